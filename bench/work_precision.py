"""Work-precision: error against CPU time for each integration method, on the presets.

    .venv/bin/python bench/work_precision.py [--cases descent-fast ...] [--methods ...]
                                            [--factors F ...] [-o FILE]

For each case and method the scenario's tolerances (rtol and every atol) are multiplied
by each factor of a ladder fixed here before anything runs (`FACTORS`: 100 ... 0.1
around the preset's own, factor 1; BDF's down to 3e-4). The error metrics of
bench/measure.py (the tension of the first tether's top segment relative to its peak,
the bottom body's position, the swing) are taken against one reference: the case at
1e-4 of its tolerances with CVODE's BDF at order 5, checked against the same at 1e-5
(the two references' difference is printed and saved: it bounds the reference's own
error; both are cached in bench/results/reference/ as bench/measure.py does). Each
point's time is the process CPU time of `driver.integrate` (the model built beforehand,
a warm-up run first), best of two, with the wall time and the load beside it. Results:
bench/results/work_precision.json and work_precision.png (one panel per case and metric).
"""

import argparse
import os
import sys
import time
from pathlib import Path
from typing import Any

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
import cases
import measure
from flighttrain.model.build import build_model
from flighttrain.scenario.load import load_scenario
from flighttrain.sim.driver import integrate

METHODS = ("bdf", "esdirk4", "esdirk5", "radau5")
#: the tolerance ladder per method, fixed before anything runs: BDF2's goes further down,
#: which it needs to reach the errors ESDIRK reaches near factor 1; ESDIRK's stops at 0.1
#: (at 0.01 a descent-fast run takes minutes); Radau's goes to 0.01 (about 3 s there)
FACTORS = {
    "bdf": (100.0, 10.0, 1.0, 0.1, 0.01, 1e-3, 3e-4),
    "radau5": (100.0, 10.0, 1.0, 0.1, 0.01),
}
DEFAULT_FACTORS = (100.0, 10.0, 1.0, 0.1)
REFERENCE = 1e-4  #: the reference's tolerances, as a factor of the preset's
TETHER = {"descent-fast": "tether", "pointing-gust": "tether", "pointing-gust-paper": "tether"}


def _scenario(name: str, method: str, factor: float, order: int | None = None) -> Any:
    s = cases.tightened(load_scenario(name), factor)
    update: dict[str, Any] = {"method": method}
    if order is not None:
        update["max_order"] = order
    return cases.with_solver(s, **update)


def _timed(scenario: Any) -> tuple[float, float, Any]:
    model = build_model(scenario)
    best_cpu, best_wall, run = np.inf, np.inf, None
    for _ in range(2):
        c0, w0 = time.process_time(), time.perf_counter()
        run = integrate(model)
        best_cpu = min(best_cpu, time.process_time() - c0)
        best_wall = min(best_wall, time.perf_counter() - w0)
    return float(best_cpu), float(best_wall), (model, run)


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
    p.add_argument("--cases", nargs="+", default=["descent-fast"])
    p.add_argument("--methods", nargs="+", default=list(METHODS))
    p.add_argument("--factors", nargs="+", type=float, default=None, help="one ladder for all")
    p.add_argument("-o", default="work_precision.json")
    a = p.parse_args()
    out: dict[str, Any] = {"provenance": measure.provenance(), "cases": {}}
    for name in a.cases:
        tether = TETHER.get(name, "tether")
        measure.warm_up(load_scenario(name))
        refs = {}
        for label, factor in (("bdf5", REFERENCE), ("bdf5-tighter", REFERENCE / 10.0)):
            c0 = time.process_time()
            refs[label] = measure.reference(build_model(_scenario(name, "bdf", factor, 5)), tether)
            print(f"{name}: reference {label} in {time.process_time() - c0:.1f} s CPU", flush=True)
        ref_gap = measure.errors(refs["bdf5"], refs["bdf5-tighter"])
        print(f"{name}: the two references differ by {ref_gap}", flush=True)
        rows = []
        for method in a.methods:
            for factor in a.factors or FACTORS.get(method, DEFAULT_FACTORS):
                load0 = os.getloadavg()[0]
                cpu, wall, (model, run) = _timed(_scenario(name, method, factor))
                err = measure.errors(measure.observables(model, run, tether), refs["bdf5"])
                row = {
                    "method": method, "factor": factor, "rtol": model.scenario.solver.rtol,
                    "cpu_s": cpu, "wall_s": wall, "steps": run.counters.steps,
                    "rhs_evaluations": run.counters.rhs_evaluations,
                    "jacobian_evaluations": run.counters.jacobian_evaluations,
                    "complete": run.complete, "load": (load0, os.getloadavg()[0]), **err,
                }  # fmt: skip
                rows.append(row)
                print(
                    f"{name:14s} {method:8s} x{factor:<6g} cpu {cpu:7.3f} s wall {wall:7.3f} s "
                    f"steps {run.counters.steps:8d} tension {err['tension_rel']:.2e} "
                    f"position {err['bottom_position_m']:.2e} m swing {err['swing_deg']:.2e} deg "
                    f"load {load0:.1f}",
                    flush=True,
                )
        out["cases"][name] = {"reference_gap": ref_gap, "rows": rows}
    path = measure.save(a.o, out)
    _figure(out, path.with_suffix(".png"))
    print(f"saved {path}")


def _figure(out: dict[str, Any], path: Path) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    metrics = (("tension_rel", "tension error (rel.)"), ("bottom_position_m", "position error [m]"),
               ("swing_deg", "swing error [deg]"))  # fmt: skip
    names = list(out["cases"])
    fig, axes = plt.subplots(len(names), 3, figsize=(13, 3.6 * len(names)), squeeze=False)
    for i, name in enumerate(names):
        rows = out["cases"][name]["rows"]
        for j, (key, label) in enumerate(metrics):
            ax = axes[i, j]
            for method in dict.fromkeys(r["method"] for r in rows):
                mine = [r for r in rows if r["method"] == method and r["complete"]]
                ax.loglog([r["cpu_s"] for r in mine], [max(r[key], 1e-16) for r in mine], "o-",
                          label=method)  # fmt: skip
            gap = out["cases"][name]["reference_gap"][key]
            ax.axhline(max(gap, 1e-16), color="grey", ls=":", label="references' gap")
            ax.set_xlabel("CPU time [s]")
            ax.set_ylabel(label)
            ax.set_title(name)
            ax.grid(True, which="both", alpha=0.3)
            ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=110)


if __name__ == "__main__":
    main()
