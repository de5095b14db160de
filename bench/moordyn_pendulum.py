"""MoorDyn and flighttrain side by side on a tether-only case both can express.

The case (an elastic pendulum in vacuum): the flight train's own lower tether, a 20-m
Kevlar cord of 1.5 g/m and EA = 66 kN (docs/model.md, "Reference values"; the
`descent-fast` preset),
hangs from a fixed anchor with the preset's 5-kg gondola as a point mass at its end,
and is released from rest, straight, 10 degrees from the vertical. Two releases:
- "taut" (the pendulum test proper): each segment starts stretched by the rigid
  pendulum's tension at release, g cos(10 deg) times the mass below it (flighttrain's
  `initial.stretch = "taut"`; here computed independently in `Pendulum.nodes`);
- "slack" (a drop test): every segment starts unstretched, so the bob first falls
  onto the line and then bounces on it, 15 mm about its static stretch, undamped to
  the end (the line's damping gives zeta = 8e-5 to that mode).
Strain-rate damping C = 0.398 N s per segment (the preset's 2 % of critical for 1-m
segments, here held fixed as a material constant C = EA tau whatever the segment count).
Uniform gravity 9.80665 m/s^2. No fluid: no drag, no added mass, no buoyancy.

flighttrain: train = [point_mass 5 kg, tether, anchor] in the Earth environment with every
drag coefficient zero (the point mass has no added mass, so the air does nothing).
MoorDyn 2.7 (the `moordyn` wheel): one line of the same segments between a Fixed point
and a Free point of 5 kg with zero volume; line Cd, Ca, CdAx, CaAx and EI zero; water
density 1e-6 kg/m^3 (vacuum-like: the line's buoyancy is 1e-9 of its weight); the line
sits below the free surface (anchor at z = -1 m) far above the seabed (depth 1000 m).
MoorDyn lumps the segment masses as flighttrain does (half to each end; the end halves
to the points) and its segment tension is EA eps + BA eps_dot with BA in N s (checked:
GetLineNodeTen), so both codes integrate the same discrete equations.

MoorDyn's explicit step is limited by its CFL factor dt = CFL * 2 pi sqrt(m_node / k)
(k = EA / l0); the default 0.5 is unstable with RK4 here, so it runs RK4 at CFL 0.2
(`tScheme RK4`, no `dtM`: the step is set by the CFL option), starting with `Init_NoIC`
(no initial-condition solver: the release state is the initial state).

Accuracy of both: the bob's position against a flighttrain reference at rtol = atol =
1e-10 on the same output grid, maximum over the samples [m]; also the pendulum period
from the bob's zero crossings against the analytic elastic-pendulum period.

The comparison (the main table, `fixed_tolerance`): every setting of both codes is
fixed here, before anything runs, and is the same at every segment count:
- flighttrain at rtol = atol_position = atol_velocity = `FIXED_TOL` = 1e-6, the
  scenario schema's default and the presets' own (docs/scenario.md): what a user gets
  without tuning. It is not chosen to match MoorDyn's accuracy; both errors are reported.
- MoorDyn at RK4, CFL 0.2 (above: its default CFL 0.5 is unstable here), as before.
Both sides' set-up is counted, each timing is the best of `REPEATS` = 3, CPU time
(time.process_time) beside wall time, with the 1-minute load (os.getloadavg):
- flighttrain: scenario validation (from the dict) + `build_model` + `integrate` + the
  samples (bob positions, top tension), after one untimed warm-up run of the same case in
  the same process, so that Numba's compiled cache is loaded (a warm process);
- MoorDyn: writing its input file + `Create` + `Init_NoIC` + the state-file rewrite that
  starts the interior nodes at the release positions + all the stepping and sampling.
The ratio is MoorDyn / flighttrain CPU time. Imports are counted on neither side.

The older reading (`compare`, `--ladder`) stays as a secondary "error against cost"
curve, flighttrain over `TOLERANCES`: a tolerance chosen from it after the runs is not
a comparison, and its "matched" figures are not the headline.

Run: `python bench/moordyn_pendulum.py [--segments 10 20 40 80] [--t-end 10] [--ladder]`.
"""

import argparse
import contextlib
import math
import os
import struct
import sys
import tempfile
import time
from collections.abc import Iterator
from dataclasses import asdict, dataclass, field, replace
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from flighttrain.model.build import build_model
from flighttrain.results.diagnostics import link_tensions
from flighttrain.scenario.schema import Scenario
from flighttrain.sim.driver import integrate

