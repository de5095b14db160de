"""The Python API: load a scenario, simulate it, get an xarray.Dataset.

Bad input of any kind (a scenario, an environment, an argument) raises
`flighttrain.ScenarioError`, a ValueError whose message is the one line the command line
prints, before anything is built or allocated. A run that fails part-way returns what it
computed, marked incomplete; so does a run interrupted by Ctrl-C once it has begun
integrating (flighttrain.interrupts).
"""

import time
from collections.abc import Callable, Mapping
from pathlib import Path
from typing import Any

import numpy as np
import xarray as xr

from flighttrain.errors import ScenarioError
from flighttrain.interrupts import Guard, guard
from flighttrain.model.build import Model, build_model
from flighttrain.model.lookup import table_range
from flighttrain.results.dataset import build_dataset
from flighttrain.results.io import (
    RESULT,
    ResultsWriteError,
    check_output_dir,
    keep_elsewhere,
    mark_incomplete,
    prepare_output_dir,
    write_netcdf,
)
from flighttrain.scenario.load import load_scenario, parse_scenario
from flighttrain.scenario.preflight import check_scenario
from flighttrain.scenario.schema import Scenario
from flighttrain.sim.driver import integrate

Progress = Callable[[float], None]
#: the message of a complete run that a Ctrl-C reached after its last sample
INTERRUPTED_AFTER = (
    "interrupted by the user after the integration, while the results were {}; every "
    "sample to t_end is kept"
)


def as_scenario(scenario: Scenario | str | Path | Mapping[str, Any]) -> Scenario:
    """A validated Scenario from a Scenario (validated again: `model_copy(update=...)`
    skips validation), a preset name, a TOML file path or a mapping of its fields."""
    if isinstance(scenario, Scenario):
        data = scenario.model_dump(exclude_unset=True, warnings=False)
        return parse_scenario(data)
    if isinstance(scenario, str | Path):
        return load_scenario(scenario)
    if isinstance(scenario, Mapping):
        return parse_scenario(dict(scenario))
    raise ScenarioError(
        f"scenario = {scenario!r:.60}: expected a Scenario, a preset name, a TOML file path "
        "or a mapping of scenario fields"
    )


def _check_progress(progress: object) -> None:
    if progress is not None and not callable(progress):
        raise ScenarioError(
            f"progress = {progress!r:.60}: expected a function of the time [s], or None"
        )


def _check_start(model: Model) -> None:
    """The initial state (solved here: a float equilibrium, a terminal speed, a taut
    stretch, the controller's set-up) finite, inside the atmosphere table and above the
    ground; its own refusals are ScenarioErrors."""
    from flighttrain.model.control_setup import control_array
    from flighttrain.model.initial import initial_state

    y0 = initial_state(model)
    control_array(model, y0)
    z = y0[model.layout.node_offset + 2]
    lo, hi = table_range(model.atm)
    sc = model.scenario
    where = f"initial.altitude = {sc.initial.altitude!r}"
    if not np.all(np.isfinite(y0)):
        raise ScenarioError(f"{where}: the initial state is not finite")
    if z.min() < lo or z.max() > hi:
        raise ScenarioError(
            f"{where}: the train starts between {z.min():.6g} and {z.max():.6g} m, outside "
            f"the {sc.environment!r} atmosphere table [{lo:g}, {hi:g}] m"
        )
    if z.min() < sc.ground_altitude:
        raise ScenarioError(
            f"{where}: the train starts down to {z.min():.6g} m, below ground_altitude = "
            f"{sc.ground_altitude:g} m"
        )


def check_ready(scenario: Scenario | str | Path | Mapping[str, Any]) -> Model:
    """Everything checked before integration, the compiled model returned: the schema,
    the run's size and altitude range (scenario.preflight), the model and its initial
    state. Raises ScenarioError (one line) on any bad input."""
    sc = as_scenario(scenario)
    check_scenario(sc)
    try:
        model = build_model(sc)
    except ScenarioError:
        raise
    except ValueError as err:  # an input the model cannot take: name it as the schema does
        raise ScenarioError(str(err).strip().splitlines()[0]) from err
    _check_start(model)
    from flighttrain.sim import arkode

    if sc.solver.method in arkode.TABLES:  # the methods of ARKODE's library
        from flighttrain.sim.sundials import SundialsError

        try:
            arkode.library()
        except SundialsError as err:
            raise ScenarioError(f"solver.method = {sc.solver.method!r}: {err}") from None
    return model


def _integrate(model: Model, progress: Progress | None, g: Guard) -> xr.Dataset:
    def tick(t: float) -> None:
        g.began = True  # the driver has stored samples: a Ctrl-C from now on keeps them
        if progress is not None:
            progress(t)

    start = time.perf_counter()
    run = integrate(model, progress=tick)
    g.began = True
    run.wall_time = time.perf_counter() - start
    ds = build_dataset(model, run)
    if g.pending:
        mark_incomplete(ds, INTERRUPTED_AFTER.format("built"))
    return ds


def simulate(
    scenario: Scenario | str | Path | Mapping[str, Any], progress: Progress | None = None
) -> xr.Dataset:
    """Run a scenario (object, TOML path, preset name or mapping) and return its results.

    Raises ScenarioError (one line naming the field and value) for bad input, before
    anything runs. A run that fails part-way, or that Ctrl-C stops, returns what it
    computed, with attrs["status"] == "incomplete" and attrs["message"] saying why.
    `progress(t)` is called as the run advances (t [s]).
    """
    _check_progress(progress)
    model = check_ready(scenario)
    with guard() as g:
        return _integrate(model, progress, g)


def run_to_directory(
    scenario: Scenario | str | Path | Mapping[str, Any],
    out: Path,
    *,
    overwrite: bool = False,
    progress: Progress | None = None,
    figures: Callable[[xr.Dataset, Path], None] | None = None,
) -> xr.Dataset:
    """Simulate `scenario` into the folder `out`: `result.nc`, `scenario.toml`, then
    whatever `figures(ds, out)` draws. Returns the dataset.

    Bad input (ScenarioError, OutputExistsError) is refused before `out` is touched. From
    the start of integration on, a Ctrl-C lets the files be written and marks the run
    incomplete. A write that fails raises ResultsWriteError (one line): its partial file
    is removed and the run is kept in the temporary folder if it can be (`kept`).
    """
    _check_progress(progress)
    check_output_dir(out, overwrite)
    model = check_ready(scenario)
    with guard() as g:
        ds = _integrate(model, progress, g)
        prepare_output_dir(out, overwrite)
        try:
            write_netcdf(ds, out / RESULT)
        except ResultsWriteError as err:
            raise keep_elsewhere(err, model.scenario.name) from None
        (out / "scenario.toml").write_text(str(ds.attrs["scenario_toml"]))
        if figures is not None:
            figures(ds, out)
        if g.pending:
            mark_incomplete(ds, INTERRUPTED_AFTER.format("written"), out / RESULT)
    return ds
