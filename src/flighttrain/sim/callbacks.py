"""The compiled callbacks CVODE calls: right-hand side, Jacobian and root functions as
C functions (Numba cfuncs) around `forces.rhs`, `jacobian.jacobian` and
`events.segment_events`, so an evaluation costs the model's arithmetic and nothing else.

CVODE hands each callback its N_Vectors and one `user_data` pointer. That pointer is the
address of a flat int64 table (`Tables.table`, laid out by the M_* indices below) holding
the state count, the measured struct offsets, and the address and shape of every model
array and scratch array of the segment; the callbacks rebuild NumPy views of them
(`numba.carray`, no copy). The arrays themselves are held by `Tables`, which must
outlive the integration.
"""

import functools
from dataclasses import dataclass
from typing import Any

import numba
import numpy as np
from llvmlite import ir
from numba import carray, types
from numba.extending import intrinsic
from numpy.typing import NDArray

from flighttrain.model.forces import rhs
from flighttrain.model.jacobian import jacobian_add
from flighttrain.physics._jit import jit
from flighttrain.sim import sundials as sd
from flighttrain.sim.events import segment_events

M_N = 0  #: number of states
M_NV_OFF = 1  #: byte offset of the data pointer in a serial N_Vector's content
M_BAND_OFF = 2  #: byte offset of the data pointer in a band SUNMatrix's content
M_LDIM = 3  #: band storage: leading dimension
M_SMU = 4  #: band storage: stored upper bandwidth
M_ML = 5  #: lower bandwidth
M_MU = 6  #: upper bandwidth
M_JJ = 7  #: address of the dense (n, n) Jacobian scratch
M_N_EVENTS = 8
M_EV_INTS = 9  #: address of the event rows (n_events, 3) int64
M_EV_VALS = 10  #: address of the event values (n_events,)
M_EV_YA = 11  #: address of the events' attachment-copy scratch (n,)
M_EV_R = 12  #: address of the events' rotation scratch (3, 3)
M_ARGS = 16  #: then (address, rows, columns) of each model argument, in `rhs` order
N_ARGS = 16
M_SIZE = M_ARGS + 3 * N_ARGS

#: (dtype, ndim) of each model argument after (t, y, ydot) of `forces.rhs`
ARG_KINDS = (
    ("f8", 2), ("i8", 1), ("i8", 2), ("f8", 2), ("i8", 2), ("f8", 2), ("f8", 2), ("f8", 1),
    ("f8", 1), ("f8", 1), ("f8", 1), ("f8", 1), ("f8", 2), ("f8", 1), ("f8", 2), ("f8", 1),
)  # fmt: skip

_SIG_RHS = types.int32(types.float64, types.voidptr, types.voidptr, types.voidptr)
_SIG_JAC = types.int32(
    types.float64, types.voidptr, types.voidptr, types.voidptr, types.voidptr,
    types.voidptr, types.voidptr, types.voidptr,
)  # fmt: skip


def _pointer_typing(typingctx: Any, address: Any) -> Any:
    """The int64 `address` as a void pointer."""

    def codegen(context: Any, builder: Any, signature: Any, args: Any) -> Any:
        return builder.inttoptr(args[0], context.get_value_type(types.voidptr))

    return types.voidptr(types.int64), codegen


_pointer: Any = intrinsic(_pointer_typing)


