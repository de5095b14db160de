"""What a fresh process loads: `import flighttrain` and a run leave the plotting and the
parallel stacks alone (each would add tenths of a second to every fresh process).

Checked in a subprocess, whose sys.modules this test session's imports cannot fill.
"""

import json
import subprocess
import sys

import pytest

#: packages that only plots and sweeps need
HEAVY = ("matplotlib", "dask", "distributed")

REPORT = """
import json, sys
loaded = sorted({{m.split(".")[0] for m in sys.modules}} & {heavy})
print(json.dumps(loaded))
"""


def _loaded_after(code: str) -> list[str]:
    """The HEAVY packages in sys.modules of a fresh interpreter after running `code`."""
    proc = subprocess.run(
        [sys.executable, "-c", code + REPORT.format(heavy=set(HEAVY))],
        capture_output=True,
        text=True,
        timeout=600,
        check=True,
    )
    return list(json.loads(proc.stdout.strip().splitlines()[-1]))


def test_import_loads_no_heavy_package() -> None:
    assert _loaded_after("import flighttrain") == []


# one preset per branch of results.dataset: plain train, rigid gondola, timeline with
# ripstitches and a rigid parachute; cut short, the dataset is built all the same
@pytest.mark.parametrize("preset", ["descent-fast", "pointing-gust", "earth-stratospheric-test"])
def test_a_run_loads_no_heavy_package(preset: str) -> None:
    code = f"""
import flighttrain
sc = flighttrain.load_scenario({preset!r})
sc = sc.model_copy(update={{"solver": sc.solver.model_copy(update={{"t_end": 0.5}})}})
ds = flighttrain.simulate(sc)
assert ds.sizes["time"] > 1
"""
    assert _loaded_after(code) == []
