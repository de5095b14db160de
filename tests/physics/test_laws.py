"""Pure force laws of `flighttrain.physics` against closed forms derived here."""

import math

import numpy as np
import pytest
from ambiance import Atmosphere
from scipy.integrate import solve_ivp
from scipy.signal import find_peaks

from conftest import G0, M_AIR, M_H2, M_HE, R0, R_AIR, R_HE
from flighttrain.constants import MOLAR_MASS, specific_gas_constant
from flighttrain.physics.aero import cylinder_normal_drag, quadratic_drag
from flighttrain.physics.balloon import (
    added_mass,
    buoyancy,
    gas_mass,
    shedding_force_magnitude,
    shedding_frequency,
)
from flighttrain.physics.gas import gas_density, sphere_radius, sphere_volume
from flighttrain.physics.tether import damping_from_ratio, tension, tension_raw

EA = 66000.0  # [N], the 1.5-mm cord of MODEL.md sec. 10
L0 = 1.0
C = 5.0  # [N s]

# --- tether -----------------------------------------------------------------------------


@pytest.mark.parametrize("strain", [-0.5, -1e-3, -1e-9], ids=lambda s: f"eps={s:g}")
@pytest.mark.parametrize("rate", [0.0, -1.0], ids=lambda r: f"ldot={r:g}")
def test_tension_zero_when_compressive(strain: float, rate: float) -> None:
    length = L0 * (1.0 + strain)
    assert tension_raw(length, rate, L0, EA, C) < 0.0  # the law's raw value is compressive
    # unilateral: a slack tether pushes nothing; exactly zero, not a small number
    assert tension(length, rate, L0, EA, C) == 0.0


@pytest.mark.parametrize("strain", [1e-6, 1e-4, 1e-2], ids=lambda s: f"eps={s:g}")
def test_tension_zero_when_damping_makes_it_negative(strain: float) -> None:
    # stretched, but shortening fast enough that C eps_dot outweighs K eps
    rate = -2.0 * EA * strain / C
    raw = tension_raw(L0 * (1.0 + strain), rate, L0, EA, C)
    expected_raw = EA * strain + C * rate / L0  # = -EA strain
    # closed form of K eps + C eps_dot evaluated in double precision
    assert raw == pytest.approx(expected_raw, rel=1e-9)
    assert tension(L0 * (1.0 + strain), rate, L0, EA, C) == 0.0


@pytest.mark.parametrize("l0", [0.05, 1.0, 20.0], ids=lambda x: f"l0={x:g}")
@pytest.mark.parametrize("strain", [1e-5, 2.8e-2], ids=lambda s: f"eps={s:g}")
def test_tension_static_stretch_is_ea_strain(l0: float, strain: float) -> None:
    length = l0 * (1.0 + strain)
    # T = EA (l - l0)/l0; rel 1e-9 covers the cancellation in l - l0 at eps = 1e-5
    assert tension(length, 0.0, l0, EA, C) == pytest.approx(EA * strain, rel=1e-9)


def test_tension_adds_strain_rate_damping() -> None:
    length, rate, l0 = 2.002, 0.3, 2.0
    expected = EA * (length - l0) / l0 + C * rate / l0  # K eps + C eps_dot, eps_dot = ldot/l0
    assert tension(length, rate, l0, EA, C) == pytest.approx(expected, rel=1e-12)  # round-off


@pytest.mark.parametrize(
    ("zeta", "l0", "m"), [(0.01, 1.0, 0.0015), (0.05, 0.5, 2.0), (0.3, 10.0, 5.0)]
)
def test_damping_from_ratio_closed_form(zeta: float, l0: float, m: float) -> None:
    k = EA / l0
    # C = c l0 with c = 2 zeta sqrt(k m) (MODEL.md sec. 10); round-off only
    assert damping_from_ratio(zeta, EA, l0, m) == pytest.approx(
        2 * zeta * math.sqrt(k * m) * l0, rel=1e-14
    )


@pytest.mark.parametrize("zeta", [0.02, 0.1, 0.3])
def test_damping_from_ratio_gives_that_free_decay(zeta: float) -> None:
    """A mass on one segment, pulled by `tension_raw`, decays with the asked damping ratio."""
    ea, l0, m = 1000.0, 1.0, 0.5
    c_strain = damping_from_ratio(zeta, ea, l0, m)

    def f(_t: float, s: np.ndarray) -> list[float]:
        x, v = s
        return [v, -tension_raw(l0 + x, v, l0, ea, c_strain) / m]

    wn = math.sqrt(ea / l0 / m)
    t = np.linspace(0.0, 12 * 2 * math.pi / wn, 20001)
    sol = solve_ivp(
        f, (t[0], t[-1]), [1e-3, 0.0], t_eval=t, rtol=1e-11, atol=1e-15, method="DOP853"
    )
    x = sol.y[0]
    peaks, _ = find_peaks(x)
    peaks = peaks[x[peaks] > 1e-3 * 1e-4]  # ignore peaks lost in the integration noise
    delta = np.mean(np.log(x[peaks[:-1]] / x[peaks[1:]]))  # logarithmic decrement
    zeta_measured = delta / math.sqrt(4 * math.pi**2 + delta**2)
    # 20001 samples over 12 periods put a peak within 3e-4 of a period: peak height
    # error < (pi*3e-4*2)^2/2 ~ 2e-6 relative, far below 1e-3 of zeta
    assert zeta_measured == pytest.approx(zeta, rel=1e-3)


# --- gas --------------------------------------------------------------------------------


