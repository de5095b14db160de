"""Gondola equations of motion against an independent Kane's-method derivation.

`kane_gondola` derives the gondola (structure, three reaction wheels, camera on a two-axis
gimbal; MODEL.md sec. 3, paper Eq. 1-3) with `sympy.physics.mechanics.KanesMethod` from the
written specification alone. The comparison tests check `flighttrain.model.gondola.accelerations`
against it at random states; the self-checks validate the derivation by hand-derived results
(Newton-Euler for a single body, gyrostat equations, statics) and by conservation laws along
an integration, so that they do not depend on the implementation under test.
"""

import numpy as np
import pytest

pytest.importorskip("sympy", reason="the Kane's-method reference derivation needs sympy")

import sympy as sp
from kane_gondola import (
    Params,
    build,
    kane_mass_forcing,
    kane_momentum,
    kane_udot,
    kane_xdot,
    quat_mul,
)

G_MARS = 3.711
N_RANDOM = 24
# slices of xdot holding the derivatives of the 11 generalised speeds, with names
SPEED_GROUPS = {
    "dv_G/dt": (slice(3, 6), slice(0, 3)),
    "domega/dt": (slice(10, 13), slice(3, 6)),
    "dOmega/dt": (slice(16, 19), slice(6, 9)),
    "thetaddot, phiddot": (slice(21, 23), slice(9, 11)),
}


# ----------------------------------------------------------------------------- helpers


def dcm(q):
    """R(q) of the specification (v_N = R v_G), written out independently of the model."""
    q0, q1, q2, q3 = q
    return np.array(
        [
            [1 - 2 * (q2**2 + q3**2), 2 * (q1 * q2 - q0 * q3), 2 * (q1 * q3 + q0 * q2)],
            [2 * (q1 * q2 + q0 * q3), 1 - 2 * (q1**2 + q3**2), 2 * (q2 * q3 - q0 * q1)],
            [2 * (q1 * q3 - q0 * q2), 2 * (q2 * q3 + q0 * q1), 1 - 2 * (q1**2 + q2**2)],
        ]
    )


def random_inertia(rng, scale):
    """A physically realisable, fully populated central inertia: J = tr(S) 1 - S, S SPD."""
    B = rng.normal(size=(3, 3))
    S = scale * (B @ B.T + 0.2 * np.eye(3))
    return np.trace(S) * np.eye(3) - S


def random_params(rng):
    """Keyword arguments for GondolaParams (and for kane_gondola.Params)."""
    J_a = rng.uniform(0.02, 0.2)
    return {
        "mass": rng.uniform(50.0, 200.0),
        "inertia": random_inertia(rng, 10.0),
        "wheel_mass": rng.uniform(0.5, 3.0),
        "wheel_axial_inertia": J_a,
        "wheel_transverse_inertia": J_a * rng.uniform(0.3, 0.9),
        "attach": rng.normal(scale=0.8, size=3),
        "hinge": rng.normal(scale=0.5, size=3),
        "camera_mass": rng.uniform(2.0, 15.0),
        "camera_inertia": random_inertia(rng, 0.2),
        "camera_offset": rng.normal(scale=0.3, size=3),
    }


def random_state(rng):
    x = np.empty(23)
    x[0:3] = rng.normal(scale=100.0, size=3)
    x[3:6] = rng.normal(scale=5.0, size=3)
    q = rng.normal(size=4)
    x[6:10] = q / np.linalg.norm(q)
    x[10:13] = rng.normal(size=3)
    x[13:16] = rng.uniform(-np.pi, np.pi, size=3)
    x[16:19] = rng.normal(scale=3.0, size=3)
    x[19] = rng.uniform(-np.pi, np.pi)
    x[20] = rng.uniform(-1.3, 1.3)
    x[21:23] = rng.normal(size=2)
    return x


def random_loads(rng):
    return {
        "f_attach": rng.normal(scale=400.0, size=3),
        "f_centre": rng.normal(scale=50.0, size=3),
        "wheel_torque": rng.normal(scale=0.5, size=3),
        "gimbal_torque": rng.normal(scale=0.5, size=2),
    }


def no_loads():
    return {
        "f_attach": np.zeros(3),
        "f_centre": np.zeros(3),
        "wheel_torque": np.zeros(3),
        "gimbal_torque": np.zeros(2),
    }


