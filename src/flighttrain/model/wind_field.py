"""The wind every aerodynamic force reads, W(t, z) (docs/model.md), compiled.

One flat array `wind_tab` packs three parts (built by `model.wind_setup.wind_table`;
its header columns W_* are named in model.layout):

    [n_time, n_gust, n_profile,
     n_time rows (t, U_x, U_y, U_z)       piecewise linear in t: rectangular gusts,
                                          turbulence and replayed series, summed;
                                          a jump is a pair of rows at one time
                                          (right-continuous; the driver restarts there)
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
    W_TIME_COLS,
)
from flighttrain.physics.jit import jit


def pack(
    time_rows: NDArray[np.float64],
    gust_rows: NDArray[np.float64],
    profile_rows: NDArray[np.float64],
) -> NDArray[np.float64]:
    """The flat wind table from its three parts (each may have zero rows)."""
    t = np.asarray(time_rows, dtype=float).reshape(-1, W_TIME_COLS)
    g = np.asarray(gust_rows, dtype=float).reshape(-1, W_GUST_COLS)
    p = np.asarray(profile_rows, dtype=float).reshape(-1, W_PROFILE_COLS)
    head = np.array([len(t), len(g), len(p)], dtype=float)
    return np.concatenate([head, t.ravel(), g.ravel(), p.ravel()])


@jit
def _time_part(wt: NDArray[np.float64], n: int, t: float) -> tuple[float, float, float]:
    """Piecewise-linear (t, U) rows starting at wt[W_HEADER], right-continuous."""
    if n == 0:
        return 0.0, 0.0, 0.0
    b = W_HEADER
    if n == 1 or t <= wt[b]:
        return wt[b + 1], wt[b + 2], wt[b + 3]
    last = b + W_TIME_COLS * (n - 1)
    if t >= wt[last]:
        return wt[last + 1], wt[last + 2], wt[last + 3]
    lo, hi = 0, n - 1  # rows with t_lo <= t < t_hi (bisection)
    while hi - lo > 1:
        mid = (lo + hi) // 2
        if wt[b + W_TIME_COLS * mid] <= t:
            lo = mid
        else:
            hi = mid
    a = b + W_TIME_COLS * lo
    c = a + W_TIME_COLS
    w = (t - wt[a]) / (wt[c] - wt[a])
    return (
        wt[a + 1] + w * (wt[c + 1] - wt[a + 1]),
        wt[a + 2] + w * (wt[c + 2] - wt[a + 2]),
        wt[a + 3] + w * (wt[c + 3] - wt[a + 3]),
    )


@jit
def wind(wt: NDArray[np.float64], t: float, z: float) -> tuple[float, float, float]:
    """Wind velocity (U_x, U_y, U_z) [m/s] at time t [s] and altitude z [m]."""
    nt, ng, n_p = int(wt[W_NT]), int(wt[W_NG]), int(wt[W_NP])
    ux, uy, uz = _time_part(wt, nt, t)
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
