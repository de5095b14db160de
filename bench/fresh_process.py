"""Import plus first run of a preset in a fresh Python process (Numba's cache warm).

The parent times the whole child process, interpreter start-up included; the child
reports how the time splits between `import flighttrain` and `flighttrain.simulate`
(which also builds the results dataset). A first child warms the on-disk cache.
"""

import json
import subprocess
import sys
import time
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


def fresh_process(preset: str, repeats: int = 3) -> dict[str, Any]:
    """Best of `repeats` fresh processes that import flighttrain and run `preset`."""
    code = CHILD.format(preset=preset)
    subprocess.run([sys.executable, "-c", code], check=True, capture_output=True)  # warm
    best: dict[str, Any] = {"total_s": float("inf")}
    for _ in range(repeats):
        start = time.perf_counter()
        out = subprocess.run([sys.executable, "-c", code], check=True, capture_output=True)
        total = time.perf_counter() - start
        if total < best["total_s"]:
            best = {"total_s": total, **json.loads(out.stdout.decode().strip().splitlines()[-1])}
    return {"preset": preset, **best}


if __name__ == "__main__":
    for name in sys.argv[1:] or ["descent-fast", "pointing-gust-paper"]:
        print(fresh_process(name))
