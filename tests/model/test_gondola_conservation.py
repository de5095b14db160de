"""Conservation laws and the analytic torque-free precession of the free rigid gondola.

`flighttrain.model.gondola.accelerations` (the free gondola: g = 0, no tether force, no
drag) is integrated here with scipy's DOP853 at rtol 1e-11; every reference quantity is
computed in this file from the bodies' masses, inertias and velocities, written out
from the conventions of the module docstring only (R(q): G -> N, scalar first; omega in
G axes; wheel i spins at Omega_i about a_i = b_i relative to G; the camera frame is
R_GC = Rz(theta) Ry(-phi) and its mass centre sits at h_C + R_GC d_C from G+).

Bodies and their momenta (all derived here, nothing taken from the model's assembly):

* structure: mass m_s at G+, inertia J_G about G+; angular momentum R J_G omega;
* wheel i: mass m_w at G+, inertia J_wi = J_a a a^T + J_t (1 - a a^T) about G+,
  angular velocity omega + Omega_i a_i, angular momentum R J_wi (omega + Omega_i a_i);
* camera: mass m_C at r_C = r_G + R p, p = h_C + R_GC d_C, with velocity
  v_C = v_G + R (omega x p + dR_GC/dt d_C); angular velocity omega + w_rel, w_rel the
  axial vector of dR_GC/dt R_GC^T (so the gimbal axes are not taken from the code),
  angular momentum R R_GC J_C R_GC^T (omega + w_rel).

With no external force the linear momentum P = sum m v is constant, the system mass
centre moves uniformly, and the angular momentum about it,
H = sum m (r - r_cm) x (v - v_cm) + sum (spin parts), is constant. Internal motor
torques (wheel motor tau_i between G and wheel i, gimbal motors between G and camera)
leave P and H unchanged and change the kinetic energy T by their power,
sum tau_i Omega_i + tau_theta theta-dot + tau_phi phi-dot (the relative rates).
"""

import numpy as np
import pytest
from numpy.typing import NDArray
from scipy.integrate import solve_ivp

from flighttrain.model.gondola_params import GondolaParams, accelerations

RTOL, ATOL = 1e-11, 1e-12
T_END = 20.0
ZERO3 = np.zeros(3)
ZERO2 = np.zeros(2)

Array = NDArray[np.float64]


# ------------------------------------------------------------------ reference mechanics


def dcm(q: Array) -> Array:
    """R(q), G -> N, of a scalar-first unit quaternion (normalised here)."""
    q0, q1, q2, q3 = np.asarray(q) / np.linalg.norm(q)
    return np.array(
        [
            [1 - 2 * (q2**2 + q3**2), 2 * (q1 * q2 - q0 * q3), 2 * (q1 * q3 + q0 * q2)],
            [2 * (q1 * q2 + q0 * q3), 1 - 2 * (q1**2 + q3**2), 2 * (q2 * q3 - q0 * q1)],
            [2 * (q1 * q3 - q0 * q2), 2 * (q2 * q3 + q0 * q1), 1 - 2 * (q1**2 + q2**2)],
        ]
    )


def rz(a: float) -> Array:
    c, s = np.cos(a), np.sin(a)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


def ry(a: float) -> Array:
    c, s = np.cos(a), np.sin(a)
    return np.array([[c, 0.0, s], [0.0, 1.0, 0.0], [-s, 0.0, c]])


def drz(a: float) -> Array:
    c, s = np.cos(a), np.sin(a)
    return np.array([[-s, -c, 0.0], [c, -s, 0.0], [0.0, 0.0, 0.0]])


def dry(a: float) -> Array:
    c, s = np.cos(a), np.sin(a)
    return np.array([[-s, 0.0, c], [0.0, 0.0, 0.0], [-c, 0.0, -s]])


def camera_frame(theta: float, phi: float, td: float, pd: float) -> tuple[Array, Array, Array]:
    """R_GC = Rz(theta) Ry(-phi), its time derivative, and the camera's angular velocity
    relative to G (G axes) from the skew matrix dR_GC/dt R_GC^T."""
    r = rz(theta) @ ry(-phi)
    rdot = drz(theta) @ ry(-phi) * td - rz(theta) @ dry(-phi) * pd
    s = rdot @ r.T
    return r, rdot, np.array([s[2, 1], s[0, 2], s[1, 0]])


