"""The rigid gondola with three reaction wheels and a two-axis gimballed camera
(paper Sec. II.B, Eq. 1-3; docs/model.md), by Kane's projection method.

Generalised speeds u (11): v_G, the velocity of G+ (gondola and wheels' mass centre) in
N components; omega, the angular velocity of G in G components; the wheel spin rates
Omega_i relative to G about a_i = b_i; the gimbal rates theta-dot (outer, about b3) and
phi-dot (inner, about e_phi = (sin theta, -cos theta, 0) in G).

For every body b the code builds its partial velocities V_b (3 x 11, here in G
components: R orthogonal leaves the dot products of Eq. 2 unchanged) and partial angular
velocities W_b, and the remainders a_rem, alpha_rem of its accelerations that do not
depend on du/dt, and assembles (docs/model.md)

    M = sum m V^T V + W^T J W                                        (paper Eq. 2)
    c = sum m V^T a_rem + W^T (J alpha_rem + omega_b x J omega_b)     (from paper Eq. 1)
    M du/dt = f - c,  f = generalised external forces                (paper Eq. 3)

Bodies: the gondola structure (mass at G+, inertia J_G), three wheels (mass at G+,
inertia J_a a a^T + J_t (I - a a^T)), the camera (mass centre at the hinge h_C plus the
offset R_GC d_C, inertia J_C in camera axes). The camera frame is R_GC = Rz(theta)
Ry(-phi): at zero gimbal angles its axes are the gondola's, its boresight is c1.
tests/model/test_gondola_kane.py checks this assembly against an independent
sympy.physics.mechanics KanesMethod derivation.

The state block of a rigid gondola (23 values, the layout's node block of the bottom
body; model.layout RS_*): position and velocity of G+ (N) as for any node, then the
quaternion (scalar first, physics.quaternion), omega, wheel angles, wheel rates, theta,
phi, their rates. Its parameters are gon_f (model.layout GF_*), its scratch gw (GW_*).
"""

import math

import numpy as np
from numpy.typing import NDArray

from flighttrain.model.layout import (
    GF_ATTACH,
    GF_CAM_INERTIA,
    GF_CAM_MASS,
    GF_CAM_OFFSET,
    GF_HINGE,
    GF_INERTIA,
    GF_MASS,
    GF_QUAT_GAIN,
    GF_WHEEL_JA,
    GF_WHEEL_JT,
    GF_WHEEL_MASS,
    GW_C,
    GW_F,
    GW_JC,
    GW_M,
    GW_R,
    GW_RGC,
    GW_U,
    GW_V,
    N_SPEEDS,
    RS_OMEGA,
    RS_PHI,
    RS_PHI_RATE,
    RS_POS,
    RS_QUAT,
    RS_THETA,
    RS_THETA_RATE,
    RS_VEL,
    RS_WHEEL_ANGLE,
    RS_WHEEL_RATE,
)
from flighttrain.physics import quaternion as quat
from flighttrain.physics.jit import jit
from flighttrain.physics.vector import (
    body_point,
    cross,
    dot,
    inertia_times,
    mat_t_vec,
    matvec,
    vec,
)


@jit
def body_mass(gf: NDArray[np.float64]) -> float:
    """Mass that moves with G+: the structure and the three wheels [kg]."""
    return gf[GF_MASS] + 3.0 * gf[GF_WHEEL_MASS]


@jit
def total_mass(gf: NDArray[np.float64]) -> float:
    """The gondola's whole mass: structure, wheels and camera [kg]."""
    return gf[GF_MASS] + 3.0 * gf[GF_WHEEL_MASS] + gf[GF_CAM_MASS]


@jit
def gimbal_axes(theta: float) -> tuple[tuple[float, float, float], tuple[float, float, float]]:
    """e_phi = (sin theta, -cos theta, 0) and its theta-derivative, G axes (paper Sec. II.A)."""
    s, c = math.sin(theta), math.cos(theta)
    return (s, -c, 0.0), (c, s, 0.0)


