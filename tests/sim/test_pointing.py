"""S3 pointing study (paper Sec. V.B, Figs. 9-10): float state, gusts, and the paper's
findings on the shipped presets."""

import math

import numpy as np
import pytest
from scipy.optimize import brentq

import flighttrain
from flighttrain.model.build import build_model
from flighttrain.model.forces import rhs, wind_time
from flighttrain.model.initial import initial_state
from flighttrain.model.layout import SPEED_STATES
from flighttrain.model.wind_field import wind
from flighttrain.results.summary import summarize
from flighttrain.scenario.load import load_scenario
from flighttrain.scenario.schema import Scenario, Tether


def _glenn_density(h: float) -> float:
    """NASA Glenn Mars model (MODEL.md sec. 10), h in m -> kg/m^3."""
    t_c = -31.0 - 0.000998 * h if h < 7000.0 else -23.4 - 0.00222 * h
    p_kpa = 0.699 * math.exp(-0.00009 * h)
    return p_kpa / (0.1921 * (t_c + 273.1))


def test_float_altitude_is_neutral_buoyancy_by_the_glenn_formulas() -> None:
    # buoyancy rho V g on the balloon balances the weight of every mass (uniform g)
    model = build_model(load_scenario("pointing-gust"))
    y0 = initial_state(model)
    volume = 4.0 / 3.0 * math.pi * 11.1**3
    total = 55.50 + 6.71 + 8.5 + 3 * 0.5 + 0.3 + 5.0 * 0.0015
    h = brentq(lambda z: _glenn_density(z) * volume - total, 0.0, 7000.0, xtol=1e-9)
    z_balloon = y0[model.layout.node_offset[-1] + 2]
    assert abs(z_balloon - h) < 0.01  # table interpolation: ~1e-4 m
    assert abs(h - 2000.0) < 5.0  # MODEL.md sec. 9: "on Mars this lands near 2 km"


def test_float_state_is_a_static_equilibrium() -> None:
    model = build_model(load_scenario("pointing-gust"))
    y0 = initial_state(model)
    ydot = np.zeros_like(y0)
    rhs(0.0, y0, ydot, model.core())
    o = model.layout.node_offset
    accel = [ydot[o[0] + SPEED_STATES]] + [ydot[k + 3 : k + 6] for k in o[1:]]
    # every acceleration vanishes to round-off: node positions near z = 2000 m carry
    # 2000 eps = 4.4e-13 m, a tension error EA / l0 x that = 1.7e-8 N on 2.5-g nodes,
    # 7e-6 m/s^2 at most
    assert np.abs(np.concatenate(accel)).max() < 1e-5
    assert np.abs(accel[0]).max() < 1e-8  # the 10.3-kg gondola


def test_gust_edges_are_restarts_and_each_segment_reads_its_own_side() -> None:
    # the windows are the ones the driver's segments get, through Model.args
    model = build_model(load_scenario("pointing-gust-paper"))  # the rectangular gust
    assert {1.0, 3.0} <= set(model.breakpoints)
    window = {seg: model.core(wwin=seg).wwin for seg in [(0.0, 1.0), (1.0, 3.0), (3.0, 30.0)]}
    assert wind(model.wind, wind_time(1.0, window[(0.0, 1.0)]), 2000.0) == (0.0, 0.0, 0.0)
    assert wind(model.wind, wind_time(1.0, window[(1.0, 3.0)]), 2000.0) == (20.0, 0.0, 0.0)
    assert wind(model.wind, wind_time(3.0, window[(1.0, 3.0)]), 2000.0) == (20.0, 0.0, 0.0)
    assert wind(model.wind, wind_time(3.0, window[(3.0, 30.0)]), 2000.0) == (0.0, 0.0, 0.0)


def _paper_model(s: Scenario) -> Scenario:
    """The paper's model (the preset pointing-gust-paper): a point balloon with the tether
    at its centre, drag alone (no force of the air's acceleration, so a step gust pushes
    the balloon through its drag, as in the paper's Figs. 9-10), rectangular gusts."""
    train = [
        it.model_copy(update={"body": "point"}) if it.type == "balloon" else it for it in s.train
    ]
    gusts = [g.model_copy(update={"shape": "rectangular"}) for g in s.wind.gusts]
    wind = s.wind.model_copy(update={"fluid_acceleration": False, "gusts": gusts})
    return s.model_copy(update={"train": train, "wind": wind})