G = 9.80665
MOORDYN_CFL = 0.2
#: flighttrain's one tolerance for the comparison, at every segment count (rtol =
#: atol_position = atol_velocity): the schema's default, the presets' own; fixed a priori
FIXED_TOL = 1e-6
#: timed repeats of each code in the comparison (the best is kept, CPU and wall apart)
REPEATS = 3
ROOT = Path(__file__).resolve().parents[1]
#: flighttrain tolerances tried for the matched-accuracy comparison (rtol = atol)
TOLERANCES = (1e-3, 3e-4, 1e-4, 3e-5, 1e-5, 3e-6, 1e-6, 1e-7, 1e-8)
RELEASES = ("taut", "slack")
REFERENCE_TOL = 1e-10
#: an engineering accuracy for the second comparison: the bob to 1 mm (5e-5 of the line)
ACCURACY_M = 1e-3


@dataclass(frozen=True)
class Pendulum:
    """The shared case (module docstring)."""

    length: float = 20.0  #: unstretched [m]
    segments: int = 20
    linear_density: float = 0.0015  #: [kg/m]
    axial_stiffness: float = 66000.0  #: EA [N]
    damping: float = 0.398  #: strain-rate damping C per segment [N s]
    mass: float = 5.0  #: bob [kg]
    angle_deg: float = 10.0  #: release angle from the vertical
    t_end: float = 10.0  #: [s]
    rate: float = 100.0  #: output samples per second [Hz]
    release: str = "taut"  #: "taut" or "slack" (module docstring)

    def nodes(self) -> NDArray[np.float64]:
        """Positions relative to the anchor at release [m], (segments + 1, 3), from the
        anchor (row 0) down to the bob. Released taut from rest, segment i from the
        bottom holds the bob and the line nodes below it against g cos(angle): the bob
        plus half a segment (docs/model.md, the lumping) and i whole segments."""
        a = math.radians(self.angle_deg)
        down = np.array([-math.sin(a), 0.0, -math.cos(a)])
        l0 = self.length / self.segments
        m_seg = self.linear_density * l0
        below = self.mass + (np.arange(self.segments) + 0.5) * m_seg  # bottom to top
        strain = below * G * math.cos(a) / self.axial_stiffness
        if self.release == "slack":
            strain[:] = 0.0
        lengths = l0 * (1.0 + strain[::-1])  # anchor downwards
        return np.concatenate([[0.0], np.cumsum(lengths)])[:, None] * down

    @property
    def start(self) -> NDArray[np.float64]:
        """Bob position relative to the anchor at release [m]."""
        return self.nodes()[-1]


@dataclass
class Trajectory:
    """Bob position relative to the anchor and the tension at the anchor, sampled."""

    code: str
    t: NDArray[np.float64]
    bob: NDArray[np.float64]  #: (n, 3) [m]
    top_tension: NDArray[np.float64]  #: [N]
    wall_s: float  #: `integrate` alone (flighttrain) or the stepping alone (MoorDyn) [s]
    work: dict[str, Any]
    #: set-up, run and total ("setup_*", "run_*", "total_*"), wall and CPU [s]
    timing: dict[str, float] = field(default_factory=dict)


def scenario_dict(p: Pendulum, tol: float, method: str = "bdf") -> dict[str, Any]:
    """The case as a flighttrain scenario dict, rtol = atol_position = atol_velocity = tol,
    integrated by solver.method `method`."""
    return {
        "name": f"pendulum-{p.segments}seg",
        "environment": "earth",
        "ground_altitude": -4000.0,
        "train": [
            {"type": "point_mass", "name": "bob", "mass": p.mass},
            {
                "type": "tether",
                "name": "line",
                "length": p.length,
                "segments": p.segments,
                "linear_density": p.linear_density,
                "axial_stiffness": p.axial_stiffness,
                "damping": p.damping,
                "diameter": 0.0,
            },
            {"type": "anchor", "name": "anchor"},
        ],
        "initial": {
            "altitude": 0.0,
            "velocity": [0.0, 0.0, 0.0],
            "tilt_deg": p.angle_deg,
            "stretch": "taut" if p.release == "taut" else "none",
        },
        "solver": {
            "t_end": p.t_end,
            "output_rate": p.rate,
            "rtol": tol,
            "atol_position": tol,
            "atol_velocity": tol,
            "method": method,
        },
    }


