"""The force of the wind's acceleration, rho (V + V_a) DU/Dt, on bodies with a volume,
and the velocity jump it gives them at a rectangular gust edge (docs/model.md, "Fluid
acceleration").

Classical results (Newman, Marine Hydrodynamics, 1977, sec. 4.13; the same follow from
Morison's equation): a body of density rho_b and added-mass coefficient C_a in a fluid
of density rho accelerating uniformly at a moves at

    dv/dt = a (1 + C_a) rho / (rho_b + C_a rho),

the fluid's own acceleration for a neutrally buoyant body, three times it for a
massless sphere (C_a = 1/2); and a step dU of the flow is an impulse that changes the
body's velocity at once by dU times the same ratio.
"""

import math

import numpy as np
import pytest

from conftest import R_HE, balloon, make_scenario, scenario_dict
from flighttrain.model.build import build_model
from flighttrain.model.forces import rhs
from flighttrain.model.initial import initial_state
from flighttrain.model.lookup import atmosphere
from flighttrain.model.wind_field import wind
from flighttrain.scenario.load import ScenarioError, parse_scenario
from flighttrain.sim.driver import integrate

C_A = 0.5  #: a sphere in potential flow
VOLUME = 2.0  #: [m^3]
ALTITUDE = 1000.0  #: [m]
#: a horizontal 1-cosine gust: DU/Dt = (speed / 2) (2 pi / T) sin(2 pi (t - t0) / T)
GUST = {"shape": "one-minus-cosine", "speed": 6.0, "start": 0.0, "duration": 4.0}


def _sphere(density_ratio: float) -> dict:
    """A point-mass sphere of VOLUME whose density is density_ratio times the air's at
    ALTITUDE (the air's density read from the model's own atmosphere: it is the input
    of the law under test, not its output)."""
    probe = build_model(make_scenario([{"type": "point_mass", "name": "s", "mass": 1.0}]))
    rho = atmosphere(probe.atm, ALTITUDE)[2]
    return {
        "type": "point_mass",
        "name": "sphere",
        "mass": max(density_ratio * rho * VOLUME, 1e-12),
        "volume": VOLUME,
        "added_mass_coefficient": C_A,
    }


def _gusty(train: list[dict], **wind: object) -> dict:
    data = scenario_dict(train, altitude=ALTITUDE)
    data["wind"] = {"gusts": [GUST], **wind}
    return data


@pytest.mark.parametrize(
    "ratio", [0.0, 0.3, 1.0, 4.0], ids=["massless", "light", "neutral", "heavy"]
)
@pytest.mark.parametrize("t", [0.5, 1.0, 2.7])
def test_a_sphere_in_an_accelerating_flow_takes_the_classical_acceleration(
    ratio: float, t: float
) -> None:
    model = build_model(parse_scenario(_gusty([_sphere(ratio)])))
    y = initial_state(model)
    u = wind(model.wind, t, ALTITUDE)
    y[3:6] = u  # moving with the air: no drag, so the flow's acceleration alone acts
    ydot = np.zeros_like(y)
    rhs(t, y, ydot, model.core())
    a = (GUST["speed"] / 2) * (2 * math.pi / GUST["duration"]) * math.sin(2 * math.pi * t / 4.0)
    expected = a * (1 + C_A) / (ratio + C_A)
    assert ydot[3] == pytest.approx(expected, rel=1e-6, abs=1e-9)
    # vertical: buoyancy rho V g against the weight (rho_b / rho - 1) rho V g
    g = atmosphere(model.atm, ALTITUDE)[6]
    assert ydot[5] == pytest.approx((1.0 - ratio) * g / (ratio + C_A), rel=1e-6, abs=1e-9)


def test_without_the_switch_the_flow_acceleration_is_not_felt() -> None:
    data = _gusty([_sphere(1.0)], fluid_acceleration=False)
    model = build_model(parse_scenario(data))
    y = initial_state(model)
    y[3:6] = wind(model.wind, 1.0, ALTITUDE)
    ydot = np.zeros_like(y)
    rhs(1.0, y, ydot, model.core())
    assert ydot[3] == 0.0  # drag alone, on no relative velocity


