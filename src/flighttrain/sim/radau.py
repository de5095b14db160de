"""Radau IIA of order 5, compiled: the three-stage, L-stable, stiffly accurate collocation
method of Hairer and Wanner (Solving Ordinary Differential Equations II, 2nd ed., 1996,
sec. IV.8, and their code RADAU5), for `solver.method = "radau5"`.

It is the algorithm of RADAU5 as scipy's `solve_ivp(method="Radau")` restates it (the
same constants, simplified Newton iteration on the transformed stages, third-order
embedded error estimate, Gustafsson's step-size predictor, Jacobian kept while the
Newton iteration converges fast), with three changes for this project's systems:
- the Newton matrices are band matrices, factored with partial pivoting (sim/band_lu.py);
- the system's callbacks are the C functions CVODE calls (sim/callback_api.py), called
  at their addresses from compiled code, so a step runs no Python;
- roots are located on the step's collocation polynomial by CVODE's Illinois iteration
  (sim/radau_roots.py, with the output loop).

The state between calls lives in a `Work` record of arrays, so an integration can stop
after any number of steps (a Ctrl-C, the step budget) and go on. Each segment restarts
the method (`start`): a fresh Jacobian, an initial step chosen as Hairer, Norsett and
Wanner (vol. I, sec. II.4) choose it, no predictor from the segment before.
"""

from typing import Any, NamedTuple

import numpy as np
from numpy.typing import NDArray

from flighttrain.model.layout import F1, F2
from flighttrain.physics.jit import jit
from flighttrain.sim import band_lu
from flighttrain.sim.native import call_d_p7, call_d_ppp

S6 = 6**0.5
#: the nodes c_i of Radau IIA(5) (Hairer and Wanner, Table IV.5.6)
C = np.array([(4 - S6) / 10, (4 + S6) / 10, 1.0])
#: the embedded error estimate's weights, divided by h (RADAU5: DD1, DD2, DD3)
E = np.array([-13 - 7 * S6, -13 + 7 * S6, -1.0]) / 3
#: the eigenvalues of A^-1: one real, one complex pair (sec. IV.8, eq. 8.16)
MU_REAL = 3 + 3 ** (2 / 3) - 3 ** (1 / 3)
MU_COMPLEX = 3 + 0.5 * (3 ** (1 / 3) - 3 ** (2 / 3)) - 0.5j * (3 ** (5 / 6) + 3 ** (7 / 6))
#: A = T diag(MU)^-1 T^-1 (RADAU5's T and TI)
T = np.array(
    [
        [0.09443876248897524, -0.14125529502095421, 0.03002919410514742],
        [0.25021312296533332, 0.20412935229379994, -0.38294211275726192],
        [1.0, 1.0, 0.0],
    ]
)
TI = np.array(
    [
        [4.17871859155190428, 0.32768282076106237, 0.52337644549944951],
        [-4.17871859155190428, -0.32768282076106237, 0.47662355450055044],
        [0.50287263494578682, -2.57192694985560522, 0.59603920482822492],
    ]
)
TI_COMPLEX = TI[1] + 1j * TI[2]
#: the collocation polynomial: y(t_old + x h) = y_old + sum_k (Z^T P)[:, k] x^(k+1)
P = np.array(
    [
        [13 / 3 + 7 * S6 / 3, -23 / 3 - 22 * S6 / 3, 10 / 3 + 5 * S6],
        [13 / 3 - 7 * S6 / 3, -23 / 3 + 22 * S6 / 3, 10 / 3 - 5 * S6],
        [1 / 3, -8 / 3, 10 / 3],
    ]
)
PT = np.ascontiguousarray(P.T)
NEWTON_MAXITER = 6
MIN_FACTOR = 0.2  #: the smallest step-size factor after a failed error test
MAX_FACTOR = 10.0  #: the largest step-size increase
EPS = float(np.finfo(float).eps)