def scenario(p: Pendulum, tol: float) -> Scenario:
    """The case as a validated flighttrain scenario (`scenario_dict`)."""
    return Scenario.model_validate(scenario_dict(p, tol))


def _clock() -> tuple[float, float]:
    return time.perf_counter(), time.process_time()


def _since(start: tuple[float, float]) -> tuple[float, float]:
    now = _clock()
    return now[0] - start[0], now[1] - start[1]


def _timing(setup: tuple[float, float], total: tuple[float, float]) -> dict[str, float]:
    run = total[0] - setup[0], total[1] - setup[1]
    names = ("setup", setup), ("run", run), ("total", total)
    return {f"{n}_{k}_s": v[i] for n, v in names for i, k in enumerate(("wall", "cpu"))}


def _best(runs: list[Trajectory]) -> Trajectory:
    """The last run with each timing the minimum over `runs` (taken apart)."""
    best = {k: min(r.timing[k] for r in runs) for k in runs[0].timing}
    return replace(runs[-1], wall_s=min(r.wall_s for r in runs), timing=best)


def _flighttrain_once(p: Pendulum, tol: float, method: str = "bdf") -> Trajectory:
    """From the scenario dict to the samples: validation, `build_model`, `integrate`, the
    bob positions and the top tension; timed, set-up apart."""
    start = _clock()
    model = build_model(Scenario.model_validate(scenario_dict(p, tol, method)))
    setup = _since(start)
    t0 = time.perf_counter()
    run = integrate(model)
    wall = time.perf_counter() - t0
    pos = model.layout.positions(run.y)
    anchor = model.node_index("anchor")
    ten = link_tensions(model, run.y, run.link_active)[:, model.item_links["line"][-1]]
    bob = pos[:, 0] - pos[:, anchor]
    total = _since(start)
    c = run.counters
    work = {
        "steps": c.steps,
        "rhs_evaluations": c.rhs_evaluations,
        "jacobian_evaluations": c.jacobian_evaluations,
    }
    return Trajectory("flighttrain", run.t, bob, ten, wall, work, _timing(setup, total))


def run_flighttrain(
    p: Pendulum, tol: float, repeats: int = 1, warm_up: bool = False, method: str = "bdf"
) -> Trajectory:
    """Integrate the case with flighttrain, each repeat from the scenario dict; `wall_s`
    is `integrate` alone, `timing` the whole (`_flighttrain_once`), each the best of
    repeats. warm_up: one untimed run first (loads Numba's compiled cache)."""
    if warm_up:
        _flighttrain_once(p, tol, method)
    return _best([_flighttrain_once(p, tol, method) for _ in range(repeats)])


def moordyn_input(p: Pendulum, cfl: float, scheme: str) -> str:
    """A MoorDyn v2 input file of the case (the layout of MoorDyn's tests/Mooring)."""
    z_anchor = -1.0
    x, z = float(p.start[0]), float(p.start[2])
    return f"""--------------------- MoorDyn Input File -----------------------------------
flighttrain benchmark: elastic pendulum in vacuum (bench/moordyn_pendulum.py)
----------------------- LINE TYPES ------------------------------------------
TypeName   Diam    Mass/m     EA         BA/-zeta    EI         Cd     Ca     CdAx    CaAx
(name)     (m)     (kg/m)     (N)        (N-s/-)     (N-m^2)    (-)    (-)    (-)     (-)
main   0.0015  {p.linear_density!r}  {p.axial_stiffness!r}  {p.damping!r}  0 0 0 0 0
---------------------- POINTS -----------------------------------------------
ID    Attachment  X       Y       Z       Mass   Volume  CdA    Ca
(#)   (-)         (m)     (m)     (m)     (kg)   (m^3)   (m^2)  (-)
1     Fixed       0.0     0.0     {z_anchor!r}   0.0    0.0     0.0    0.0
2     Free        {x:.17g}   0.0     {z + z_anchor:.17g}   {p.mass!r}   0.0   0.0   0.0
---------------------- LINES ------------------------------------------------
ID   LineType   AttachA  AttachB  UnstrLen  NumSegs  LineOutputs
(#)  (name)     (#)      (#)      (m)       (-)      (-)
1    main       1        2        {p.length!r}   {p.segments}   -
---------------------- OPTIONS ----------------------------------------------
0             writeLog   no log file
{scheme}      tScheme    time integration scheme
{cfl!r}       CFL        step from the CFL factor (no dtM given)
1E-6          WtrDnsty   vacuum-like fluid density (kg/m^3)
1000.0        WtrDpth    seabed far below (m)
{G!r}         gravity    (m/s^2)
------------------------- need this line ------------------------------------
"""


