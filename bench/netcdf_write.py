"""What result.nc's compression costs: one run's dataset written at several encodings.

    .venv/bin/python bench/netcdf_write.py [PRESET] [-o FILE]

The preset (default descent-fast) is simulated once; its dataset is then written with
xarray's netCDF4 engine at each encoding of `ENCODINGS` (fixed here before the runs):
zlib levels 1 and 4, each with and without HDF5's byte shuffle, and none. Each time is
the best of three writes in this process (so xarray's one-off imports are not in it),
process CPU and wall, with the file's size and the load average. The writer the
package uses is `flighttrain.results.io.write_netcdf` (its `_encoding`); this script
writes the same variables with each encoding in its place. Saved to
bench/results/FILE (default netcdf_write.json).
"""

import argparse
import os
import sys
import tempfile
import time
from pathlib import Path
from typing import Any

import flighttrain

#: (label, zlib level or 0 for none, shuffle)
ENCODINGS = (("zlib 4 + shuffle", 4, True), ("zlib 4", 4, False),
             ("zlib 1 + shuffle", 1, True), ("zlib 1", 1, False), ("none", 0, False))  # fmt: skip


def _encoding(ds: Any, level: int, shuffle: bool) -> dict[str, dict[str, object]]:
    settings: dict[str, object] = (
        {"zlib": True, "complevel": level, "shuffle": shuffle} if level else {"zlib": False}
    )
    return {str(n): settings for n, v in ds.data_vars.items() if v.dtype.kind == "f"}


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
    p.add_argument("preset", nargs="?", default="descent-fast")
    p.add_argument("-o", default="netcdf_write.json")
    a = p.parse_args()
    sys.path.insert(0, str(Path(__file__).resolve().parent))
    import measure

    ds = flighttrain.simulate(a.preset)
    raw = sum(v.nbytes for v in ds.data_vars.values())
    rows = []
    with tempfile.TemporaryDirectory(prefix="bench-netcdf-") as tmp:
        path = Path(tmp) / "result.nc"
        ds.to_netcdf(path, engine="netcdf4")  # xarray's imports, once
        for label, level, shuffle in ENCODINGS:
            enc = _encoding(ds, level, shuffle)
            load = os.getloadavg()[0]
            cpu = wall = float("inf")
            for _ in range(3):
                c0, w0 = time.process_time(), time.perf_counter()
                ds.to_netcdf(path, engine="netcdf4", encoding=enc)
                cpu = min(cpu, time.process_time() - c0)
                wall = min(wall, time.perf_counter() - w0)
            size = path.stat().st_size
            rows.append({"encoding": label, "cpu_s": cpu, "wall_s": wall, "bytes": size,
                         "load": load})  # fmt: skip
            print(f"{label:18s} cpu {cpu:.3f} s wall {wall:.3f} s  {size / 1e6:5.1f} MB  "
                  f"load {load:.1f}", flush=True)  # fmt: skip
    print(f"{a.preset}: {raw / 1e6:.1f} MB of variables")
    out = {"provenance": measure.provenance(), "preset": a.preset, "variables_bytes": raw,
           "rows": rows}  # fmt: skip
    print(f"saved {measure.save(a.o, out)}")


if __name__ == "__main__":
    main()
