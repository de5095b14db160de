"""The rigid parachute block (model.parachute) integrated alone, against analytic results.

Every reference is computed here from the conventions of the module docstring only:
R(q) maps P to N (scalar first; scipy's Rotation builds it), p3 = R e3 points from the confluence
point to the apex, alpha is the angle between -p3 and the velocity relative to the air,
added masses a = k rho (4/3) pi R^3, added transverse inertia k_J rho (4/3) pi R^5.
Densities come from the USSA76 table of MODEL.md sec. 10 or the `ambiance` package
(ICAO 1993 = USSA76 below 86 km), gravity is standard gravity.
"""

import dataclasses
import math
from collections.abc import Callable
from typing import Any

import numpy as np
import pytest
from ambiance import Atmosphere
from numpy.typing import NDArray
from pydantic import ValidationError
from scipy.integrate import solve_ivp
from scipy.spatial.transform import Rotation

from conftest import G0, zero_crossings
from flighttrain.environment import AtmosphereTable, get_environment
from flighttrain.model import layout as lay
from flighttrain.model import parachute as pc
from flighttrain.model import wind_field as wf
from flighttrain.model.wind_setup import wind_table
from flighttrain.scenario.rigid_parachute import RigidParachute
from flighttrain.scenario.schema import MeanWind, Wind

Array = NDArray[np.float64]

ATM = AtmosphereTable.from_environment(get_environment("earth"), 0.0, 12000.0).as_array()
NO_WIND = wind_table(Wind(), 1000.0)[0]
RADIUS = 2.0  # the paper's cross parachute (Sec. V.A)
VOLUME = 4.0 / 3.0 * math.pi * RADIUS**3
AREA = math.pi * RADIUS**2
ZERO_TABLE = [(0.0, 0.0, 0.0, 0.0), (180.0, 0.0, 0.0, 0.0)]


def chute(**kw: Any) -> RigidParachute:
    base: dict[str, Any] = {
        "type": "rigid_parachute",
        "mass": 1.5,
        "radius": RADIUS,
        "transverse_inertia": 2.0,
        "axial_inertia": 3.0,
    }
    return RigidParachute(**(base | kw))


def dcm(q: Array) -> Array:
    """R(q), P -> N, of a scalar-first quaternion, by scipy (an independent convention
    check: it normalises q)."""
    return np.asarray(Rotation.from_quat(np.asarray(q), scalar_first=True).as_matrix())


def about_n2(angle: float) -> Array:
    """Quaternion of a rotation by `angle` about n2."""
    return np.array([math.cos(angle / 2), 0.0, math.sin(angle / 2), 0.0])


def state(z: float, v: Array, q: Array, w: Array) -> Array:
    return np.concatenate([[0.0, 0.0, z], v, q, w]).astype(float)


def rhs(
    pf: Array,
    atm: Array = ATM,
    wind_tab: Array = NO_WIND,
    f_attach: tuple[float, float, float] = (0.0, 0.0, 0.0),
    hold: bool = False,
) -> Callable[[float, Array], Array]:
    """The block's right-hand side; `hold` freezes the mass centre (a wind-tunnel sting)."""
    out = np.zeros(lay.PS_SIZE)

    def f(t: float, y: Array) -> Array:
        pc.rates(t, y, 0, pf, *f_attach, atm, wind_tab, t, True, out)
        if hold:
            out[0:6] = 0.0
        return out.copy()

    return f


def integrate(f: Callable[[float, Array], Array], y0: Array, t_end: float, **kw: Any) -> Any:
    sol = solve_ivp(f, (0.0, t_end), y0, method="DOP853", dense_output=True, **kw)
    assert sol.success, sol.message
    return sol


def alpha_of(y: Array) -> float:
    """Angle between -p3 and the mass centre's velocity (still air)."""
    p3 = dcm(y[6:10])[:, 2]
    v = y[3:6]
    return float(np.arccos(np.clip(-p3 @ v / np.linalg.norm(v), -1.0, 1.0)))