def wheel_inertias(p: GondolaParams) -> list[Array]:
    eye = np.eye(3)
    ja, jt = p.wheel_axial_inertia, p.wheel_transverse_inertia
    return [ja * np.outer(a, a) + jt * (eye - np.outer(a, a)) for a in eye]


def mechanics(p: GondolaParams, x: Array) -> dict[str, Array | float]:
    """P, the mass centre and its velocity, H about the mass centre (N), and T."""
    r_g, v_g, q, w = x[0:3], x[3:6], x[6:10], x[10:13]
    om = x[16:19]
    theta, phi, td, pd = x[19], x[20], x[21], x[22]
    R = dcm(q)
    rgc, rgc_dot, w_rel = camera_frame(theta, phi, td, pd)
    pc = np.asarray(p.hinge, float) + rgc @ np.asarray(p.camera_offset, float)
    pc_dot = rgc_dot @ np.asarray(p.camera_offset, float)  # rate of p seen in G
    r_c = r_g + R @ pc
    v_c = v_g + R @ (np.cross(w, pc) + pc_dot)
    m_b = p.mass + 3.0 * p.wheel_mass  # structure and wheels, all at G+
    m_c = p.camera_mass
    m = m_b + m_c
    P = m_b * v_g + m_c * v_c
    r_cm = (m_b * r_g + m_c * r_c) / m
    v_cm = P / m
    jg = np.asarray(p.inertia, float)
    jc = rgc @ np.asarray(p.camera_inertia, float) @ rgc.T
    w_c = w + w_rel
    spin = jg @ w + jc @ w_c
    t_rot = w @ jg @ w + w_c @ jc @ w_c
    h_wheel_axial = np.zeros(3)  # sum J_a s_i a_i, G axes (s_i = absolute axial spin)
    for i, jw in enumerate(wheel_inertias(p)):
        ww = w + om[i] * np.eye(3)[i]
        spin = spin + jw @ ww
        t_rot += ww @ jw @ ww
        h_wheel_axial[i] = p.wheel_axial_inertia * ww[i]
    H = m_b * np.cross(r_g - r_cm, v_g - v_cm) + m_c * np.cross(r_c - r_cm, v_c - v_cm) + R @ spin
    T = 0.5 * (m_b * v_g @ v_g + m_c * v_c @ v_c + t_rot)
    return {"P": P, "r_cm": r_cm, "v_cm": v_cm, "H": H, "T": T, "h_wheel": R @ h_wheel_axial}


def integrate(p, x0, wheel_torque=None, gimbal_torque=None, t_end=T_END, n_out=401):
    """DOP853 of `accelerations` (g = 0, no forces) plus one state: the work of the motors
    W = int (sum tau_i Omega_i + tau_theta theta-dot + tau_phi phi-dot) dt."""
    wt = wheel_torque or (lambda t: ZERO3)
    gt = gimbal_torque or (lambda t: ZERO2)

    def f(t: float, z: Array) -> Array:
        x = z[:23]
        tw, tg = wt(t), gt(t)
        dx = accelerations(p, x, ZERO3, ZERO3, tw, tg, 0.0)
        power = tw @ x[16:19] + tg @ x[21:23]
        return np.append(dx, power)

    t_eval = np.linspace(0.0, t_end, n_out)
    sol = solve_ivp(
        f, (0.0, t_end), np.append(x0, 0.0), method="DOP853", rtol=RTOL, atol=ATOL, t_eval=t_eval
    )
    assert sol.success, sol.message
    return sol.t, sol.y.T


def unit_quaternion(rng: np.random.Generator) -> Array:
    q = rng.normal(size=4)
    return q / np.linalg.norm(q)