@contextlib.contextmanager
def _quiet() -> Iterator[None]:
    """Silence MoorDyn's C++ console output (file descriptors 1 and 2)."""
    sys.stdout.flush()
    sys.stderr.flush()
    saved = os.dup(1), os.dup(2)
    null = os.open(os.devnull, os.O_WRONLY)
    try:
        os.dup2(null, 1)
        os.dup2(null, 2)
        yield
    finally:
        os.dup2(saved[0], 1)
        os.dup2(saved[1], 2)
        for fd in (*saved, null):
            os.close(fd)


def _straight_start(system: Any, tmp: str, p: Pendulum) -> None:
    """Put the line's interior nodes on the straight line at `Pendulum.nodes`, at rest, as
    flighttrain starts.

    MoorDyn places them on a static catenary even with `Init_NoIC`. Its state file
    (SaveState / LoadState, the format of moordyn.moorpyic: b"MoorDyn", two version
    bytes, uint64 count and instances, then per instance uint64 rows, cols and the
    doubles) holds the free point and then the line's N - 1 interior nodes (x, v).
    """
    import moordyn

    path = os.path.join(tmp, "state.bin")
    moordyn.SaveState(system, path)
    with open(path, "rb") as f:
        data = bytearray(f.read())
    off = 9 + 16
    n_inst = struct.unpack_from("<Q", data, 9 + 8)[0]
    anchor = np.array(moordyn.GetPointPos(moordyn.GetPoint(system, 1)))
    for _ in range(n_inst):
        rows, cols = struct.unpack_from("<QQ", data, off)
        off += 16
        if rows == p.segments - 1 and cols == 6:
            nodes = np.hstack([anchor + p.nodes()[1:-1], np.zeros((rows, 3))])
            data[off : off + 8 * rows * cols] = nodes.astype("<f8").tobytes()
        off += 8 * rows * cols
    with open(path, "wb") as f:
        f.write(data)
    moordyn.LoadState(system, path)


def run_moordyn(p: Pendulum, cfl: float = MOORDYN_CFL, scheme: str = "RK4") -> Trajectory:
    """Integrate the case with MoorDyn; `wall_s` is the stepping loop alone, `timing`
    counts the set-up too: the input file, Create, Init_NoIC and the state rewrite."""
    import cmoordyn
    import moordyn

    n_out = round(p.t_end * p.rate)
    dt_out = 1.0 / p.rate
    bob = np.zeros((n_out + 1, 3))
    ten = np.full(n_out + 1, np.nan)  # MoorDyn computes tensions only as it steps
    with tempfile.TemporaryDirectory() as tmp, _quiet():
        begin = _clock()
        path = os.path.join(tmp, "pendulum.txt")
        with open(path, "w") as f:
            f.write(moordyn_input(p, cfl, scheme))
        system = moordyn.Create(path)
        moordyn.SetVerbosity(system, moordyn.LEVEL_NONE)
        moordyn.Init_NoIC(system, [], [])
        _straight_start(system, tmp, p)
        point = moordyn.GetPoint(system, 2)
        anchor = np.array(moordyn.GetPointPos(moordyn.GetPoint(system, 1)))
        line = moordyn.GetLine(system, 1)
        bob[0] = np.array(moordyn.GetPointPos(point)) - anchor
        setup = _since(begin)
        t = 0.0
        start = time.perf_counter()
        for k in range(1, n_out + 1):
            moordyn.Step(system, [], [], t, dt_out)
            t = k * dt_out
            bob[k] = moordyn.GetPointPos(point)
            # the top segment's tension (node 0 is end A, the anchor): elastic + damping
            ten[k] = np.linalg.norm(moordyn.GetLineNodeTen(line, 0))
        wall = time.perf_counter() - start
        total = _since(begin)
        dt = float(cmoordyn.get_dt(system))
        moordyn.Close(system)
    bob[1:] -= anchor
    work = {"scheme": scheme, "cfl": cfl, "dt_s": dt, "steps": round(p.t_end / dt)}
    t_out = np.arange(n_out + 1) * dt_out
    return Trajectory("moordyn", t_out, bob, ten, wall, work, _timing(setup, total))


