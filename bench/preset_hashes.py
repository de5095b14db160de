"""Hashes of every scenario preset's run (t, y, link tables, counters, events) and of
its results dataset (every variable's values), so a refactor of the numeric core can
show that it changed no result, bit for bit.

    .venv/bin/python bench/preset_hashes.py [--skip NAME ...] [-o FILE]

Writes bench/results/preset_hashes.json (or FILE) and, with --compare FILE, prints which
presets differ from a saved set and in which part.
"""

import argparse
import hashlib
import json
import time
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from flighttrain.model.build import build_model
from flighttrain.results.dataset import build_dataset
from flighttrain.scenario.load import list_presets, load_scenario
from flighttrain.sim.driver import Run, integrate

if TYPE_CHECKING:
    import xarray as xr

HERE = Path(__file__).resolve().parent


def _digest(*arrays: np.ndarray) -> str:
    h = hashlib.sha256()
    for a in arrays:
        a = np.ascontiguousarray(a)
        h.update(str(a.dtype).encode() + str(a.shape).encode())
        h.update(a.tobytes())
    return h.hexdigest()[:16]


def dataset_digest(ds: "xr.Dataset") -> str:
    """One hash of every data variable's and coordinate's values, by name."""
    h = hashlib.sha256()
    for name in sorted(map(str, ds.variables)):
        v = np.asarray(ds[name].values)
        h.update(name.encode())
        h.update((_digest(v) if v.dtype.kind in "biuf" else repr(v.tolist())).encode())
    return h.hexdigest()[:16]


def hashes(run: Run) -> dict[str, str | int | bool]:
    """The parts of a run a refactor must leave unchanged."""
    c = run.counters
    ev = [(e.time, e.name) for e in run.events]
    return {
        "t": _digest(run.t),
        "y": _digest(run.y),
        "links": _digest(run.link_active, run.link_state),
        "control": _digest(run.control_times, run.control_torques, run.control_estimates),
        "events": hashlib.sha256(repr(ev).encode()).hexdigest()[:16],
        "steps": c.steps,
        "rhs_evaluations": c.rhs_evaluations,
        "jacobian_evaluations": c.jacobian_evaluations,
        "segments": c.segments,
        "complete": run.complete,
    }


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--skip", nargs="*", default=[])
    p.add_argument("--only", nargs="*", default=None)
    p.add_argument("-o", "--output", type=Path, default=HERE / "results" / "preset_hashes.json")
    p.add_argument("--compare", type=Path, default=None)
    a = p.parse_args()
    names = [n for n in list_presets() if n not in a.skip and (a.only is None or n in a.only)]
    out: dict[str, dict[str, str | int | bool | float]] = {}
    for name in names:
        model = build_model(load_scenario(name))
        start = time.perf_counter()
        run = integrate(model)
        wall = time.perf_counter() - start
        ds = build_dataset(model, run)
        out[name] = {**hashes(run), "dataset": dataset_digest(ds), "wall_s": round(wall, 3)}
        print(f"{name:28s} {wall:8.2f} s  steps {run.counters.steps}", flush=True)
    a.output.parent.mkdir(parents=True, exist_ok=True)
    a.output.write_text(json.dumps(out, indent=1) + "\n")
    if a.compare is not None:
        ref = json.loads(a.compare.read_text())
        for name, h in out.items():
            if name not in ref:
                continue
            diff = [k for k in h if k != "wall_s" and k in ref[name] and ref[name][k] != h[k]]
            print(f"{name:28s} {'same' if not diff else 'DIFFERS: ' + ', '.join(diff)}")


if __name__ == "__main__":
    main()