def cases(seed, n):
    rng = np.random.default_rng(seed)
    return [(random_params(rng), random_state(rng), random_loads(rng)) for _ in range(n)]


def rz(a):
    c, s = np.cos(a), np.sin(a)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


def ry(a):
    c, s = np.cos(a), np.sin(a)
    return np.array([[c, 0.0, s], [0.0, 1.0, 0.0], [-s, 0.0, c]])


def call_kane(pk, x, loads, g):
    return kane_udot(
        Params(**pk),
        x,
        loads["f_attach"],
        loads["f_centre"],
        loads["wheel_torque"],
        loads["gimbal_torque"],
        g,
    )


@pytest.fixture(scope="module")
def gondola():
    """The module under test; a missing module fails the comparison tests, not the self-checks."""
    from flighttrain.model import gondola_params as mod
    from flighttrain.model.layout import RS_SIZE

    assert RS_SIZE == 23
    return mod


def call_impl(mod, pk, x, loads, g):
    p = mod.GondolaParams(**pk)
    xd = mod.accelerations(
        p,
        np.array(x),
        np.array(loads["f_attach"]),
        np.array(loads["f_centre"]),
        np.array(loads["wheel_torque"]),
        np.array(loads["gimbal_torque"]),
        g,
    )
    xd = np.asarray(xd, dtype=float)
    assert xd.shape == (23,)
    return xd


def assert_speeds_match(xd, ud, label):
    """Each group of speed derivatives within rtol 1e-9, atol 1e-9 x the group's magnitude."""
    for name, (sx, su) in SPEED_GROUPS.items():
        ref = ud[su]
        scale = max(float(np.max(np.abs(ref))), 1e-300)
        rel = float(np.max(np.abs(xd[sx] - ref)) / scale)
        np.testing.assert_allclose(
            xd[sx],
            ref,
            rtol=1e-9,
            atol=1e-9 * scale,
            err_msg=f"{label}: {name} (max |diff|/max |ref| = {rel:.3e})",
        )


# ----------------------------------------------------------------------------- comparison


@pytest.mark.parametrize("k", range(N_RANDOM))
def test_speed_derivatives_match_kane(gondola, k):
    pk, x, loads = cases(20240611, N_RANDOM)[k]
    ud = call_kane(pk, x, loads, G_MARS)
    xd = call_impl(gondola, pk, x, loads, G_MARS)
    assert np.all(np.isfinite(xd))
    assert_speeds_match(xd, ud, f"case {k}")


@pytest.mark.parametrize("k", range(N_RANDOM))
def test_kinematic_rates(gondola, k):
    """qdot = q (x) (0, omega) / 2 and the other coordinate rates are the speeds."""
    pk, x, loads = cases(20240611, N_RANDOM)[k]
    xd = call_impl(gondola, pk, x, loads, G_MARS)
    q, w = x[6:10], x[10:13]
    q0, q1, q2, q3 = q
    qdot = 0.5 * np.array(
        [
            -q1 * w[0] - q2 * w[1] - q3 * w[2],
            q0 * w[0] + q2 * w[2] - q3 * w[1],
            q0 * w[1] + q3 * w[0] - q1 * w[2],
            q0 * w[2] + q1 * w[1] - q2 * w[0],
        ]
    )
    np.testing.assert_allclose(xd[6:10], qdot, rtol=1e-12, atol=1e-14)
    np.testing.assert_allclose(xd[0:3], x[3:6], rtol=1e-14, atol=0)
    np.testing.assert_allclose(xd[13:16], x[16:19], rtol=1e-14, atol=0)
    np.testing.assert_allclose(xd[19:21], x[21:23], rtol=1e-14, atol=0)


def test_loads_superpose(gondola):
    """One load at a time, each against Kane's (isolates a wrong sign or lever arm)."""
    rng = np.random.default_rng(7)
    pk, x = random_params(rng), random_state(rng)
    full = random_loads(rng)
    for name, value in full.items():
        for i in range(len(value)):
            loads = no_loads()
            loads[name][i] = value[i]
            ud = call_kane(pk, x, loads, 0.0)
            xd = call_impl(gondola, pk, x, loads, 0.0)
            assert_speeds_match(xd, ud, f"{name}[{i}] alone")