def _with_length(s: Scenario, length: float) -> Scenario:
    train = [
        it.model_copy(update={"length": length}) if isinstance(it, Tether) else it for it in s.train
    ]
    return s.model_copy(update={"train": train})


@pytest.fixture(scope="module", params=["paper model", "full model"])
def tether_pair(request: pytest.FixtureRequest) -> tuple:
    long = load_scenario("pointing-tether-length-ideal")
    if request.param == "paper model":
        long = _paper_model(long)
    return flighttrain.simulate(_with_length(long, 5.0)), flighttrain.simulate(long)


def test_longer_tether_gives_smaller_oscillations(tether_pair: tuple) -> None:
    # paper Sec. V.B: "the longer the length of the tether ... the smaller the
    # oscillations of the system" (10 m/s gust, 5 m vs 100 m, Fig. 10a); it holds in the
    # full model too (a finite balloon carried by the air, a 1-cos gust)
    short, long = (summarize(ds) for ds in tether_pair)
    assert long.max_swing_deg < 0.5 * short.max_swing_deg
    assert long.pointing["peak_error_arcsec"] < short.pointing["peak_error_arcsec"]


def test_pointing_error_after_the_paper_gust_is_within_half_an_arcsecond() -> None:
    # paper Sec. V.B, Fig. 9a: "the pointing angle remains bounded to within 0.5 arcs
    # after the wind gust has acted" (20 m/s along x for 2 s, 5-m tether), in the
    # paper's model: with the air's acceleration on the balloon the step gust is an
    # impulse that whips the gondola round (docs/validation.md, S3)
    s = summarize(flighttrain.simulate(load_scenario("pointing-gust-paper")))
    assert s.status == "complete"
    assert s.pointing["post_gust_error_arcsec"] < 0.5


def test_earth_float_altitude_is_neutral_buoyancy_by_ussa76() -> None:
    # a 2-m superpressure sphere lifting a point-mass gondola on a 10-m tether; the
    # expected altitude comes from `ambiance` directly (USSA 1976), not from the table
    from ambiance import Atmosphere

    from conftest import make_scenario, point_mass, tether

    volume = 4.0 / 3.0 * math.pi * 2.0**3
    payload, envelope, helium, line = 8.0, 4.0, 1.92, 10.0 * 1e-3  # floats near 10 km
    bal = {
        "type": "balloon",
        "name": "balloon",
        "envelope_mass": envelope,
        "gas_mass": helium,
        "inflation": {"kind": "radius", "times": [0.0], "values": [2.0]},
        "shedding_coefficient": 0.0,
    }
    scenario = make_scenario(
        [point_mass("gondola", payload), tether(length=10.0, segments=4, linear_density=1e-3), bal],
        altitude="float",
    )
    model = build_model(scenario)
    y0 = initial_state(model)
    total = payload + envelope + helium + line
    h = brentq(lambda z: float(Atmosphere(z).density[0]) * volume - total, 0.0, 30000.0, xtol=1e-6)
    z_balloon = y0[model.layout.node_offset[-1] + 2]
    # uniform g (the Earth table's default) cancels from the balance
    assert abs(z_balloon - h) < 0.05  # 5-m log-linear table: rho error < 2e-8 -> < 1e-3 m


@pytest.mark.parametrize("point", [(3000.0, 4000.0, 0.0), (-500.0, 200.0, 1500.0)])
def test_camera_starts_on_a_given_target_point(point: tuple[float, float, float]) -> None:
    base = load_scenario("pointing-gust")
    cmd = base.control.command.model_copy(update={"point": point})
    ctl = base.control.model_copy(update={"command": cmd})
    solver = base.solver.model_copy(update={"t_end": 0.1})
    ds = flighttrain.simulate(base.model_copy(update={"control": ctl, "solver": solver}))
    # the initial gimbal angles put the boresight on the line of sight (round-off)
    assert ds.pointing_error_arcsec.values[0] < 1e-6
