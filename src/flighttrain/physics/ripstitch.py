"""Ripstitch shock absorber laws (paper Sec. III, Fig. 4b; docs/model.md).

A ripstitch is a webbing folded and stitched with rows of thread. Pulled apart by the
elongation dx = l - l0 between its two ends [m], it first loads elastically
(stiffness k_e [N/m]) up to f_max [N], then tears: the force follows a zig-zag between
f_max and f_min with period dx_stitch [m] (each row loads to f_max and lets go to f_min),
for dx_max [m] of tearable length. Past that the fully deployed webbing is a stiff strap
(k_strap [N/m]). The area under the zig-zag is (f_min + f_max) / 2 per metre torn.

Two laws share that envelope:

- `zigzag` (the paper's, no internal state): F = envelope(dx). Unloading retraces the
  envelope, as if torn stitches re-stitched.
- `stateful`: the torn length is a state d (the largest elongation reached while
  tearing). Below d the webbing unloads and reloads along an elastic line of slope k_e
  from (d, envelope(d)) and does not tear again until dx passes d.

Both add a viscous damper c [N s/m] in parallel and never push (F >= 0).
Units: SI; every function returns (force [N], dF/d(dx) [N/m]).
"""

import math

from flighttrain.physics.jit import jit


@jit
def tear_start(f_max: float, k_e: float) -> float:
    """Elongation where the elastic loading line first reaches f_max [m]."""
    return f_max / k_e


@jit
def _zigzag(s: float, f_min: float, f_max: float, dx_stitch: float) -> tuple[float, float]:
    """Zig-zag force and slope at torn length s >= 0 into the tearing region."""
    frac = s / dx_stitch - math.floor(s / dx_stitch)
    drop = f_max - f_min
    slope = 2.0 * drop / dx_stitch
    if frac < 0.5:
        return f_max - 2.0 * drop * frac, -slope
    return f_max - 2.0 * drop * (1.0 - frac), slope


@jit
def envelope(
    dx: float,
    f_min: float,
    f_max: float,
    dx_stitch: float,
    dx_max: float,
    k_e: float,
    k_strap: float,
) -> tuple[float, float]:
    """Tearing envelope of paper Fig. 4b: elastic rise, zig-zag, then strap.

    The zig-zag starts at f_max at dx_e = f_max / k_e, falls linearly to f_min at half
    a period and rises back to f_max at the end of each period of dx_stitch.
    """
    if dx <= 0.0:
        return 0.0, 0.0
    dx_e = tear_start(f_max, k_e)
    if dx < dx_e:
        return k_e * dx, k_e
    s = dx - dx_e
    if s >= dx_max:
        f_end, _ = _zigzag(dx_max, f_min, f_max, dx_stitch)
        return f_end + k_strap * (s - dx_max), k_strap
    return _zigzag(s, f_min, f_max, dx_stitch)


@jit
def stateful(
    dx: float,
    torn: float,
    f_min: float,
    f_max: float,
    dx_stitch: float,
    dx_max: float,
    k_e: float,
    k_strap: float,
) -> tuple[float, float]:
    """Stateful law: the envelope at or beyond the torn state `torn` [m], else the
    elastic line of slope k_e through (torn, envelope(torn)), never below zero."""
    if dx >= torn:
        return envelope(dx, f_min, f_max, dx_stitch, dx_max, k_e, k_strap)
    f_d, _ = envelope(torn, f_min, f_max, dx_stitch, dx_max, k_e, k_strap)
    f = f_d + k_e * (dx - torn)
    if f <= 0.0:
        return 0.0, 0.0
    return f, k_e


@jit
def with_damper(spring: float, slope: float, rate: float, c: float) -> tuple[float, float, float]:
    """(force [N], dF/d(dx) [N/m], dF/d(rate) [N s/m]) with a parallel damper c, clipped
    at zero: a webbing does not push."""
    f = spring + c * rate
    if f <= 0.0 or (spring <= 0.0 and slope == 0.0):
        return 0.0, 0.0, 0.0
    return f, slope, c


def absorbed_per_metre(f_min: float, f_max: float) -> float:
    """Energy absorbed per metre torn along the zig-zag [J/m] = (f_min + f_max) / 2."""
    return 0.5 * (f_min + f_max)
