"""S1 map: where in design space slow balloon inflation calms the gondola (paper Sec. V.A).

Run: `.venv/bin/python studies/s1_inflation_map.py` (about an hour with two Dask workers
here; the whipping cases take about 17 million steps each). `--no-run` only reads what
the sweeps stored so far and writes the results and figures (cases not yet run are
listed as missing). Writes studies/results/s1_inflation_map.json and
docs/figures/s1-map-paper.png, s1-map-defaults.png, s1-cuts.png; docs/validation.md
quotes the numbers. The sweeps go to out/s1-inflation-map/ (resumable: rerunning the
command skips the cases already stored).

Two sweeps of explicit cases (combine = "zip"), each a list in the order it runs:

- `paper`: the literal set-up (`descent-fast-paper`), with
  - the map: the `sweep-inflation-map` preset's inflation durations x gondola drag
    areas, with the point balloon and with the finite one (`body = "sphere"`);
  - 1-D cuts through tether damping ratio, lateral shedding coefficient and final
    balloon radius, at 5-s and 100-s inflation, gondola drag area 0 and 0.25 m^2;
  - convergence: a few of the map's cases at rtol 1e-7 and with 40 tether segments.
- `defaults`: the same map on the documented defaults (`descent-fast`: inflation by
  gas mass, shedding coefficient 0.1, tether drag), and its convergence cases.

The finite-balloon cases run last in each sweep, on a coarser grid and with a step cap
(SPHERE_MAX_STEPS): a capped case is `incomplete` and shows as such, never as a number;
its whipping flag still holds (the slack it had before the cap is a lower bound). The
literal set-up's sweep runs first.
"""

import json
import os
import resource
import sys
import time
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd
import tomli_w

import flighttrain
from flighttrain.sweep.paths import get_path
from flighttrain.sweep.runner import load_sweep, run_sweep
from flighttrain.sweep.store import CaseStore

HERE = Path(__file__).parent
ROOT = HERE.parent
FIGS = ROOT / "docs" / "figures"
OUT = ROOT / "out" / "s1-inflation-map"
PRESET = "sweep-inflation-map"
WORKERS = 2

DUR = "train.balloon.inflation.times.1"
DRAG = "train.gondola.drag_area"
BODY = "train.balloon.body"
DAMP = "train.tether.damping_ratio"
SHED = "train.balloon.shedding_coefficient"
RADIUS = "train.balloon.inflation.values.1"  #: final radius [m] (radius tables only)
RTOL = "solver.rtol"
SEG = "train.tether.segments"
CAP = "solver.max_steps"

#: cut levels (the base's own level is the map's case); final radius 2 m is about the
#: documented defaults' 1.96-m balloon (20 % free lift), 12 m the paper's
CUTS = {DAMP: [0.005, 0.1, 0.3], SHED: [0.0, 0.1, 0.2], RADIUS: [2.0, 4.0, 8.0]}
CUT_DURATIONS = [5.0, 100.0]
CUT_DRAGS = [0.0, 0.25]
#: convergence samples (inflation duration, gondola drag area): whipping, marginal,
#: bounded fast and bounded slow on the literal set-up
CONVERGENCE = {
    "paper": [(5.0, 0.0), (20.0, 0.0), (5.0, 0.25), (100.0, 0.0)],
    "defaults": [(5.0, 0.1), (100.0, 0.1)],
}
#: (rtol, tether segments) besides the base (1e-6, 20)
VARIANTS = [(1e-7, 20), (1e-6, 40)]
#: the finite-balloon (sphere) panels: a coarser grid, within the budget of about two
#: hours on two cores (a sphere case with 5-s inflation takes 1-3 minutes, not 1-3 s)
SPHERE_DURATIONS = [5.0, 20.0, 100.0]
SPHERE_DRAGS = [0.0, 0.05, 0.25, 0.5]
#: and a step cap on them, about 130 s of CPU here (the point balloon's whipping case
#: takes 17 M steps; the sphere with drag 0.25 and 5-s inflation 5.8 M)
SPHERE_MAX_STEPS = 10_000_000
BASES = {"paper": "descent-fast-paper", "defaults": "descent-fast"}


def map_levels() -> tuple[list[float], list[float]]:
    """The preset's inflation durations and gondola drag areas."""
    sweep = load_sweep(PRESET)
    grids = {g.path: g.levels() for g in sweep.spec.grid}
    return [float(v) for v in grids[DUR]], [float(v) for v in grids[DRAG]]


def whip_prone(p: dict[str, Any]) -> bool:
    """A case likely to whip (light gondola drag, short inflation, strong shedding): run
    late, as each takes minutes."""
    return p[DRAG] <= 0.02 and p[DUR] <= 20.0 and p.get(SHED, 0.4) >= 0.2