def realisable_inertia(rng: np.random.Generator, scale: float) -> Array:
    """A fully populated central inertia obeying the triangle inequalities."""
    b = rng.normal(size=(3, 3))
    s = scale * (b @ b.T + 0.3 * np.eye(3))
    return np.trace(s) * np.eye(3) - s


def asymmetric_gondola(rng: np.random.Generator) -> GondolaParams:
    return GondolaParams(
        mass=10.0,
        inertia=realisable_inertia(rng, 0.5),
        wheel_mass=0.5,
        wheel_axial_inertia=0.02,
        wheel_transverse_inertia=0.011,
        attach=(0.0, 0.0, 0.5),
        hinge=(0.12, -0.05, -0.30),
        camera_mass=0.8,
        camera_inertia=realisable_inertia(rng, 0.01),
        camera_offset=(0.06, 0.02, -0.04),
    )


def drift(series: list[Array | float], scale: float) -> float:
    """max |value(t) - value(0)| / scale."""
    a = np.asarray(series, dtype=float)
    return float(np.max(np.abs(a - a[0])) / scale)


# ------------------------------------------------------------------------------- tests


def test_torque_free_conserves_momentum_and_energy() -> None:
    rng = np.random.default_rng(20240611)
    p = asymmetric_gondola(rng)
    x0 = np.zeros(23)
    x0[0:3] = (10.0, -4.0, 1000.0)
    x0[3:6] = (0.4, -0.2, 0.1)
    x0[6:10] = unit_quaternion(rng)
    x0[10:13] = rng.normal(scale=0.5, size=3)
    x0[13:16] = rng.uniform(-np.pi, np.pi, size=3)
    x0[16:19] = (8.0, -5.0, 12.0)
    x0[19:21] = (0.7, -0.4)
    x0[21:23] = (0.3, -0.5)
    t, z = integrate(p, x0)
    mech = [mechanics(p, zi[:23]) for zi in z]
    h0, p0, e0 = mech[0]["H"], mech[0]["P"], mech[0]["T"]
    h_err = drift([m["H"] for m in mech], np.linalg.norm(h0))
    p_err = drift([m["P"] for m in mech], np.linalg.norm(p0))
    e_err = drift([m["T"] for m in mech], e0)
    # the mass centre moves uniformly: r_cm(t) = r_cm(0) + v_cm(0) t
    r_pred = mech[0]["r_cm"] + np.outer(t, mech[0]["v_cm"])
    r_err = float(np.max(np.abs(np.array([m["r_cm"] for m in mech]) - r_pred)))
    print(f"\n|dH|/|H| {h_err:.2e}  |dP|/|P| {p_err:.2e}  |dT|/T {e_err:.2e}  r_cm {r_err:.2e} m")
    # the motion must be non-trivial for the test to mean anything: the gimbals and the
    # body exchange momentum (the camera's relative rate changes)
    assert np.ptp(z[:, 21]) > 0.05 and np.ptp(z[:, 10:13], axis=0).max() > 0.05
    assert h_err < 1e-9
    assert p_err < 1e-9
    assert e_err < 1e-9
    assert r_err < 1e-8


# bodies made negligible: the back-reaction of a part scaled by EPS is of order EPS,
# while its own motion (rates) is independent of the scale
EPS = 1e-10


def _tiny_camera() -> dict[str, object]:
    return {
        "camera_mass": EPS,
        "camera_inertia": EPS * np.diag([1.0, 1.2, 1.4]),
        "hinge": (0.0, 0.0, 0.0),
        "camera_offset": (0.0, 0.0, 0.0),
    }


