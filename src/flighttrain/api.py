"""The Python API: load a scenario, simulate it, get an xarray.Dataset."""

import time
from collections.abc import Callable
from pathlib import Path

import xarray as xr

from flighttrain.model.build import build_model
from flighttrain.results.dataset import build_dataset
from flighttrain.scenario.load import load_scenario
from flighttrain.scenario.schema import Scenario
from flighttrain.sim.driver import integrate


def simulate(
    scenario: Scenario | str | Path, progress: Callable[[float], None] | None = None
) -> xr.Dataset:
    """Run a scenario (object, TOML path or preset name) and return its results dataset.

    A run that fails part-way returns what it computed, with attrs["status"] ==
    "incomplete" and attrs["message"] saying why.
    """
    sc = scenario if isinstance(scenario, Scenario) else load_scenario(scenario)
    model = build_model(sc)
    start = time.perf_counter()
    run = integrate(model, progress=progress)
    run.wall_time = time.perf_counter() - start
    return build_dataset(model, run)
