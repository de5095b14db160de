"""Where the time of a flighttrain run goes (docs/speed.md, "Where the time goes").

Run: `python bench/where_time_goes.py [PRESET ...]` (default descent-fast and pointing-gust).
For each preset it prints and saves to bench/results/profile.json:

- a cProfile of `integrate` (Python-level time by function, top entries);
- the cost of one right-hand side two ways: the compiled kernel called in a compiled
  loop (what CVODE's C callbacks pay, sim/callbacks.py) and the kernel called from
  Python (Numba's dispatch, what a Python-level solver wrapper would add); likewise the
  Jacobian;
- the run's wall time split into rhs, Jacobian and remaining (CVODE's own work: the band
  LU factorisations and solves, vector operations; and the driver's Python between
  output times), from the kernels' per-call costs and the counters;
- the step count with CVODE's maximum BDF order 2 (the default) and 5.
"""

import cProfile
import io
import pstats
import sys
import time
from typing import Any

import numba
import numpy as np

import measure
from flighttrain.model import band as bd
from flighttrain.model.build import Model, build_model
from flighttrain.model.forces import rhs
from flighttrain.model.initial import initial_state
from flighttrain.model.jacobian import jacobian_add
from flighttrain.scenario.load import load_scenario
from flighttrain.sim.driver import bandwidth, integrate

CALLS = 100_000


@numba.njit(cache=False)
def _kernel_loop(n, t, y, ydot, core):  # type: ignore[no-untyped-def]
    for _ in range(n):
        rhs(t, y, ydot, core)


@numba.njit(cache=False)
def _jacobian_loop(n, t, y, jac, core):  # type: ignore[no-untyped-def]
    for _ in range(n):
        jac.cols[:, :] = 0.0  # as the C callback does
        jacobian_add(t, y, jac, core)


def _per_call(fn: Any, calls: int) -> float:
    start = time.perf_counter()
    for _ in range(calls):
        fn()
    return 1e6 * (time.perf_counter() - start) / calls


def call_costs(model: Model) -> dict[str, float]:
    """Microseconds per rhs / Jacobian evaluation, by calling path."""
    core = model.core()
    y = initial_state(model)
    ydot = np.zeros_like(y)
    jac = bd.empty(len(y), *bandwidth(model))
    t = 0.5
    _kernel_loop(1, t, y, ydot, core)
    _jacobian_loop(1, t, y, jac, core)
    start = time.perf_counter()
    _kernel_loop(CALLS, t, y, ydot, core)
    kernel = 1e6 * (time.perf_counter() - start) / CALLS
    start = time.perf_counter()
    _jacobian_loop(CALLS // 10, t, y, jac, core)
    jac_kernel = 1e6 * (time.perf_counter() - start) / (CALLS // 10)

    def jacobian_from_python() -> None:
        jac.cols[:, :] = 0.0
        jacobian_add(t, y, jac, core)

    return {
        "rhs_kernel_us": kernel,
        "rhs_from_python_us": _per_call(lambda: rhs(t, y, ydot, core), CALLS),
        "jacobian_kernel_us": jac_kernel,
        "jacobian_from_python_us": _per_call(jacobian_from_python, CALLS // 10),
        "states": float(len(y)),
    }


def profile_run(model: Model, top: int = 15) -> tuple[str, float]:
    """cProfile of one integration: (report of the top entries by own time, wall [s])."""
    prof = cProfile.Profile()
    start = time.perf_counter()
    prof.enable()
    integrate(model)
    prof.disable()
    wall = time.perf_counter() - start
    out = io.StringIO()
    pstats.Stats(prof, stream=out).sort_stats("tottime").print_stats(top)
    return out.getvalue(), wall


def max_order_steps(model: Model) -> dict[str, dict[str, float]]:
    """Steps, evaluations and wall time with the BDF order capped at 2 and at 5
    (solver.max_order)."""
    out = {}
    for order in (2, 5):
        sc = model.scenario
        sc = sc.model_copy(update={"solver": sc.solver.model_copy(update={"max_order": order})})
        m = build_model(sc)
        start = time.perf_counter()
        run = integrate(m)
        c = run.counters
        out[str(order)] = {
            "wall_s": time.perf_counter() - start,
            "steps": c.steps,
            "rhs_evaluations": c.rhs_evaluations,
            "jacobian_evaluations": c.jacobian_evaluations,
            "complete": run.complete,
        }
    return out


def analyse(name: str) -> dict[str, Any]:
    """All of the module docstring's measurements for one preset."""
    model = build_model(load_scenario(name))
    measure.warm_up(model.scenario)
    wall, run = measure.timed_runs(model, 3)
    costs = call_costs(model)
    c = run.counters
    n_cols = len(model.layout.node_offset)
    split = {
        "rhs_s": c.rhs_evaluations * costs["rhs_kernel_us"] * 1e-6,
        "jacobian_s": c.jacobian_evaluations * costs["jacobian_kernel_us"] * 1e-6,
    }
    split["rest_s"] = wall - split["rhs_s"] - split["jacobian_s"]
    report, prof_wall = profile_run(model)
    return {
        "preset": name,
        "wall_s": wall,
        "nodes": n_cols,
        "counters": {
            "steps": c.steps,
            "rhs_evaluations": c.rhs_evaluations,
            "jacobian_evaluations": c.jacobian_evaluations,
            "segments": c.segments,
        },
        "wall_per_rhs_us": 1e6 * wall / c.rhs_evaluations,
        "wall_per_step_us": 1e6 * wall / c.steps,
        "call_costs_us": costs,
        "split": split,
        "max_order": max_order_steps(model),
        "cprofile_wall_s": prof_wall,
        "cprofile": report,
    }


def main(argv: list[str]) -> int:
    out = {"provenance": measure.provenance(), "presets": []}
    for name in argv or ["descent-fast", "pointing-gust"]:
        r = analyse(name)
        out["presets"].append(r)
        print(f"== {name}: {r['wall_s']:.2f} s, {r['counters']}")
        print(
            f"   wall per rhs {r['wall_per_rhs_us']:.1f} us, "
            f"per step {r['wall_per_step_us']:.1f} us"
        )
        print("   call costs [us]:", {k: round(v, 2) for k, v in r["call_costs_us"].items()})
        print("   split [s]:", {k: round(v, 3) for k, v in r["split"].items()})
        print("   max order:", r["max_order"])
        print(r["cprofile"])
    print(f"saved {measure.save('profile.json', out)}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
