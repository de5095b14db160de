"""Import plus first run of a preset in a fresh Python process (Numba's cache warm).

    .venv/bin/python bench/fresh_process.py [PRESET ...] [--command] [-o FILE]

The parent times the whole child process, interpreter start-up included; the child
reports how the time splits between `import flighttrain` and `flighttrain.simulate`
(which also builds the results dataset). A first child warms the on-disk cache.

With --command, what a user types is timed too: `flighttrain run PRESET -o DIR
--overwrite`, whole, with its figures and with --no-plots; and, in one more child, the
same steps one after the other with their times (imports, build, integration and
dataset, the NetCDF file, the figures); the import of each heavy package in a fresh
process; the load of each compiled function from Numba's cache during a run; and the
interpreter's start-up and exit around a run (its wall time less the run's own), also
with the exit skipped (os._exit) to show what the shutdown itself costs. Each
time is the best of the repeats, wall and CPU (the child's user + system time), with
the load average beside it; results saved to bench/results/FILE (default
fresh_process.json, the record: name another file for a trial).
"""

import argparse
import json
import os
import resource
import subprocess
import sys
import tempfile
import time
from pathlib import Path
from typing import Any

CHILD = """
import json, time
t0 = time.perf_counter()
import flighttrain
t1 = time.perf_counter()
ds = flighttrain.simulate({preset!r})
t2 = time.perf_counter()
print(json.dumps({{"import_s": t1 - t0, "simulate_s": t2 - t1, "status": ds.attrs["status"]}}))
"""

#: the steps of `flighttrain run`, one after the other, each timed (wall, CPU)
STEPS = """
import json, sys, time
from pathlib import Path
marks, w0, c0 = {{}}, time.perf_counter(), time.process_time()
def mark(what):
    global w0, c0
    marks[what] = (time.perf_counter() - w0, time.process_time() - c0)
    w0, c0 = time.perf_counter(), time.process_time()
import flighttrain.cli
mark("import (the command's modules)")
from flighttrain import api
from flighttrain.interrupts import guard
from flighttrain.results.io import write_netcdf
model = api.check_ready({preset!r})
mark("scenario and model")
with guard() as g:
    ds = api._integrate(model, None, g)
mark("integration and dataset")
out = Path({out!r})
write_netcdf(ds, out / "result.nc")
mark("NetCDF file")
from flighttrain.plots.run import run_figures
run_figures(ds, out)
mark("figures (matplotlib's import included)")
print(json.dumps(marks))
"""


#: the heavy packages a run imports, each timed in a fresh process after NumPy
PACKAGES = ("xarray", "scipy.interpolate", "scipy.optimize", "numba", "pydantic", "netCDF4")

IMPORT = """
import time, numpy
t0 = time.perf_counter()
import {module}
print(time.perf_counter() - t0)
"""

#: the compiled functions a run loads from Numba's cache, each load timed
LOADS = """
import json, time
from numba.core import caching
loads, load = [], caching.Cache.load_overload
def timed(self, sig, target_context):
    t0 = time.perf_counter()
    out = load(self, sig, target_context)
    name = str(getattr(self, "_name", "?")).removeprefix("<function ").split(" at ")[0]
    loads.append((name, time.perf_counter() - t0))
    return out
caching.Cache.load_overload = timed
import flighttrain
flighttrain.simulate({preset!r})
print(json.dumps(loads))
"""


#: a run, then the interpreter's own shutdown (or none: os._exit), timed from outside
SHUTDOWN = """
import json, os, sys, time
t0 = time.perf_counter()
import flighttrain
flighttrain.simulate({preset!r})
print(json.dumps(time.perf_counter() - t0), flush=True)
if {skip}:
    os._exit(0)
"""


def _last_line(text: str) -> Any:
    return json.loads(text.strip().splitlines()[-1])


def _child_cpu() -> float:
    r = resource.getrusage(resource.RUSAGE_CHILDREN)
    return r.ru_utime + r.ru_stime


def _timed(cmd: list[str]) -> tuple[float, float, str]:
    """(wall, CPU) of one child process, and what it printed."""
    c0, w0 = _child_cpu(), time.perf_counter()
    out = subprocess.run(cmd, check=True, capture_output=True)
    return time.perf_counter() - w0, _child_cpu() - c0, out.stdout.decode()


def fresh_process(preset: str, repeats: int = 3) -> dict[str, Any]:
    """Best of `repeats` fresh processes that import flighttrain and run `preset`."""
    code = CHILD.format(preset=preset)
    subprocess.run([sys.executable, "-c", code], check=True, capture_output=True)  # warm
    best: dict[str, Any] = {"total_s": float("inf")}
    for _ in range(repeats):
        total, cpu, text = _timed([sys.executable, "-c", code])
        if total < best["total_s"]:
            best = {"total_s": total, "cpu_s": cpu, **_last_line(text)}
    return {"preset": preset, **best}


