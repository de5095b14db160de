"""Aerodynamic loads on a rigid, axisymmetric parachute vs angle of attack (paper Sec. II.A;
docs/model.md; docs/parachute.md).

Body axes P = (p1, p2, p3), p3 from the suspension-line confluence point up to the canopy
apex. v is the velocity of the aerodynamic reference point relative to the air, in P
components; at alpha = 0 the parachute descends apex up, v = -|v| p3.

    alpha = angle between -p3 and v, in [0, pi]    (cos alpha = -v3 / |v|)
    e_v   = (v1, v2, 0) / |(v1, v2)|                transverse direction of the flow
    e_n   = -e_v                                    positive normal force
    e_m   = p3 x e_v = (-v2, v1, 0) / |(v1, v2)|    positive pitching moment

Loads at the reference point, q = rho |v|^2 / 2, S = pi R^2, D = 2 R:

    F = q S (C_T(alpha) p3 + C_N(alpha) e_n)
    M = q S D C_m(alpha) e_m + q S D C_mq (D / (2 |v|)) (w1, w2, 0)

Signs, without a figure. Write v = |v| (sin(alpha) e_v - cos(alpha) p3). Turn the body by a
small angle d about e_m: a vector fixed in N is seen in body axes turned by -d, that is
v' = v - d e_m x v. With e_m x e_v = -p3 and e_m x p3 = e_v, v' = |v| ((sin alpha + d cos
alpha) e_v - (cos alpha - d sin alpha) p3) = |v| (sin(alpha + d) e_v - cos(alpha + d) p3).
So a rotation about +e_m raises alpha by d: a moment along +e_m (C_m > 0) drives alpha up,
and for the pitch equation J d^2(alpha)/dt^2 = q S D C_m(alpha) about the trim alpha = 0,
C_m_alpha = dC_m/dalpha < 0 gives a restoring moment (an oscillation rather than a
divergence): **C_m_alpha < 0 is statically stable**. Likewise the rotation rate about e_m
is d(alpha)/dt, so C_mq < 0 damps. C_T > 0 pushes along +p3 (it resists descent); C_N > 0
pushes the reference point against the transverse flow (drag-like): a pure drag C_D along
the flow is C_T = C_D cos(alpha), C_N = C_D sin(alpha). A reference point at a distance h
along +p3 above the mass centre adds -h C_N to the moment about the mass centre (c x e_n =
-h e_m), so there C_N_alpha > 0 is stabilising too (the shuttlecock effect).

The coefficients are a table (alpha [rad], C_T, C_N, C_m) interpolated linearly in alpha
(`table_coefficients`); `model_table` builds the default one. Linear, because a measured
table is sparse and a spline through it can overshoot and create trim points (sign
changes of C_m) that the data do not have; because its value is bounded by the data and
its cost is a bisection; the slope kinks at the knots are mild and the implicit integrator
takes them (its error control shortens the step there).
"""

import math

import numpy as np
from numpy.typing import NDArray

from flighttrain.physics.jit import jit

#: columns of one coefficient row in the flat table
T_ALPHA = 0  #: angle of attack [rad]
T_CT = 1
T_CN = 2
T_CM = 3
T_ROW = 4


def model_table(
    drag_coefficient: float,
    normal_force_slope: float,
    moment_slope: float,
    step_deg: float = 1.0,
) -> NDArray[np.float64]:
    """Rows (alpha_deg, C_T, C_N, C_m) of the default coefficient model on 0..180 deg.

        C_T = C_D0 cos(alpha), C_N = C_N_alpha sin(alpha), C_m = C_m_alpha sin(alpha)

    With C_N_alpha = C_D0 the resultant is a drag C_D0 along the relative flow at every
    alpha, so with C_m = 0 and the reference point at the mass centre the rigid parachute
    is the point-mass parachute of paper Sec. V.A. C_m_alpha < 0 trims at alpha = 0 and
    makes alpha = 180 deg (inverted) unstable. An engineering model, not data: no public
    C_N(alpha), C_m(alpha) table of a cross parachute was found (docs/parachute.md).

    drag_coefficient: C_D0 on the nominal area; normal_force_slope: C_N_alpha [1/rad];
    moment_slope: C_m_alpha [1/rad]; step_deg: grid spacing [deg] (180 / step an integer).
    """
    n = round(180.0 / step_deg)
    if not math.isclose(n * step_deg, 180.0):
        raise ValueError(f"step_deg = {step_deg}: 180 must be a whole number of steps")
    a_deg = np.linspace(0.0, 180.0, n + 1)
    a = np.radians(a_deg)
    s = np.sin(a)
    s[-1] = 0.0  # exactly axisymmetric at the inverted axis (sin(pi) is 1.2e-16)
    return np.column_stack(
        [a_deg, drag_coefficient * np.cos(a), normal_force_slope * s, moment_slope * s]
    )


