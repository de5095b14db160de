"""Before/after timing of presets from two source trees, interleaved in one session.

    .venv/bin/python bench/ab_timing.py BEFORE_SRC AFTER_SRC [--cases NAME ...]
                                        [--rounds 4] [-o FILE]

BEFORE_SRC and AFTER_SRC are `src` folders of two checkouts (e.g. a `git worktree` of
the old commit). Each round runs every case in a fresh process of each tree in turn
(before, after, after, before, ...), so a change in the machine's load reaches both
alike. In each process the case is run once untimed (Numba's cache loaded, SUNDIALS
loaded) and then timed three times; the process reports its best wall and CPU time
(time.process_time, which counts only this process). The table gives, per case and
tree, the best and the median over rounds of those bests, the load average before and
after, and the ratio after / before of the best CPU times. The same steps are checked
on both sides (the two trees must integrate the same way to be compared).

A case `OLD=NEW` runs preset (or file) OLD in the before tree and NEW in the after tree:
the same flight under a preset renamed between the two, or the old and the new physics
of one preset (then the steps differ, and the ratio is that of the two answers' costs).
"""

import argparse
import json
import os
import statistics
import subprocess
import sys
from pathlib import Path
from typing import Any

HERE = Path(__file__).resolve().parent

_CHILD = r"""
import json, sys, time
from flighttrain.model.build import build_model
from flighttrain.scenario.load import load_scenario
from flighttrain.sim.driver import integrate
model = build_model(load_scenario(sys.argv[1]))
integrate(model)
best_wall = best_cpu = float("inf")
for _ in range(3):
    w, c = time.perf_counter(), time.process_time()
    run = integrate(model)
    best_wall = min(best_wall, time.perf_counter() - w)
    best_cpu = min(best_cpu, time.process_time() - c)
print(json.dumps({"wall": best_wall, "cpu": best_cpu, "steps": run.counters.steps,
                  "simulated": float(run.t[-1])}))
"""


def _time(src: Path, case: str) -> dict[str, Any]:
    env = {**os.environ, "PYTHONPATH": str(src)}
    out = subprocess.run(
        [sys.executable, "-c", _CHILD, case], env=env, capture_output=True, text=True, check=True
    )
    return dict(json.loads(out.stdout.strip().splitlines()[-1]))


def _sides(case: str) -> dict[str, str]:
    """The case each tree runs: `OLD=NEW`, or the same name in both."""
    before, _, after = case.partition("=")
    return {"before": before, "after": after or before}


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("before", type=Path)
    p.add_argument("after", type=Path)
    p.add_argument("--cases", nargs="*", default=["descent-fast", "pointing-gust"])
    p.add_argument("--rounds", type=int, default=4)
    p.add_argument("-o", "--output", type=Path, default=HERE / "results" / "ab_timing.json")
    a = p.parse_args()
    trees = {"before": a.before.resolve(), "after": a.after.resolve()}
    for name, src in trees.items():  # compile or load the caches once, untimed
        for case in a.cases:
            _time(src, _sides(case)[name])
    load_start = os.getloadavg()
    rows: dict[str, dict[str, list[dict[str, Any]]]] = {c: {k: [] for k in trees} for c in a.cases}
    for r in range(a.rounds):
        order = list(trees) if r % 2 == 0 else list(reversed(trees))
        for case in a.cases:
            for name in order:
                rows[case][name].append(_time(trees[name], _sides(case)[name]))
    load_end = os.getloadavg()
    summary: dict[str, Any] = {"trees": {k: str(v) for k, v in trees.items()}}
    summary["load_average_1_5_15"] = {"start": load_start, "end": load_end}
    summary["cpu_count"] = os.cpu_count()
    for case, by_tree in rows.items():
        steps = {k: {r["steps"] for r in v} for k, v in by_tree.items()}
        out: dict[str, Any] = {"steps": {k: sorted(v) for k, v in steps.items()}}
        for name, runs in by_tree.items():
            out[name] = {
                "wall_best_s": min(r["wall"] for r in runs),
                "wall_median_s": statistics.median(r["wall"] for r in runs),
                "cpu_best_s": min(r["cpu"] for r in runs),
                "cpu_median_s": statistics.median(r["cpu"] for r in runs),
                "real_time_factor_best": runs[0]["simulated"] / min(r["wall"] for r in runs),
            }
        out["cpu_ratio_after_before"] = out["after"]["cpu_best_s"] / out["before"]["cpu_best_s"]
        summary[case] = out
        same = "same steps" if steps["before"] == steps["after"] else f"STEPS DIFFER {steps}"
        print(f"{case} ({same})")
        for name in trees:
            s = out[name]
            print(
                f"  {name:6s} wall best {s['wall_best_s']:.3f} s, median {s['wall_median_s']:.3f}"
                f" s; cpu best {s['cpu_best_s']:.3f} s, median {s['cpu_median_s']:.3f} s"
            )
        print(f"  cpu after / before (best): {out['cpu_ratio_after_before']:.3f}")
    print(f"load average (1, 5, 15 min): start {load_start}, end {load_end}")
    a.output.parent.mkdir(parents=True, exist_ok=True)
    a.output.write_text(json.dumps(summary, indent=1) + "\n")


if __name__ == "__main__":
    main()
