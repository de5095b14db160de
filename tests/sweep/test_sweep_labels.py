"""Sweep figure labels: each parameter's name and unit come from the scenario schema's
field comments, each metric's unit from its column name."""

import pytest

from flighttrain.scenario.load import load_scenario
from flighttrain.sweep.labels import metric_label, parameter_label


@pytest.mark.parametrize(
    ("base", "path", "label"),
    [
        ("descent-fast", "train.tether.length", "tether length [m]"),
        ("descent-fast", "train.balloon.inflation.times.1", "balloon inflation times[1] [s]"),
        ("descent-fast", "train.2.envelope_mass", "balloon envelope mass [kg]"),
        ("pointing-tether-length", "wind.gusts.0.speed", "wind gusts[0] speed [m/s]"),
        ("pointing-gust", "train.gondola.wheels.torque_limit", "gondola wheels torque limit [N m]"),
        ("descent-fast", "solver.rtol", "rtol"),  # the schema gives no unit: none shown
    ],
)
def test_parameter_label_has_the_schema_unit(base: str, path: str, label: str) -> None:
    assert parameter_label(load_scenario(base).model_dump(mode="json"), path) == label


def test_a_path_outside_the_schema_is_shown_as_it_is() -> None:
    assert parameter_label({}, "train.nothing.length") == "train.nothing.length"


@pytest.mark.parametrize(
    ("column", "label"),
    [
        ("max_swing_deg", "max swing [deg]"),
        ("peak_tension_N.tether", "peak tension, tether [N]"),
        ("swing_decay_rate_per_s", "swing decay rate [1/s]"),
        ("pointing_error_rms_arcsec", "pointing error rms [arcsec]"),
        ("slack_events.riser", "slack events, riser"),
    ],
)
def test_metric_label_has_the_unit_of_its_name(column: str, label: str) -> None:
    assert metric_label(column) == label