def pack_table(rows_deg: NDArray[np.float64]) -> NDArray[np.float64]:
    """Flat (alpha [rad], C_T, C_N, C_m) * n of rows (alpha_deg, C_T, C_N, C_m)."""
    t = np.array(rows_deg, dtype=float).reshape(-1, T_ROW)
    t[:, T_ALPHA] = np.radians(t[:, T_ALPHA])
    return t.ravel()


@jit
def table_coefficients(
    tab: NDArray[np.float64], start: int, n: int, alpha: float
) -> tuple[float, float, float]:
    """(C_T, C_N, C_m) at alpha [rad], linear between the n rows stored flat from tab[start]
    (T_ROW values each, alpha increasing); the end rows hold outside the table."""
    if n == 1 or alpha <= tab[start + T_ALPHA]:
        return tab[start + T_CT], tab[start + T_CN], tab[start + T_CM]
    last = start + T_ROW * (n - 1)
    if alpha >= tab[last + T_ALPHA]:
        return tab[last + T_CT], tab[last + T_CN], tab[last + T_CM]
    lo, hi = 0, n - 1  # rows with alpha_lo <= alpha < alpha_hi (bisection)
    while hi - lo > 1:
        mid = (lo + hi) // 2
        if tab[start + T_ROW * mid + T_ALPHA] <= alpha:
            lo = mid
        else:
            hi = mid
    a = start + T_ROW * lo
    b = a + T_ROW
    w = (alpha - tab[a + T_ALPHA]) / (tab[b + T_ALPHA] - tab[a + T_ALPHA])
    return (
        tab[a + T_CT] + w * (tab[b + T_CT] - tab[a + T_CT]),
        tab[a + T_CN] + w * (tab[b + T_CN] - tab[a + T_CN]),
        tab[a + T_CM] + w * (tab[b + T_CM] - tab[a + T_CM]),
    )


@jit
def flow_angle(vx: float, vy: float, vz: float) -> tuple[float, float, float, float]:
    """(alpha [rad], |v| [m/s], e_v = (ex, ey)) of a relative velocity in P components.

    On the axis (v1 = v2 = 0) e_v is undefined; p1 is returned, harmless because an
    axisymmetric table has C_N = C_m = 0 at alpha = 0 and 180 deg.
    """
    vt = math.sqrt(vx * vx + vy * vy)
    speed = math.sqrt(vt * vt + vz * vz)
    alpha = math.atan2(vt, -vz)
    if vt > 0.0:
        return alpha, speed, vx / vt, vy / vt
    return alpha, speed, 1.0, 0.0


@jit
def canopy_loads(
    rho: float,
    v: tuple[float, float, float],
    w: tuple[float, float, float],
    area: float,
    length: float,
    cmq: float,
    tab: NDArray[np.float64],
    start: int,
    n: int,
) -> tuple[float, float, float, float, float, float]:
    """Force [N] and moment about the reference point [N m], P components (module doc).

    rho [kg/m^3]; v: reference-point velocity relative to the air [m/s] and w: angular
    velocity [rad/s], P components; area S [m^2] and length D [m] of reference; cmq: C_mq;
    the coefficient table as for `table_coefficients`.
    """
    alpha, speed, ex, ey = flow_angle(v[0], v[1], v[2])
    if speed == 0.0:
        return 0.0, 0.0, 0.0, 0.0, 0.0, 0.0
    ct, cn, cm = table_coefficients(tab, start, n, alpha)
    qs = 0.5 * rho * speed * speed * area
    fn = -qs * cn  # along e_v
    m = qs * length * cm  # along e_m = (-ey, ex, 0)
    damp = qs * length * cmq * length / (2.0 * speed)
    return (
        fn * ex,
        fn * ey,
        qs * ct,
        -m * ey + damp * w[0],
        m * ex + damp * w[1],
        0.0,
    )
