"""The wind every aerodynamic force reads, W(t, z), and its rate along a body, compiled
(docs/model.md, "Wind" and "Fluid acceleration").

One flat array `wind_tab` packs three parts (built by `model.wind_setup.wind_table`;
its header columns W_* are named in model.layout):

    [n_time, n_gust, n_profile, smooth,
     n_time rows (t, U_x, U_y, U_z, dU_x/dt, dU_y/dt, dU_z/dt)
                                          rectangular gusts, turbulence and replayed
                                          series, summed; a jump is a pair of rows at
                                          one time (right-continuous; the driver
                                          restarts there). smooth = 0: linear between
                                          rows; 1: cubic Hermite with the rows' slopes
                                          (C1: its rate is continuous between jumps)
     n_gust rows (start, duration, speed, d_x, d_y, d_z)   1-cosine gusts,
                                          U = speed (1 - cos(2 pi (t - start)/duration)) / 2
     n_profile rows (z, U_x, U_y)]        mean wind vs altitude, linear, constant outside

W(t, z) is the sum of the three. It is uniform in x and y.
"""

import math

import numpy as np
from numpy.typing import NDArray

from flighttrain.model.layout import (
    W_GUST_COLS,
    W_HEADER,
    W_NG,
    W_NP,
    W_NT,
    W_PROFILE_COLS,
    W_SMOOTH,
    W_TIME_COLS,
)
from flighttrain.physics.jit import jit


def pack(
    time_rows: NDArray[np.float64],
    gust_rows: NDArray[np.float64],
    profile_rows: NDArray[np.float64],
    smooth: bool = False,
) -> NDArray[np.float64]:
    """The flat wind table from its three parts (each may have zero rows): time rows
    (t [s], U_x, U_y, U_z [m/s]), their slopes added here (`slopes`)."""
    t = np.asarray(time_rows, dtype=float).reshape(-1, 4)
    rows = np.column_stack([t, slopes(t[:, 0], t[:, 1:])]) if len(t) else np.zeros((0, 7))
    g = np.asarray(gust_rows, dtype=float).reshape(-1, W_GUST_COLS)
    p = np.asarray(profile_rows, dtype=float).reshape(-1, W_PROFILE_COLS)
    head = np.array([len(t), len(g), len(p), 1.0 if smooth else 0.0], dtype=float)
    return np.concatenate([head, rows.reshape(-1, W_TIME_COLS).ravel(), g.ravel(), p.ravel()])


def slopes(t: NDArray[np.float64], u: NDArray[np.float64]) -> NDArray[np.float64]:
    """dU/dt [m/s^2] at each knot of the rows (t_k, U_k) for a C1 cubic Hermite
    interpolant: the three-point (parabola through the neighbours) derivative inside a
    continuous stretch, one-sided at its ends, zero on a stretch of one row. A jump (two
    rows at one time) ends one stretch and starts the next, so no slope spans it (de
    Boor, A Practical Guide to Splines, 1978, ch. IV: the Bessel end and interior
    slopes)."""
    out = np.zeros_like(u)
    n = len(t)
    start = 0
    for end in range(1, n + 1):
        if end < n and t[end] > t[end - 1]:
            continue
        k = np.arange(start, end)  # one continuous stretch: rows start..end-1
        if len(k) > 1:
            h = np.diff(t[k])
            d = np.diff(u[k], axis=0) / h[:, None]
            out[k[0]] = d[0]
            out[k[-1]] = d[-1]
            hl, hr = h[:-1, None], h[1:, None]
            out[k[1:-1]] = (d[:-1] * hr + d[1:] * hl) / (hl + hr)
        start = end
    return out


@jit
def _bracket(wt: NDArray[np.float64], n: int, t: float) -> int:
    """Row lo with t_lo <= t < t_lo+1 of the n time rows (t inside their span)."""
    b = W_HEADER
    lo, hi = 0, n - 1
    while hi - lo > 1:
        mid = (lo + hi) // 2
        if wt[b + W_TIME_COLS * mid] <= t:
            lo = mid
        else:
            hi = mid
    return lo


@jit
def _time_part(
    wt: NDArray[np.float64], n: int, t: float
) -> tuple[float, float, float, float, float, float]:
    """(U, dU/dt) of the time rows at t: linear or cubic Hermite (W_SMOOTH) between rows,
    right-continuous, constant outside them [m/s, m/s^2]."""
    if n == 0:
        return 0.0, 0.0, 0.0, 0.0, 0.0, 0.0
    b = W_HEADER
    if n == 1 or t <= wt[b]:
        return wt[b + 1], wt[b + 2], wt[b + 3], 0.0, 0.0, 0.0
    last = b + W_TIME_COLS * (n - 1)
    if t >= wt[last]:
        return wt[last + 1], wt[last + 2], wt[last + 3], 0.0, 0.0, 0.0
    a = b + W_TIME_COLS * _bracket(wt, n, t)
    c = a + W_TIME_COLS
    h = wt[c] - wt[a]
    w = (t - wt[a]) / h
    if wt[W_SMOOTH] == 0.0:
        return (
            wt[a + 1] + w * (wt[c + 1] - wt[a + 1]),
            wt[a + 2] + w * (wt[c + 2] - wt[a + 2]),
            wt[a + 3] + w * (wt[c + 3] - wt[a + 3]),
            (wt[c + 1] - wt[a + 1]) / h,
            (wt[c + 2] - wt[a + 2]) / h,
            (wt[c + 3] - wt[a + 3]) / h,
        )
    # cubic Hermite basis on [t_a, t_c] and its derivative (w = 0..1)
    w2, w3 = w * w, w * w * w
    h00, h01 = 2.0 * w3 - 3.0 * w2 + 1.0, 3.0 * w2 - 2.0 * w3
    h10, h11 = (w3 - 2.0 * w2 + w) * h, (w3 - w2) * h
    d00, d01 = 6.0 * (w2 - w) / h, 6.0 * (w - w2) / h
    d10, d11 = 3.0 * w2 - 4.0 * w + 1.0, 3.0 * w2 - 2.0 * w
    ux, uy, uz = wt[a + 1], wt[a + 2], wt[a + 3]
    vx, vy, vz = wt[c + 1], wt[c + 2], wt[c + 3]
    mx, my, mz = wt[a + 4], wt[a + 5], wt[a + 6]
    nx, ny, nz = wt[c + 4], wt[c + 5], wt[c + 6]
    return (
        h00 * ux + h10 * mx + h01 * vx + h11 * nx,
        h00 * uy + h10 * my + h01 * vy + h11 * ny,
        h00 * uz + h10 * mz + h01 * vz + h11 * nz,
        d00 * ux + d10 * mx + d01 * vx + d11 * nx,
        d00 * uy + d10 * my + d01 * vy + d11 * ny,
        d00 * uz + d10 * mz + d01 * vz + d11 * nz,
    )


