"""Case metrics against numbers computed here, independently, from the dataset, and the
swing decay rate and slack counting against signals whose answer is known."""

from pathlib import Path

import numpy as np
import pytest

from flighttrain.api import simulate
from flighttrain.scenario.load import load_scenario, parse_scenario
from flighttrain.sweep.metrics import (
    inflation_end,
    slack_episodes,
    slack_mask,
    slack_time,
    snap_tension,
    swing_decay_rate,
)
from flighttrain.sweep.runner import load_sweep
from flighttrain.sweep.worker import Task, run_case
from sweep.sweep_helpers import write_sweep

EXTRA = """
[[metrics.extra]]
name = "wheel_y_peak"
variable = "wheel_speed"
reduction = "max"
select = { body_axis = 1 }
[[metrics.extra]]
name = "error_peak_time"
variable = "pointing_error_arcsec"
reduction = "time_of_max"
[[metrics.extra]]
name = "bottom_tension_final"
variable = "link_tension"
reduction = "final"
select = { link = "tether[0]" }
[[metrics.extra]]
name = "torque_rms"
variable = "wheel_torque"
reduction = "rms"
"""


def test_metrics_match_the_dataset(tmp_path: Path) -> None:
    sweep = load_sweep(write_sweep(tmp_path, EXTRA))
    # case 6: 5-m tether, 30 m/s gust (grid point 1 of [5, 20] x [1, 30], sample 0)
    case = sweep.cases[3]
    assert case.params["wind.gusts.0.speed"] == 30.0
    rec = run_case(Task(case, sweep.spec.metrics))
    ds = simulate(parse_scenario(case.scenario))
    assert rec["status"] == "complete"
    t = ds.time.values
    ten = ds.link_tension.values  # (time, 3 segments of "tether")
    err = ds.pointing_error_arcsec.values
    # the same run twice gives the same numbers: compare exactly
    assert rec["max_swing_deg"] == np.nanmax(ds.swing_angle_deg.values)
    assert rec["peak_tension_N.tether"] == ten.max()
    assert rec["min_tension_N.tether"] == ten.min()
    assert rec["margin_N.tether"] == 100.0 - ten.max()
    assert rec["flag_over_strength"] == (ten.max() > 100.0)
    assert rec["pointing_error_peak_arcsec"] == err.max()
    assert rec["pointing_error_rms_arcsec"] == pytest.approx(np.sqrt(np.mean(err**2)), rel=1e-12)
    cmd, app = ds.wheel_torque_commanded.values, ds.wheel_torque.values
    saturated = bool(np.any(np.abs(cmd) > np.abs(app) + 1e-9))
    assert rec["flag_controller_saturation"] == saturated
    assert rec["t_final_s"] == 3.0
    assert rec["wheel_y_peak"] == ds.wheel_speed.values[:, 1].max()
    assert rec["error_peak_time"] == t[np.argmax(err)]
    assert rec["bottom_tension_final"] == ten[-1, 0]
    assert rec["torque_rms"] == pytest.approx(np.sqrt(np.mean(app**2)), rel=1e-12)
    assert not rec["flag_integration_failure"] and not rec["flag_recontact"]


@pytest.mark.parametrize("rate", [0.05, 0.2, -0.02])
def test_decay_rate_of_an_exponential_envelope(rate: float) -> None:
    # |cos| of period 4 s peaks every 2 s, on the 0.02-s grid exactly: the peaks are
    # 10 exp(-rate t_k), so the fitted rate is exact to rounding
    t = np.arange(0.0, 60.0 + 1e-9, 0.02)
    s = 10.0 * np.exp(-rate * t) * np.abs(np.cos(2 * np.pi * t / 4.0))
    assert swing_decay_rate(t, s) == pytest.approx(rate, rel=1e-9)


def test_decay_rate_needs_three_peaks() -> None:
    t = np.arange(0.0, 3.0, 0.02)  # one period of a 4-s |cos|: one interior peak
    assert np.isnan(swing_decay_rate(t, np.abs(np.cos(2 * np.pi * t / 4.0))))


def test_slack_episodes_count_taut_to_slack_after_first_loading() -> None:
    # two segments; slack at the start (unloaded) does not count, then two episodes
    seg0 = np.array([0, 0, 5, 5, 0, 0, 5, 5, 5, 0, 5], dtype=float)
    seg1 = np.array([0, 5, 5, 5, 5, 5, 5, 5, 0, 0, 5], dtype=float)
    ten = np.column_stack([seg0, seg1])
    count, first = slack_episodes(ten, np.ones_like(ten))
    assert (count, first) == (2, 4)
    # once cut (inactive) a zero tension is not slack
    active = np.ones_like(ten)
    active[8:] = 0.0
    assert slack_episodes(ten, active) == (1, 4)


def _slack_then_snap() -> tuple[np.ndarray, np.ndarray]:
    """A hand-made two-segment link on a 0.02-s grid over 0-4 s: unloaded (slack) at the
    start until 0.1 s, taut at 50 N, then slack over [1.0, 1.5) s (segment 1 at zero), a
    snap of 300 N at 1.56 s, taut at 50 N, slack again over [3.0, 3.2) s, then a 120-N
    snap at 3.3 s and 50 N to the end. Slack after loading: 0.5 + 0.2 = 0.7 s."""
    t = np.round(np.arange(0.0, 4.0 + 1e-9, 0.02), 10)
    ten = np.full((t.size, 2), 50.0)
    ten[t < 0.1] = 0.0
    ten[(t >= 1.0) & (t < 1.5), 1] = 0.0
    ten[np.isclose(t, 1.56)] = 300.0
    ten[(t >= 3.0) & (t < 3.2), 0] = 0.0
    ten[np.isclose(t, 3.3)] = 120.0
    return t, ten


def test_slack_time_and_snap_tension_of_a_hand_made_link() -> None:
    t, ten = _slack_then_snap()
    slack = slack_mask(ten, np.ones_like(ten))
    assert slack_time(t, slack) == pytest.approx(0.7, abs=1e-12)  # 25 + 10 intervals
    assert slack_time(t, slack, after=2.0) == pytest.approx(0.2, abs=1e-12)
    assert slack_time(t, slack, after=3.5) == 0.0
    # the initial unloaded stretch is not slack: only the two episodes count
    assert slack_episodes(ten, np.ones_like(ten)) == (2, 50)
    assert snap_tension(t, ten.max(axis=1), slack) == 300.0
    # in a 0.05-s window both snaps are missed (0.06 s and 0.1 s after re-tautening)
    assert snap_tension(t, ten.max(axis=1), slack, window=0.05) == 50.0


def test_snap_tension_without_slack_is_nan() -> None:
    t = np.arange(0.0, 1.0, 0.02)
    ten = np.full((t.size, 1), 10.0)
    assert np.isnan(snap_tension(t, ten[:, 0], slack_mask(ten, np.ones_like(ten))))


def test_inflation_end_is_the_presets_table_end() -> None:
    # descent-fast-paper: radius table [0, 5] s; descent-slow: gas-mass table [0, 100] s
    fast = load_scenario("descent-fast-paper").model_dump(mode="json")
    slow = load_scenario("descent-slow").model_dump(mode="json")
    assert inflation_end(fast) == 5.0
    assert inflation_end(slow) == 100.0
    assert inflation_end({"train": [{"type": "point_mass"}]}) == 0.0
