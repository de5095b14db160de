"""Whole simulations against analytic mechanics and conservation laws.

Each reference is derived here from textbook mechanics; the package supplies only the
simulated trajectory. Gravity is the model's default, uniform g0 = 9.80665 m/s^2
(MODEL.md sec. 1; checked in tests/environment/test_earth.py).
"""

import math
from collections.abc import Callable

import numpy as np
import pytest
import xarray as xr

import flighttrain
from conftest import (
    G0,
    R_HE,
    balloon,
    hanging_train,
    lumped_node_masses,
    make_scenario,
    parachute,
    point_mass,
    tether,
    zero_crossings,
)
from flighttrain.environment import EarthUSSA76
from flighttrain.model.build import build_model
from flighttrain.model.forces import rhs

ENV = EarthUSSA76()


def _rho(z: float) -> float:
    return float(ENV.state(z).density[0])


def _dlnrho_dz(z: float) -> float:
    rho = ENV.state(np.array([z - 1.0, z + 1.0])).density
    return float(np.log(rho[1] / rho[0]) / 2.0)


def _link_lengths(ds: xr.Dataset) -> np.ndarray:
    """Lengths of the links of a single chain, (time, link), from node positions."""
    return np.linalg.norm(np.diff(ds.node_position.values, axis=1), axis=-1)


def _slow_manifold(speed: Callable[[float, float], float], z: float, levels: int = 2) -> float:
    """Speed on the slow manifold of dv/dt = F(z, v)/m, as in a Chapman-Enskog expansion.

    `speed(z, a)` solves the force balance for the speed when the train accelerates at a
    (along its velocity). Level 0 is the plain balance (a = 0); each level puts in the
    acceleration a = v dv/dz of the level below, so the error of level n is of order
    r^(n+1), r = m a / (net force) the inertia ratio.
    """
    if levels == 0:
        return speed(z, 0.0)
    dz = 10.0
    v = _slow_manifold(speed, z, levels - 1)
    slope = (
        _slow_manifold(speed, z + dz, levels - 1) - _slow_manifold(speed, z - dz, levels - 1)
    ) / (2 * dz)
    return speed(z, v * slope)


# --- a. terminal descent under a parachute ----------------------------------------------

DESCENT_CASES = {
    # start altitude [m], initial vz [m/s], bob mass [kg], segments, t_end [s]
    "3km-from-rest": (3000.0, 0.0, 5.0, 1, 30.0),
    "3km-from-rest-5seg": (3000.0, 0.0, 5.0, 5, 30.0),
    "20km-from-10mps-down": (20000.0, -10.0, 2.0, 2, 40.0),
    "1km-from-20mps-down": (1000.0, -20.0, 10.0, 3, 30.0),
}


@pytest.mark.parametrize("case", list(DESCENT_CASES))
def test_terminal_descent_speed(case: str) -> None:
    z0, vz0, m_bob, segments, t_end = DESCENT_CASES[case]
    length, rho_l, m_chute, radius, cd = 5.0, 0.0015, 1.0, 2.0, 0.75
    train = [
        point_mass("bob", m_bob),
        tether("tether", length, segments, rho_l, 66000.0, damping_ratio=0.02),
        parachute("parachute", m_chute, radius, cd),
    ]
    sc = make_scenario(train, altitude=z0, velocity=(0.0, 0.0, vz0), t_end=t_end, output_rate=10.0)
    ds = flighttrain.simulate(sc)
    assert ds.attrs["status"] == "complete", ds.attrs["message"]
    mass = m_bob + rho_l * length + m_chute  # everything hangs from the canopy
    cds = cd * math.pi * radius**2
    z = float(ds.node_position.values[-1, -1, 2])  # drag acts at the parachute's altitude
    rho = _rho(z)
    v_t = math.sqrt(2 * mass * G0 / (rho * cds))
    speeds = -ds.node_velocity.values[-1, :, 2]
    assert np.ptp(speeds) < 1e-6 * v_t  # the train descends as one body (settled)
    print(f"{case}: v = {speeds[-1]:.6g} m/s, rel err vs v_t {speeds[-1] / v_t - 1:.2e}")
    # the bound; the residual is the lag behind a v_t that grows with rho
    assert speeds[-1] == pytest.approx(v_t, rel=5e-3)
    # the slow manifold: m (g + a) = D, a = v dv/dz (decelerating into denser air)

    def balance(z: float, a: float) -> float:
        return math.sqrt(2 * mass * (G0 + a) / (_rho(z) * cds))

    v_qs = _slow_manifold(balance, z)
    err = speeds[-1] / v_qs - 1
    ratio = (v_qs / v_t) ** 2 - 1  # a / g, the inertia ratio
    # left out: third order in a/g; 10 (a/g)^3 bounds it, 1e-7 = 10 rtol is the
    # integration floor. The plain v_t alone is off by ~ (a/g)/2.
    tol = 10 * abs(ratio) ** 3 + 1e-7
    print(f"{case}: a/g = {ratio:.1e}, rel err vs slow manifold {err:.2e} (tol {tol:.1e})")
    assert abs(err) < tol