@jit
def wind(wt: NDArray[np.float64], t: float, z: float) -> tuple[float, float, float]:
    """Wind velocity (U_x, U_y, U_z) [m/s] at time t [s] and altitude z [m]."""
    nt, ng, n_p = int(wt[W_NT]), int(wt[W_NG]), int(wt[W_NP])
    ux, uy, uz = _time_part(wt, nt, t)[:3]
    g0 = W_HEADER + W_TIME_COLS * nt
    for k in range(ng):
        r = g0 + W_GUST_COLS * k
        start, dur = wt[r], wt[r + 1]
        if start <= t <= start + dur:
            s = 0.5 * wt[r + 2] * (1.0 - math.cos(2.0 * math.pi * (t - start) / dur))
            ux += s * wt[r + 3]
            uy += s * wt[r + 4]
            uz += s * wt[r + 5]
    if n_p > 0:
        p0 = g0 + W_GUST_COLS * ng
        if n_p == 1 or z <= wt[p0]:
            return ux + wt[p0 + 1], uy + wt[p0 + 2], uz
        last = p0 + W_PROFILE_COLS * (n_p - 1)
        if z >= wt[last]:
            return ux + wt[last + 1], uy + wt[last + 2], uz
        k = p0
        while wt[k + W_PROFILE_COLS] <= z:
            k += W_PROFILE_COLS
        w = (z - wt[k]) / (wt[k + W_PROFILE_COLS] - wt[k])
        ux += wt[k + 1] + w * (wt[k + W_PROFILE_COLS + 1] - wt[k + 1])
        uy += wt[k + 2] + w * (wt[k + W_PROFILE_COLS + 2] - wt[k + 2])
    return ux, uy, uz


@jit
def wind_rate(wt: NDArray[np.float64], t: float, z: float, vz: float) -> tuple[float, float, float]:
    """Rate of change of the wind seen by a body at altitude z [m] climbing at vz [m/s]:
    DU/Dt = dU/dt + vz dU/dz [m/s^2] (Newman, Marine Hydrodynamics, 1977, sec. 4.13:
    the acceleration of the flow the body is immersed in, followed along the body's
    path). Between rows of a linear time part it is that row pair's slope; a jump of a
    rectangular gust is not in it (an impulse, applied at the driver's restart)."""
    nt, ng, n_p = int(wt[W_NT]), int(wt[W_NG]), int(wt[W_NP])
    ax, ay, az = _time_part(wt, nt, t)[3:]
    g0 = W_HEADER + W_TIME_COLS * nt
    for k in range(ng):
        r = g0 + W_GUST_COLS * k
        start, dur = wt[r], wt[r + 1]
        if start <= t <= start + dur:
            w = 2.0 * math.pi / dur
            rate = 0.5 * wt[r + 2] * w * math.sin(w * (t - start))
            ax += rate * wt[r + 3]
            ay += rate * wt[r + 4]
            az += rate * wt[r + 5]
    if n_p > 1:
        p0 = g0 + W_GUST_COLS * ng
        last = p0 + W_PROFILE_COLS * (n_p - 1)
        if wt[p0] < z < wt[last]:
            k = p0
            while wt[k + W_PROFILE_COLS] <= z:
                k += W_PROFILE_COLS
            dz = wt[k + W_PROFILE_COLS] - wt[k]
            ax += vz * (wt[k + W_PROFILE_COLS + 1] - wt[k + 1]) / dz
            ay += vz * (wt[k + W_PROFILE_COLS + 2] - wt[k + 2]) / dz
    return ax, ay, az


@jit
def wind_jump(wt: NDArray[np.float64], t: float) -> tuple[float, float, float]:
    """U(t) - U(t-) [m/s]: the jump of the time rows at t (a rectangular gust edge), zero
    where the wind is continuous."""
    n = int(wt[W_NT])
    b = W_HEADER
    for k in range(1, n):
        r = b + W_TIME_COLS * k
        if wt[r] == t and wt[r - W_TIME_COLS] == t:
            return (
                wt[r + 1] - wt[r - W_TIME_COLS + 1],
                wt[r + 2] - wt[r - W_TIME_COLS + 2],
                wt[r + 3] - wt[r - W_TIME_COLS + 3],
            )
    return 0.0, 0.0, 0.0