@pytest.mark.parametrize("case", ["bare-body", "gyrostat"])
def test_axisymmetric_precession(case: str) -> None:
    """Torque-free axisymmetric body: omega3 constant, omega_1 + i omega_2 turns at the
    body-frame rate Omega_p (Euler's equations, derived in the comments below).

    The model cannot drop the camera and wheels (their zero inertia would make the mass
    matrix singular), so:

    * bare-body: wheels and camera scaled to EPS = 1e-10 (their effect on omega is
      O(EPS), far below the 1e-8 tolerance); J = diag(I, I, I3);
    * gyrostat: real wheels that turn freely: a frictionless symmetric rotor keeps its
      absolute axial spin s_i = omega_i + Omega_i (J_a ds_i/dt = axial torque = 0).
      Wheels 1, 2 start with s = 0 (Omega_i = -omega_i): they add only their transverse
      inertia J_t. Wheel 3 spins at s_3: a constant rotor momentum h_r = J_a s_3 along b3.
      With A = J_G + J_t (2, 2, 2) (each axis collects J_t from the two wheels across it)
      Euler's equation for the body is A domega/dt = -omega x (A omega + h_r b3), whence
      omega3 constant and Omega_p = ((A3 - A1) omega3 + h_r) / A1.
    The camera stays tiny in both (on free gimbals a finite camera is not a rigid part of
    the axisymmetric body: its universal joint passes torque about one axis only).
    """
    i1, i3 = 2.0, 3.2
    w1, w3 = 0.3, 1.1
    if case == "bare-body":
        p = GondolaParams(
            mass=10.0,
            inertia=np.diag([i1, i1, i3]),
            wheel_mass=EPS,
            wheel_axial_inertia=EPS,
            wheel_transverse_inertia=0.5 * EPS,
            **_tiny_camera(),
        )
        a1, a3, h_r, s3 = i1, i3, 0.0, 0.0
    else:
        ja, jt, s3 = 0.02, 0.011, 40.0
        p = GondolaParams(
            mass=10.0,
            inertia=np.diag([i1, i1, i3]),
            wheel_mass=0.5,
            wheel_axial_inertia=ja,
            wheel_transverse_inertia=jt,
            **_tiny_camera(),
        )
        a1, a3, h_r = i1 + 2 * jt, i3 + 2 * jt, ja * s3
    x0 = np.zeros(23)
    x0[6:10] = (1.0, 0.0, 0.0, 0.0)
    x0[10:13] = (w1, 0.0, w3)
    if case == "gyrostat":
        x0[16:19] = (-w1, 0.0, s3 - w3)  # absolute spins (0, 0, s3)
    # Euler: A1 dw1/dt = -w2 ((A3 - A1) w3 + h_r) = -Omega_p A1 w2, A1 dw2/dt = +Omega_p A1 w1
    omega_p = ((a3 - a1) * w3 + h_r) / a1
    t, z = integrate(p, x0)
    w = z[:, 10:13]
    expected = np.column_stack(
        [w1 * np.cos(omega_p * t), w1 * np.sin(omega_p * t), np.full_like(t, w3)]
    )
    err = float(np.max(np.abs(w - expected)))
    spins = z[:, 10:13] + z[:, 16:19]  # s_i = omega . a_i + Omega_i
    s_err = float(np.max(np.abs(spins - spins[0])))
    print(
        f"\n{case}: Omega_p = {omega_p:.6f} rad/s, {omega_p * t[-1] / (2 * np.pi):.2f} turns; "
        f"max |omega - analytic| = {err:.2e} rad/s, max |s_i - s_i(0)| = {s_err:.2e} rad/s"
    )
    assert omega_p * t[-1] > 2 * np.pi  # at least one full precession cycle
    assert err < 1e-8
    if case == "gyrostat":
        assert s_err < 1e-8