# --- b. small-oscillation pendulum ----------------------------------------------------

PENDULUM_CASES = {
    # length [m], segments, linear density [kg/m], tilt [deg]
    "10m-1seg-2deg": (10.0, 1, 1e-6, 2.0),
    "10m-4seg-2deg": (10.0, 4, 1e-4, 2.0),
    "3m-1seg-5deg": (3.0, 1, 1e-6, 5.0),
}


@pytest.mark.parametrize("case", list(PENDULUM_CASES))
def test_pendulum_period(case: str) -> None:
    length, segments, rho_l, tilt = PENDULUM_CASES[case]
    m, ea = 1.0, 1e6
    # axial damping only (it acts on the length rate): kills the stretch bounce, leaves
    # the swing alone; c = 2 * 0.5 * sqrt(k m) on the whole line, C = c l0 per segment
    damping = math.sqrt(ea / length * m) * length / segments
    train = hanging_train(m, length, segments, rho_l, ea, damping=damping)
    period0 = 2 * math.pi * math.sqrt(length / G0)
    sc = make_scenario(train, tilt_deg=tilt, t_end=4.2 * period0, output_rate=50.0)
    ds = flighttrain.simulate(sc)
    assert ds.attrs["status"] == "complete", ds.attrs["message"]
    pos = ds.node_position.values
    x = pos[:, 0, 0] - pos[0, -1, 0]  # bob relative to the anchor (laid out above it)
    crossings = zero_crossings(ds.time.values, x)
    assert len(crossings) >= 7
    period = 2 * np.mean(np.diff(crossings))
    theta0 = math.radians(tilt)
    # finite-amplitude series T0 (1 + theta0^2/16) (at most 5e-4 here)
    expected = period0 * (1 + theta0**2 / 16)
    print(f"{case}: period {period:.6f} s, rel err {period / expected - 1:.2e}")
    # the 1 %; tether mass shifts it by ~ -m_tether/(12 m) < 1e-4, stretch by 5e-6
    assert period == pytest.approx(expected, rel=1e-2)


# --- c. vertical bounce on an elastic tether -------------------------------------------

BOUNCE_CASES = {
    # mass [kg], EA [N], length [m]
    "1kg-EA100-1m": (1.0, 100.0, 1.0),
    "2.5kg-EA1000-1m": (2.5, 1000.0, 1.0),
    "0.5kg-EA2000-4m": (0.5, 2000.0, 4.0),
}