# flags, as CVODE's (sim.sundials)
NORMAL, TSTOP_RETURN, ROOT_RETURN, TOO_MUCH_WORK = 0, 1, 2, -1
ERR_FAILURE, CONV_FAILURE, SETUP_FAILURE, RHS_FAILURE, ROOT_FAILURE = -3, -4, -6, -8, -12
OK, RECOVERABLE = 0, 1  #: a callback's outcome besides a failure flag

# the C addresses of `Work.fns`
A_RHS, A_JAC, A_ROOTS, A_USER, A_ARG, A_OUT, A_JMAT, A_TMP1, A_TMP2, A_TMP3 = range(10)
N_ADDRESSES = 10
# the floats of `Work.s`
(S_T, S_H, S_H_OLD, S_ERR_OLD, S_T_OLD, S_HD, S_RTOL, S_MAX_STEP, S_NEWTON_TOL, S_THET,
 S_QUOT1, S_QUOT2, S_H_LU) = range(13)  # fmt: skip
N_FLOATS = 13
#: RADAU5's WORK(3): the Newton contraction rate above which the Jacobian is recomputed
THET = 1e-3
#: RADAU5's WORK(5), WORK(6): a new step size h_new / h within [QUOT1, QUOT2] is not taken,
#: so the factored Newton matrices serve on (Hairer's values for systems whose
#: factorisation costs many right-hand sides, as here: docs/speed.md)
QUOT1, QUOT2 = 0.99, 2.0
# the integers of `Work.iv`
(I_STEPS, I_NFEV, I_NJEV, I_NLU, I_HAVE_SOL, I_CURRENT_JAC, I_LU_OK, I_ML, I_MU, I_JSMU,
 I_HAS_JAC, I_N_ROOTS, I_LU_ML, I_LU_MU) = range(14)  # fmt: skip
N_INTS = 14


class Work(NamedTuple):
    """The method's state and scratch for a system of n states (`work`)."""

    fns: NDArray[np.int64]  #: the callbacks' and SUNDIALS objects' addresses (A_*)
    s: F1  #: S_* floats
    iv: NDArray[np.int64]  #: I_* integers
    atol: F1  #: (n,) absolute tolerances
    y: F1  #: (n,) the state at s[S_T]
    f: F1  #: (n,) f(t, y)
    y_new: F1
    y_old: F1  #: where the dense output starts
    scale: F1
    err: F1
    tmp: F1
    arg: F1  #: the data of the N_Vector A_ARG: the y the callbacks are given
    out: F1  #: the data of the N_Vector A_OUT: their ydot
    z: F2  #: (3, n) the stages minus y
    w: F2  #: (3, n) the transformed stages
    fz: F2  #: (3, n) the stages' derivatives
    dw: F2  #: (3, n)
    q: F2  #: (3, n) the dense output's coefficients
    jac: F2  #: the data of the band SUNMatrix A_JMAT: the Jacobian
    m_re: F2  #: (n, 2 ml + mu + 1) the real Newton matrix's factors (band I_LU_ML, I_LU_MU)
    m_cx: NDArray[np.complex128]  #: the complex one's
    piv_re: NDArray[np.int64]
    piv_cx: NDArray[np.int64]
    b_cx: NDArray[np.complex128]  #: (n,)
    g_old: F1  #: root values where the last step began (n_roots,)
    g_new: F1
    g_lo: F1
    g_mid: F1
    dirs: NDArray[np.int64]  #: the direction each root is located in (-1, 0, +1)
    hits: NDArray[np.int64]  #: 1 for the roots found at the returned time