@jit
def camera_dcm(theta: float, phi: float, out: NDArray[np.float64], r0: int) -> None:
    """out[r0:r0+3, 0:3] = R_GC = Rz(theta) Ry(-phi), camera axes -> G axes."""
    ct, st = math.cos(theta), math.sin(theta)
    cp, sp = math.cos(phi), math.sin(phi)
    # Ry(-phi) = [[cp, 0, -sp], [0, 1, 0], [sp, 0, cp]]
    out[r0, 0] = ct * cp
    out[r0, 1] = -st
    out[r0, 2] = -ct * sp
    out[r0 + 1, 0] = st * cp
    out[r0 + 1, 1] = ct
    out[r0 + 1, 2] = -st * sp
    out[r0 + 2, 0] = sp
    out[r0 + 2, 1] = 0.0
    out[r0 + 2, 2] = cp


@jit
def _add_body(
    gw: NDArray[np.float64],
    mass: float,
    a_rem: tuple[float, float, float],
    force: tuple[float, float, float],
) -> None:
    """Add a point-like translational body with partials gw[GW_V:GW_V+3] (G components):
    M += m V^T V, c += m V^T a_rem, f += V^T force (a_rem, force in G components)."""
    v = GW_V
    for r in range(N_SPEEDS):
        vr = (gw[v, r], gw[v + 1, r], gw[v + 2, r])
        if vr[0] == 0.0 and vr[1] == 0.0 and vr[2] == 0.0:
            continue
        gw[GW_C, r] += mass * dot(vr, a_rem)
        gw[GW_F, r] += dot(vr, force)
        for s in range(N_SPEEDS):
            gw[GW_M + r, s] += mass * (
                vr[0] * gw[v, s] + vr[1] * gw[v + 1, s] + vr[2] * gw[v + 2, s]
            )


@jit
def _w_column(
    cols: tuple[int, int, int, int, int],
    axes: tuple[tuple[float, float, float], tuple[float, float, float]],
    a: int,
) -> tuple[int, tuple[float, float, float]]:
    """(speed index, partial angular velocity) of a rotor's a-th column: the unit
    vectors on the omega columns, then `axes`; index -1 marks an unused column."""
    if a < 3:
        return cols[a], (1.0 if a == 0 else 0.0, 1.0 if a == 1 else 0.0, 1.0 if a == 2 else 0.0)
    return cols[a], axes[a - 3]


@jit
def _add_rotor(
    gw: NDArray[np.float64],
    cols: tuple[int, int, int, int, int],
    axes: tuple[tuple[float, float, float], tuple[float, float, float]],
    inertia: NDArray[np.float64],
    term: tuple[float, float, float],
) -> None:
    """Add a rotating body whose partial angular velocities are I3 on the omega columns
    (3, 4, 5) plus `axes` on columns cols[3], cols[4] (-1: none): M += W^T J W and
    c += W^T term. `inertia` is the 3x3 J in G axes."""
    for a in range(5):
        ra, wa = _w_column(cols, axes, a)
        if ra < 0:
            continue
        gw[GW_C, ra] += dot(wa, term)
        ja = matvec(inertia, 0, wa)
        for b in range(5):
            rb, wb = _w_column(cols, axes, b)
            if rb >= 0:
                gw[GW_M + rb, ra] += dot(wb, ja)