@numba.njit(inline="always")
def _word(address: int, offset: int) -> int:
    """The 8-byte word at address + offset (offset a multiple of 8)."""
    return carray(_pointer(address), (offset // 8 + 1,), np.int64)[offset // 8]


@numba.njit(inline="always")
def _content_data(handle: Any, offset: int) -> Any:
    """The data pointer of a SUNDIALS object: its content's word at `offset`."""
    content = carray(handle, (1,), np.int64)[0]
    return _pointer(_word(content, offset))


@numba.njit(inline="always")
def _vector(handle: Any, meta: NDArray[np.int64]) -> NDArray[np.float64]:
    return carray(_content_data(handle, meta[M_NV_OFF]), (meta[M_N],), np.float64)


@numba.njit(inline="always")
def _f1(meta: NDArray[np.int64], k: int) -> NDArray[np.float64]:
    o = M_ARGS + 3 * k
    return carray(_pointer(meta[o]), (meta[o + 1],), np.float64)


@numba.njit(inline="always")
def _f2(meta: NDArray[np.int64], k: int) -> NDArray[np.float64]:
    o = M_ARGS + 3 * k
    return carray(_pointer(meta[o]), (meta[o + 1], meta[o + 2]), np.float64)


@numba.njit(inline="always")
def _i1(meta: NDArray[np.int64], k: int) -> NDArray[np.int64]:
    o = M_ARGS + 3 * k
    return carray(_pointer(meta[o]), (meta[o + 1],), np.int64)


@numba.njit(inline="always")
def _i2(meta: NDArray[np.int64], k: int) -> NDArray[np.int64]:
    o = M_ARGS + 3 * k
    return carray(_pointer(meta[o]), (meta[o + 1], meta[o + 2]), np.int64)


@numba.njit(inline="always")
def _args(m: NDArray[np.int64]) -> Any:
    """The model arguments as `ARG_KINDS` lays them out."""
    return (
        _f2(m, 0), _i1(m, 1), _i2(m, 2), _f2(m, 3), _i2(m, 4), _f2(m, 5), _f2(m, 6), _f1(m, 7),
        _f1(m, 8), _f1(m, 9), _f1(m, 10), _f1(m, 11), _f2(m, 12), _f1(m, 13), _f2(m, 14),
        _f1(m, 15),
    )  # fmt: skip


def _rhs_callback(t: float, y_v: Any, ydot_v: Any, user: Any) -> int:
    """CVRhsFn: ydot = f(t, y)."""
    m = carray(user, (M_SIZE,), np.int64)
    a = _args(m)
    rhs(
        t, _vector(y_v, m), _vector(ydot_v, m), a[0], a[1], a[2], a[3], a[4], a[5], a[6],
        a[7], a[8], a[9], a[10], a[11], a[12], a[13], a[14], a[15],
    )  # fmt: skip
    return 0


def _jacobian_callback(
    t: float, y_v: Any, fy_v: Any, jac_m: Any, user: Any, t1: Any, t2: Any, t3: Any
) -> int:
    """CVLsJacFn: the analytic Jacobian into the dense scratch, its band moved into
    CVODE's band matrix (column j holds rows j - mu .. j + ml at
    data[j * ldim + i - j + smu]) and zeroed in the scratch for the next call."""
    m = carray(user, (M_SIZE,), np.int64)
    n = m[M_N]
    a = _args(m)
    jj = carray(_pointer(m[M_JJ]), (n, n), np.float64)
    jacobian_add(
        t, _vector(y_v, m), jj, a[0], a[1], a[2], a[3], a[4], a[5], a[6], a[7], a[8], a[9],
        a[10], a[11], a[12], a[13], a[14], a[15],
    )  # fmt: skip
    ldim, smu, ml, mu = m[M_LDIM], m[M_SMU], m[M_ML], m[M_MU]
    band = carray(_content_data(jac_m, m[M_BAND_OFF]), (n * ldim,), np.float64)
    for j in range(n):
        base = j * ldim + smu - j
        for i in range(max(0, j - mu), min(n, j + ml + 1)):
            band[base + i] = jj[i, j]
            jj[i, j] = 0.0
    return 0


def _root_callback(t: float, y_v: Any, g_out: Any, user: Any) -> int:
    """CVRootFn: the segment's event functions g_k(y)."""
    m = carray(user, (M_SIZE,), np.int64)
    n_ev = m[M_N_EVENTS]
    if n_ev == 0:
        return 0
    a = _args(m)
    ints = carray(_pointer(m[M_EV_INTS]), (n_ev, 3), np.int64)
    vals = carray(_pointer(m[M_EV_VALS]), (n_ev,), np.float64)
    ya = carray(_pointer(m[M_EV_YA]), (m[M_N],), np.float64)
    r = carray(_pointer(m[M_EV_R]), (3, 3), np.float64)
    out = carray(g_out, (n_ev,), np.float64)
    segment_events(a, ints, vals, ya, r, _vector(y_v, m), out)
    return 0


# --- the output loop: CVode called from compiled code, once per output time ----------

_CV_NORMAL, _CV_TSTOP_RETURN = sd.CV_NORMAL, sd.CV_TSTOP_RETURN  # CVODE's, as sd declares them
_CV_ROOT_RETURN, _CV_TOO_MUCH_WORK = sd.CV_ROOT_RETURN, sd.CV_TOO_MUCH_WORK

F_CVODE = 0  #: `advance_outputs` entry points: address of CVode
F_GET_STEPS = 1  #: CVodeGetNumSteps
F_SET_MAX_STEPS = 2  #: CVodeSetMaxNumSteps
F_GET_TIME = 3  #: CVodeGetCurrentTime
F_SIZE = 4

_I8P = ir.IntType(8).as_pointer()
_F8P = ir.DoubleType().as_pointer()
_I32 = ir.IntType(32)


def _cvode_typing(
    typingctx: Any, fn: Any, mem: Any, tout: Any, y: Any, tret: Any, itask: Any
) -> Any:
    """int CVode(void *mem, sunrealtype tout, N_Vector yout, sunrealtype *tret, int itask),
    called at the address `fn`; pointers as int64 addresses."""

    def codegen(context: Any, builder: Any, signature: Any, args: Any) -> Any:
        f, m, t, v, r, task = args
        fnty = ir.FunctionType(_I32, [_I8P, ir.DoubleType(), _I8P, _F8P, _I32])
        call = builder.inttoptr(f, fnty.as_pointer())
        return builder.call(
            call,
            [builder.inttoptr(m, _I8P), t, builder.inttoptr(v, _I8P), builder.inttoptr(r, _F8P),
             builder.trunc(task, _I32)],
        )  # fmt: skip

    i8 = types.int64
    return types.int32(i8, i8, types.float64, i8, i8, i8), codegen


def _long_call_typing(typingctx: Any, fn: Any, mem: Any, value: Any) -> Any:
    """int f(void *mem, long value) at the address `fn`: CVodeSetMaxNumSteps; with an
    address as `value`, CVodeGetNumSteps (long *) and CVodeGetCurrentTime (double *): a
    pointer and a 64-bit integer pass alike on the x86-64 and AArch64 C conventions."""

    def codegen(context: Any, builder: Any, signature: Any, args: Any) -> Any:
        f, m, v = args
        fnty = ir.FunctionType(_I32, [_I8P, ir.IntType(64)])
        return builder.call(builder.inttoptr(f, fnty.as_pointer()), [builder.inttoptr(m, _I8P), v])

    return types.int32(types.int64, types.int64, types.int64), codegen


_cvode: Any = intrinsic(_cvode_typing)
_long_call: Any = intrinsic(_long_call_typing)


@jit
def _steps_taken(fns: NDArray[np.int64], mem: int, count: NDArray[np.int64]) -> int:
    _long_call(fns[F_GET_STEPS], mem, count.ctypes.data)
    return count[0]


@jit
def advance_outputs(
    fns: NDArray[np.int64],
    mem: int,
    y_handle: int,
    y: NDArray[np.float64],
    tret: NDArray[np.float64],
    count: NDArray[np.int64],
    outputs: NDArray[np.float64],
    i: int,
    t_out: NDArray[np.float64],
    y_out: NDArray[np.float64],
    k: int,
    limit: int,
    t_stop: float,
) -> tuple[int, int, int, int]:
    """Integrate through outputs[i:], storing each reached output in t_out[k], y_out[k]
    (y is the NumPy view of the N_Vector y_handle), with at most `limit` (>= 0) steps in
    all: CVode's own step limit is set to what is left before each call. Outputs that
    need no further step (at or before CVODE's internal time) are still taken once the
    steps are used up.

    Returns (i, k, flag, steps taken) after the first CVode flag that ends the loop: a
    failure (< 0), a root, the stop time, the last output, or the step limit
    (CV_TOO_MUCH_WORK, inside an output interval or between two). tret[0] and y then
    hold where CVODE is; tret[1] and count are scratch.
    """
    start = _steps_taken(fns, mem, count)
    allowed = -1
    flag = 0
    while i < len(outputs):
        left = limit - (_steps_taken(fns, mem, count) - start)
        if left <= 0:
            _long_call(fns[F_GET_TIME], mem, tret.ctypes.data + 8)  # into tret[1]
            if outputs[i] > tret[1]:
                flag = _CV_TOO_MUCH_WORK
                break
            left = 1  # CVode interpolates there without a step (0 would mean 500)
        if left != allowed:
            _long_call(fns[F_SET_MAX_STEPS], mem, left)
            allowed = left
        flag = _cvode(fns[F_CVODE], mem, outputs[i], y_handle, tret.ctypes.data, _CV_NORMAL)
        if flag == _CV_TOO_MUCH_WORK:
            break
        t_out[k] = tret[0]
        y_out[k, :] = y
        k += 1
        i += 1
        if flag < 0 or flag == _CV_ROOT_RETURN or flag == _CV_TSTOP_RETURN:
            break
        if outputs[i - 1] >= t_stop:
            break
    return i, k, flag, _steps_taken(fns, mem, count) - start


@dataclass(frozen=True)
class Callbacks:
    """The three C functions (Numba cfuncs: `.address` for CVODE, `.ctypes` to call)."""

    rhs: Any
    jacobian: Any
    root: Any


@functools.cache
def compiled() -> Callbacks:
    """The callbacks, compiled or loaded from Numba's cache at first use (not at import,
    so a command that never integrates does not pay for them)."""
    return Callbacks(
        numba.cfunc(_SIG_RHS, cache=True)(_rhs_callback),
        numba.cfunc(_SIG_JAC, cache=True)(_jacobian_callback),
        numba.cfunc(_SIG_RHS, cache=True)(_root_callback),
    )


def _address(a: NDArray[Any]) -> int:
    return int(a.__array_interface__["data"][0])


class Tables:
    """The user-data table the callbacks read and the scratch arrays it points to, for
    one run (n states); `bind` points it at a segment's model arguments and event rows,
    which it keeps alive until the next `bind`."""

    def __init__(self, n_states: int) -> None:
        self.table = np.zeros(M_SIZE, dtype=np.int64)
        self.jj = np.zeros((n_states, n_states))  # zero but for the band in use
        self.ya, self.r = np.zeros(n_states), np.zeros((3, 3))
        self.table[M_N] = n_states
        self.table[M_JJ] = _address(self.jj)
        self.table[M_EV_YA], self.table[M_EV_R] = _address(self.ya), _address(self.r)
        self._bound: tuple[Any, ...] = ()
        self.address = _address(self.table)

    def bind(
        self, args: tuple[NDArray[Any], ...], ints: NDArray[np.int64], vals: NDArray[np.float64]
    ) -> None:
        """Model arguments `args` (as `Model.args` gives them) and the event rows
        (`events.event_table`)."""
        if len(args) != N_ARGS:
            raise ValueError(f"{len(args)} model arguments, the callbacks take {N_ARGS}")
        table = self.table
        for k, (a, (dtype, ndim)) in enumerate(zip(args, ARG_KINDS, strict=True)):
            if a.dtype != np.dtype(dtype) or a.ndim != ndim or not a.flags.c_contiguous:
                raise TypeError(
                    f"model argument {k}: {a.dtype} {a.ndim}-d, expected {dtype} {ndim}-d"
                )
            o = M_ARGS + 3 * k
            table[o] = _address(a)
            table[o + 1 : o + 1 + ndim] = a.shape
        ints = np.ascontiguousarray(ints, dtype=np.int64).reshape(-1, 3)
        vals = np.ascontiguousarray(vals, dtype=float)
        table[M_N_EVENTS] = len(vals)
        table[M_EV_INTS], table[M_EV_VALS] = _address(ints), _address(vals)
        self._bound = (*args, ints, vals)