@pytest.mark.parametrize("case", list(BOUNCE_CASES))
def test_vertical_bounce_frequency(case: str) -> None:
    m, ea, length = BOUNCE_CASES[case]
    k = ea / length
    omega = math.sqrt(k / m)
    zeta = 0.02
    # light damping so that, starting at zero tension, the line never reaches it again
    damping = 2 * zeta * math.sqrt(k * m) * length  # C = c l0
    train = hanging_train(m, length, 1, 1e-6, ea, damping=damping)
    n_periods = 15
    t_end = n_periods * 2 * math.pi / omega
    sc = make_scenario(train, t_end=t_end, output_rate=100 * omega / (2 * math.pi))
    ds = flighttrain.simulate(sc)
    assert ds.attrs["status"] == "complete", ds.attrs["message"]
    t = ds.time.values
    tension = ds.link_tension.values[:, 0]
    assert tension[t > 0.05 * t_end].min() > 0.0  # stays taut: the linear oscillator holds
    z = ds.node_position.values[:, 0, 2]
    z_eq = ds.node_position.values[0, -1, 2] - length - m * G0 / k  # static stretch mg/k
    crossings = zero_crossings(t, z - z_eq)
    assert len(crossings) >= 2 * n_periods - 2
    omega_measured = math.pi / np.mean(np.diff(crossings))
    expected = omega * math.sqrt(1 - zeta**2)  # damped natural frequency, exact for zeta
    print(f"{case}: omega {omega_measured:.6f} rad/s, rel err {omega_measured / expected - 1:.2e}")
    # the 1 %; m_tether/(2m) = 5e-7 and zeta are accounted for
    assert omega_measured == pytest.approx(expected, rel=1e-2)


# --- d. static tension equals the weight below -----------------------------------------

STATIC_CASES = {
    # bob mass [kg], tether length [m], segments, linear density [kg/m], EA [N]
    "1kg-5seg": (1.0, 10.0, 5, 0.1, 1e4),
    "0.2kg-8seg-heavy-line": (0.2, 10.0, 8, 0.05, 5e3),
    "5kg-3seg": (5.0, 20.0, 3, 0.0015, 66000.0),
}


@pytest.mark.parametrize("case", list(STATIC_CASES))
def test_static_tension_is_weight_below(case: str) -> None:
    m, length, segments, rho_l, ea = STATIC_CASES[case]
    train = hanging_train(m, length, segments, rho_l, ea, damping_ratio=0.5)
    ds = flighttrain.simulate(make_scenario(train, t_end=30.0, output_rate=5.0))
    assert ds.attrs["status"] == "complete", ds.attrs["message"]
    masses = lumped_node_masses(m, length, segments, rho_l)
    # segment j (from the bottom) holds the nodes 0..j below it
    expected = G0 * np.cumsum(masses[:-1])
    # = a continuous rope's tension (m + rho_l s) g at the segment midpoint s
    m_seg = rho_l * length / segments
    np.testing.assert_allclose(expected, G0 * (m + (np.arange(segments) + 0.5) * m_seg), rtol=1e-12)
    final = ds.link_tension.values[-1]
    print(f"{case}: max rel err {np.abs(final / expected - 1).max():.2e}")
    # the 0.1 %; the slowest case (5 kg on a light line: zeta_eff ~ 0.013 at
    # 26 rad/s) keeps exp(-0.33 * 30) ~ 5e-5 of its start-up bounce, the others << 1e-9
    np.testing.assert_allclose(final, expected, rtol=1e-3)


# --- e. energy conservation -----------------------------------------------------------

ENERGY_CASES = {
    # initial velocity [m/s], tilt [deg]; both swing in 3-D and bounce on the line
    "swing-30deg-with-side-push": ((0.5, 0.3, 0.0), 30.0),
    "swing-60deg-goes-slack": ((0.0, 1.5, 2.0), 60.0),
}


def _energy(ds: xr.Dataset, masses: np.ndarray, ea: float, l0: float) -> np.ndarray:
    pos = ds.node_position.values
    vel = ds.node_velocity.values
    kinetic = 0.5 * (masses * (vel**2).sum(-1)).sum(-1)
    gravity = (masses * G0 * pos[..., 2]).sum(-1)
    stretch = np.clip(_link_lengths(ds) - l0, 0.0, None)
    elastic = (ea / (2 * l0) * stretch**2).sum(-1)  # EA/(2 l0) (l - l0)^2 when taut
    return kinetic + gravity + elastic