def work(n: int, ml: int, mu: int, jac: F2, jsmu: int, n_roots_max: int, has_jac: bool) -> Work:
    """Fresh state for n states whose Jacobian (band ml, mu) the callbacks write into
    `jac` (stored upper bandwidth jsmu); addresses and views of the callbacks' vectors
    are the caller's to fill in (fns, arg, out)."""
    ld = 2 * ml + mu + 1
    iv = np.zeros(N_INTS, dtype=np.int64)
    iv[I_ML], iv[I_MU], iv[I_JSMU], iv[I_HAS_JAC] = ml, mu, jsmu, int(has_jac)
    r = max(1, n_roots_max)
    s = np.zeros(N_FLOATS)
    s[S_THET], s[S_QUOT1], s[S_QUOT2] = THET, QUOT1, QUOT2
    vectors = ("atol", "y", "f", "y_new", "y_old", "scale", "err", "tmp", "arg", "out")
    arrays: dict[str, Any] = {name: np.zeros(n) for name in vectors}
    arrays.update({name: np.zeros((3, n)) for name in ("z", "w", "fz", "dw", "q")})
    arrays.update({name: np.zeros(r) for name in ("g_old", "g_new", "g_lo", "g_mid")})
    arrays.update({name: np.zeros(r, dtype=np.int64) for name in ("dirs", "hits")})
    return Work(
        fns=np.zeros(N_ADDRESSES, dtype=np.int64), s=s, iv=iv, jac=jac,
        m_re=np.zeros((n, ld)), m_cx=np.zeros((n, ld), dtype=np.complex128),
        piv_re=np.zeros(n, dtype=np.int64), piv_cx=np.zeros(n, dtype=np.int64),
        b_cx=np.zeros(n, dtype=np.complex128), **arrays,
    )  # fmt: skip


def internal_tolerances(rtol: float, atol: F1) -> tuple[float, F1]:
    """The tolerances the error estimate is held to, from the user's: RADAU5's
    transformation rtol' = 0.1 rtol^(2/3), atol' = atol rtol' / rtol (Hairer and Wanner,
    RADAU5, 1996). The estimate is of order 3 and the method of order 5, so this makes
    the global error track the user's rtol; scipy's Radau omits it."""
    inner = 0.1 * rtol ** (2 / 3)
    return inner, atol * (inner / rtol)


@jit
def _rms(x: F1) -> float:
    return float(np.sqrt(np.mean(x * x)))


@jit
def _f(wk: Work, t: float, v: F1, out: F1) -> int:
    """out = f(t, v) by the system's callback: OK; RECOVERABLE if it returned a positive
    flag or a value that is not finite (a smaller step may do); RHS_FAILURE if it returned
    a negative one (CVODE's convention, sim/callback_api.py)."""
    wk.arg[:] = v
    flag = call_d_ppp(wk.fns[A_RHS], t, wk.fns[A_ARG], wk.fns[A_OUT], wk.fns[A_USER])
    wk.iv[I_NFEV] += 1
    out[:] = wk.out
    if flag < 0:
        return RHS_FAILURE
    return OK if flag == 0 and np.all(np.isfinite(out)) else RECOVERABLE


@jit
def _g(wk: Work, t: float, v: F1, g: F1) -> bool:
    """g = the root functions at (t, v); False if the callback failed."""
    wk.arg[:] = v
    return call_d_ppp(wk.fns[A_ROOTS], t, wk.fns[A_ARG], g.ctypes.data, wk.fns[A_USER]) == 0


@jit
def _filled_band(wk: Work) -> tuple[int, int]:
    """The lower and upper bandwidth the Jacobian in wk.jac fills (its nonzero entries),
    within the declared one: a node chain's is 11 and 8 where 12 and 12 are declared."""
    ml, mu, jsmu = wk.iv[I_ML], wk.iv[I_MU], wk.iv[I_JSMU]
    n = len(wk.y)
    lower = upper = 0
    for j in range(n):
        for i in range(max(0, j - mu), min(n, j + ml + 1)):
            if wk.jac[j, jsmu + i - j] != 0.0:
                lower, upper = max(lower, i - j), max(upper, j - i)
    return lower, upper