def position_error(a: Trajectory, b: Trajectory) -> float:
    """Maximum over the common samples of the distance between the bobs [m]."""
    n = min(len(a.t), len(b.t))
    return float(np.linalg.norm(a.bob[:n] - b.bob[:n], axis=1).max())


def measured_period(tr: Trajectory) -> float:
    """Pendulum period [s] from the bob's x zero crossings (linear interpolation)."""
    x = tr.bob[:, 0]
    k = np.flatnonzero(np.sign(x[1:]) != np.sign(x[:-1]))
    tc = tr.t[k] - x[k] * (tr.t[k + 1] - tr.t[k]) / (x[k + 1] - x[k])
    if len(tc) < 2:
        return math.nan
    return float(2.0 * (tc[-1] - tc[0]) / (len(tc) - 1))


def analytic_period(p: Pendulum) -> float:
    """Period of the case to first order in amplitude, line mass and stretch [s].

    A bob M on a uniform line of mass m and length L is a physical pendulum of
    omega^2 = g (M + m/2) / (L (M + m/3)); the line stretches by the mean strain
    (M + m/2) g / EA; the finite amplitude theta0 lengthens the period by
    (1 + theta0^2 / 16) (Landau & Lifshitz, Mechanics, sec. 28, problem 1).
    """
    m_line = p.linear_density * p.length
    strain = (p.mass + 0.5 * m_line) * G / p.axial_stiffness
    length = p.length * (1.0 + strain)
    omega2 = G * (p.mass + 0.5 * m_line) / (length * (p.mass + m_line / 3.0))
    theta0 = math.radians(p.angle_deg)
    return 2.0 * math.pi / math.sqrt(omega2) * (1.0 + theta0**2 / 16.0)


_REFERENCES: dict[Pendulum, Trajectory] = {}


def reference(p: Pendulum) -> Trajectory:
    """flighttrain at `REFERENCE_TOL`, once per case in a process."""
    if p not in _REFERENCES:
        _REFERENCES[p] = run_flighttrain(p, REFERENCE_TOL)
    return _REFERENCES[p]


def fixed_tolerance(p: Pendulum, repeats: int = REPEATS, method: str = "bdf") -> dict[str, Any]:
    """The comparison (module docstring): flighttrain at `FIXED_TOL` by solver.method
    `method`, MoorDyn at RK4 and CFL 0.2, set-up counted on both sides, best of
    `repeats`; both against the reference (BDF, whatever `method`). Timings: the whole
    (total_*), the set-up and the run apart, CPU and wall [s]."""
    load = [os.getloadavg()[0]]
    ft = run_flighttrain(p, FIXED_TOL, repeats, warm_up=True, method=method)
    load.append(os.getloadavg()[0])
    md = _best([run_moordyn(p) for _ in range(repeats)])
    load.append(os.getloadavg()[0])
    ref = reference(p)
    period = analytic_period(p)

    def side(tr: Trajectory) -> dict[str, Any]:
        t = measured_period(tr)
        return {
            **tr.timing,
            "error_m": position_error(tr, ref),
            "period_s": t,
            "period_error_rel": t / period - 1.0,
            **tr.work,
        }

    tm = md.timing, ft.timing
    return {
        "segments": p.segments,
        "release": p.release,
        "t_end": p.t_end,
        "flighttrain": {"rtol": FIXED_TOL, "atol": FIXED_TOL, "method": method, **side(ft)},
        "moordyn": side(md),
        "ratio_cpu": tm[0]["total_cpu_s"] / tm[1]["total_cpu_s"],
        "ratio_wall": tm[0]["total_wall_s"] / tm[1]["total_wall_s"],
        "period_s": {"analytic": period, "reference": measured_period(ref)},
        "reference_period_error_rel": measured_period(ref) / period - 1.0,
        "load_1min": {"before_flighttrain": load[0], "before_moordyn": load[1], "after": load[2]},
    }