@pytest.mark.parametrize("case", list(ENERGY_CASES))
def test_mechanical_energy_conserved(case: str) -> None:
    velocity, tilt = ENERGY_CASES[case]
    m, length, rho_l, ea = 1.0, 2.0, 0.01, 200.0
    train = hanging_train(m, length, 1, rho_l, ea, damping_ratio=0.0)
    masses = lumped_node_masses(m, length, 1, rho_l)
    drifts = {}
    for rtol in (1e-8, 1e-10):
        sc = make_scenario(
            train,
            velocity=velocity,
            tilt_deg=tilt,
            t_end=10.0,
            output_rate=100.0,
            rtol=rtol,
            atol=0.1 * rtol,
        )
        ds = flighttrain.simulate(sc)
        assert ds.attrs["status"] == "complete", ds.attrs["message"]
        energy = _energy(ds, masses, ea, length)
        drift = np.abs(energy - energy[0]).max() / (m * G0 * length)
        print(f"{case} rtol={rtol:g}: drift {drift:.2e}, bound {rtol * ds.attrs['steps']:.2e}")
        # local errors are <= rtol |y| per step and add at worst linearly over the steps
        assert drift < rtol * ds.attrs["steps"], f"rtol={rtol:g}: drift {drift:.2e}"
        drifts[rtol] = drift
    # a non-conservative model error would not shrink with rtol; integrator error does
    # (BDF2: ~ rtol^0.8..1, i.e. a factor 40..100 here)
    assert drifts[1e-10] < drifts[1e-8] / 20.0, drifts


# --- f. a slack tether carries no compression -----------------------------------------


@pytest.mark.parametrize("zeta", [0.0, 0.5])
@pytest.mark.parametrize("segments", [1, 3])
def test_slack_tether_carries_no_compression(segments: int, zeta: float) -> None:
    m, length, rho_l, ea = 1.0, 2.0, 0.01, 1e4
    train = hanging_train(m, length, segments, rho_l, ea, damping_ratio=zeta)
    # thrown up at 3 m/s: the line goes slack, the mass falls back and snaps it taut
    sc = make_scenario(train, velocity=(0.0, 0.0, 3.0), tilt_deg=1.0, t_end=3.0, output_rate=200.0)
    ds = flighttrain.simulate(sc)
    assert ds.attrs["status"] == "complete", ds.attrs["message"]
    tension = ds.link_tension.values
    slack = _link_lengths(ds) < length / segments
    assert slack.mean() > 0.3 and tension.max() > 5 * m * G0  # both regimes were visited
    # the published tensions follow the paper's law, evaluated here from node states:
    # T = max(0, EA eps + C eps_dot) while l > l0, else 0 (a slack line holds nothing,
    # even while extending fast with damping on), with C = 2 zeta sqrt(k m) l0
    l0 = length / segments
    pos, vel = ds.node_position.values, ds.node_velocity.values
    d = np.diff(pos, axis=1)
    lengths = np.linalg.norm(d, axis=-1)
    rate = np.einsum("tlk,tlk->tl", d / lengths[..., None], np.diff(vel, axis=1))
    c = 2 * zeta * math.sqrt(ea / l0 * rho_l * l0) * l0
    law = np.where(lengths > l0, np.maximum(0.0, ea * (lengths - l0) / l0 + c * rate / l0), 0.0)
    # 1e-9 N: round-off of the strain of a 1e4-N/m line (tension up to ~100 N)
    np.testing.assert_allclose(tension, law, rtol=1e-9, atol=1e-9)
    assert (law[~slack] > 0.0).any()  # the taut regime was visited too
    # and the force the model integrates agrees: with its line slack the bob is in free fall
    model = build_model(sc)
    y = np.concatenate([ds.node_position.values, ds.node_velocity.values], axis=-1)
    y = y.reshape(len(ds.time), -1)  # no balloon: [x, y, z, vx, vy, vz] per node
    ydot = np.zeros(model.layout.size)
    t, core, accel = ds.time.values, model.core(), []
    for k in np.flatnonzero(slack[:, 0]):
        rhs(float(t[k]), y[k], ydot, core)
        accel.append(ydot[3:6].copy())
    # a = (0, 0, -g0) exactly: the only force left is the bob's weight (round-off only)
    np.testing.assert_allclose(np.array(accel), [[0.0, 0.0, -G0]] * len(accel), rtol=0, atol=1e-12)


# --- g. drag-limited ascent of a free balloon -----------------------------------------

