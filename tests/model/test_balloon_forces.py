"""Balloon acceleration from the compiled right-hand side vs an independent derivation.

The expected values are computed here from the paper's Sec. II.A formulas with the
atmosphere taken straight from `ambiance` (not from flighttrain's table), so the test
checks the assembly: buoyancy counted once, gas weight, drag, shedding direction and
phase, and the added-mass rate term -(dm_a/dt)(v - U) (Ohl et al. 2003).
"""

import math

import numpy as np
import pytest
from ambiance import Atmosphere

from flighttrain.model.build import build_model
from flighttrain.model.forces import rhs
from flighttrain.scenario.load import parse_scenario

R0 = 8314.46
R_HE = R0 / 4.0026
R_AIR = R0 / 28.9645
G = 9.80665


def _balloon_only(inflation: dict, frac: float) -> dict:  # type: ignore[type-arg]
    return {
        "name": "balloon-only",
        "train": [
            {
                "type": "balloon",
                "name": "balloon",
                "envelope_mass": 7.0,
                "lift_gas_fraction": frac,
                "shedding_coefficient": 0.3,
                "inflation": inflation,
            }
        ],
        "initial": {"altitude": 1000.0, "velocity": [1.0, 0.0, -3.0]},
        "solver": {"t_end": 10.0},
    }


def _ambient(h: float) -> tuple[float, float, float, float]:
    """p, T, rho and d rho/dh (central difference over +-1 m) from ambiance."""
    a = Atmosphere(np.array([h - 1.0, h, h + 1.0]))
    return (
        float(a.pressure[1]),
        float(a.temperature[1]),
        float(a.density[1]),
        float((a.density[2] - a.density[0]) / 2.0),
    )


def _expected(h, v, radius, radius_rate, frac, phase):  # type: ignore[no-untyped-def]
    p, temp, rho, drho = _ambient(h)
    vol = 4.0 / 3.0 * math.pi * radius**3
    vol_rate = 4.0 * math.pi * radius**2 * radius_rate
    # the ambient gas inside has the ambient density (same p and T)
    m_gas = vol * (frac * p / (R_HE * temp) + (1 - frac) * rho)
    m_add = 0.5 * rho * vol
    m_add_rate = 0.5 * (rho * vol_rate + vol * drho * v[2])
    area = math.pi * radius**2
    speed = np.linalg.norm(v)
    force = np.array([0.0, 0.0, rho * vol * G - (7.0 + m_gas) * G])
    force += -0.5 * rho * speed * v * 0.4 * area
    u = v / speed
    n = np.array([1.0, 0.0, 0.0]) - u[0] * u
    force += 0.5 * rho * speed**2 * 0.3 * area * math.sin(phase) * n / np.linalg.norm(n)
    force += -m_add_rate * v
    # ambient air drawn in at rest (no wind) and brought to v: -(1 - a) rho dV/dt v
    force += -(1 - frac) * rho * vol_rate * v
    return force / (7.0 + m_gas + m_add)


@pytest.mark.parametrize("phase", [0.0, math.pi / 2, 2.0])
@pytest.mark.parametrize("frac", [1.0, 0.3])
def test_radius_table_acceleration(phase: float, frac: float) -> None:
    infl = {"kind": "radius", "times": [0.0, 5.0], "values": [0.01, 12.0]}
    model = build_model(parse_scenario(_balloon_only(infl, frac)))
    y = np.array([0.0, 0.0, 1000.0, 1.0, 0.0, -3.0, phase])
    ydot = np.zeros(7)
    rhs(2.0, y, ydot, model.core())
    expected = _expected(
        1000.0, np.array([1.0, 0.0, -3.0]), 0.01 + 11.99 * 0.4, 11.99 / 5, frac, phase
    )
    # 1e-6: the core reads a 5-m log-linear table (<1e-7) and d rho/dh differs from
    # ambiance's central difference by O(1e-6) relative; added-mass rate is ~10 % of a_z
    np.testing.assert_allclose(ydot[3:6], expected, rtol=1e-6, atol=1e-9)
    # phase rate 2 pi Sr |v| / D (paper Sec. II.A)
    speed = math.sqrt(10.0)
    assert ydot[6] == pytest.approx(
        2 * math.pi * 0.2 * speed / (2 * (0.01 + 11.99 * 0.4)), rel=1e-12
    )


def test_gas_mass_table_volume() -> None:
    # lift gas 0 -> 100 kg over 10 s; at t = 5 s, 50 kg of helium at the local density
    infl = {"kind": "gas_mass", "times": [0.0, 10.0], "values": [1e-6, 100.0]}
    model = build_model(parse_scenario(_balloon_only(infl, 1.0)))
    from flighttrain.results.diagnostics import balloon_radius

    y = np.array([[0.0, 0.0, 1000.0, 1.0, 0.0, -3.0, 0.0]])
    p, temp, _, _ = _ambient(1000.0)
    vol = 50.0 / (p / (R_HE * temp))
    radius = (3 * vol / (4 * math.pi)) ** (1 / 3)
    # 1e-7: log-linear table interpolation of p and T
    assert balloon_radius(model, np.array([5.0]), y)[0] == pytest.approx(radius, rel=1e-7)


@pytest.mark.parametrize("frac", [1e-3, 0.2, 1.0])
def test_static_lift_is_lift_gas_only(frac: float) -> None:
    # at rest, after inflation: buoyancy minus gas and envelope weight is the lift of the
    # lift-gas share alone, a V (rho_air - rho_He) g - m_env g; the ambient share is
    # exactly neutral (Archimedes)
    infl = {"kind": "radius", "times": [0.0], "values": [12.0]}
    sc = _balloon_only(infl, frac)
    sc["initial"]["velocity"] = [0.0, 0.0, 0.0]
    model = build_model(parse_scenario(sc))
    y = np.array([0.0, 0.0, 1000.0, 0.0, 0.0, 0.0, 0.0])
    ydot = np.zeros(7)
    rhs(50.0, y, ydot, model.core())
    p, temp, rho, _ = _ambient(1000.0)
    vol = 4.0 / 3.0 * math.pi * 12.0**3
    m_gas = vol * (frac * p / (R_HE * temp) + (1 - frac) * rho)
    net = frac * vol * (rho - p / (R_HE * temp)) * G - 7.0 * G
    m_total = 7.0 + m_gas + 0.5 * rho * vol
    # 1e-9 of the buoyancy: the 5-m table reproduces ambiance to ~1e-8 relative in rho,
    # but the same table value enters buoyancy and the ambient share, which cancel exactly
    assert ydot[5] * m_total == pytest.approx(net, abs=1e-9 * rho * vol * G + 1e-8 * abs(net))