STATIC_CASES = [
    # (yaw of G about n3, upside down?, theta, wheel spins)
    (0.0, False, 0.0, (0.0, 0.0, 0.0)),
    (0.7, False, 1.9, (0.0, 0.0, 0.0)),
    (-2.2, False, -0.4, (0.0, 0.0, 0.0)),
    (1.1, True, 2.5, (0.0, 0.0, 0.0)),
    (0.3, False, 0.8, (12.0, -7.0, 30.0)),  # spinning wheels in a non-rotating G: no load
]


@pytest.mark.parametrize(("yaw", "flip", "theta", "spins"), STATIC_CASES)
def test_statics(gondola, yaw, flip, theta, spins):
    """Hanging at rest with b3 vertical and every offset on b3, f_attach = total weight.

    By hand: the net force is zero; every force acts on the vertical line through G+ (the
    attachment h1 b3, the camera's weight at h_C b3 + d_C b3 when phi = 0, any theta) so no
    torque acts about G+, the hinge, or a wheel axis; with omega = 0 the spinning wheels
    add no gyroscopic load. All accelerations are zero.
    """
    pk = {
        "mass": 120.0,
        "inertia": random_inertia(np.random.default_rng(3), 10.0),
        "wheel_mass": 1.5,
        "wheel_axial_inertia": 0.05,
        "wheel_transverse_inertia": 0.03,
        "attach": np.array([0.0, 0.0, 1.2]),
        "hinge": np.array([0.0, 0.0, -0.6]),
        "camera_mass": 8.0,
        "camera_inertia": random_inertia(np.random.default_rng(4), 0.2),
        "camera_offset": np.array([0.0, 0.0, -0.25]),
    }
    m_tot = pk["mass"] + 3 * pk["wheel_mass"] + pk["camera_mass"]
    x = np.zeros(23)
    x[0:3] = [10.0, -20.0, 5000.0]
    qz = np.array([np.cos(yaw / 2), 0.0, 0.0, np.sin(yaw / 2)])
    qx = np.array([0.0, 1.0, 0.0, 0.0]) if flip else np.array([1.0, 0.0, 0.0, 0.0])
    x[6:10] = quat_mul(qz, qx)
    x[13:16] = [0.3, -1.0, 2.0]
    x[16:19] = spins
    x[19] = theta
    loads = no_loads()
    loads["f_attach"] = np.array([0.0, 0.0, m_tot * G_MARS])
    ud = call_kane(pk, x, loads, G_MARS)
    np.testing.assert_allclose(ud, 0.0, atol=1e-12)  # the reference agrees with the hand result
    xd = call_impl(gondola, pk, x, loads, G_MARS)
    for _, (sx, _) in SPEED_GROUPS.items():
        np.testing.assert_allclose(xd[sx], 0.0, atol=1e-10)


# ----------------------------------------------------------------------------- self-checks


def test_derivation_time():
    m = build()
    assert m.derive_seconds + m.lambdify_seconds < 60.0


def test_reference_kinematics():
    """The model's frames are those of the specification."""
    m = build()
    f = m.frames
    N, G, C = f["N"], f["G"], f["C"]
    th, ph, thd, phd = f["theta"], f["phi"], f["thetad"], f["phid"]
    # attitude: N.dcm(G) is R(q) as written in the spec; sympy's own scalar-first quaternion
    # orientation gives the same matrix on the unit sphere
    assert sp.expand(N.dcm(G) - f["R"]) == sp.zeros(3, 3)
    q0, q1, q2, q3 = f["q"]
    Gq = sp.physics.mechanics.ReferenceFrame("Gq")
    Gq.orient_quaternion(N, (q0, q1, q2, q3))
    diff = (N.dcm(Gq) - f["R"]).subs(q0**2, 1 - q1**2 - q2**2 - q3**2).applyfunc(sp.expand)
    assert diff == sp.zeros(3, 3)
    # R_GC = Rz(theta) Ry(-phi)
    c, s = sp.cos, sp.sin
    Rz = sp.Matrix([[c(th), -s(th), 0], [s(th), c(th), 0], [0, 0, 1]])
    Ry = sp.Matrix([[c(-ph), 0, s(-ph)], [0, 1, 0], [-s(-ph), 0, c(-ph)]])
    assert sp.simplify(G.dcm(C) - Rz * Ry) == sp.zeros(3, 3)
    # omega_C/G = (phid sin theta, -phid cos theta, thetad) in G
    wCG = C.ang_vel_in(G).to_matrix(G)
    assert sp.simplify(wCG - sp.Matrix([phd * s(th), -phd * c(th), thd])) == sp.zeros(3, 1)
    # camera mass centre at G+ + h_C + R_GC d_C
    r = f["C*"].pos_from(f["G+"]).to_matrix(G)
    assert sp.simplify(r - f["hC"] - Rz * Ry * f["dC"]) == sp.zeros(3, 1)


