"""Environments by name: the closed-form models, the shipped tables, or a user's table file."""

from collections.abc import Callable
from pathlib import Path

from flighttrain.environment.base import Environment
from flighttrain.environment.earth import EarthUSSA76
from flighttrain.environment.mars import MarsGlenn
from flighttrain.environment.planets import DATA_DIR
from flighttrain.environment.tabulated import TabulatedEnvironment
from flighttrain.errors import ScenarioError, did_you_mean

#: Shipped table files (data/), by environment name; docs/environments.md gives sources.
TABLE_FILES = {
    "mars-table": "mars_glenn_sampled.csv",
    "venus": "venus_vira.csv",
    "titan": "titan_justus_braun_2007.csv",
}

_MODELS: dict[str, Callable[[], Environment]] = {"earth": EarthUSSA76, "mars": MarsGlenn}


def environment_names() -> list[str]:
    """Names `get_environment` accepts (besides a path to a table file)."""
    return [*_MODELS, *TABLE_FILES]


def _looks_like_path(spec: str) -> bool:
    return spec.lower().endswith(".csv") or "/" in spec or "\\" in spec or Path(spec).is_file()


def get_environment(spec: str) -> Environment:
    """The environment named `spec` (`environment_names()`), or the table file at path `spec`.

    Raises ScenarioError (a ValueError) for an unknown name, and EnvironmentFileError (a
    ScenarioError) for a table file that cannot be read.
    """
    if not isinstance(spec, str):
        raise ScenarioError(
            f"environment = {spec!r:.60}: expected a name ({', '.join(environment_names())}) "
            "or the path to a table file"
        )
    if spec in _MODELS:
        return _MODELS[spec]()
    if spec in TABLE_FILES:
        return TabulatedEnvironment.from_csv(DATA_DIR / TABLE_FILES[spec])
    if _looks_like_path(spec):
        return TabulatedEnvironment.from_csv(spec)
    raise ScenarioError(
        f"unknown environment {spec!r}; expected one of: {', '.join(environment_names())}, "
        f"or the path to a table file (.csv, docs/environments.md)"
        f"{did_you_mean(spec, environment_names())}"
    )