@jit
def rigid_system(
    y: NDArray[np.float64],
    o: int,
    gf: NDArray[np.float64],
    f_attach: tuple[float, float, float],
    f_centre: tuple[float, float, float],
    g: float,
    gw: NDArray[np.float64],
    jtmp: NDArray[np.float64],
) -> None:
    """Assemble M, f (gravity, the force at H1, the force at G+) and c of the rigid block
    whose states start at y[o] into gw (rows GW_M, GW_F, GW_C); also R(q), R_GC, J_C in G.

    f_attach, f_centre [N] and the gravity g [m/s^2] act in N; `jtmp` is (3, 3) scratch.
    """
    gw[:, :] = 0.0
    q = quat.normalized((y[o + 6], y[o + 7], y[o + 8], y[o + 9]))
    quat.to_dcm(q, gw[GW_R : GW_R + 3, 0:3])
    w = (y[o + RS_OMEGA], y[o + RS_OMEGA + 1], y[o + RS_OMEGA + 2])
    b3 = (0.0, 0.0, 1.0)
    gravity_g = mat_t_vec(gw, GW_R, (0.0, 0.0, -g))  # unit-mass weight in G axes
    fa_g = mat_t_vec(gw, GW_R, f_attach)
    fc_g = mat_t_vec(gw, GW_R, f_centre)

    # gondola and wheels translate with G+ (paper Eq. 1, first line)
    m_body = body_mass(gf)
    gw[GW_V : GW_V + 3, :] = 0.0
    for r in range(3):
        for s in range(3):
            gw[GW_V + r, s] = gw[GW_R + s, r]  # v_G partials in G axes: R^T
    _add_body(
        gw,
        m_body,
        (0.0, 0.0, 0.0),
        (
            m_body * gravity_g[0] + fc_g[0] + fa_g[0],
            m_body * gravity_g[1] + fc_g[1] + fa_g[1],
            m_body * gravity_g[2] + fc_g[2] + fa_g[2],
        ),
    )
    # the tether force at H1 also acts through the rotation: e_k^H1 = e_k^G+ + omega x h1
    h1 = vec(gf, GF_ATTACH)
    moment = cross(h1, fa_g)
    for r in range(3):
        gw[GW_F, 3 + r] += moment[r]

    # gondola structure rotation
    for r in range(3):
        for s in range(3):
            jtmp[r, s] = gf[GF_INERTIA + 3 * r + s]
    jw = inertia_times(gf, GF_INERTIA, w)
    _add_rotor(gw, (3, 4, 5, -1, -1), (b3, b3), jtmp, cross(w, jw))

    # wheels: omega_Wi = omega + Omega_i a_i, alpha_rem = Omega_i omega x a_i
    ja, jt = gf[GF_WHEEL_JA], gf[GF_WHEEL_JT]
    for i in range(3):
        a = (1.0 if i == 0 else 0.0, 1.0 if i == 1 else 0.0, 1.0 if i == 2 else 0.0)
        for r in range(3):
            for s in range(3):
                jtmp[r, s] = (ja - jt) * a[r] * a[s] + (jt if r == s else 0.0)
        om = y[o + RS_WHEEL_RATE + i]
        ww = (w[0] + om * a[0], w[1] + om * a[1], w[2] + om * a[2])
        hw = (jtmp[0, 0] * ww[0], jtmp[1, 1] * ww[1], jtmp[2, 2] * ww[2])
        arem = cross(w, a)
        arem = (om * arem[0], om * arem[1], om * arem[2])
        gyro = cross(ww, hw)
        term = (
            jtmp[0, 0] * arem[0] + gyro[0],
            jtmp[1, 1] * arem[1] + gyro[1],
            jtmp[2, 2] * arem[2] + gyro[2],
        )
        _add_rotor(gw, (3, 4, 5, 6 + i, -1), (a, a), jtmp, term)

    _add_camera(y, o, gf, w, gravity_g, gw, jtmp)


@jit
def _add_camera(
    y: NDArray[np.float64],
    o: int,
    gf: NDArray[np.float64],
    w: tuple[float, float, float],
    gravity_g: tuple[float, float, float],
    gw: NDArray[np.float64],
    jtmp: NDArray[np.float64],
) -> None:
    """The camera's rotation and translation terms (paper Eq. 1, second and fourth lines)."""
    theta, phi = y[o + RS_THETA], y[o + RS_PHI]
    td, pd = y[o + RS_THETA_RATE], y[o + RS_PHI_RATE]
    e_phi, de_phi = gimbal_axes(theta)
    b3 = (0.0, 0.0, 1.0)
    # camera rotation: omega_C = omega + theta-dot b3 + phi-dot e_phi (paper Sec. II.A)
    camera_dcm(theta, phi, gw, GW_RGC)
    for r in range(3):
        for s in range(3):
            acc = 0.0
            for k in range(3):
                for m in range(3):
                    acc += gw[GW_RGC + r, k] * gf[GF_CAM_INERTIA + 3 * k + m] * gw[GW_RGC + s, m]
            gw[GW_JC + r, s] = acc
            jtmp[r, s] = acc
    wrel = (pd * e_phi[0], pd * e_phi[1], td)
    wc = (w[0] + wrel[0], w[1] + wrel[1], w[2] + wrel[2])
    arem_c = cross(w, wrel)
    arem_c = (arem_c[0] + pd * td * de_phi[0], arem_c[1] + pd * td * de_phi[1], arem_c[2])
    jc_arem = matvec(jtmp, 0, arem_c)
    jc_wc = matvec(jtmp, 0, wc)
    gyro_c = cross(wc, jc_wc)
    term_c = (jc_arem[0] + gyro_c[0], jc_arem[1] + gyro_c[1], jc_arem[2] + gyro_c[2])
    _add_rotor(gw, (3, 4, 5, 9, 10), (b3, e_phi), jtmp, term_c)

    # camera translation: r_C = r_G + R (h_C + d_G), d_G = R_GC d_C
    p, col9, col10, arem_t = camera_point_terms(y, o, gf, gw, w)
    # partials in G axes: [R^T | -[p]x | 0 | b3 x d_G | e_phi x d_G]
    gw[GW_V : GW_V + 3, 3:] = 0.0
    gw[GW_V, 3], gw[GW_V, 4], gw[GW_V, 5] = 0.0, p[2], -p[1]
    gw[GW_V + 1, 3], gw[GW_V + 1, 4], gw[GW_V + 1, 5] = -p[2], 0.0, p[0]
    gw[GW_V + 2, 3], gw[GW_V + 2, 4], gw[GW_V + 2, 5] = p[1], -p[0], 0.0
    for r in range(3):
        gw[GW_V + r, 9] = col9[r]
        gw[GW_V + r, 10] = col10[r]
    mc = gf[GF_CAM_MASS]
    _add_body(gw, mc, arem_t, (mc * gravity_g[0], mc * gravity_g[1], mc * gravity_g[2]))