@jit
def _jacobian(wk: Work, t: float) -> bool:
    """The Jacobian at (t, wk.y) into wk.jac: the system's, or by difference quotients
    of the right-hand side in groups of ml + mu + 1 columns (Curtis, Powell and Reid,
    1974), with the increment sqrt(eps) max(|y_j|, atol_j / rtol); then the band it
    fills (I_LU_ML, I_LU_MU), on which the Newton matrices are factored."""
    wk.jac[:, :] = 0.0
    wk.iv[I_NJEV] += 1
    ml, mu, smu = wk.iv[I_ML], wk.iv[I_MU], wk.iv[I_JSMU]
    if wk.iv[I_HAS_JAC]:
        wk.arg[:] = wk.y
        wk.out[:] = wk.f
        a = wk.fns
        flag = call_d_p7(
            a[A_JAC], t, a[A_ARG], a[A_OUT], a[A_JMAT], a[A_USER], a[A_TMP1], a[A_TMP2], a[A_TMP3]
        )
        if flag != 0:
            return False
        wk.iv[I_LU_ML], wk.iv[I_LU_MU] = _filled_band(wk)
        return True
    n = len(wk.y)
    width = ml + mu + 1
    rel = np.sqrt(EPS)
    for g in range(min(width, n)):
        wk.tmp[:] = wk.y
        for j in range(g, n, width):
            wk.tmp[j] += rel * max(abs(wk.y[j]), wk.atol[j] / wk.s[S_RTOL])
        if _f(wk, t, wk.tmp, wk.err) != OK:
            return False
        for j in range(g, n, width):
            inc = wk.tmp[j] - wk.y[j]
            for i in range(max(0, j - mu), min(n, j + ml + 1)):
                wk.jac[j, smu + i - j] = (wk.err[i] - wk.f[i]) / inc
    wk.iv[I_LU_ML], wk.iv[I_LU_MU] = _filled_band(wk)
    return True


@jit
def _factor(wk: Work, h: float) -> bool:
    """The Newton matrices MU_REAL / h I - J and MU_COMPLEX / h I - J, factored on the
    band J fills: an LU with partial pivoting keeps a band matrix's zeros outside its
    band (Golub and Van Loan, Matrix Computations, sec. 4.3), so wherever the factors
    are finite they and the solves are the same, for less work, as on the declared band
    (tests/sim/test_band_lu.py)."""
    jsmu, ml, mu = wk.iv[I_JSMU], wk.iv[I_LU_ML], wk.iv[I_LU_MU]  # `_jacobian` set the band
    n = len(wk.y)
    smu = ml + mu
    wk.m_re[:, :] = 0.0
    wk.m_cx[:, :] = 0.0
    for j in range(n):
        for i in range(max(0, j - mu), min(n, j + ml + 1)):
            v = -wk.jac[j, jsmu + i - j]
            wk.m_re[j, smu + i - j] = v
            wk.m_cx[j, smu + i - j] = v
        wk.m_re[j, smu] += MU_REAL / h
        wk.m_cx[j, smu] += MU_COMPLEX / h
    wk.iv[I_NLU] += 1
    wk.s[S_H_LU] = h
    ok = band_lu.factor(wk.m_re, ml, smu, wk.piv_re) == 0
    return ok and band_lu.factor(wk.m_cx, ml, smu, wk.piv_cx) == 0


@jit
def _dense(wk: Work, t: float, out: F1) -> None:
    """The last step's collocation polynomial at t (also outside the step: the predictor)."""
    x = (t - wk.s[S_T_OLD]) / wk.s[S_HD]
    out[:] = wk.y_old + x * (wk.q[0] + x * (wk.q[1] + x * wk.q[2]))


