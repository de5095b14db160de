"""The corpus, Python API: bad scenarios, environments and arguments raise the one
documented family, flighttrain.ScenarioError (a ValueError), with a one-line message,
before anything runs; the same input gives the command line's message."""

import math
from collections.abc import Callable
from pathlib import Path
from typing import Any

import pytest

import flighttrain
from flighttrain.api import check_ready, run_to_directory
from flighttrain.cli import main
from flighttrain.environment import get_environment, read_atmosphere_csv
from flighttrain.scenario.load import load_scenario, parse_scenario
from flighttrain.sweep.runner import load_sweep
from flighttrain.wind.series import read_series

SC = load_scenario("descent-fast")


def with_solver(**update: Any) -> Any:
    return SC.model_copy(update={"solver": SC.solver.model_copy(update=update)})


def with_item(k: int, **update: Any) -> Any:
    train = list(SC.train)
    train[k] = train[k].model_copy(update=update)
    return SC.model_copy(update={"train": train})


def with_initial(**update: Any) -> Any:
    return SC.model_copy(update={"initial": SC.initial.model_copy(update=update)})


def _binary(tmp: Path) -> Path:
    (tmp / "b.toml").write_bytes(b"\x00\xff" * 10)
    return tmp / "b.toml"


def _file(tmp: Path) -> Path:
    (tmp / "x.txt").write_text("mine\n")
    return tmp / "x.txt"


def _folder(tmp: Path) -> Path:
    (tmp / "f").mkdir()
    return tmp / "f"


#: name -> (a call that must raise, given a fresh folder; pieces of the message)
API_CASES: dict[str, tuple[Callable[[Path], object], tuple[str, ...]]] = {
    "simulate-a-number": (
        lambda t: flighttrain.simulate(5),
        ("scenario = 5", "expected a Scenario"),
    ),
    "simulate-none": (lambda t: flighttrain.simulate(None), ("scenario = None",)),
    "progress-a-string": (
        lambda t: flighttrain.simulate(SC, progress="x"),
        ("progress = 'x'", "function of the time"),
    ),
    "progress-a-number": (lambda t: flighttrain.simulate(SC, progress=5), ("progress = 5",)),
    "t-end-nan-by-model-copy": (
        lambda t: flighttrain.simulate(with_solver(t_end=math.nan)),
        ("solver.t_end = nan", "finite"),
    ),
    "atol-inf-by-model-copy": (
        lambda t: flighttrain.simulate(with_solver(atol_position=math.inf)),
        ("solver.atol_position = inf",),
    ),
    "environment-a-number-by-model-copy": (
        lambda t: flighttrain.simulate(SC.model_copy(update={"environment": 5})),
        ("environment = 5", "valid string"),
    ),
    "mass-inf-by-model-copy": (
        lambda t: flighttrain.simulate(with_item(0, mass=math.inf)),
        ("train[0].mass = inf",),
    ),
    "velocity-nan-by-model-copy": (
        lambda t: flighttrain.simulate(with_initial(velocity=(0.0, 0.0, math.nan))),
        ("initial.velocity[2] = nan",),
    ),
    "altitude-out-of-the-table-by-model-copy": (
        lambda t: flighttrain.simulate(with_initial(altitude=2e5)),
        ("initial.altitude = 200000 m", "outside"),
    ),
    "mapping-missing-train": (
        lambda t: flighttrain.simulate({"name": "x"}),
        ("train: missing required field",),
    ),
    "mapping-misspelt": (
        lambda t: flighttrain.simulate({**SC.model_dump(), "solvr": {}}),
        ("solvr: unknown table", "did you mean 'solver'"),
    ),
    "unknown-preset": (
        lambda t: flighttrain.simulate("descnet-fast"),
        ("did you mean 'descent-fast'",),
    ),
    "missing-path": (lambda t: flighttrain.simulate(t / "missing.toml"), ("does not exist",)),
    "folder-path": (lambda t: flighttrain.load_scenario(_folder(t)), ("is a folder",)),
    "binary-path": (lambda t: flighttrain.load_scenario(_binary(t)), ("binary file",)),
    "load-a-number": (lambda t: flighttrain.load_scenario(5), ("scenario = 5",)),
    "parse-a-list": (lambda t: parse_scenario([]), ("expected a table",)),
    "environment-a-number": (lambda t: get_environment(5), ("environment = 5",)),
    "environment-misspelt": (lambda t: get_environment("mras"), ("did you mean 'mars'",)),
    "environment-table-binary": (lambda t: read_atmosphere_csv(_binary(t)), ("binary file",)),
    "wind-series-missing": (lambda t: read_series(t / "w.csv"), ("w.csv: does not exist",)),
    "run-too-big": (lambda t: check_ready(with_solver(t_end=1e7)), ("needs about",)),
    "output-is-a-file": (
        lambda t: run_to_directory(SC, _file(t)),
        ("is a file, not a folder",),
    ),
    "sweep-missing": (lambda t: load_sweep(t / "sw.toml"), ("sw.toml", "does not exist")),
}


@pytest.mark.parametrize("name", list(API_CASES))
def test_api_raises_scenario_error(name: str, tmp_path: Path) -> None:
    call, expected = API_CASES[name]
    with pytest.raises(flighttrain.ScenarioError) as info:
        call(tmp_path)
    assert isinstance(info.value, ValueError)
    msg = str(info.value)
    assert "\n" not in msg
    for piece in expected:
        assert piece in msg, f"{piece!r} not in {msg!r}"


@pytest.mark.parametrize(
    ("old", "new"),
    [("mass = 5.0", "mass = inf"), ("segments = 20", 'segments = "20"'), ("rtol", "rtl")],
)
def test_api_and_command_line_say_the_same(
    old: str, new: str, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    from flighttrain.scenario.load import preset_text

    f = tmp_path / "s.toml"
    f.write_text(preset_text("descent-fast").replace(old, new, 1))
    with pytest.raises(flighttrain.ScenarioError) as info:
        flighttrain.simulate(f)
    assert main(["validate", str(f)]) == 2
    assert capsys.readouterr().err.strip() == f"flighttrain: error: {info.value}"