def cases(which: str) -> list[tuple[str, dict[str, Any]]]:
    """(role, parameters) of every case of sweep `which`, in the order they run; a case
    with several roles (a cut's base level is a map case) appears once, first role."""
    durations, drags = map_levels()
    base = flighttrain.load_scenario(BASES[which]).model_dump(mode="json")
    paths = [BODY, DUR, DRAG, DAMP, SHED, RTOL, SEG, CAP] + ([RADIUS] if which == "paper" else [])
    default = {p: get_path(base, p) for p in paths}

    def case(**kw: Any) -> dict[str, Any]:
        c = dict(default)
        c.update({k.replace("__", "."): v for k, v in kw.items()})
        return c

    point = [("map", case(**{BODY: "point", DUR: d, DRAG: g})) for d in durations for g in drags]
    sphere = [
        ("map", case(**{BODY: "sphere", DUR: d, DRAG: g, CAP: SPHERE_MAX_STEPS}))
        for d in SPHERE_DURATIONS
        for g in SPHERE_DRAGS
    ]
    cut = []
    if which == "paper":
        for path, levels in CUTS.items():
            for d in CUT_DURATIONS:
                for g in CUT_DRAGS:
                    cut += [(f"cut {path}", case(**{DUR: d, DRAG: g, path: v})) for v in levels]
    conv = [
        ("convergence", case(**{DUR: d, DRAG: g, RTOL: r, SEG: n}))
        for d, g in CONVERGENCE[which]
        for r, n in VARIANTS
    ]
    rest = point + cut + conv
    order = [c for c in rest if not whip_prone(c[1])] + [c for c in rest if whip_prone(c[1])]
    # cheapest first: slow inflation, then heavy drag
    order += sorted(sphere, key=lambda c: (-c[1][DUR], -c[1][DRAG]))
    seen: dict[str, int] = {}
    out: list[tuple[str, dict[str, Any]]] = []
    for role, p in order:
        key = json.dumps(p, sort_keys=True)
        if key not in seen:
            seen[key] = len(out)
            out.append((role, p))
    return out


def sweep_file(which: str) -> Path:
    """The zip sweep of `which`, written as a TOML file beside its directory."""
    listed = cases(which)
    params = list(listed[0][1])
    strength = load_sweep(PRESET).spec.metrics.strength
    spec: dict[str, Any] = {
        "name": f"s1-inflation-map-{which}",
        "description": f"S1 map, {BASES[which]}: roles {sorted({r for r, _ in listed})}",
        "base": BASES[which],
        "seed": 2024,
        "combine": "zip",
        "grid": [{"path": p, "values": [c[p] for _, c in listed]} for p in params],
        "metrics": {"strength": strength},
    }
    OUT.mkdir(parents=True, exist_ok=True)
    path = OUT / f"{which}.toml"
    path.write_text(tomli_w.dumps(spec))
    return path


def run(which: str) -> dict[str, Any]:
    """Run (or resume) sweep `which`; its wall time and the CPU time of its cases."""
    sweep = load_sweep(sweep_file(which))
    t0 = time.perf_counter()
    done = [0]

    def progress(rec: dict[str, Any]) -> None:
        done[0] += 1
        print(
            f"  {which} case {rec['case']:3d} {rec['status']:<10} "
            f"{rec.get('wall_time_s', float('nan')):7.1f} s  ({done[0]} this run)",
            flush=True,
        )

    cpu0 = _children_cpu()
    outcome = run_sweep(sweep, OUT / which, workers=WORKERS, on_record=progress)
    wall = time.perf_counter() - t0
    cpu = _children_cpu() - cpu0
    print(f"{which}: {outcome.ran} run, {outcome.skipped} stored before, {wall:.0f} s wall, "
          f"{cpu:.0f} s CPU of the workers")  # fmt: skip
    return {"wall_s": wall, "worker_cpu_s": cpu, "ran": outcome.ran, "skipped": outcome.skipped}


def _children_cpu() -> float:
    """CPU time [s] of this process's ended children: the local cluster's worker
    processes, once it has shut down."""
    r = resource.getrusage(resource.RUSAGE_CHILDREN)
    return r.ru_utime + r.ru_stime


def table(which: str) -> pd.DataFrame:
    """Every stored case of sweep `which` (complete, incomplete or failed), with its
    role and wall time (= its CPU time: a worker is single-threaded); the cases not
    stored yet as status "missing"."""
    listed = cases(which)
    store = CaseStore(OUT / which)
    got = store.records() if (OUT / which).exists() else pd.DataFrame()
    rows = []
    by_case = {} if got.empty else {int(r["case"]): r for _, r in got.iterrows()}
    for i, (role, p) in enumerate(listed):
        r = dict(by_case[i]) if i in by_case else {"case": i, "status": "missing"}
        r.update(p)
        r["role"] = role
        r.setdefault("wall_time_s", np.nan)
        rows.append(r)
    return pd.DataFrame(rows)


def main(args: list[str]) -> int:
    """Run both sweeps (unless --no-run), then write the results and figures (unless
    --run-only). Each run's wall time, its cases' CPU time and the load average before
    and after are kept in OUT/timings.json, so a later --no-run reports them."""
    log = OUT / "timings.json"
    timings: dict[str, Any] = json.loads(log.read_text()) if log.exists() else {}
    if "--no-run" not in args:
        for which in ("paper", "defaults"):
            before = os.getloadavg()
            runs = timings.setdefault(which, [])  # one entry per command (resumed runs)
            runs.append(run(which) | {"load_before": before, "load_after": os.getloadavg()})
            log.write_text(json.dumps(timings, indent=2))
    if "--run-only" in args:
        return 0
    from s1_inflation_map_report import report

    return report({w: table(w) for w in ("defaults", "paper")}, timings)


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
