"""Pointing and attitude control of the rigid gondola (paper Sec. V.B, Eq. 7;
docs/control.md), compiled for the right-hand side, plus the actuator limits and wheel
friction.

Both loops use the law of paper Eq. 7,

    tau = Gp lambda theta_err + Gv (omega_cmd - omega_est) + J alpha_cmd + h_cancel,

with lambda theta_err the eigenaxis-angle of the error rotation and h_cancel the
velocity-dependent (Coriolis, centrifugal, gyroscopic) terms c of the model's own
Eq. (1) (`model.gondola`, row by row): feedback linearisation, switchable per loop.

- Wheel loop: holds the gondola at a commanded attitude (default: its static hanging
  attitude). The body torque tau is produced by the wheel motors, tau_w = -tau (a_i = b_i);
  the gondola feels -tau_w.
- Camera loop: the camera boresight c1 is commanded to a direction in N (constant, a
  step, or the line of sight to an inertially fixed ground point). The error rotation is
  the shortest one from c1 to the command, so it has no roll about the boresight (two
  gimbal axes cannot control roll); tau is mapped onto the gimbal axes by projection,
  tau_theta = b3 . tau, tau_phi = e_phi . tau (the generalised forces of paper Eq. 3).

The controller reads the estimated state: in continuous mode the true state (an ideal
estimator); in held mode (a discrete controller with zero-order hold, `sim.control`)
the torques are computed at each tick from the estimator and held in `ctl_f`.
"""

import math

import numpy as np
from numpy.typing import NDArray

from flighttrain.model import gondola as gd
from flighttrain.model import layout as lay
from flighttrain.physics import quaternion as quat
from flighttrain.physics import vector as vec3
from flighttrain.physics.jit import jit, jit_inline

#: fraction of the wheel speed range over which the motor torque fades to zero
SPEED_TAPER = 0.05


def derive_gains(frequency_hz: float, damping_ratio: float, inertia: float) -> tuple[float, float]:
    """(Gp [N m/rad], Gv [N m s/rad]) placing the poles of J s^2 + Gv s + Gp at the natural
    frequency and damping ratio: Gp = J w^2, Gv = 2 zeta w J (paper Sec. V.B: 1 Hz,
    zeta = 1, J = 1.02 kg m^2 give 40.2680 and 12.8177)."""
    w = 2.0 * math.pi * frequency_hz
    return inertia * w * w, 2.0 * damping_ratio * w * inertia


@jit
def camera_kinematics(
    y: NDArray[np.float64], o: int, gf: NDArray[np.float64], gw: NDArray[np.float64]
) -> tuple[tuple[float, float, float], tuple[float, float, float], tuple[float, float, float]]:
    """(position, velocity of the camera mass centre in N, boresight c1 in G axes), with
    gw holding R and R_GC from `gondola.rigid_system`."""
    d_g = vec3.matvec(gw, lay.GW_RGC, vec3.vec(gf, lay.GF_CAM_OFFSET))
    h_c = vec3.vec(gf, lay.GF_HINGE)
    p = (h_c[0] + d_g[0], h_c[1] + d_g[1], h_c[2] + d_g[2])
    w = (y[o + lay.RS_OMEGA], y[o + lay.RS_OMEGA + 1], y[o + lay.RS_OMEGA + 2])
    e_phi, _ = gd.gimbal_axes(y[o + lay.RS_THETA])
    pd, td = y[o + lay.RS_PHI_RATE], y[o + lay.RS_THETA_RATE]
    wrel = (pd * e_phi[0], pd * e_phi[1], td)
    a = vec3.cross(w, p)
    b = vec3.cross(wrel, d_g)
    pos = vec3.matvec(gw, lay.GW_R, p)
    vel = vec3.matvec(gw, lay.GW_R, (a[0] + b[0], a[1] + b[1], a[2] + b[2]))
    c1 = (gw[lay.GW_RGC, 0], gw[lay.GW_RGC + 1, 0], gw[lay.GW_RGC + 2, 0])
    x, y_, z, vx, vy, vz = vec3.body_point(y, o, pos, vel)
    return (x, y_, z), (vx, vy, vz), c1