def compare(p: Pendulum, repeats: int = 1, tolerances: tuple[float, ...] = TOLERANCES) -> dict:  # type: ignore[type-arg]
    """The secondary "error against cost" curve: MoorDyn at its stable step, flighttrain
    over `tolerances` (`wall_s`: `integrate` alone; `total_cpu_s`: with the set-up), both
    against the reference. "matched" and "at accuracy" choose the tolerance after the
    runs: readings of the curve, not the comparison (`fixed_tolerance`)."""
    ref = reference(p)
    md = _best([run_moordyn(p) for _ in range(repeats)])
    md_err = position_error(md, ref)
    rows = []
    for tol in tolerances:
        ft = run_flighttrain(p, tol, repeats)
        err = position_error(ft, ref)
        rows.append({"tol": tol, "wall_s": ft.wall_s, "error_m": err, **ft.timing, **ft.work})
    matched = [r for r in rows if r["error_m"] <= md_err]
    best = min(matched, key=lambda r: r["wall_s"]) if matched else None
    # MoorDyn cannot trade accuracy for speed (its step is the stability limit); at a
    # stated accuracy, compare each code's cheapest run that meets it
    enough = [r for r in rows if r["error_m"] <= ACCURACY_M]
    cheap = min(enough, key=lambda r: r["wall_s"]) if enough and md_err <= ACCURACY_M else None
    # the work-precision reading of the 10x target: the finest error flighttrain reaches
    # in a tenth of MoorDyn's time (any coarser requirement is met 10x faster too)
    fast = [r for r in rows if r["wall_s"] <= md.wall_s / 10.0]
    finest = min(fast, key=lambda r: r["error_m"]) if fast else None
    return {
        "segments": p.segments,
        "release": p.release,
        "t_end": p.t_end,
        "moordyn": {"wall_s": md.wall_s, "error_m": md_err, **md.timing, **md.work},
        "flighttrain": rows,
        "matched": best,
        "speedup_at_matched_accuracy": md.wall_s / best["wall_s"] if best else None,
        "at_accuracy": {"accuracy_m": ACCURACY_M, "flighttrain": cheap},
        "speedup_at_accuracy": md.wall_s / cheap["wall_s"] if cheap else None,
        "finest_error_at_a_tenth_m": finest["error_m"] if finest else None,
        "agreement_m": position_error(md, ref),
        "period_s": {
            "analytic": analytic_period(p),
            "moordyn": measured_period(md),
            "flighttrain_reference": measured_period(ref),
        },
    }


