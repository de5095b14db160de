"""flighttrain: multibody dynamics of planetary parachute-balloon flight trains."""

__version__ = "0.1.0"

from flighttrain.api import simulate
from flighttrain.scenario.load import load_scenario

__all__ = ["__version__", "load_scenario", "simulate"]