# --------------------------------------------------------------------- schema and table


@pytest.mark.parametrize(
    ("rows", "match"),
    [
        ([(0.0, 0.7, 0.0, 0.0)], "at least two"),
        ([(5.0, 0.7, 0.0, 0.0), (90.0, 0.0, 0.5, -0.1)], "start at 0"),
        ([(0.0, 0.7, 0.0, 0.0), (90.0, 0.0, 0.5, -0.1), (60.0, 0.1, 0.2, 0.0)], "increasing"),
        ([(0.0, 0.7, 0.0, 0.0), (190.0, 0.0, 0.0, 0.0)], "exceed 180"),
        ([(0.0, 0.7, 0.0, 0.0), (90.0, math.nan, 0.5, -0.1)], "finite"),
        ([(0.0, 0.7, 0.1, 0.0), (90.0, 0.0, 0.5, -0.1)], "axisymmetry"),
        ([(0.0, 0.7, 0.0, 0.0), (180.0, -0.5, 0.0, 0.02)], "axisymmetry"),
    ],
    ids=["one-row", "not-from-0", "not-monotone", "past-180", "nan", "cn-at-0", "cm-at-180"],
)
def test_bad_tables_are_refused(rows: list[tuple[float, ...]], match: str) -> None:
    with pytest.raises(ValidationError, match=match):
        chute(coefficients=rows)


def test_table_and_model_fields_are_exclusive() -> None:
    with pytest.raises(ValidationError, match="default model"):
        chute(coefficients=ZERO_TABLE, moment_slope=-0.2)


def test_lookup_is_linear_in_alpha() -> None:
    """Against numpy's interp on the same rows (alpha in degrees in the entry)."""
    rows = [(0.0, 0.8, 0.0, 0.0), (20.0, 0.7, 0.3, -0.05), (60.0, 0.3, 0.6, -0.02)]
    pf = pc.parachute_array(chute(coefficients=rows))
    a = np.array(rows)
    for deg in (0.0, 7.5, 20.0, 41.0, 60.0, 90.0):  # 90: past the last row, held
        got = pc.coefficients(pf, math.radians(deg))
        want = [np.interp(deg, a[:, 0], a[:, k]) for k in (1, 2, 3)]
        np.testing.assert_allclose(got, want, rtol=1e-14, atol=1e-15)


def test_default_model_table() -> None:
    """C_T = C_D0 cos, C_N = C_D0 sin, C_m = C_m_alpha sin on a 1-deg grid: between knots
    linear interpolation of sin errs by at most (pi/180)^2 / 8 = 3.8e-5."""
    pf = pc.parachute_array(chute(drag_coefficient=0.7, moment_slope=-0.2))
    for deg in (0.0, 10.0, 33.3, 90.0, 147.5):
        a = math.radians(deg)
        want = (0.7 * math.cos(a), 0.7 * math.sin(a), -0.2 * math.sin(a))
        np.testing.assert_allclose(pc.coefficients(pf, a), want, atol=0.7 * 4e-5)


def test_attachment_is_the_confluence_point() -> None:
    """r + R h and v + R (w x h) for h = (0.1, -0.2, -2)."""
    pf = pc.parachute_array(chute(confluence=(0.1, -0.2, -2.0)))
    q = np.array([0.9, 0.1, -0.3, 0.2])
    q /= np.linalg.norm(q)
    y = state(500.0, np.array([1.0, -2.0, -3.0]), q, np.array([0.3, -0.4, 0.5]))
    R, h = dcm(q), np.array([0.1, -0.2, -2.0])
    want = np.concatenate([y[0:3] + R @ h, y[3:6] + R @ np.cross(y[10:13], h)])
    np.testing.assert_allclose(pc.attachment(y, 0, pf), want, rtol=1e-14, atol=1e-14)


