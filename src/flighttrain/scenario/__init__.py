"""Scenario files: schema, loading and presets."""

from flighttrain.scenario.load import (
    ScenarioError,
    list_presets,
    load_scenario,
    preset_text,
    scenario_to_toml,
)
from flighttrain.scenario.schema import Scenario

__all__ = [
    "Scenario",
    "ScenarioError",
    "list_presets",
    "load_scenario",
    "preset_text",
    "scenario_to_toml",
]
