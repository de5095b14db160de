"""Wind in the dynamics (MODEL.md sec. 5): the packed W(t, z), determinism by seed, and
what the restart at a gust edge saves."""

import math
from pathlib import Path

import numpy as np
import pytest

import flighttrain
from conftest import make_scenario, point_mass
from flighttrain.model import layout as lay
from flighttrain.model.build import build_model
from flighttrain.model.wind_field import wind
from flighttrain.scenario.load import load_scenario
from flighttrain.scenario.schema import Scenario, Wind


def _with_wind(s: Scenario, wind_data: dict) -> Scenario:
    return s.model_copy(update={"wind": Wind.model_validate(wind_data)})


def test_mean_profile_interpolates_speed_and_direction_linearly_in_altitude() -> None:
    sc = make_scenario([point_mass("bob", 1.0)])
    sc = _with_wind(
        sc, {"mean": {"altitudes": [0, 1000], "speed": [2.0, 6.0], "direction_deg": [0, 90]}}
    )
    table = build_model(sc).wind
    # the components are interpolated: at 500 m halfway between (2, 0) and (0, 6)
    assert wind(table, 0.0, 500.0) == pytest.approx((1.0, 3.0, 0.0))
    assert wind(table, 0.0, -50.0) == pytest.approx((2.0, 0.0, 0.0))  # constant outside
    assert wind(table, 7.0, 2000.0) == pytest.approx((0.0, 6.0, 0.0), abs=1e-12)


def test_one_minus_cosine_gust_follows_its_formula() -> None:
    sc = make_scenario([point_mass("bob", 1.0)])
    gust = {"shape": "one-minus-cosine", "speed": 8.0, "direction": [0, 3, 4], "start": 1.0}
    table = build_model(_with_wind(sc, {"gusts": [{**gust, "duration": 2.0}]})).wind
    for t in (0.5, 1.0, 1.5, 2.0, 2.7, 3.0, 3.5):
        s = 4.0 * (1 - math.cos(math.pi * (t - 1.0))) if 1.0 <= t <= 3.0 else 0.0
        assert wind(table, t, 0.0) == pytest.approx((0.0, 0.6 * s, 0.8 * s), abs=1e-12)


def test_turbulence_is_continuous_in_time_from_either_side() -> None:
    base = load_scenario("wind-descent")
    table = build_model(base).wind
    n = int(table[lay.W_NT])
    rows = table[lay.W_HEADER : lay.W_HEADER + lay.W_TIME_COLS * n].reshape(n, lay.W_TIME_COLS)
    knots = rows[:, 0]
    for t in knots[1:200:17]:
        left = np.array(wind(table, float(np.nextafter(t, -np.inf)), 1000.0))
        right = np.array(wind(table, float(np.nextafter(t, np.inf)), 1000.0))
        at = np.array(wind(table, float(t), 1000.0))
        # linear pieces meet at the knot: the sides differ by slope x 1 ulp of t
        np.testing.assert_allclose(left, at, atol=1e-9)
        np.testing.assert_allclose(right, at, atol=1e-9)


def _short_wind_descent(seed: int) -> Scenario:
    base = load_scenario("wind-descent")
    turb = base.wind.turbulence.model_copy(update={"seed": seed})
    solver = base.solver.model_copy(update={"t_end": 20.0})
    return base.model_copy(
        update={"wind": base.wind.model_copy(update={"turbulence": turb}), "solver": solver}
    )


def test_same_seed_same_run_and_another_seed_another() -> None:
    a = flighttrain.simulate(_short_wind_descent(1))
    b = flighttrain.simulate(_short_wind_descent(1))
    c = flighttrain.simulate(_short_wind_descent(2))
    assert np.array_equal(a.node_position.values, b.node_position.values)
    assert np.array_equal(a.wind_balloon.values, b.wind_balloon.values)
    assert np.abs(a.wind_balloon.values - c.wind_balloon.values).max() > 0.1
    assert np.abs(a.node_position.values - c.node_position.values).max() > 1e-3


def _gust_run(restart: bool, max_step: float, max_order: int = 5) -> dict:
    """The paper's step gust in the drag-only model, where a restart at its edges is a
    matter of efficiency, not of the physics (with the air's acceleration on, the edges
    are impulses and must be restarts)."""
    base = load_scenario("pointing-gust-paper")
    assert not base.wind.fluid_acceleration and base.wind.gusts[0].shape == "rectangular"
    solver = base.solver.model_copy(
        update={
            "t_end": 8.0,
            "restart_at_jumps": restart,
            "max_step": max_step,
            "max_order": max_order,
        }
    )
    ds = flighttrain.simulate(base.model_copy(update={"solver": solver}))
    assert ds.attrs["status"] == "complete"
    return {"x": ds.node_position.values[:, -1, 0], "rhs": ds.attrs["rhs_evaluations"]}