@jit
def camera_point_terms(
    y: NDArray[np.float64],
    o: int,
    gf: NDArray[np.float64],
    gw: NDArray[np.float64],
    w: tuple[float, float, float],
) -> tuple[
    tuple[float, float, float],
    tuple[float, float, float],
    tuple[float, float, float],
    tuple[float, float, float],
]:
    """(p = G+ to the camera mass centre, its partial velocities along theta-dot and
    phi-dot, and the remainder of its acceleration), G axes; gw must hold R_GC."""
    td, pd = y[o + RS_THETA_RATE], y[o + RS_PHI_RATE]
    e_phi, de_phi = gimbal_axes(y[o + RS_THETA])
    d_g = matvec(gw, GW_RGC, vec(gf, GF_CAM_OFFSET))
    h_c = vec(gf, GF_HINGE)
    p = (h_c[0] + d_g[0], h_c[1] + d_g[1], h_c[2] + d_g[2])
    wrel = (pd * e_phi[0], pd * e_phi[1], td)
    rd = cross(wrel, d_g)  # rate of d_G seen in G
    wv = cross(w, p)
    wv = (wv[0] + rd[0], wv[1] + rd[1], wv[2] + rd[2])  # velocity of C rel. G+ (G axes)
    t1 = cross(w, wv)
    t2 = cross(w, rd)
    t3 = cross((pd * td * de_phi[0], pd * td * de_phi[1], 0.0), d_g)
    t4 = cross(wrel, rd)
    arem = (
        t1[0] + t2[0] + t3[0] + t4[0],
        t1[1] + t2[1] + t3[1] + t4[1],
        t1[2] + t2[2] + t3[2] + t4[2],
    )
    return p, cross((0.0, 0.0, 1.0), d_g), cross(e_phi, d_g), arem


@jit
def camera_acceleration(
    y: NDArray[np.float64],
    o: int,
    gf: NDArray[np.float64],
    gw: NDArray[np.float64],
    udot: NDArray[np.float64],
) -> tuple[float, float, float]:
    """Acceleration of the camera's mass centre in N [m/s^2] for speed derivatives udot
    (11,): a_C = dv_G/dt + R (omega-dot x p + col9 theta'' + col10 phi'' + a_rem)."""
    w = (y[o + RS_OMEGA], y[o + RS_OMEGA + 1], y[o + RS_OMEGA + 2])
    p, col9, col10, arem = camera_point_terms(y, o, gf, gw, w)
    wd = (udot[3], udot[4], udot[5])
    rot = cross(wd, p)
    a_g = (
        rot[0] + col9[0] * udot[9] + col10[0] * udot[10] + arem[0],
        rot[1] + col9[1] * udot[9] + col10[1] * udot[10] + arem[1],
        rot[2] + col9[2] * udot[9] + col10[2] * udot[10] + arem[2],
    )
    a_n = matvec(gw, GW_R, a_g)
    return udot[0] + a_n[0], udot[1] + a_n[1], udot[2] + a_n[2]