def test_reference_newton_euler_single_body():
    """No wheels, no camera: the (v, omega) block is m v' = F - m g n3 and Euler's equations
    J w' + w x J w = h1 x R^T f_attach (G components)."""
    rng = np.random.default_rng(11)
    for _ in range(5):
        pk = random_params(rng)
        pk.update(
            wheel_mass=0.0,
            wheel_axial_inertia=0.0,
            wheel_transverse_inertia=0.0,
            camera_mass=0.0,
            camera_inertia=np.zeros((3, 3)),
        )
        x = random_state(rng)
        loads = random_loads(rng)
        loads["wheel_torque"][:] = 0.0
        loads["gimbal_torque"][:] = 0.0
        M, f = kane_mass_forcing(Params(**pk), x, *loads.values(), G_MARS)
        m, J, h1 = pk["mass"], pk["inertia"], pk["attach"]
        R = dcm(x[6:10])
        w = x[10:13]
        np.testing.assert_allclose(M[:6, 6:], 0.0, atol=1e-14)
        np.testing.assert_allclose(M[6:, :], 0.0, atol=1e-14)
        np.testing.assert_allclose(M[:3, :3], m * np.eye(3), rtol=1e-14, atol=1e-12)
        np.testing.assert_allclose(M[:3, 3:6], 0.0, atol=1e-12)
        np.testing.assert_allclose(M[3:6, 3:6], J, rtol=1e-14, atol=1e-12)
        F = loads["f_attach"] + loads["f_centre"] - m * G_MARS * np.array([0.0, 0.0, 1.0])
        tau = np.cross(h1, R.T @ loads["f_attach"])
        np.testing.assert_allclose(f[:3], F, rtol=1e-13, atol=1e-10)
        np.testing.assert_allclose(f[3:6], tau - np.cross(w, J @ w), rtol=1e-12, atol=1e-10)


def test_reference_gyrostat():
    """Massless camera: gondola + wheels is a gyrostat. By hand (G components):
    (J_G + (J_a + 2 J_t) 1) w' + J_a W' + w x ((J_G + (J_a + 2 J_t) 1) w + J_a W) = h1 x R^T f_a
    J_a (w_i' + W_i') = tau_i (no transverse coupling on the axis of a symmetric wheel)."""
    rng = np.random.default_rng(12)
    for _ in range(5):
        pk = random_params(rng)
        pk.update(camera_mass=0.0, camera_inertia=np.zeros((3, 3)))
        x = random_state(rng)
        loads = random_loads(rng)
        loads["gimbal_torque"][:] = 0.0
        M, f = kane_mass_forcing(Params(**pk), x, *loads.values(), G_MARS)
        ud = np.linalg.solve(M[:9, :9], f[:9])
        m = pk["mass"] + 3 * pk["wheel_mass"]
        Ja, Jt = pk["wheel_axial_inertia"], pk["wheel_transverse_inertia"]
        Jtot = pk["inertia"] + (Ja + 2 * Jt) * np.eye(3)
        w, W = x[10:13], x[16:19]
        R = dcm(x[6:10])
        A = np.zeros((9, 9))
        b = np.zeros(9)
        A[:3, :3] = m * np.eye(3)
        b[:3] = loads["f_attach"] + loads["f_centre"] - m * G_MARS * np.array([0.0, 0.0, 1.0])
        A[3:6, 3:6] = Jtot
        A[3:6, 6:9] = Ja * np.eye(3)
        b[3:6] = np.cross(pk["attach"], R.T @ loads["f_attach"]) - np.cross(w, Jtot @ w + Ja * W)
        A[6:9, 3:6] = Ja * np.eye(3)
        A[6:9, 6:9] = Ja * np.eye(3)
        b[6:9] = loads["wheel_torque"]
        np.testing.assert_allclose(ud, np.linalg.solve(A, b), rtol=1e-10, atol=1e-10)
        np.testing.assert_allclose(M[9:, :], 0.0, atol=1e-14)


