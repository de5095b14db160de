"""Does loosening a tolerance ever make a preset slower? Steps and CPU time per preset at
its own tolerances and with each one loosened 10x, released parts in the train's
system (the way every run went before they got their own) and in their own.

    .venv/bin/python bench/tolerance_ladder.py [--presets NAME ...] [-o FILE]

Each row: the preset's tolerances, then rtol, atol_position, atol_velocity and (for a
rigid gondola) atol_angle each multiplied by 10 alone, then all four together. Steps are
the train's solver's plus the released parts' (each a small system: a step there costs
about states/train-states of a train step); CPU is the process time of
`driver.integrate` (the model built beforehand, a warm-up run first), best of two.
Results: bench/results/tolerance_ladder.json.
"""

import argparse
import json
import os
import sys
import time
from pathlib import Path
from typing import Any

sys.path.insert(0, str(Path(__file__).resolve().parent))
import cases
from flighttrain.model.build import build_model
from flighttrain.scenario.load import load_scenario
from flighttrain.sim.driver import integrate

PRESETS = ("descent-fast", "descent-slow", "wind-descent", "mars-deployment",
           "earth-stratospheric-test", "pointing-gust-paper", "ripstitch-pull")  # fmt: skip
KNOBS = ("rtol", "atol_position", "atol_velocity", "atol_angle")
LOOSER = 10.0


def variants(name: str) -> list[tuple[str, Any]]:
    """(label, scenario) of the preset and each loosening."""
    base = load_scenario(name)
    s = base.solver
    out = [("preset", base)]
    for k in KNOBS:
        rigid = any(getattr(it, "type", "") == "rigid_gondola" for it in base.train)
        if k == "atol_angle" and not rigid:
            continue
        out.append((f"{k} x10", cases.with_solver(base, **{k: getattr(s, k) * LOOSER})))
    every = {k: getattr(s, k) * LOOSER for k in KNOBS}
    out.append(("all x10", cases.with_solver(base, **every)))
    return out


def timed(scenario: Any) -> dict[str, Any]:
    model = build_model(scenario)
    integrate(model)  # warm-up
    best, wall, run = float("inf"), float("inf"), None
    for _ in range(2):
        c0, w0 = time.process_time(), time.perf_counter()
        run = integrate(model)
        best = min(best, time.process_time() - c0)
        wall = min(wall, time.perf_counter() - w0)
    assert run is not None
    return {
        "cpu_s": best, "wall_s": wall, "complete": run.complete,
        "train_steps": run.counters.steps, "part_steps": run.part_counters.steps,
        "steps": run.counters.steps + run.part_counters.steps,
        "rhs_evaluations": run.counters.rhs_evaluations + run.part_counters.rhs_evaluations,
        "jacobian_evaluations": (
            run.counters.jacobian_evaluations + run.part_counters.jacobian_evaluations
        ),
        "train_states": model.layout.size,
    }  # fmt: skip


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--presets", nargs="+", default=list(PRESETS))
    default = Path(__file__).parent / "results/tolerance_ladder.json"
    ap.add_argument("-o", type=Path, default=default)
    args = ap.parse_args()
    out: dict[str, Any] = {"load_before": os.getloadavg(), "rows": []}
    for name in args.presets:
        for detach in (False, True):
            for label, sc in variants(name):
                r = timed(cases.with_solver(sc, detach_released=detach))
                r.update(preset=name, variant=label, detach_released=detach)
                out["rows"].append(r)
                mode = "own" if detach else "coupled"
                steps = f"steps {r['train_steps']:>9,d} + {r['part_steps']:>7,d}"
                times = f"cpu {r['cpu_s']:7.3f} s  wall {r['wall_s']:7.3f} s"
                print(f"{name:26s} {mode:7s} {label:16s} {steps}  {times}", flush=True)
    out["load_after"] = os.getloadavg()
    args.o.write_text(json.dumps(out, indent=1))
    print(f"load {out['load_before'][0]:.2f} -> {out['load_after'][0]:.2f}; wrote {args.o}")


if __name__ == "__main__":
    main()
