"""Planetary environments: ambient p, T, rho, g and gas constant vs altitude."""

from flighttrain.environment.base import AtmosphereTable, Environment, EnvironmentState
from flighttrain.environment.earth import EarthUSSA76

__all__ = ["AtmosphereTable", "EarthUSSA76", "Environment", "EnvironmentState", "get_environment"]


def get_environment(name: str) -> Environment:
    """Return the environment registered under `name` ("earth")."""
    if name == "earth":
        return EarthUSSA76()
    raise ValueError(f"unknown environment {name!r}; expected one of: earth")