def test_reference_statics():
    for yaw, flip, theta, spins in STATIC_CASES:
        pk = random_params(np.random.default_rng(5))
        pk.update(
            attach=np.array([0.0, 0.0, 0.9]),
            hinge=np.array([0.0, 0.0, -0.4]),
            camera_offset=np.array([0.0, 0.0, 0.3]),
        )
        m_tot = pk["mass"] + 3 * pk["wheel_mass"] + pk["camera_mass"]
        x = np.zeros(23)
        qz = np.array([np.cos(yaw / 2), 0.0, 0.0, np.sin(yaw / 2)])
        qx = np.array([0.0, 1.0, 0.0, 0.0]) if flip else np.array([1.0, 0.0, 0.0, 0.0])
        x[6:10] = quat_mul(qz, qx)
        x[16:19] = spins
        x[19] = theta
        loads = no_loads()
        loads["f_attach"] = np.array([0.0, 0.0, m_tot * G_MARS])
        np.testing.assert_allclose(call_kane(pk, x, loads, G_MARS), 0.0, atol=1e-12)


def _integrate(pk, x0, loads, g, t_end, with_work=False):
    from scipy.integrate import solve_ivp

    p = Params(**pk)

    def rhs(_t, y):
        x = y[:23]
        dx = kane_xdot(p, x, *loads.values(), g)
        if not with_work:
            return dx
        R = dcm(x[6:10])
        v_h1 = x[3:6] + R @ np.cross(x[10:13], pk["attach"])
        power = (
            loads["f_attach"] @ v_h1
            + loads["f_centre"] @ x[3:6]
            + loads["wheel_torque"] @ x[16:19]
            + loads["gimbal_torque"] @ x[21:23]
        )
        return np.append(dx, power)

    y0 = np.append(x0, 0.0) if with_work else x0
    sol = solve_ivp(rhs, (0.0, t_end), y0, method="DOP853", rtol=1e-11, atol=1e-12)
    assert sol.success
    return sol.y[:, -1]


def test_reference_conserves_momentum_with_internal_torques():
    """No external load (g = 0): p and H about the system mass centre stay constant while the
    wheel and gimbal motors (internal torques) exchange momentum between the bodies."""
    rng = np.random.default_rng(13)
    pk, x0 = random_params(rng), random_state(rng)
    loads = no_loads()
    loads["wheel_torque"] = rng.normal(scale=0.5, size=3)
    loads["gimbal_torque"] = rng.normal(scale=0.5, size=2)
    p0, H0, _, _ = kane_momentum(Params(**pk), x0)
    x1 = _integrate(pk, x0, loads, 0.0, 2.0)
    p1, H1, _, _ = kane_momentum(Params(**pk), x1)
    assert abs(np.linalg.norm(x1[6:10]) - 1.0) < 1e-9
    # the motors did change the motion: the bodies' speeds moved
    assert np.max(np.abs(x1[16:23] - x0[16:23])) > 0.1
    np.testing.assert_allclose(p1, p0, rtol=1e-10, atol=1e-10 * np.linalg.norm(p0))
    np.testing.assert_allclose(H1, H0, rtol=1e-9, atol=1e-9 * np.linalg.norm(H0))


def test_reference_work_energy_and_impulse():
    """Constant random loads and gravity: T + V - (work of f_attach, f_centre and the motors)
    is constant, and p(t) - p(0) = (f_attach + f_centre - m g n3) t."""
    rng = np.random.default_rng(14)
    pk, x0, loads = random_params(rng), random_state(rng), random_loads(rng)
    loads["f_attach"] *= 0.05  # keep the tumbling moderate over the interval
    t_end = 1.5
    p = Params(**pk)
    p0, _, T0, V0 = kane_momentum(p, x0, G_MARS)
    y1 = _integrate(pk, x0, loads, G_MARS, t_end, with_work=True)
    x1, work = y1[:23], y1[23]
    p1, _, T1, V1 = kane_momentum(p, x1, G_MARS)
    m_tot = pk["mass"] + 3 * pk["wheel_mass"] + pk["camera_mass"]
    impulse = (loads["f_attach"] + loads["f_centre"] - m_tot * G_MARS * np.array([0, 0, 1])) * t_end
    np.testing.assert_allclose(p1 - p0, impulse, rtol=1e-9, atol=1e-9 * np.linalg.norm(p0))
    assert abs(work) > 1.0
    assert abs((T1 + V1 - work) - (T0 + V0)) < 1e-9 * (abs(T0) + abs(V0) + abs(work))
