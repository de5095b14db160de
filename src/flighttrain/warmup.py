"""Compiling the numeric core ahead of the first run (`flighttrain warmup`).

Numba compiles the core (right-hand side, Jacobian, event and output kernels,
diagnostics) at its first use and caches the machine code on disk, keyed by the core's
source (physics/jit.py). On the 2-core development machine that first use costs
35-45 s; every later run loads the cache in well under a second. `warmup` pays the
compile once, visibly, by running a fraction of a second of each kind of preset (point
masses with a balloon and a parachute, a rigid gondola in both control modes, ripstitch
links between anchors, a timeline with stowed tethers, turbulence) and drawing one
figure (matplotlib builds its font cache on its first figure).
"""

import tempfile
import time
from collections.abc import Callable
from pathlib import Path

import numba

import flighttrain.physics.jit  # noqa: F401  (sets numba's cache directory)

#: the presets whose first fraction of a second compiles every specialisation a run uses
WARMUP_PRESETS = (
    "descent-fast",
    "pointing-gust-ideal",
    "pointing-gust",
    "ripstitch-pull",
    "mars-deployment",
    "wind-descent",
)
#: simulated time of each warm-up run [s]
WARMUP_T_END = 0.05
#: what the compile takes on the development machine (2 cores) [s]
TYPICAL_COMPILE_S = 40


def cache_dir() -> Path:
    """Where numba keeps the compiled core of this version of the source."""
    return Path(str(numba.config.CACHE_DIR))  # type: ignore[attr-defined]


#: what compiling the Radau method (solver.method "radau5", sim/radau.py) takes [s]; the
#: warm-up leaves it to the first run that asks for it
TYPICAL_RADAU_COMPILE_S = 35


def core_is_compiled(method: str = "bdf") -> bool:
    """True if the cache holds compiled code for this source (some run or a warm-up
    has compiled it), and for `method` "radau5" the Radau method's too; a run then
    starts without the compile."""
    d = cache_dir()
    if not (d.is_dir() and any(d.rglob("*.nbi"))):
        return False
    return method != "radau5" or any(d.rglob("radau.*.nbi"))


def compile_message(method: str = "bdf") -> str:
    """What a run prints when it is about to compile the core (or the Radau method)."""
    if method == "radau5" and core_is_compiled():
        return f"compiling the Radau method (once per install, about {TYPICAL_RADAU_COMPILE_S} s)"
    return (
        f"compiling the numeric core (once per install, about {TYPICAL_COMPILE_S} s; "
        "`flighttrain warmup` does it ahead)"
    )


def warm_up(report: Callable[[str, float], None]) -> float:
    """Run each of WARMUP_PRESETS for WARMUP_T_END s and draw one figure; call
    `report(name, seconds)` after each. Returns the total time [s]."""
    from flighttrain.api import simulate
    from flighttrain.plots import descent
    from flighttrain.scenario.load import load_scenario

    start = time.perf_counter()
    ds = None
    for name in WARMUP_PRESETS:
        t0 = time.perf_counter()
        sc = load_scenario(name)
        sc = sc.model_copy(update={"solver": sc.solver.model_copy(update={"t_end": WARMUP_T_END})})
        out = simulate(sc)
        ds = out if ds is None else ds
        report(name, time.perf_counter() - t0)
    t0 = time.perf_counter()
    with tempfile.TemporaryDirectory() as tmp:
        assert ds is not None
        descent.time_histories(ds, Path(tmp) / "warmup.png")
    report("figures", time.perf_counter() - t0)
    return time.perf_counter() - start