def test_wheel_spin_up_keeps_total_momentum() -> None:
    """Constant motor torques, from rest: every wheel's absolute spin grows linearly
    (J_a ds_i/dt = tau_i exactly for a symmetric rotor: the axial gyroscopic term
    h . (omega x a_i) vanishes), the total momentum stays zero so the rest of the system
    counter-rotates, and T grows by the motors' work int sum tau_i Omega_i dt."""
    rng = np.random.default_rng(7)
    p = asymmetric_gondola(rng)
    tau = np.array([0.02, -0.03, 0.015])
    x0 = np.zeros(23)
    x0[6:10] = unit_quaternion(rng)
    x0[19:21] = (0.3, 0.2)
    t, z = integrate(p, x0, wheel_torque=lambda _t: tau)
    mech = [mechanics(p, zi[:23]) for zi in z]
    h_wheel = np.array([m["h_wheel"] for m in mech])
    scale = float(np.linalg.norm(h_wheel[-1]))  # |wheel momentum| at the end [N m s]
    h_err = float(np.max(np.linalg.norm([m["H"] for m in mech], axis=1))) / scale
    p_err = float(np.max(np.linalg.norm([m["P"] for m in mech], axis=1)))
    spins = z[:, 10:13] + z[:, 16:19]
    s_pred = np.outer(t, tau / p.wheel_axial_inertia)
    s_err = float(np.max(np.abs(spins - s_pred)))
    work = z[:, 23]
    energy = np.array([m["T"] for m in mech])
    e_err = float(np.max(np.abs(energy - energy[0] - work)) / work[-1])
    # counter-rotation: the rest of the system carries -h_wheel; in particular the body
    # turns against the wheels' momentum, omega . (sum J_a s_i a_i) < 0 (G axes)
    h_wheel_g = p.wheel_axial_inertia * spins
    opposition = np.einsum("ij,ij->i", z[1:, 10:13], h_wheel_g[1:])
    print(
        f"\n|H|/|h_wheel| {h_err:.2e}  |P| {p_err:.2e} kg m/s  spin err {s_err:.2e} rad/s  "
        f"|T - T0 - W|/W {e_err:.2e}  (W = {work[-1]:.4f} J, |h_wheel| = {scale:.4f} N m s)"
    )
    assert scale > 0.5 and work[-1] > 1.0
    assert np.all(opposition < 0.0)
    assert h_err < 1e-9
    assert p_err < 1e-10  # atol 1e-12 on 11 kg of velocities
    assert s_err < 1e-8
    assert e_err < 1e-9


def test_gimbal_slew_keeps_total_momentum() -> None:
    """Gimbal motors slew a massive, offset camera; no external load: H and P conserved,
    the mass centre moves uniformly, the gondola reacts, and T changes by the gimbal
    work int (tau_theta theta-dot + tau_phi phi-dot) dt."""
    rng = np.random.default_rng(11)
    p = asymmetric_gondola(rng)

    def tg(t: float) -> Array:
        return np.array([0.02 * np.sin(0.8 * t), 0.015 * np.cos(1.1 * t)])

    x0 = np.zeros(23)
    x0[3:6] = (0.0, 0.3, -0.1)
    x0[6:10] = unit_quaternion(rng)
    x0[10:13] = (0.01, -0.02, 0.015)
    x0[16:19] = (3.0, -2.0, 1.0)
    t, z = integrate(p, x0, gimbal_torque=tg)
    mech = [mechanics(p, zi[:23]) for zi in z]
    h0 = mech[0]["H"]
    h_scale = float(np.linalg.norm(h0))
    h_err = drift([m["H"] for m in mech], h_scale)
    p_err = drift([m["P"] for m in mech], float(np.linalg.norm(mech[0]["P"])))
    r_pred = mech[0]["r_cm"] + np.outer(t, mech[0]["v_cm"])
    r_err = float(np.max(np.abs(np.array([m["r_cm"] for m in mech]) - r_pred)))
    energy = np.array([m["T"] for m in mech])
    work = z[:, 23]
    e_err = float(np.max(np.abs(energy - energy[0] - work)) / np.max(np.abs(work)))
    # the gondola reacts: its rates change by much more than the tolerance
    dw = float(np.max(np.abs(z[:, 10:13] - z[0, 10:13])))
    slew = float(np.ptp(z[:, 19]) + np.ptp(z[:, 20]))
    print(
        f"\n|dH|/|H| {h_err:.2e}  |dP|/|P| {p_err:.2e}  r_cm {r_err:.2e} m  "
        f"|dT - W|/max|W| {e_err:.2e}  slew {np.degrees(slew):.1f} deg, "
        f"max |d omega| {dw:.3e} rad/s"
    )
    assert slew > 0.5 and dw > 1e-3
    assert h_err < 1e-9
    assert p_err < 1e-9
    assert r_err < 1e-8
    assert e_err < 1e-8
