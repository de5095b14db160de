"""Build the flat wind table of `model.wind_field` from a scenario's `[wind]`.

Everything stochastic is generated here, once, with its seed (docs/model.md: never a
random number inside the right-hand side); the core only interpolates.
"""

import math

import numpy as np
from numpy.typing import NDArray

from flighttrain.model import wind_field as wf
from flighttrain.scenario.schema import MeanWind, Wind


def _profile_rows(mean: MeanWind) -> NDArray[np.float64]:
    """(z, U_x, U_y) rows of the mean wind; one row when it is constant."""
    z = [0.0] if mean.altitudes is None else list(mean.altitudes)
    n = len(z)
    speed = np.broadcast_to(np.asarray(mean.speed, dtype=float), (n,))
    az = np.radians(np.broadcast_to(np.asarray(mean.direction_deg, dtype=float), (n,)))
    rows = np.column_stack([z, speed * np.cos(az), speed * np.sin(az)])
    return rows if np.any(rows[:, 1:] != 0.0) else np.zeros((0, 3))


def _smooth_series(wind: Wind, t_end: float) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Times and (n, 3) velocities of the continuous, piecewise-linear parts: the
    Gauss-Markov turbulence and a replayed series, on the union of their knots."""
    parts: list[tuple[NDArray[np.float64], NDArray[np.float64]]] = []
    if wind.turbulence is not None:
        from flighttrain.wind.gauss_markov import generate

        tb = wind.turbulence
        dt = tb.dt or min(tb.correlation_time) / 20.0
        # samples at k dt up to floor(duration / dt): one more step reaches past t_end
        s = generate(tb.sigma, tb.correlation_time, dt, t_end + dt, tb.seed)
        parts.append((np.asarray(s.t), np.asarray(s.u)))
    if wind.series is not None:
        from flighttrain.wind.series import read_series

        s = read_series(wind.series)
        parts.append((np.asarray(s.t), np.asarray(s.u)))
    if not parts:
        return np.zeros(0), np.zeros((0, 3))
    times = np.unique(np.concatenate([p[0] for p in parts]))
    u = np.zeros((len(times), 3))
    for t, v in parts:
        for k in range(v.shape[1]):
            u[:, k] += np.interp(times, t, v[:, k])
    return times, u


def _rectangular(wind: Wind, t: float) -> NDArray[np.float64]:
    u = np.zeros(3)
    for g in wind.gusts:
        if g.shape == "rectangular" and g.start <= t < g.start + g.duration:
            d = np.asarray(g.direction, dtype=float)
            u += g.speed * d / np.linalg.norm(d)
    return u


def wind_table(wind: Wind, t_end: float) -> tuple[NDArray[np.float64], list[float]]:
    """(packed wind table, times the driver must restart at: the gusts' edges).

    The time rows sum the rectangular gusts, the turbulence and a replayed series on
    the union of their knots, so linear interpolation between rows is exact for the sum;
    a rectangular edge is a pair of rows at one time (left then right value). With the
    fluid-acceleration force on, the rows are interpolated by C1 cubic Hermite pieces
    instead (model.wind_field), through the same values."""
    rect = [g for g in wind.gusts if g.shape == "rectangular"]
    jumps = sorted({e for g in rect for e in (g.start, g.start + g.duration)})
    edges = sorted({e for g in wind.gusts for e in (g.start, g.start + g.duration)})
    times, smooth = _smooth_series(wind, t_end)
    knots = sorted(set(times.tolist()) | set(jumps) | ({0.0} if jumps else set()))
    rows = []
    for t in knots:
        base = (
            np.array([np.interp(t, times, smooth[:, k]) for k in range(3)]) if len(times) else 0.0
        )
        if t in jumps:
            left = _rectangular(wind, float(np.nextafter(t, -np.inf))) if t > 0.0 else None
            if left is not None:
                rows.append([t, *(base + left)])
        rows.append([t, *(base + _rectangular(wind, t))])
    gusts = []
    for g in wind.gusts:
        if g.shape == "one-minus-cosine":
            d = np.asarray(g.direction, dtype=float)
            gusts.append([g.start, g.duration, g.speed, *(d / np.linalg.norm(d))])
    table = wf.pack(
        np.array(rows, dtype=float).reshape(-1, 4),
        np.array(gusts, dtype=float).reshape(-1, 6),
        _profile_rows(wind.mean),
        # a bounded, continuous DU/Dt for the fluid-acceleration force (docs/model.md)
        smooth=wind.fluid_acceleration,
    )
    assert math.isfinite(float(table.sum()))
    return table, edges