# ------------------------------------------------------------------ 1. static stability


@pytest.mark.parametrize(
    ("moment_slope", "pitch_damping", "expect"),
    [(-0.1, -0.1, "trims"), (-0.1, 0.0, "oscillates"), (0.3, 0.0, "diverges")],
    ids=["cm-alpha<0-damped", "cm-alpha<0-undamped", "cm-alpha>0"],
)
def test_trim_at_zero_angle_of_attack(
    moment_slope: float, pitch_damping: float, expect: str
) -> None:
    """Released at 10 deg in steady descent (terminal speed at 3000 m), free flight.

    Isotropic added mass (no Munk moment) and the reference point at the mass centre, so
    C_m alone decides. C_m_alpha < 0 is a restoring moment: with pitch damping C_mq < 0
    alpha decays to 0 (below 1e-3 deg in 300 s, some 20 pitch periods); without damping
    it swings through 0 and never beyond its 10-deg start (energy is not fed in). With
    C_m_alpha > 0 it turns over toward the other trim, alpha = 180 deg."""
    p = chute(
        moment_slope=moment_slope,
        pitch_damping=pitch_damping,
        normal_added_mass_coefficient=1.07,
    )
    pf = pc.parachute_array(p)
    rho = float(Atmosphere(3000.0).density[0])
    v_t = math.sqrt(2 * p.mass * G0 / (rho * 0.75 * AREA))
    y0 = state(3000.0, np.array([0.0, 0.0, -v_t]), about_n2(math.radians(10.0)), np.zeros(3))
    sol = integrate(rhs(pf), y0, 300.0, rtol=1e-9, atol=1e-10)
    alpha = np.degrees([alpha_of(sol.sol(t)) for t in np.linspace(0.0, 300.0, 3001)])
    # the compiled diagnostic agrees with this file's alpha
    assert math.degrees(pc.angle_of_attack(sol.y[:, -1], 0, pf, NO_WIND, 300.0)) == (
        pytest.approx(alpha[-1], abs=1e-7)
    )
    if expect == "trims":
        assert alpha[-1] < 1e-3
    elif expect == "oscillates":
        assert alpha.max() < 10.0 + 1e-3
        assert alpha.min() < 1.0
    else:
        assert alpha.max() > 90.0


# ------------------------------------------------------- 2. small oscillation frequency