@jit
def _increment(wk: Work, t: float, h: float) -> float:
    """One simplified Newton increment of the transformed stages into wk.dw, from the
    stages wk.z and their transform wk.w: its scaled RMS norm; -1 if the right-hand side
    failed recoverably, -2 if not (Hairer and Wanner, sec. IV.8, eqs. 8.20-8.21)."""
    n = len(wk.y)
    ml, smu = wk.iv[I_LU_ML], wk.iv[I_LU_ML] + wk.iv[I_LU_MU]  # the factors' band
    m_re, m_cx = MU_REAL / h, MU_COMPLEX / h
    for s in range(3):
        wk.tmp[:] = wk.y + wk.z[s]
        status = _f(wk, t + C[s] * h, wk.tmp, wk.fz[s])
        if status != OK:
            return -1.0 if status == RECOVERABLE else -2.0
    for j in range(n):
        f0, f1, f2 = wk.fz[0, j], wk.fz[1, j], wk.fz[2, j]
        wk.err[j] = TI[0, 0] * f0 + TI[0, 1] * f1 + TI[0, 2] * f2 - m_re * wk.w[0, j]
        fc = TI_COMPLEX[0] * f0 + TI_COMPLEX[1] * f1 + TI_COMPLEX[2] * f2
        wk.b_cx[j] = fc - m_cx * (wk.w[1, j] + 1j * wk.w[2, j])
    band_lu.solve(wk.m_re, ml, smu, wk.piv_re, wk.err)
    band_lu.solve(wk.m_cx, ml, smu, wk.piv_cx, wk.b_cx)
    total = 0.0
    for j in range(n):
        wk.dw[0, j], wk.dw[1, j], wk.dw[2, j] = wk.err[j], wk.b_cx[j].real, wk.b_cx[j].imag
        for s in range(3):
            r = wk.dw[s, j] / wk.scale[j]
            total += r * r
    return float(np.sqrt(total / (3 * n)))


@jit
def _transform(a: F2, x: F2, out: F2) -> None:
    """out = a x for the (3, 3) matrix a and the (3, n) stages x."""
    for s in range(3):
        out[s] = a[s, 0] * x[0] + a[s, 1] * x[1] + a[s, 2] * x[2]


@jit
def _newton(wk: Work, t: float, h: float, tol: float) -> tuple[int, int, float]:
    """The simplified Newton iteration on the collocation system, from the stages in
    wk.z: (1 converged, 0 not, or RHS_FAILURE; iterations; contraction rate, -1 if not
    measured), stopped as soon as the rate predicts it will not converge in
    NEWTON_MAXITER (RADAU5's test)."""
    _transform(TI, wk.z, wk.w)
    old, rate = -1.0, -1.0
    for k in range(NEWTON_MAXITER):
        norm = _increment(wk, t, h)
        if norm < 0.0:
            return (0 if norm == -1.0 else RHS_FAILURE), k + 1, rate
        if old >= 0.0:
            rate = norm / old if old > 0.0 else 0.0
        if rate >= 0.0 and (rate >= 1.0 or rate ** (NEWTON_MAXITER - k) / (1 - rate) * norm > tol):
            return 0, k + 1, rate
        wk.w[:, :] = wk.w + wk.dw
        _transform(T, wk.w, wk.z)
        if norm == 0.0 or (rate >= 0.0 and rate / (1 - rate) * norm < tol):
            return 1, k + 1, rate
        old = norm
    return 0, NEWTON_MAXITER, rate


@jit
def _predict(h: float, h_old: float, err: float, err_old: float) -> float:
    """Gustafsson's step-size factor (Hairer and Wanner, sec. IV.8, eq. 8.25)."""
    if err_old < 0.0 or h_old <= 0.0 or err == 0.0:
        multiplier = 1.0
    else:
        multiplier = h / h_old * (err_old / err) ** 0.25
    return np.inf if err == 0.0 else min(1.0, multiplier) * err**-0.25