@jit
def cholesky_solve(a: NDArray[np.float64], b: NDArray[np.float64], x: NDArray[np.float64]) -> None:
    """Solve a x = b for symmetric positive definite a (n x n, overwritten by its factor)."""
    n = b.shape[0]
    for j in range(n):
        s = a[j, j]
        for k in range(j):
            s -= a[j, k] * a[j, k]
        a[j, j] = math.sqrt(s)
        for i in range(j + 1, n):
            s = a[i, j]
            for k in range(j):
                s -= a[i, k] * a[j, k]
            a[i, j] = s / a[j, j]
    for i in range(n):
        s = b[i]
        for k in range(i):
            s -= a[i, k] * x[k]
        x[i] = s / a[i, i]
    for i in range(n - 1, -1, -1):
        s = x[i]
        for k in range(i + 1, n):
            s -= a[k, i] * x[k]
        x[i] = s / a[i, i]


@jit
def solve_speeds(
    gw: NDArray[np.float64], gen_torque: NDArray[np.float64], m_work: NDArray[np.float64]
) -> None:
    """With gw assembled by `rigid_system`, solve M du/dt = f + gen_torque - c into
    gw[GW_U]. gen_torque (11,) holds the generalised motor and friction torques (wheel
    rows 6-8, gimbal rows 9-10); M is factored in m_work (11, 11), gw's M kept."""
    rhs = gw[GW_V]  # scratch row, free after assembly
    for k in range(N_SPEEDS):
        rhs[k] = gw[GW_F, k] + gen_torque[k] - gw[GW_C, k]
        for j in range(N_SPEEDS):
            m_work[k, j] = gw[GW_M + k, j]
    cholesky_solve(m_work, rhs, gw[GW_U])


@jit
def write_rates(
    y: NDArray[np.float64],
    o: int,
    gf: NDArray[np.float64],
    gw: NDArray[np.float64],
    ydot: NDArray[np.float64],
) -> None:
    """The 23 rates of the rigid block into ydot[o:o+23], speeds' from gw[GW_U]."""
    u = gw[GW_U]
    for k in range(3):
        ydot[o + RS_POS + k] = y[o + RS_VEL + k]
        ydot[o + RS_VEL + k] = u[k]
        ydot[o + RS_OMEGA + k] = u[3 + k]
        ydot[o + RS_WHEEL_ANGLE + k] = y[o + RS_WHEEL_RATE + k]
        ydot[o + RS_WHEEL_RATE + k] = u[6 + k]
    q = (y[o + 6], y[o + 7], y[o + 8], y[o + 9])
    dq = quat.rate(q, y[o + RS_OMEGA], y[o + RS_OMEGA + 1], y[o + RS_OMEGA + 2])
    # drive |q| back to 1 (Baumgarte-type): zero on the unit sphere, so exact solutions
    # are unchanged and the integrator's drift decays at rate 2k
    drift = gf[GF_QUAT_GAIN] * (1.0 - (q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]))
    for k in range(4):
        ydot[o + RS_QUAT + k] = dq[k] + drift * q[k]
    ydot[o + RS_THETA] = y[o + RS_THETA_RATE]
    ydot[o + RS_PHI] = y[o + RS_PHI_RATE]
    ydot[o + RS_THETA_RATE] = u[9]
    ydot[o + RS_PHI_RATE] = u[10]


@jit
def attachment(
    y: NDArray[np.float64], o: int, gf: NDArray[np.float64], r: NDArray[np.float64]
) -> tuple[float, float, float, float, float, float]:
    """Position and velocity (N) of the tether attachment H1; r is (3, 3) scratch for R."""
    q = quat.normalized((y[o + 6], y[o + 7], y[o + 8], y[o + 9]))
    quat.to_dcm(q, r)
    h1 = vec(gf, GF_ATTACH)
    w = (y[o + RS_OMEGA], y[o + RS_OMEGA + 1], y[o + RS_OMEGA + 2])
    wh = cross(w, h1)
    return body_point(y, o, matvec(r, 0, h1), matvec(r, 0, wh))
