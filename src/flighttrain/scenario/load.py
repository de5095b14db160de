"""Loading scenarios from TOML files or presets, with one-line errors."""

import tomllib
from importlib import resources
from pathlib import Path
from typing import Any

import tomli_w
from pydantic import ValidationError

from flighttrain.checks import read_text
from flighttrain.errors import ScenarioError, did_you_mean
from flighttrain.scenario.messages import one_line
from flighttrain.scenario.schema import Scenario

_PRESETS = "flighttrain.scenario.presets"

__all__ = [
    "ScenarioError",
    "list_presets",
    "load_scenario",
    "parse_scenario",
    "preset_text",
    "scenario_to_toml",
]


def list_presets() -> list[str]:
    """Names of the shipped presets."""
    files = resources.files(_PRESETS).iterdir()
    return sorted(f.name.removesuffix(".toml") for f in files if f.name.endswith(".toml"))


def preset_text(name: str) -> str:
    """The TOML text of preset `name`."""
    names = list_presets()
    if name not in names:
        raise ScenarioError(
            f"preset: unknown preset {name!r}{did_you_mean(name, names)} (expected one of {names})"
        )
    return resources.files(_PRESETS).joinpath(f"{name}.toml").read_text()


def _one_line(err: ValidationError) -> str:
    """The one-line message of a scenario's validation error (scenario.messages)."""
    return one_line(err, Scenario)


def parse_scenario(data: dict[str, Any]) -> Scenario:
    """Validate a mapping into a Scenario; raise ScenarioError with a one-line message."""
    if not isinstance(data, dict):
        raise ScenarioError(f"scenario = {data!r:.60}: expected a table (a mapping of fields)")
    try:
        return Scenario.model_validate(data)
    except ValidationError as err:
        raise ScenarioError(_one_line(err)) from None


def parse_toml(text: str, source: str, error: type[ValueError] = ScenarioError) -> dict[str, Any]:
    """The mapping of TOML `text`; `error` names `source` and the TOML parser's reason."""
    try:
        return tomllib.loads(text)
    except tomllib.TOMLDecodeError as err:
        raise error(f"{source}: not valid TOML ({err})") from None


def load_scenario(path_or_preset: str | Path) -> Scenario:
    """Read a scenario from a TOML file, or the preset of that name."""
    if not isinstance(path_or_preset, str | Path):
        raise ScenarioError(
            f"scenario = {path_or_preset!r:.60}: expected a preset name or a TOML file path"
        )
    p = Path(path_or_preset)
    if p.suffix == ".toml" or p.exists() or p.is_symlink() or len(p.parts) > 1:
        text = read_text(p, "scenario file")
        source = f"scenario file {str(p)!r}"
    else:
        text = preset_text(str(path_or_preset))
        source = f"preset {str(path_or_preset)!r}"
    return parse_scenario(parse_toml(text, source))


def scenario_to_toml(scenario: Scenario) -> str:
    """TOML text that `load_scenario` turns back into the same scenario."""
    data = scenario.model_dump(mode="json", exclude_none=True)
    return tomli_w.dumps(data)