@jit
def start(wk: Work, t0: float, t_end: float) -> int:
    """A segment from (t0, wk.y): f, the Jacobian, the initial step, the root values."""
    s, iv = wk.s, wk.iv
    s[S_T] = t0
    rtol = s[S_RTOL]
    if _f(wk, t0, wk.y, wk.f) != OK:
        return RHS_FAILURE
    if not _jacobian(wk, t0):
        return SETUP_FAILURE
    iv[I_CURRENT_JAC], iv[I_LU_OK], iv[I_HAVE_SOL] = 1, 0, 0
    s[S_H_OLD], s[S_ERR_OLD] = -1.0, -1.0
    s[S_NEWTON_TOL] = max(10 * EPS / rtol, min(0.03, rtol**0.5))
    # the initial step (Hairer, Norsett and Wanner, vol. I, sec. II.4, for order 3)
    wk.scale[:] = wk.atol + np.abs(wk.y) * rtol
    span = t_end - t0
    d0, d1 = _rms(wk.y / wk.scale), _rms(wk.f / wk.scale)
    h0 = 1e-6 if d0 < 1e-5 or d1 < 1e-5 else 0.01 * d0 / d1
    h0 = min(h0, span)
    wk.tmp[:] = wk.y + h0 * wk.f
    if _f(wk, t0 + h0, wk.tmp, wk.err) != OK:
        return RHS_FAILURE
    d2 = _rms((wk.err - wk.f) / wk.scale) / h0
    h1 = max(1e-6, h0 * 1e-3) if d1 <= 1e-15 and d2 <= 1e-15 else (0.01 / max(d1, d2)) ** 0.25
    h = min(100 * h0, h1, span)
    s[S_H] = min(h, s[S_MAX_STEP]) if s[S_MAX_STEP] > 0.0 else h
    n_roots = iv[I_N_ROOTS]
    if n_roots and not _g(wk, t0, wk.y, wk.g_old[:n_roots]):
        return ROOT_FAILURE
    return NORMAL


@jit
def _predictor(wk: Work, t: float, h: float) -> None:
    """The stages' starting values: the last step's collocation polynomial extrapolated
    to t + c_i h, or zero at a segment's start."""
    if wk.iv[I_HAVE_SOL]:
        for k in range(3):
            _dense(wk, t + C[k] * h, wk.tmp)
            wk.z[k] = wk.tmp - wk.y
    else:
        wk.z[:, :] = 0.0


@jit
def _stages(wk: Work, t: float, h: float) -> tuple[int, int, float]:
    """The collocation system solved for a step h: (1 converged, 0 not, or a failure
    flag; iterations; rate). A Newton failure with an old Jacobian recomputes it once.
    Matrices factored for another h (a step cut to t_stop) are factored again."""
    iv = wk.iv
    _predictor(wk, t, h)
    wk.scale[:] = wk.atol + np.abs(wk.y) * wk.s[S_RTOL]
    while True:
        if not iv[I_LU_OK] or h != wk.s[S_H_LU]:
            if not _factor(wk, h):
                return 0, 0, -1.0
            iv[I_LU_OK] = 1
        converged, n_iter, rate = _newton(wk, t, h, wk.s[S_NEWTON_TOL])
        if converged != 0 or iv[I_CURRENT_JAC]:
            return converged, n_iter, rate
        if not _jacobian(wk, t):
            return SETUP_FAILURE, n_iter, rate
        iv[I_CURRENT_JAC], iv[I_LU_OK] = 1, 0
        _predictor(wk, t, h)


@jit
def _error(wk: Work, t: float, h: float, rejected: bool) -> float:
    """The embedded third-order error estimate of the step in wk.z, scaled RMS norm
    (RADAU5's ESTRAD: after a rejection or on a segment's first step, refined by one more
    solve); inf if that right-hand side failed recoverably, -1 if not."""
    ml, smu = wk.iv[I_LU_ML], wk.iv[I_LU_ML] + wk.iv[I_LU_MU]  # the factors' band
    rtol = wk.s[S_RTOL]
    for j in range(len(wk.y)):
        wk.fz[0, j] = (E[0] * wk.z[0, j] + E[1] * wk.z[1, j] + E[2] * wk.z[2, j]) / h
    wk.err[:] = wk.f + wk.fz[0]
    band_lu.solve(wk.m_re, ml, smu, wk.piv_re, wk.err)
    wk.scale[:] = wk.atol + np.maximum(np.abs(wk.y), np.abs(wk.y_new)) * rtol
    error = _rms(wk.err / wk.scale)
    if (rejected or not wk.iv[I_HAVE_SOL]) and error > 1.0:
        wk.tmp[:] = wk.y + wk.err
        status = _f(wk, t, wk.tmp, wk.err)
        if status != OK:
            return np.inf if status == RECOVERABLE else -1.0
        wk.err[:] = wk.err + wk.fz[0]
        band_lu.solve(wk.m_re, ml, smu, wk.piv_re, wk.err)
        error = _rms(wk.err / wk.scale)
    return error