def test_without_a_restart_the_step_control_steps_right_over_the_gust() -> None:
    # the train rests at float, so its rates are zero and CVODE's steps grow until they
    # straddle the whole 2-s gust: it never sees it (measured: 9 rhs evaluations)
    missed = _gust_run(restart=False, max_step=0.0)
    seen = _gust_run(restart=True, max_step=0.0)
    assert np.abs(missed["x"]).max() < 1e-9
    assert seen["x"][-1] > 10.0  # the balloon is blown 28.9 m downwind in 8 s


def test_with_a_step_limit_the_restart_still_saves_evaluations() -> None:
    # a 0.05-s step limit makes both see the gust; at BDF order 2 the restart then saves
    # the rejected steps at the two jumps (measured: 17,850 against 18,171 evaluations).
    # At order 5 (the preset's) it does not: a restart drops the method to order 1 and
    # climbing back costs more than the rejections (measured: 8,107 against 7,982)
    with_restart = _gust_run(restart=True, max_step=0.05, max_order=2)
    without = _gust_run(restart=False, max_step=0.05, max_order=2)
    assert with_restart["rhs"] < without["rhs"]
    np.testing.assert_allclose(with_restart["x"], without["x"], atol=1e-3)


def test_wind_fit_prints_a_turbulence_table_the_scenario_accepts(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    import tomllib

    from flighttrain.cli import main

    csv = tmp_path / "w.csv"
    args = ["--sigma", "1.5", "--correlation-time", "8", "--dt", "0.2", "--duration", "3000"]
    assert main(["wind", "generate", *args, "--seed", "5", "-o", str(csv), "--no-plot"]) == 0
    capsys.readouterr()
    assert main(["wind", "fit", str(csv), "-o", str(tmp_path / "fit")]) == 0
    out = capsys.readouterr().out
    fragment = tomllib.loads(out[out.index("[wind.turbulence]") : out.index("figure in")])
    w = Wind.model_validate(fragment["wind"])
    assert w.turbulence is not None
    # 3000 s is 375 correlation times: sigma within 10 %, T_V within 30 % (the helper's
    # tests/wind check the intervals themselves)
    assert w.turbulence.sigma[0] == pytest.approx(1.5, rel=0.1)
    assert w.turbulence.correlation_time[0] == pytest.approx(8.0, rel=0.3)


def test_a_measured_series_is_replayed_at_every_aerodynamic_force(tmp_path: Path) -> None:
    # a CSV written here by hand: U_x = 0.5 t m/s, U_y = -1 m/s, every 0.1 s
    t = np.arange(0.0, 2.01, 0.1)
    lines = ["time_s,u_x_m_s,u_y_m_s"] + [f"{a:.1f},{0.5 * a:.3f},-1.0" for a in t]
    csv = tmp_path / "measured.csv"
    csv.write_text("\n".join(lines) + "\n")
    sc = make_scenario([point_mass("bob", 1.0, drag_area=0.1)], t_end=1.5, output_rate=10.0)
    ds = flighttrain.simulate(_with_wind(sc, {"series": str(csv)}))
    seen = ds.wind_gondola.values
    np.testing.assert_allclose(seen[:, 0], 0.5 * ds.time.values, atol=1e-12)
    np.testing.assert_allclose(seen[:, 1], -1.0, atol=1e-12)
    # and the drag follows it: the free bob drifts toward -y
    assert ds.node_position.values[-1, 0, 1] < -1e-3


def test_with_the_air_s_acceleration_on_the_turbulence_is_c1_and_its_rate_is_its_slope() -> None:
    """The fluid-acceleration force needs DU/Dt: the time rows are then cubic Hermite
    pieces through the samples, continuous in value and slope at every knot, and the
    rate the force reads is the derivative of the wind the drag reads."""
    from flighttrain.model.wind_field import wind_rate

    base = load_scenario("wind-descent")
    assert base.wind.fluid_acceleration  # the default
    table = build_model(base).wind
    assert table[lay.W_SMOOTH] == 1.0
    n = int(table[lay.W_NT])
    rows = table[lay.W_HEADER : lay.W_HEADER + lay.W_TIME_COLS * n].reshape(n, lay.W_TIME_COLS)
    for t in rows[1:200:17, 0]:
        left = np.array(wind_rate(table, float(np.nextafter(t, -np.inf)), 1000.0, 0.0))
        right = np.array(wind_rate(table, float(np.nextafter(t, np.inf)), 1000.0, 0.0))
        # the rate at a knot from both sides: the shared slope, to the round-off of a
        # cubic's derivative over one ulp of t (|U''| < 10 m/s^3 here)
        np.testing.assert_allclose(left, right, atol=1e-9)
        np.testing.assert_allclose(left, rows[list(rows[:, 0]).index(t), 4:], atol=1e-9)
    # between knots: the rate is the derivative of the wind (central differences, h^2)
    for t in (3.31, 7.77, 12.05):
        h = 1e-5
        up = np.array(wind(table, t + h, 1000.0))
        down = np.array(wind(table, t - h, 1000.0))
        np.testing.assert_allclose(
            wind_rate(table, t, 1000.0, 0.0), (up - down) / (2 * h), atol=1e-6
        )