@pytest.mark.parametrize(
    ("h", "cmq", "k_n", "cn_slope", "cm_slope"),
    [
        (0.0, 0.0, 1.07, 0.75, -0.1),  # C_m alone
        (0.0, 0.0, 0.5, 0.0, 0.0),  # Munk moment alone
        (0.5, -0.05, 0.5, 0.75, -0.1),  # everything: moment arm, damping, Munk
    ],
    ids=["cm-only", "munk-only", "all-terms"],
)
def test_pitch_frequency_in_a_wind_tunnel(
    h: float, cmq: float, k_n: float, cn_slope: float, cm_slope: float
) -> None:
    """Mass centre held (translational rates set to zero) in a vertical wind V = 5 m/s
    at 1000 m; pitch about n2 from 1 deg. The rotational equations do not involve the
    translational acceleration (model.parachute docstring), so holding is clean.

    Linearised (theta = pitch; the reference point h above the mass centre sees
    alpha = theta + theta' h / V): I theta'' + c theta' + k theta = 0 with
        I = J_t + k_J rho (4/3) pi R^5
        K = q S (D C_m_alpha - h C_N_alpha)       (aerodynamic pitch stiffness, < 0)
        k = -K + (a_t - a_n) V^2                 (the Munk moment's stiffness)
        c = -K h / V - q S D^2 C_mq / (2 V)
    and zero crossings every pi / omega_d, omega_d = sqrt(k / I - (c / 2I)^2).
    The table is exactly linear on [0, 10 deg], so it is linear where theta lives."""
    v, rho = 5.0, 1.1117  # USSA76 at 1 km (MODEL.md sec. 10)
    a10 = math.radians(10.0)
    rows = [(0.0, 0.75, 0.0, 0.0), (10.0, 0.75, cn_slope * a10, cm_slope * a10)]
    p = chute(
        coefficients=[*rows, (180.0, -0.75, 0.0, 0.0)],
        reference_point=(0.0, 0.0, h),
        pitch_damping=cmq,
        normal_added_mass_coefficient=k_n,
    )
    pf = pc.parachute_array(p)
    d, qs = 2 * RADIUS, 0.5 * rho * v * v * AREA
    inertia = p.transverse_inertia + 0.2 * rho * VOLUME * RADIUS**2
    k_aero = qs * (d * cm_slope - h * cn_slope)
    k = -k_aero + (1.07 - k_n) * rho * VOLUME * v * v
    c = -k_aero * h / v - qs * d * d * cmq / (2 * v)
    omega_d = math.sqrt(k / inertia - (c / (2 * inertia)) ** 2)

    tunnel = wf.pack(np.array([[0.0, 0.0, 0.0, v]]), np.zeros((0, 6)), np.zeros((0, 3)))
    y0 = state(1000.0, np.zeros(3), about_n2(math.radians(1.0)), np.zeros(3))
    t_end = 6 * 2 * math.pi / omega_d
    sol = integrate(rhs(pf, wind_tab=tunnel, hold=True), y0, t_end, rtol=1e-11, atol=1e-13)
    t = np.linspace(0.0, t_end, 20001)
    y = sol.sol(t)
    theta = 2 * np.arctan2(y[8], y[6])
    crossings = zero_crossings(t, theta)
    assert len(crossings) >= 10
    period = 2 * float(np.mean(np.diff(crossings)))
    # 1 %: the brief's bound; the linearisation errs by O(theta^2) ~ 1e-4
    assert period == pytest.approx(2 * math.pi / omega_d, rel=1e-2)
    assert period == pytest.approx(2 * math.pi / omega_d, rel=1e-3)


# ------------------------------------------------------------------- 3. terminal speed


def test_terminal_speed_matches_the_point_mass() -> None:
    """Vertical descent from 3000 m, no wind: alpha stays 0 by symmetry and the speed
    tends to sqrt(2 m g / (rho C_T(0) S)) at the altitude reached. The speed lags the
    slowly rising density by about (m + a) v^2 / (2 H) / (2 m g) ~ 2e-4; 1e-3 covers it."""
    p = chute()
    pf = pc.parachute_array(p)
    rho0 = float(Atmosphere(3000.0).density[0])
    v0 = math.sqrt(2 * p.mass * G0 / (rho0 * 0.75 * AREA))
    y0 = state(3000.0, np.array([0.0, 0.0, -0.5 * v0]), np.array([1.0, 0, 0, 0]), np.zeros(3))
    sol = integrate(rhs(pf), y0, 120.0, rtol=1e-10, atol=1e-12)
    y = sol.y[:, -1]
    rho = float(Atmosphere(y[2]).density[0])
    v_t = math.sqrt(2 * p.mass * G0 / (rho * 0.75 * AREA))
    assert np.abs(sol.y[[0, 1, 3, 4, 7, 8, 9, 10, 11, 12]]).max() < 1e-12
    assert -y[5] == pytest.approx(v_t, rel=1e-3)


# -------------------------------------------------------------------- 4. added mass