def plot_work_precision(
    cases: list[dict[str, Any]], path: str, fixed: list[dict[str, Any]] | None = None
) -> None:
    """Time against error for each `compare` result: flighttrain's tolerance ladder (the
    secondary "error against cost" curve) and MoorDyn at its stable step, one panel per
    release and segment count; `fixed` (`fixed_tolerance` results) marks the comparison
    proper. Time is CPU with the set-up where the runs have it, else wall time."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    releases = sorted({c["release"] for c in cases}, key=RELEASES.index)
    segments = sorted({c["segments"] for c in cases})
    fig, axes = plt.subplots(
        len(releases), len(segments), figsize=(3.2 * len(segments), 3.0 * len(releases)),
        sharex=True, sharey=True, squeeze=False,
    )  # fmt: skip
    cpu = "total_cpu_s" in cases[0]["moordyn"]
    key = "total_cpu_s" if cpu else "wall_s"
    by_case = {(f["release"], f["segments"]): f for f in fixed or []}
    for c in cases:
        ax = axes[releases.index(c["release"])][segments.index(c["segments"])]
        ft = c["flighttrain"]
        ax.loglog([r["error_m"] for r in ft], [r[key] for r in ft], "o-", ms=3, color="0.6",
                  label="error against cost: flighttrain rtol ladder")  # fmt: skip
        md = c["moordyn"]
        ax.loglog([md["error_m"]], [md[key]], "s", color="C3", label="MoorDyn RK4, CFL 0.2")
        ax.axhline(md[key] / 10.0, color="C3", lw=0.8, ls=":", label="MoorDyn / 10")
        f = by_case.get((c["release"], c["segments"]))
        if f:
            m, t = f["moordyn"], f["flighttrain"]
            ax.loglog([m["error_m"]], [m["total_cpu_s"]], "s", mfc="none", color="C3", ms=8,
                      label="MoorDyn, comparison run")  # fmt: skip
            ax.loglog([t["error_m"]], [t["total_cpu_s"]], "*", color="C0", ms=10,
                      label=f"flighttrain rtol {FIXED_TOL:g} (the comparison)")  # fmt: skip
        ax.axvline(ACCURACY_M, color="0.5", lw=0.8, ls="--", label="1 mm")
        ax.set_title(f"{c['release']} release, {c['segments']} segments", fontsize=9)
        ax.grid(True, which="major", lw=0.3)
    for ax in axes[-1]:
        ax.set_xlabel("bob position error [m]")
    for row in axes:
        row[0].set_ylabel("CPU s with set-up, 10 s" if cpu else "wall time for 10 s [s]")
    fig.legend(*axes[0][0].get_legend_handles_labels(), loc="lower center", ncol=6, fontsize=8)
    fig.tight_layout(rect=(0.0, 0.06, 1.0, 1.0))
    fig.savefig(path, dpi=110)
    plt.close(fig)


def _row(c: dict[str, Any]) -> str:
    f, m = c["flighttrain"], c["moordyn"]
    return (
        f"| {c['segments']} | {c['release']} | {f['total_cpu_s']:.4f} | {f['total_wall_s']:.4f} "
        f"| {f['setup_cpu_s'] * 1e3:.1f} | {m['total_cpu_s']:.3f} | {m['total_wall_s']:.3f} "
        f"| {m['setup_cpu_s'] * 1e3:.1f} | {c['ratio_cpu']:.3g} | {c['ratio_wall']:.3g} "
        f"| {f['error_m']:.1e} | {m['error_m']:.1e} | {f['period_error_rel']:.1e} "
        f"| {m['period_error_rel']:.1e} | {f['steps']:,} | {m['steps']:,} "
        f"| {c['load_1min']['before_flighttrain']:.1f}-{c['load_1min']['after']:.1f} |"
    )


HEADER = (
    "| N | release | flighttrain CPU s | wall s | set-up CPU ms | MoorDyn CPU s | wall s "
    "| set-up CPU ms | ratio CPU | ratio wall | flighttrain error m | MoorDyn error m "
    "| flighttrain period error | MoorDyn period error | flighttrain steps | MoorDyn steps "
    "| load |\n" + "|---" * 17 + "|"
)


def main(argv: list[str]) -> int:
    a = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    a.add_argument("--segments", type=int, nargs="*", default=[10, 20, 40, 80])
    a.add_argument("--t-end", type=float, default=10.0)
    a.add_argument("--release", choices=RELEASES, nargs="*", default=list(RELEASES))
    a.add_argument("--ladder", action="store_true", help="also the error-against-cost curve")
    a.add_argument(
        "--method", default="bdf", help="flighttrain's solver.method (the reference: BDF)"
    )
    a.add_argument("--out", default=str(ROOT / "bench" / "results" / "moordyn_fixed_tol.json"))
    a.add_argument("--figure", default=str(ROOT / "docs" / "figures" / "speed-moordyn.png"))
    args = a.parse_args(argv)
    import json
    from importlib.metadata import version

    cases = [
        replace(Pendulum(), segments=n, t_end=args.t_end, release=r)
        for r in args.release
        for n in args.segments
    ]
    start, load0 = _clock(), os.getloadavg()
    fixed = [fixed_tolerance(p, method=args.method) for p in cases]
    print(HEADER, *map(_row, fixed), sep="\n", flush=True)
    tol = dict(rtol=FIXED_TOL, atol_position=FIXED_TOL, atol_velocity=FIXED_TOL)
    out: dict[str, Any] = {
        "settings": {
            "case": asdict(Pendulum()) | {"t_end": args.t_end},
            "flighttrain": tol | {"warm_up_runs": 1, "method": args.method},
            "moordyn": {"scheme": "RK4", "cfl": MOORDYN_CFL, "version": version("moordyn")},
            "repeats": REPEATS,
            "best_of": "minimum of each timing apart",
            "reference_tol": REFERENCE_TOL,
            "ratio": "MoorDyn / flighttrain, total CPU",
        },
        "machine": {"cpus": os.cpu_count(), "load_start": load0, "load_end": os.getloadavg()},
        "elapsed_wall_cpu_s": _since(start),
        "cases": fixed,
    }
    for step in range(1 + args.ladder):  # the comparison saved before the ladder runs
        out |= {"ladder": [compare(p) for p in cases] if step else None}
        out["machine"]["load_end"] = os.getloadavg()
        Path(args.out).write_text(json.dumps(out, indent=1, default=float) + "\n")
        print(f"saved {args.out}", flush=True)
    if args.ladder:
        plot_work_precision(out["ladder"], args.figure, fixed)
        print(f"saved {args.figure}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