def test_air_gas_constant_is_287_not_286() -> None:
    r_air = specific_gas_constant(MOLAR_MASS["earth_air"])
    # R0/M with R0 = 8314.46, M = 28.9645: the same division done here (round-off only)
    assert r_air == pytest.approx(R0 / M_AIR, rel=1e-14)
    # 287.05 quoted to 5 significant figures: one unit in its last digit (0.01) holds
    # it, and also the CODATA (8314.46) vs USSA76 (8314.32) R0 difference of 0.005
    assert abs(r_air - 287.05) < 0.01
    assert abs(r_air - 286.06) > 0.9  # the paper's typo is not what is used


@pytest.mark.parametrize(
    ("gas", "molar"), [("helium", M_HE), ("hydrogen", M_H2), ("earth_air", M_AIR)]
)
def test_specific_gas_constants(gas: str, molar: float) -> None:
    # R = R0 / M (MODEL.md sec. 4): round-off only
    assert specific_gas_constant(MOLAR_MASS[gas]) == pytest.approx(R0 / molar, rel=1e-14)


def test_ideal_gas_density_reproduces_sea_level_density() -> None:
    rho = gas_density(101325.0, specific_gas_constant(MOLAR_MASS["earth_air"]), 288.15)
    # USSA76 Table I: 1.2250 (half a unit in the last digit, 5e-5)
    assert abs(rho - 1.2250) <= 5e-5


@pytest.mark.parametrize("radius", [0.01, 2.0, 12.0])
def test_sphere_volume_and_radius(radius: float) -> None:
    v = sphere_volume(radius)
    assert v == pytest.approx(4.0 / 3.0 * math.pi * radius**3, rel=1e-14)  # round-off
    assert sphere_radius(v) == pytest.approx(radius, rel=1e-14)  # cube root round-off


# --- balloon ----------------------------------------------------------------------------

BALLOON_CASES = {
    # altitude [m], radius [m], lift-gas fraction
    "12m-pure-He-1km": (1000.0, 12.0, 1.0),
    "2m-70pc-He-sea-level": (0.0, 2.0, 0.7),
    "5m-pure-He-20km": (20000.0, 5.0, 1.0),
}


@pytest.mark.parametrize("case", sorted(BALLOON_CASES))
def test_balloon_buoyancy_and_gas_mass(case: str) -> None:
    h, radius, frac = BALLOON_CASES[case]
    atm = Atmosphere(h)
    p, temp, rho = float(atm.pressure[0]), float(atm.temperature[0]), float(atm.density[0])
    vol = 4.0 / 3.0 * math.pi * radius**3
    rho_he = p / (R_HE * temp)
    rho_air = p / (R_AIR * temp)
    # closed forms of paper Sec. II.A evaluated here: round-off only
    assert buoyancy(rho, vol, G0) == pytest.approx(rho * vol * G0, rel=1e-14)
    m_gas = gas_mass(vol, frac, gas_density(p, specific_gas_constant(4.0026), temp), rho_air)
    assert m_gas == pytest.approx(vol * (frac * rho_he + (1 - frac) * rho_air), rel=1e-13)
    assert added_mass(rho, vol, 0.5) == pytest.approx(0.5 * rho * vol, rel=1e-14)
    # pure helium at ambient p, T lifts (1 - M_He/M_air) = 86.2 % of the displaced air
    if frac == 1.0:
        net = (buoyancy(rho_air, vol, G0) - m_gas * G0) / (rho_air * vol * G0)
        assert net == pytest.approx(1.0 - M_HE / M_AIR, rel=1e-12)


def test_shedding_frequency_and_force() -> None:
    # f = Sr V / D (paper Sec. II.A): 0.2 * 5 / 24 Hz
    assert shedding_frequency(5.0, 24.0, 0.2) == pytest.approx(0.2 * 5.0 / 24.0, rel=1e-14)
    area = math.pi * 12.0**2
    for phase in (0.0, 0.3, math.pi / 2, 4.0):
        f = shedding_force_magnitude(1.1, 5.0, 0.4, area, phase)
        expected = 0.5 * 1.1 * 25.0 * 0.4 * area * math.sin(phase)
        assert f == pytest.approx(expected, rel=1e-13, abs=1e-12)  # round-off


@pytest.mark.parametrize("v", [(0.0, 0.0, -5.0), (3.0, -4.0, 1.0), (1e-3, 0.0, 0.0)])
def test_quadratic_drag(v: tuple[float, float, float]) -> None:
    rho, cds = 1.1, 9.42
    f = np.array(quadratic_drag(rho, *v, cds))
    vv = np.array(v)
    speed = np.linalg.norm(vv)
    # D = 0.5 rho V^2 C_D S opposite to the relative velocity: round-off only
    np.testing.assert_allclose(f, -0.5 * rho * cds * speed * vv, rtol=1e-13)


def test_cylinder_drag_uses_only_the_normal_flow() -> None:
    e = np.array([0.0, 0.6, 0.8])
    # flow along the axis: no cross-flow drag at all
    assert np.allclose(cylinder_normal_drag(1.2, *(7.0 * e), *e, 0.01), 0.0, atol=1e-15)
    v = np.array([2.0, 1.0, -3.0])
    vn = v - (v @ e) * e
    expected = -0.5 * 1.2 * 0.01 * np.linalg.norm(vn) * vn  # Hoerner's independence principle
    np.testing.assert_allclose(cylinder_normal_drag(1.2, *v, *e, 0.01), expected, rtol=1e-13)


@pytest.mark.parametrize("rate", [1.0, 10.0, 1e3])
def test_slack_line_does_not_pull_while_extending(rate: float) -> None:
    # l < l0: the fibres are not straight, so even a fast extension carries no load
    # (raw K eps + C eps_dot > 0 here); MoorDyn's segment law does the same
    length = L0 * (1 - 1e-6)
    assert tension_raw(length, rate, L0, EA, C) > 0.0
    assert tension(length, rate, L0, EA, C) == 0.0