def command(preset: str, repeats: int = 3) -> dict[str, Any]:
    """`flighttrain run preset` in fresh processes: whole (with figures, and without),
    best of `repeats`, and split into its steps (the best of `repeats` per step)."""
    exe = str(Path(sys.executable).with_name("flighttrain"))
    out: dict[str, Any] = {"preset": preset, "load": os.getloadavg()[0]}
    with tempfile.TemporaryDirectory(prefix="bench-fresh-") as tmp:
        base = [exe, "run", preset, "-o", f"{tmp}/out", "--overwrite", "--quiet"]
        subprocess.run(base, check=True, capture_output=True)  # warm the cache
        for label, cmd in (("run", base), ("run --no-plots", [*base, "--no-plots"])):
            runs = [_timed(cmd)[:2] for _ in range(repeats)]
            out[label] = {"wall_s": min(w for w, _ in runs), "cpu_s": min(c for _, c in runs)}
        code = STEPS.format(preset=preset, out=f"{tmp}/out")
        steps: dict[str, list[float]] = {}
        for _ in range(repeats):
            for what, (wall, cpu) in _last_line(_timed([sys.executable, "-c", code])[2]).items():
                best = steps.setdefault(what, [wall, cpu])
                best[0], best[1] = min(best[0], wall), min(best[1], cpu)
        out["steps"] = {k: {"wall_s": w, "cpu_s": c} for k, (w, c) in steps.items()}
    out["imports_s"] = {
        m: min(float(_timed([sys.executable, "-c", IMPORT.format(module=m)])[2]) for _ in
               range(repeats))
        for m in PACKAGES
    }  # fmt: skip
    for label, skip in (("shutdown_s", False), ("shutdown_skipped_s", True)):
        times = []
        for _ in range(repeats):
            wall, _cpu, text = _timed(
                [sys.executable, "-c", SHUTDOWN.format(preset=preset, skip=skip)]
            )
            times.append(wall - float(_last_line(text)))
        out[label] = min(times)  # start-up and exit: the child's wall less its own run
    loads = _last_line(_timed([sys.executable, "-c", LOADS.format(preset=preset)])[2])
    out["cache_loads_s"] = sorted(([n, t] for n, t in loads), key=lambda x: -x[1])
    out["load_after"] = os.getloadavg()[0]
    return out


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
    p.add_argument("presets", nargs="*", default=["descent-fast", "pointing-gust-paper"])
    p.add_argument("--command", action="store_true", help="time `flighttrain run` too")
    p.add_argument("--repeats", type=int, default=3)
    p.add_argument("-o", default="fresh_process.json")
    a = p.parse_args()
    sys.path.insert(0, str(Path(__file__).resolve().parent))
    import measure

    result: dict[str, Any] = {"provenance": measure.provenance(), "simulate": [], "command": []}
    for name in a.presets:
        r = fresh_process(name, a.repeats)
        result["simulate"].append(r)
        print(f"{name}: import + simulate in a fresh process {r['total_s']:.2f} s wall, "
              f"{r['cpu_s']:.2f} s CPU (import {r['import_s']:.2f} s, simulate "
              f"{r['simulate_s']:.2f} s)", flush=True)  # fmt: skip
        if a.command:
            c = command(name, a.repeats)
            result["command"].append(c)
            for label in ("run", "run --no-plots"):
                print(f"  flighttrain {label}: {c[label]['wall_s']:.2f} s wall, "
                      f"{c[label]['cpu_s']:.2f} s CPU", flush=True)  # fmt: skip
            for what, t in c["steps"].items():
                print(f"    {what:40s} {t['wall_s']:5.2f} s wall {t['cpu_s']:5.2f} s CPU")
            print("  imports, each in a fresh process after NumPy: " + ", ".join(
                f"{m} {t:.2f} s" for m, t in c["imports_s"].items()))  # fmt: skip
            print(f"  interpreter start-up and exit around a run: {c['shutdown_s']:.2f} s "
                  f"({c['shutdown_skipped_s']:.2f} s with os._exit)")  # fmt: skip
            loads = c["cache_loads_s"]
            print(
                f"  Numba cache loads: {sum(t for _, t in loads):.2f} s for {len(loads)}, "
                "the largest " + ", ".join(f"{n} {t:.2f} s" for n, t in loads[:3])
            )
            print(f"  load {c['load']:.1f} -> {c['load_after']:.1f}", flush=True)
    print(f"saved {measure.save(a.o, result)}")


if __name__ == "__main__":
    main()
