"""Roots and outputs of the compiled Radau IIA(5) (sim/radau.py): its output loop
`advance`, and where in a step a root function changes sign.

A root is located as CVODE locates it, by the Illinois variant of regula falsi
(cvRootfind) on the step's interpolant, here the collocation polynomial; the state
returned at a root is where the root function has changed sign.
"""

import numpy as np
from numpy.typing import NDArray

from flighttrain.model.layout import F1, F2
from flighttrain.physics.jit import jit
from flighttrain.sim.radau import (
    EPS,
    I_N_ROOTS,
    NORMAL,
    ROOT_FAILURE,
    ROOT_RETURN,
    S_HD,
    S_T,
    S_T_OLD,
    TOO_MUCH_WORK,
    TSTOP_RETURN,
    Work,
    _dense,
    _g,
    step,
)  # fmt: skip


@jit
def _crossed(g0: float, g1: float, direction: int) -> bool:
    """A root between the values g0 and g1 in `direction` (g0 == 0: none; CVODE leaves a
    root function that starts at zero alone until it moves away)."""
    if g0 == 0.0 or not (g0 * g1 < 0.0 or g1 == 0.0):
        return False
    return direction == 0 or (g1 - g0) * direction > 0.0


@jit
def _strict(g_lo: F1, g_hi: F1, dirs: NDArray[np.int64]) -> bool:
    """Some root function changes sign strictly (not only to zero) in its direction."""
    for r in range(len(g_lo)):
        if g_lo[r] * g_hi[r] < 0.0 and _crossed(g_lo[r], g_hi[r], dirs[r]):
            return True
    return False


@jit
def _widest(g_lo: F1, g_hi: F1, dirs: NDArray[np.int64]) -> int:
    """The root function whose sign change lies nearest the low end (CVODE's imax), or
    -1 if none changes sign."""
    best, pick = -1.0, -1
    for r in range(len(g_lo)):
        if _crossed(g_lo[r], g_hi[r], dirs[r]):
            frac = abs(g_hi[r] / (g_hi[r] - g_lo[r]))
            if frac > best:
                best, pick = frac, r
    return pick


@jit
def _locate(wk: Work, n_roots: int, t_lo: float, t_hi: float) -> tuple[int, float]:
    """The earliest root in [t_lo, t_hi] on the polynomial wk.q, whose root values at the
    ends are wk.g_old and wk.g_new, by CVODE's Illinois iteration (cvRootfind) to its time
    tolerance 100 eps (|t| + |h|): (1, the time where the roots have changed sign, with
    wk.hits set), (0, t_hi) if there is none, or (ROOT_FAILURE, t_hi)."""
    ttol = 100 * EPS * (abs(t_hi) + abs(wk.s[S_HD]))
    g_lo, g_hi, g_mid = wk.g_lo[:n_roots], wk.g_new[:n_roots], wk.g_mid[:n_roots]
    dirs = wk.dirs[:n_roots]
    g_lo[:] = wk.g_old[:n_roots]
    pick = _widest(g_lo, g_hi, dirs)
    if pick < 0:
        return 0, t_hi
    alpha, side, side_before = 1.0, 0, -1
    # a root function exactly zero at the step's end and no sign change: the root is there
    while abs(t_hi - t_lo) > ttol and _strict(g_lo, g_hi, dirs):
        if side_before == side:  # the same side twice: weight the retained end
            alpha = alpha * 2.0 if side == 2 else alpha * 0.5
        else:
            alpha = 1.0
        t_mid = t_hi - (t_hi - t_lo) * g_hi[pick] / (g_hi[pick] - alpha * g_lo[pick])
        width = abs(t_hi - t_lo) / ttol
        inward = 0.1 if width > 5.0 else 0.5 / width
        if abs(t_mid - t_lo) < 0.5 * ttol:
            t_mid = t_lo + inward * (t_hi - t_lo)
        if abs(t_hi - t_mid) < 0.5 * ttol:
            t_mid = t_hi - inward * (t_hi - t_lo)
        _dense(wk, t_mid, wk.tmp)
        if not _g(wk, t_mid, wk.tmp, g_mid):
            return ROOT_FAILURE, t_hi
        side_before = side
        low = _widest(g_lo, g_mid, dirs)
        if low >= 0:  # the sign changes in (t_lo, t_mid], or is zero at t_mid
            t_hi, pick, side = t_mid, low, 1
            g_hi[:] = g_mid
        else:
            t_lo, side = t_mid, 2
            g_lo[:] = g_mid
    for r in range(n_roots):
        wk.hits[r] = 1 if _crossed(g_lo[r], g_hi[r], dirs[r]) else 0
    return 1, t_hi


@jit
def _sample(wk: Work, t: float, t_out: F1, y_out: F2, k: int) -> None:
    """Row k: the state at t in the last step, the step's own end at its end, else its
    collocation polynomial."""
    t_out[k] = t
    if t == wk.s[S_T]:
        y_out[k, :] = wk.y
    else:
        _dense(wk, t, wk.tmp)
        y_out[k, :] = wk.tmp


@jit
def advance(
    wk: Work,
    outputs: F1,
    i: int,
    t_out: F1,
    y_out: F2,
    k: int,
    limit: int,
    t_stop: float,
) -> tuple[int, int, int, int]:
    """Integrate through outputs[i:] (the last is t_stop), storing each output reached in
    t_out[k], y_out[k] from the dense output, with at most `limit` steps: the contract of
    sim.output_loop.advance_outputs, with the same flags. At a root the row stored last
    is the root's time and state, and wk.hits names the roots."""
    s, iv = wk.s, wk.iv
    n_roots = iv[I_N_ROOTS]
    taken = 0
    while i < len(outputs):
        if outputs[i] <= s[S_T]:  # reached
            _sample(wk, outputs[i], t_out, y_out, k)
            k += 1
            i += 1
            if outputs[i - 1] >= t_stop:
                return i, k, TSTOP_RETURN, taken
            continue
        if taken >= limit:
            return i, k, TOO_MUCH_WORK, taken
        flag = step(wk, t_stop)
        if flag < 0:
            t_out[k], y_out[k, :] = s[S_T], wk.y
            return i, k + 1, flag, taken
        taken += 1
        if n_roots:
            found, t_root = ROOT_FAILURE, s[S_T]
            if _g(wk, s[S_T], wk.y, wk.g_new[:n_roots]):
                found, t_root = _locate(wk, n_roots, s[S_T_OLD], s[S_T])
            if found < 0:  # the last state whose root values are known
                t_out[k], y_out[k, :] = s[S_T_OLD], wk.y_old
                return i, k + 1, ROOT_FAILURE, taken
            if found:
                while i < len(outputs) and outputs[i] < t_root:
                    _sample(wk, outputs[i], t_out, y_out, k)
                    k += 1
                    i += 1
                _sample(wk, t_root, t_out, y_out, k)
                return i, k + 1, ROOT_RETURN, taken
            wk.g_old[:n_roots] = wk.g_new[:n_roots]
    return i, k, NORMAL, taken
