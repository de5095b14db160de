"""Compiled table look-ups for the numeric core: atmosphere and inflation (the wind is
model.wind_field).

Each returns the value and its slope so that rates (dV/dt, d rho/dt) are consistent
with the interpolant the forces use.
"""

import math

import numpy as np
from numpy.typing import NDArray

from flighttrain.model.layout import (
    A_DATA,
    A_DH,
    A_G0,
    A_H0,
    A_LNP,
    A_LNRHO,
    A_N,
    A_RADIUS,
    A_T,
)
from flighttrain.physics.jit import jit


def table_range(atm: NDArray[np.float64]) -> tuple[float, float]:
    """(lowest, highest) altitude [m] of an atmosphere table (environment.base)."""
    h0 = float(atm[A_H0])
    return h0, h0 + float(atm[A_DH]) * (float(atm[A_N]) - 1.0)


@jit
def atmosphere(
    atm: NDArray[np.float64], h: float
) -> tuple[float, float, float, float, float, float, float]:
    """Ambient (T [K], p [Pa], rho [kg/m^3], dT/dh, dlnp/dh, dlnrho/dh [1/m], g [m/s^2]).

    Linear in T, ln p, ln rho on the table's uniform grid; clamped at its ends (the
    driver stops a run that leaves the table). Gravity: uniform g0, or g0 (R/(R+h))^2
    when the table carries a planet radius.
    """
    n = int(atm[A_N])
    s = (h - atm[A_H0]) / atm[A_DH]
    if s < 0.0:
        s = 0.0
    if s > n - 1.0:
        s = n - 1.0
    k = int(s)
    if k > n - 2:
        k = n - 2
    w = s - k
    a = A_DATA + 3 * k
    b = a + 3
    inv_dh = 1.0 / atm[A_DH]
    temp = atm[a + A_T] + w * (atm[b + A_T] - atm[a + A_T])
    lnp = atm[a + A_LNP] + w * (atm[b + A_LNP] - atm[a + A_LNP])
    lnr = atm[a + A_LNRHO] + w * (atm[b + A_LNRHO] - atm[a + A_LNRHO])
    dtemp = (atm[b + A_T] - atm[a + A_T]) * inv_dh
    dlnp = (atm[b + A_LNP] - atm[a + A_LNP]) * inv_dh
    dlnr = (atm[b + A_LNRHO] - atm[a + A_LNRHO]) * inv_dh
    radius = atm[A_RADIUS]
    g = atm[A_G0]
    if radius > 0.0:
        g = g * (radius / (radius + h)) ** 2
    return temp, math.exp(lnp), math.exp(lnr), dtemp, dlnp, dlnr, g


@jit
def _bracket(tab: NDArray[np.float64], start: int, n: int, t: float) -> int:
    """Row lo in [start, start + n - 2] with tab[lo, 0] <= t < tab[lo + 1, 0] (bisection).

    The caller handles t outside the table's first and last times.
    """
    lo = start
    hi = start + n - 1
    while hi - lo > 1:
        mid = (lo + hi) // 2
        if tab[mid, 0] <= t:
            lo = mid
        else:
            hi = mid
    return lo


@jit
def piecewise_linear(tab: NDArray[np.float64], start: int, n: int, t: float) -> tuple[float, float]:
    """Value and slope of the table rows tab[start:start+n] = (t_k, v_k) at time t.

    Constant (slope 0) before the first and after the last knot. The knots are
    discontinuities of the slope: the driver restarts the integrator at each.
    """
    if n == 1 or t <= tab[start, 0]:
        return tab[start, 1], 0.0
    last = start + n - 1
    if t >= tab[last, 0]:
        return tab[last, 1], 0.0
    lo = _bracket(tab, start, n, t)
    slope = (tab[lo + 1, 1] - tab[lo, 1]) / (tab[lo + 1, 0] - tab[lo, 0])
    return tab[lo, 1] + slope * (t - tab[lo, 0]), slope