def test_a_neutral_sphere_follows_turbulent_air_exactly() -> None:
    """Moving with the air, neutrally buoyant: dv/dt = DU/Dt holds for all t, so v = U(t)
    to the integration error, however the wind varies; this needs the wind's rate to be
    the derivative of the wind the drag sees (the C1 interpolant of the turbulence)."""
    data = scenario_dict(
        [_sphere(1.0)], altitude=ALTITUDE, t_end=20.0, output_rate=20.0, rtol=1e-10, atol=1e-10
    )
    data["solver"]["max_order"] = 5  # a smooth, undamped problem: BDF5 is stable on it
    data["wind"] = {"turbulence": {"sigma": [2.0, 1.0], "correlation_time": [3.0, 5.0], "seed": 4}}
    model = build_model(parse_scenario(data))
    y0 = initial_state(model)
    y0[3:6] = wind(model.wind, 0.0, ALTITUDE)
    data["initial"]["velocity"] = [float(v) for v in y0[3:6]]
    model = build_model(parse_scenario(data))
    run = integrate(model)
    assert run.complete
    u = np.array([wind(model.wind, t, ALTITUDE) for t in run.t])
    assert np.abs(u[:, :2]).max() > 1.0  # the air does move
    # v is then a pure quadrature of DU/Dt: nothing damps its error, which adds up over
    # the steps, about n_steps x tol = 1e4 x 1e-10 [m/s]
    assert run.counters.steps < 20_000  # 8,900 with CVODE 7.x
    np.testing.assert_allclose(run.y[:, 3:6], u, rtol=0.0, atol=1e-6)


def _edge_run(train: list[dict]) -> tuple[object, np.ndarray, np.ndarray]:
    """Run `train` at rest through a 7-m/s rectangular gust edge at 0.3 s: (model, the
    last sample before the edge, the state just after it)."""
    gust = {"shape": "rectangular", "speed": 7.0, "start": 0.3, "duration": 1.0}
    data = scenario_dict(train, altitude=ALTITUDE, t_end=0.5)
    data["wind"] = {"gusts": [gust]}
    model = build_model(parse_scenario(data))
    run = integrate(model)
    edges = [e for e in run.events if e.name == "gust_edge"]
    assert [e.time for e in edges] == [0.3]
    return model, run.y[int(np.searchsorted(run.t, 0.3)) - 1], edges[0].y


def test_a_neutral_balloon_moves_with_the_air_at_a_gust_edge() -> None:
    """A pure-helium balloon whose envelope makes it exactly neutral: m_env + m_gas =
    rho V, with m_gas = V p / (R_He T) from the ideal gas (independent of the model)."""
    probe = build_model(make_scenario([balloon(radius=1.5)], altitude=ALTITUDE))
    temp, p, rho, _, _, _, _ = atmosphere(probe.atm, ALTITUDE)
    volume = 4.0 / 3.0 * math.pi * 1.5**3
    m_gas = volume * p / (R_HE * temp)
    _, before, after = _edge_run([balloon(envelope_mass=rho * volume - m_gas, radius=1.5)])
    assert np.abs(before[3:6]).max() < 1e-9  # neutral, at rest, in still air
    # the air's velocity at once: the ratio is exactly 1 when m = rho V
    assert after[3] == pytest.approx(7.0, rel=1e-9)
    assert abs(after[4]) < 1e-12 and abs(after[5] - before[5]) < 1e-12


@pytest.mark.parametrize("ratio", [1e-9, 0.5, 2.0], ids=["massless", "light", "heavy"])
def test_a_sphere_takes_up_a_gust_edge_by_the_classical_ratio(ratio: float) -> None:
    train = [_sphere(ratio)]
    model, before, after = _edge_run(train)
    # at the edge the sphere has risen or sunk a little: the ratio is the local air's
    rho = atmosphere(model.atm, after[2])[2]
    m, fluid = train[0]["mass"], rho * VOLUME
    expected = 7.0 * (1 + C_A) * fluid / (m + C_A * fluid)  # 3 x the gust if massless
    assert abs(before[3]) < 1e-12
    assert after[3] == pytest.approx(expected, rel=1e-9)


def test_a_step_gust_without_restarts_is_refused_with_the_force_on() -> None:
    data = _gusty([_sphere(1.0)])
    data["wind"]["gusts"] = [{"shape": "rectangular", "speed": 5.0, "start": 1.0, "duration": 1.0}]
    data["solver"]["restart_at_jumps"] = False
    with pytest.raises(ScenarioError, match=r"restart_at_jumps = false: with wind\.fluid_accel"):
        parse_scenario(data)
    data["wind"]["fluid_acceleration"] = False
    parse_scenario(data)  # drag alone: the edges need no restart