@pytest.mark.parametrize(
    ("z", "rho", "tilt_deg"),
    [(1000.0, 1.1117, 0.0), (5000.0, 0.73643, 0.0), (1000.0, 1.1117, 30.0)],
    ids=["1km-upright", "5km-upright", "1km-tilted-30"],
)
def test_initial_acceleration_from_rest(z: float, rho: float, tilt_deg: float) -> None:
    """From rest no drag acts: the vertical acceleration is -m g / (m + a_t) upright, and
    -m g (cos^2 b / (m + a_t) + sin^2 b / (m + a_n)) tilted by b. rho: USSA76 (MODEL.md
    sec. 10, 5 digits, hence rel 1e-4)."""
    p = chute()
    pf = pc.parachute_array(p)
    b = math.radians(tilt_deg)
    a_t, a_n = 1.07 * rho * VOLUME, 0.5 * rho * VOLUME
    want = -p.mass * G0 * (math.cos(b) ** 2 / (p.mass + a_t) + math.sin(b) ** 2 / (p.mass + a_n))
    ydot = rhs(pf)(0.0, state(z, np.zeros(3), about_n2(b), np.zeros(3)))
    assert ydot[5] == pytest.approx(want, rel=1e-4)
    np.testing.assert_allclose(ydot[10:13], 0.0, atol=1e-15)


def test_reduces_to_the_point_mass_parachute() -> None:
    """C_m = 0, reference point at the mass centre, isotropic added mass a: the force is
    the drag C_D0 S along the relative flow whatever the attitude, and
    (m + a) dv/dt = D - m g n3 - a dln(rho)/dh v_z (v - U) (model.forces, point masses)."""
    p = chute(moment_slope=0.0, normal_added_mass_coefficient=1.07)
    pf = pc.parachute_array(p)
    wind = Wind(mean=MeanWind(speed=3.0, direction_deg=30.0))
    tab = wind_table(wind, 10.0)[0]
    u = 3.0 * np.array([math.cos(math.radians(30.0)), math.sin(math.radians(30.0)), 0.0])
    q = np.array([0.8, 0.3, -0.4, 0.33])
    q /= np.linalg.norm(q)
    v = np.array([0.5, -1.0, -4.0])
    y = state(2000.0, v, q, np.zeros(3))
    st = Atmosphere(np.array([1999.0, 2000.0, 2001.0]))
    rho = float(st.density[1])
    dlnr = float(np.log(st.density[2] / st.density[0]) / 2.0)
    a = 1.07 * rho * VOLUME
    vr = v - u
    drag = -0.5 * rho * 0.75 * AREA * np.linalg.norm(vr) * vr
    want = (drag - p.mass * G0 * np.array([0, 0, 1.0]) - a * dlnr * v[2] * vr) / (p.mass + a)
    # the 1-deg table: the drag's direction errs by up to 4e-5 of C_D0 (see above)
    np.testing.assert_allclose(rhs(pf, wind_tab=tab)(0.0, y)[3:6], want, rtol=1e-4, atol=1e-5)


# ----------------------------------------------------------- 5. torque-free rotation


def test_torque_free_rotation() -> None:
    """No aerodynamics, no added mass: free fall z = z0 - g t^2 / 2, and Euler's
    torque-free axisymmetric solution w3 = const, w1 + i w2 = (w1 + i w2)_0 exp(-i l t),
    l = (J_t - J_ax) w3 / J_t; energy and N-frame angular momentum R J w conserved."""
    p = chute(
        coefficients=ZERO_TABLE,
        axial_added_mass_coefficient=0.0,
        normal_added_mass_coefficient=0.0,
        added_inertia_coefficient=0.0,
    )
    pf = pc.parachute_array(p)
    j = np.array([2.0, 2.0, 3.0])
    w0 = np.array([0.4, -0.3, 1.1])
    q0 = np.array([0.9, 0.2, 0.1, -0.3])
    y0 = state(5000.0, np.zeros(3), q0 / np.linalg.norm(q0), w0)
    t_end = 20.0
    sol = integrate(rhs(pf), y0, t_end, rtol=1e-11, atol=1e-12)
    lam = (j[0] - j[2]) * w0[2] / j[0]
    for t in np.linspace(0.0, t_end, 9):
        y = sol.sol(t)
        w = y[10:13]
        z = (w0[0] + 1j * w0[1]) * np.exp(-1j * lam * t)
        np.testing.assert_allclose(w, [z.real, z.imag, w0[2]], atol=1e-8)
        assert y[2] == pytest.approx(5000.0 - 0.5 * G0 * t * t, abs=1e-7)
        np.testing.assert_allclose(
            dcm(y[6:10]) @ (j * w), dcm(y0[6:10]) @ (j * w0), rtol=1e-9, atol=1e-10
        )
        assert 0.5 * w @ (j * w) == pytest.approx(0.5 * w0 @ (j * w0), rel=1e-10)