ASCENT_CASES = {
    # radius [m], envelope [kg], payload [kg] (0: balloon alone), start altitude [m]
    "2m-balloon-alone-1km": (2.0, 1.0, 0.0, 1000.0),
    "3m-balloon-3kg-payload-1km": (3.0, 5.0, 3.0, 1000.0),
    "4m-balloon-10kg-payload-8km": (4.0, 4.0, 10.0, 8000.0),
}
CD_BALLOON, CA_BALLOON = 0.4, 0.5


def _ascent_speed(
    z: float, radius: float, m_solid: float, *, added_rate: bool = False, accel: float = 0.0
) -> float:
    """Steady rise speed of a helium sphere plus m_solid [kg] of envelope, line and payload.

    Plain: (B - W) = D, B = rho V g, W = (m_solid + m_gas) g, D = 0.5 rho v^2 C_D S.
    With `added_rate`, also the force -d(m_a)/dt v = -C_a V (d rho/dz) v^2 (upward while
    rising) and the inertia (m + m_a) a of a speed that follows the density.
    """
    st = ENV.state(z)
    rho, p, temp = float(st.density[0]), float(st.pressure[0]), float(st.temperature[0])
    vol = 4.0 / 3.0 * math.pi * radius**3
    m_phys = m_solid + vol * p / (R_HE * temp)  # helium at ambient p and T
    lift = rho * vol * G0 - m_phys * G0
    drag = 0.5 * rho * CD_BALLOON * math.pi * radius**2
    if not added_rate:
        return math.sqrt(lift / drag)
    rate = CA_BALLOON * vol * rho * _dlnrho_dz(z)
    return math.sqrt((lift - (m_phys + CA_BALLOON * rho * vol) * accel) / (drag + rate))


@pytest.mark.parametrize("case", list(ASCENT_CASES))
def test_balloon_ascent_speed(case: str) -> None:
    radius, m_env, m_pay, z0 = ASCENT_CASES[case]
    length, rho_l = 5.0, 0.0015
    bal = balloon("balloon", m_env, radius, CD_BALLOON, 0.0, CA_BALLOON)
    if m_pay > 0.0:
        # line damping 0.3 of critical for the payload's bounce, so that it is gone
        damping = 2 * 0.3 * math.sqrt(66000.0 / length * m_pay) * length  # C = c l0, in series
        line = tether("tether", length, 2, rho_l, 66000.0, damping=damping)
        train = [point_mass("payload", m_pay), line, bal]
        m_solid = m_env + m_pay + rho_l * length
    else:
        train, m_solid = [bal], m_env
    ds = flighttrain.simulate(make_scenario(train, altitude=z0, t_end=60.0, output_rate=10.0))
    assert ds.attrs["status"] == "complete", ds.attrs["message"]
    z = float(ds.node_position.values[-1, -1, 2])
    v = float(ds.node_velocity.values[-1, -1, 2])
    assert np.ptp(ds.node_velocity.values[-1, :, 2]) < 1e-6 * v  # rising as one body
    err = v / _ascent_speed(z, radius, m_solid) - 1.0
    print(f"{case}: v = {v:.6g} m/s at z = {z:.1f} m, plain balance rel err {err:.2e}")
    # the bound 1 %; the added-mass-rate force (~ 1.7e-4 R[m] of the drag) and
    # the lag behind a speed that follows the density make up the rest (< 1e-3 here)
    assert abs(err) < 1e-2

    def balance(z: float, a: float) -> float:
        return _ascent_speed(z, radius, m_solid, added_rate=True, accel=a)

    v_qs = _slow_manifold(balance, z)
    err = v / v_qs - 1.0
    ratio = 1.0 - (v_qs / balance(z, 0.0)) ** 2  # (m + m_a) a / (B - W), the inertia ratio
    # with the added-mass rate and the inertia of a speed that follows the density, what
    # is left is of third order in the ratio: 10 r^3 bounds it, 1e-7 = 10 rtol is the
    # integration floor. A sign error in the added-mass rate would give ~ 2e-4 R[m].
    tol = 10 * abs(ratio) ** 3 + 1e-7
    print(f"{case}: r = {ratio:.1e}, rel err vs slow manifold {err:.2e} (tol {tol:.1e})")
    assert abs(err) < tol