@jit
def camera_command(
    t: float,
    cf: NDArray[np.float64],
    pos: tuple[float, float, float],
    vel: tuple[float, float, float],
    acc: tuple[float, float, float],
) -> tuple[tuple[float, float, float], tuple[float, float, float], tuple[float, float, float]]:
    """Command profiler: boresight l, angular rate and acceleration (all N) at time t.

    Tracking: l = (target - r_C) / d, P = I - l l^T, dl/dt = -P v / d,
    d2l/dt2 = (dl/dt (l.v) + l (dl/dt . v)) / d - P a / d - P v (l.v) / d^2,
    omega = l x dl/dt, alpha = l x d2l/dt2, with v, a the camera's velocity and
    acceleration (a from the accelerometers: the gondola's measured specific force).
    """
    if cf[lay.CF_C_MODE] == 0.0:
        k = lay.CF_C_DIR1 if t >= cf[lay.CF_C_TSTEP] else lay.CF_C_DIR0
        return (cf[k], cf[k + 1], cf[k + 2]), (0.0, 0.0, 0.0), (0.0, 0.0, 0.0)
    r = (
        cf[lay.CF_C_TARGET] - pos[0],
        cf[lay.CF_C_TARGET + 1] - pos[1],
        cf[lay.CF_C_TARGET + 2] - pos[2],
    )
    d = math.sqrt(vec3.dot(r, r))
    lv = (r[0] / d, r[1] / d, r[2] / d)
    lvv = vec3.dot(lv, vel)
    ld = (-(vel[0] - lvv * lv[0]) / d, -(vel[1] - lvv * lv[1]) / d, -(vel[2] - lvv * lv[2]) / d)
    ldv = vec3.dot(ld, vel)
    la = vec3.dot(lv, acc)
    ldd = (
        (ld[0] * lvv + lv[0] * ldv - acc[0] + la * lv[0]) / d
        - (vel[0] - lvv * lv[0]) * lvv / (d * d),
        (ld[1] * lvv + lv[1] * ldv - acc[1] + la * lv[1]) / d
        - (vel[1] - lvv * lv[1]) * lvv / (d * d),
        (ld[2] * lvv + lv[2] * ldv - acc[2] + la * lv[2]) / d
        - (vel[2] - lvv * lv[2]) * lvv / (d * d),
    )
    return lv, vec3.cross(lv, ld), vec3.cross(lv, ldd)


@jit
def control_torques(
    t: float,
    y: NDArray[np.float64],
    o: int,
    gf: NDArray[np.float64],
    cf: NDArray[np.float64],
    gw: NDArray[np.float64],
    acc: tuple[float, float, float],
    out: NDArray[np.float64],
) -> None:
    """Commanded torques out[0:5] = (tau_w1..3, tau_theta, tau_phi) [N m] of paper Eq. 7 at
    the (estimated) state y, with gw assembled at that state by `gondola.rigid_system`;
    acc [m/s^2] is the measured acceleration of the gondola (N)."""
    for k in range(5):
        out[k] = 0.0
    w = (y[o + lay.RS_OMEGA], y[o + lay.RS_OMEGA + 1], y[o + lay.RS_OMEGA + 2])
    if cf[lay.CF_W_ON] != 0.0:
        q = quat.normalized((y[o + 6], y[o + 7], y[o + 8], y[o + 9]))
        qc = (
            cf[lay.CF_W_QUAT],
            cf[lay.CF_W_QUAT + 1],
            cf[lay.CF_W_QUAT + 2],
            cf[lay.CF_W_QUAT + 3],
        )
        err = quat.rotation_vector(quat.multiply(quat.conjugate(q), qc))  # G axes
        fl = cf[lay.CF_W_FL]
        for i in range(3):
            tau = (
                cf[lay.CF_W_KP + i] * err[i] - cf[lay.CF_W_KD + i] * w[i] + fl * gw[lay.GW_C, 3 + i]
            )
            out[i] = -tau
    if cf[lay.CF_C_ON] != 0.0:
        pos, vel, c1 = camera_kinematics(y, o, gf, gw)
        l_n, w_n, a_n = camera_command(t, cf, pos, vel, acc)
        l_g = vec3.mat_t_vec(gw, lay.GW_R, l_n)
        w_cmd = vec3.mat_t_vec(gw, lay.GW_R, w_n)
        a_cmd = vec3.mat_t_vec(gw, lay.GW_R, a_n)
        axis = vec3.cross(c1, l_g)
        s = math.sqrt(vec3.dot(axis, axis))
        ang = math.atan2(s, vec3.dot(c1, l_g))
        kr = ang / s if s > 0.0 else 0.0  # lambda theta_err = kr (c1 x l)
        e_phi, _ = gd.gimbal_axes(y[o + lay.RS_THETA])
        pd, td = y[o + lay.RS_PHI_RATE], y[o + lay.RS_THETA_RATE]
        wc = (w[0] + pd * e_phi[0], w[1] + pd * e_phi[1], w[2] + td)
        dw = (w_cmd[0] - wc[0], w_cmd[1] - wc[1], w_cmd[2] - wc[2])
        roll = vec3.dot(dw, c1)
        dw = (dw[0] - roll * c1[0], dw[1] - roll * c1[1], dw[2] - roll * c1[2])
        ja = vec3.matvec(gw, lay.GW_JC, a_cmd)
        kp, kd = cf[lay.CF_C_KP], cf[lay.CF_C_KD]
        tv = (
            kp * kr * axis[0] + kd * dw[0] + ja[0],
            kp * kr * axis[1] + kd * dw[1] + ja[1],
            kp * kr * axis[2] + kd * dw[2] + ja[2],
        )
        fl = cf[lay.CF_C_FL]
        out[3] = tv[2] + fl * gw[lay.GW_C, 9]
        out[4] = e_phi[0] * tv[0] + e_phi[1] * tv[1] + fl * gw[lay.GW_C, 10]