@jit
def _accept(wk: Work, t: float, t_new: float, error: float, factor: float, jac: bool) -> int:
    """Take the step to t_new: the new state, f there, the Jacobian if the iteration was
    slow, the dense output, the next step size h * factor."""
    s, iv = wk.s, wk.iv
    if _f(wk, t_new, wk.y_new, wk.fz[1]) != OK:  # the state stays at t
        return RHS_FAILURE
    wk.y_old[:] = wk.y
    wk.y[:] = wk.y_new
    wk.f[:] = wk.fz[1]
    h = t_new - t
    # RADAU5 keeps at least 1e-2 as the last error: 0 (a state at rest) would stop the
    # predictor's step at 0
    s[S_H_OLD], s[S_ERR_OLD], s[S_H] = h, max(1e-2, error), h * factor
    s[S_T_OLD], s[S_HD], s[S_T] = t, h, t_new
    _transform(PT, wk.z, wk.q)  # Q = Z^T P, by rows
    iv[I_HAVE_SOL] = 1
    iv[I_STEPS] += 1
    if jac and not _jacobian(wk, t_new):
        return SETUP_FAILURE
    iv[I_CURRENT_JAC] = int(jac)
    return NORMAL


@jit
def step(wk: Work, t_stop: float) -> int:
    """One accepted step of at most t_stop - t (RADAU5's, as scipy's Radau._step_impl,
    with RADAU5's window [QUOT1, QUOT2] in which the step size is kept)."""
    s, iv = wk.s, wk.iv
    t = s[S_T]
    min_step = 10 * abs(np.nextafter(t, np.inf) - t)
    h_abs, h_old, err_old = s[S_H], s[S_H_OLD], s[S_ERR_OLD]
    if s[S_MAX_STEP] > 0.0 and h_abs > s[S_MAX_STEP]:
        h_abs, h_old, err_old = s[S_MAX_STEP], -1.0, -1.0
    elif h_abs < min_step:
        h_abs, h_old, err_old = min_step, -1.0, -1.0
    rejected = newton_failed = False
    while True:
        if h_abs < min_step:
            return CONV_FAILURE if newton_failed else ERR_FAILURE
        t_new = min(t + h_abs, t_stop)
        h = h_abs = t_new - t
        ok, n_iter, rate = _stages(wk, t, h)
        if ok < 0:
            return ok
        newton_failed = ok == 0
        if newton_failed:
            h_abs *= 0.5
            iv[I_LU_OK] = 0
            continue
        wk.y_new[:] = wk.y + wk.z[2]
        error = _error(wk, t, h, rejected)
        if error < 0.0:
            return RHS_FAILURE
        safety = 0.9 * (2 * NEWTON_MAXITER + 1) / (2 * NEWTON_MAXITER + n_iter)
        if error <= 1.0:
            break
        h_abs *= max(MIN_FACTOR, safety * _predict(h_abs, h_old, error, err_old))
        iv[I_LU_OK] = 0
        rejected = True
    jac = n_iter > 2 and rate > s[S_THET]
    factor = min(MAX_FACTOR, safety * _predict(h_abs, h_old, error, err_old))
    if rejected:  # RADAU5: no growth right after a rejection
        factor = min(factor, 1.0)
    if not jac and s[S_QUOT1] <= factor <= s[S_QUOT2]:
        factor = 1.0
    else:
        iv[I_LU_OK] = 0
    return _accept(wk, t, t_new, error, factor, jac)
