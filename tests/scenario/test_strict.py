"""Strict mode keeps everything valid that was meant: a TOML integer where a number is
expected, every shipped preset and sweep preset, the docs' examples. And the size check
(scenario.preflight) is an upper bound of what a run really takes."""

import re
import tomllib
import tracemalloc
from pathlib import Path

import pytest

import flighttrain
from flighttrain.scenario.load import list_presets, load_scenario, parse_scenario, preset_text
from flighttrain.scenario.preflight import check_scenario, counts, run_bytes
from flighttrain.scenario.wind_schema import Turbulence
from flighttrain.sweep.runner import load_sweep
from flighttrain.sweep.spec import list_sweep_presets, load_sweep_text

DOCS = Path(__file__).parents[2] / "docs"


def test_integers_are_numbers_but_no_other_type_is() -> None:
    data = tomllib.loads(preset_text("descent-fast").replace("mass = 5.0", "mass = 5", 1))
    sc = parse_scenario(data)
    assert sc.train[0].mass == 5.0 and isinstance(sc.train[0].mass, float)
    assert sc.train[1].segments == 20 and isinstance(sc.train[1].segments, int)


@pytest.mark.parametrize("name", list_presets())
def test_every_preset_passes_the_checks_before_the_run(name: str) -> None:
    check_scenario(load_scenario(name))


@pytest.mark.parametrize("name", list_sweep_presets())
def test_every_sweep_preset_loads(name: str) -> None:
    assert load_sweep(name).cases


def _toml_blocks(doc: str) -> list[str]:
    return re.findall(r"```toml\n(.*?)```", (DOCS / doc).read_text(), flags=re.S)


def test_the_sweep_docs_example_is_valid() -> None:
    (block,) = _toml_blocks("sweep.md")
    spec = load_sweep_text(block, "docs/sweep.md")
    # 7 tether lengths x 3 gust speeds x 20 samples, as the example's comments say
    assert spec.n_cases == 7 * 3 * 20


def test_the_wind_docs_fragment_is_a_valid_table() -> None:
    (block,) = _toml_blocks("wind.md")
    table = tomllib.loads(block)["wind"]["turbulence"]
    assert Turbulence.model_validate(table).correlation_time == [9.7, 10.4]


def test_integer_ranges_of_a_sweep_stay_integers() -> None:
    text = (
        'name = "n"\nbase = "descent-fast"\n[[grid]]\npath = "train.tether.segments"\n'
        "range = [10, 40, 4]\n"
    )
    spec = load_sweep_text(text)
    assert spec.grid[0].levels() == [10, 20, 30, 40]


def test_the_size_estimate_bounds_the_measured_peak() -> None:
    """tracemalloc's peak over a 20-s descent (1001 samples, the JIT warmed up first)
    stays below what preflight.run_bytes reserves for it."""
    sc = load_scenario("descent-fast")
    sc = sc.model_copy(update={"solver": sc.solver.model_copy(update={"t_end": 20.0})})
    flighttrain.simulate(
        sc.model_copy(update={"solver": sc.solver.model_copy(update={"t_end": 0.1})})
    )
    tracemalloc.start()
    try:
        ds = flighttrain.simulate(sc)
        _, peak = tracemalloc.get_traced_memory()
    finally:
        tracemalloc.stop()
    samples, estimate = run_bytes(sc)
    assert samples == ds.sizes["time"] == 1001
    nodes, links, _ = counts(sc)
    assert (nodes, links) == (ds.sizes["node"], ds.sizes["link"])
    assert peak < estimate