@jit
def applied_torques(
    y: NDArray[np.float64],
    o: int,
    gf: NDArray[np.float64],
    cmd: NDArray[np.float64],
    gen: NDArray[np.float64],
) -> None:
    """Generalised torques gen (11,) from commanded torques cmd (5,) after the actuator
    limits (torque clipped; near the top speed a wheel's accelerating torque fades to
    zero), plus wheel-bearing friction (viscous and tanh-regularised Coulomb)."""
    for k in range(lay.N_SPEEDS):
        gen[k] = 0.0
    t_max = gf[lay.GF_WHEEL_TORQUE_MAX]
    s_max = gf[lay.GF_WHEEL_SPEED_MAX]
    for i in range(3):
        tau = cmd[i]
        if t_max > 0.0:
            tau = min(max(tau, -t_max), t_max)
        om = y[o + lay.RS_WHEEL_RATE + i]
        if s_max > 0.0 and tau * om > 0.0:
            # a motor's torque fades as it nears its top speed: linear over the last
            # SPEED_TAPER of the range (continuous, so no chattering at the limit)
            tau *= min(max((s_max - abs(om)) / (SPEED_TAPER * s_max), 0.0), 1.0)
        fric = gf[lay.GF_FRICTION_VISCOUS] * om
        if gf[lay.GF_FRICTION_COULOMB] > 0.0:
            fric += gf[lay.GF_FRICTION_COULOMB] * math.tanh(om / gf[lay.GF_FRICTION_SPEED])
        gen[6 + i] = tau - fric
    g_max = gf[lay.GF_GIMBAL_TORQUE_MAX]
    for i in range(2):
        tau = cmd[3 + i]
        if g_max > 0.0:
            tau = min(max(tau, -g_max), g_max)
        gen[9 + i] = tau


@jit_inline
def commanded_torques(
    tc: float,
    y: NDArray[np.float64],
    o: int,
    f_attach: tuple[float, float, float],
    f_drag: tuple[float, float, float],
    g: float,
    gf: NDArray[np.float64],
    cf: NDArray[np.float64],
    gw: NDArray[np.float64],
    cmd: NDArray[np.float64],
) -> None:
    """The torques the controller commands at time tc [s] and state y into cmd (5,):
    wheels 1-3, tau_theta, tau_phi [N m], before the actuator limits (`applied_torques`).
    The one place the right-hand side and the results take them from.

    Assembles the rigid gondola's Kane system into gw[:GW_ROWS] (model.layout GW_*),
    loaded by the tether force f_attach at H1, the drag f_drag at G+ [N] and gravity g
    [m/s^2] (all N). Continuous mode (paper Eq. 7): the command profiler reads an ideal
    accelerometer, chosen by cf[CF_C_ACCEL]: none, the whole gondola's specific force
    plus gravity, or the camera mass centre's acceleration; the latter depends on the
    torques it helps choose, so one fixed-point pass with the torques from the first.
    Held mode: the torques of the last controller tick; off: zero.
    """
    sys = gw[: lay.GW_ROWS]
    gd.rigid_system(y, o, gf, f_attach, f_drag, g, sys, gw[lay.GW_ROT : lay.GW_ROT + 3, :3])
    mode = cf[lay.CF_MODE]
    if mode == lay.MODE_CONTINUOUS:
        m = gd.total_mass(gf)
        acc = (
            (f_attach[0] + f_drag[0]) / m,
            (f_attach[1] + f_drag[1]) / m,
            (f_attach[2] + f_drag[2]) / m - g,
        )
        if cf[lay.CF_C_ACCEL] == lay.ACCEL_NONE:
            acc = (0.0, 0.0, 0.0)
        control_torques(tc, y, o, gf, cf, sys, acc, cmd)
        if cf[lay.CF_C_ACCEL] == lay.ACCEL_CAMERA:
            gen = gw[lay.GW_GEN]
            applied_torques(y, o, gf, cmd, gen)
            gd.solve_speeds(sys, gen, gw[lay.GW_MWORK : lay.GW_MWORK + lay.N_SPEEDS])
            acc = gd.camera_acceleration(y, o, gf, sys, sys[lay.GW_U])
            control_torques(tc, y, o, gf, cf, sys, acc, cmd)
    else:
        for k in range(5):
            cmd[k] = cf[lay.CF_HELD + k] if mode == lay.MODE_HELD else 0.0
