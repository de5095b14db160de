"""Peak memory of building a long train and taking its first steps, against segment count.

    .venv/bin/python bench/memory.py [SEGMENTS ...]      (default 20 200 2000)

For each count, in a fresh process (so one case's memory cannot hide another's): the
`descent-fast` preset with its tether cut into that many segments, built (model, initial
state, solver) and integrated for 1 ms. Reported per case:

- `core_mb`: the numeric core's arrays for a segment (the record model.layout.Core,
  scratch included) and the band Jacobian CVODE stores (n x (2 ml + mu + 1) doubles),
  summed from their sizes (before the record, at 8c1433b: the argument tuple and the
  dense n x n Jacobian scratch the callbacks wrote into);
- `traced_peak_mb`: the peak of memory allocated through Python while building and
  stepping (tracemalloc: NumPy arrays included; SUNDIALS' own C allocations not);
- `max_rss_mb`: the process's peak resident set (getrusage), which also holds the
  interpreter, NumPy, SciPy, Numba and the compiled core (about 300 MB of it before
  any model is built, `baseline_rss_mb`).

Prints a table and saves bench/results/memory.json (with the git commit), or FILE with -o.
"""

import argparse
import json
import resource
import subprocess
import sys
import tracemalloc
from pathlib import Path
from typing import Any

HERE = Path(__file__).resolve().parent


def one(segments: int) -> dict[str, Any]:
    """The measurements of one case, in this process."""
    import numpy as np

    from flighttrain.model.build import build_model
    from flighttrain.scenario.load import load_scenario
    from flighttrain.sim.driver import bandwidth, integrate

    sc = load_scenario("descent-fast")
    train = [
        t.model_copy(update={"segments": segments}) if getattr(t, "name", "") == "tether" else t
        for t in sc.train
    ]
    solver = sc.solver.model_copy(update={"t_end": 1e-3})
    sc = sc.model_copy(update={"train": train, "solver": solver})
    integrate(build_model(load_scenario("descent-fast").model_copy(update={"solver": solver})))
    baseline = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0
    tracemalloc.start()
    model = build_model(sc)
    run = integrate(model)
    _, peak = tracemalloc.get_traced_memory()
    tracemalloc.stop()
    n = model.layout.size
    ml, mu = bandwidth(model)
    core = model.core() if hasattr(model, "core") else model.args()  # before/after the record
    arrays = sum(a.nbytes for a in core if isinstance(a, np.ndarray))
    band = 8 * n * (2 * ml + mu + 1)  # SUNBandMatrix(n, mu, ml): ldim = smu + ml + 1
    dense = 0 if hasattr(model, "core") else 8 * n * n  # the old dense Jacobian scratch
    return {
        "segments": segments,
        "states": n,
        "bandwidth": [ml, mu],
        "steps": run.counters.steps,
        "core_mb": (arrays + band + dense) / 1e6,
        "traced_peak_mb": peak / 1e6,
        "max_rss_mb": resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0,
        "baseline_rss_mb": baseline,
    }


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("segments", nargs="*", type=int, default=[20, 200, 2000])
    p.add_argument("-o", "--output", type=Path, default=HERE / "results" / "memory.json")
    p.add_argument("--one", type=int, help=argparse.SUPPRESS)  # the child process
    a = p.parse_args()
    if a.one is not None:
        print(json.dumps(one(a.one)))
        return
    rows = []
    for n in a.segments:
        out = subprocess.run(
            [sys.executable, __file__, "--one", str(n)], capture_output=True, text=True, check=True
        )
        rows.append(json.loads(out.stdout.strip().splitlines()[-1]))
        r = rows[-1]
        print(
            f"{n:5d} segments {r['states']:6d} states: core {r['core_mb']:8.2f} MB, "
            f"traced peak {r['traced_peak_mb']:8.1f} MB, max RSS {r['max_rss_mb']:7.0f} MB "
            f"(baseline {r['baseline_rss_mb']:.0f} MB)",
            flush=True,
        )
    commit = subprocess.run(
        ["git", "rev-parse", "--short", "HEAD"], cwd=HERE, capture_output=True, text=True
    ).stdout.strip()
    a.output.parent.mkdir(parents=True, exist_ok=True)
    a.output.write_text(json.dumps({"commit": commit, "cases": rows}, indent=1) + "\n")


if __name__ == "__main__":
    main()