# ------------------------------------------------------- 6. Kirchhoff's conservation


@pytest.mark.parametrize("wind_speed", [0.0, 3.0], ids=["still-air", "steady-wind"])
def test_kirchhoff_impulse_and_energy(wind_speed: float) -> None:
    """Aero coefficients zero, added mass on, constant density 1 kg/m^3, no gravity, a
    steady wind U: Kirchhoff's body + fluid system (Lamb sec. 124-126) conserves
        P = m v_r,N + R A v_r,   L = r x P + R (J + J_a) w,
        E = m |v_r|^2 / 2 + v_r.A v_r / 2 + w.(J + J_a) w / 2,  v_r = R^T (v - U)
    with r, v taken in the frame moving with the wind (r - U t, v - U). A disc-like added mass
    (a_t > a_n) makes the Munk moment turn the canopy: all three depend on it."""
    table = get_environment("earth")
    base = AtmosphereTable.from_environment(table, 0.0, 12000.0)
    data = base.data.copy()
    data[:, 2] = 0.0  # ln rho = 0: rho = 1 kg/m^3 everywhere, dln(rho)/dh = 0
    atm = dataclasses.replace(base, data=data, g0=0.0).as_array()
    wtab = wind_table(Wind(mean=MeanWind(speed=wind_speed)), 100.0)[0]
    u = np.array([wind_speed, 0.0, 0.0])
    p = chute(coefficients=ZERO_TABLE)
    pf = pc.parachute_array(p)
    rho, m = 1.0, p.mass
    a = rho * VOLUME * np.array([0.5, 0.5, 1.07])
    jj = np.array([2.0, 2.0, 3.0]) + rho * VOLUME * RADIUS**2 * np.array([0.2, 0.2, 0.0])

    def invariants(t: float, y: Array) -> tuple[Array, Array, float]:
        R = dcm(y[6:10])
        vr = R.T @ (y[3:6] - u)
        w = y[10:13]
        big_p = m * (y[3:6] - u) + R @ (a * vr)
        big_l = np.cross(y[0:3] - u * t, big_p) + R @ (jj * w)
        e = 0.5 * m * vr @ vr + 0.5 * vr @ (a * vr) + 0.5 * w @ (jj * w)
        return big_p, big_l, float(e)

    q0 = np.array([0.95, 0.2, -0.1, 0.2])
    y0 = state(
        3000.0, np.array([1.0, 0.5, -2.0]), q0 / np.linalg.norm(q0), np.array([0.3, -0.2, 0.5])
    )
    sol = integrate(rhs(pf, atm=atm, wind_tab=wtab), y0, 30.0, rtol=1e-11, atol=1e-12)
    p0, l0, e0 = invariants(0.0, y0)
    turned = 0.0
    for t, y in zip(sol.t, sol.y.T, strict=True):
        big_p, big_l, e = invariants(t, y)
        np.testing.assert_allclose(big_p, p0, rtol=1e-8, atol=1e-8 * np.abs(p0).max())
        np.testing.assert_allclose(big_l, l0, rtol=1e-8, atol=1e-8 * np.abs(l0).max())
        assert e == pytest.approx(e0, rel=1e-9)
        turned = max(turned, float(np.abs(y[3:6] - y0[3:6]).max()))
    assert turned > 0.1  # the exchange between body and fluid impulse really happened
