"""The one wrapper around the stiff integrator: SUNDIALS CVODE (BDF, orders 1-5, the
method family of MATLAB's ode15s that the paper used) with a band linear solver fed by
the analytic Jacobian and CVODE's own root finding.

CVODE is driven through its C API (sim/sundials.py) and calls the compiled callbacks of
sim/callbacks.py directly, so no Python runs inside an integration step. A `Segment` is
one restart: discontinuities (cut links, inflation knots) end a segment and the driver
opens a new one from the state there, so the BDF history never spans a kink.
"""

import ctypes
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from flighttrain.sim import callbacks as cb
from flighttrain.sim import sundials as sd


@dataclass
class Counters:
    """Work done by the integrator, summed over segments (CVODE's own counters)."""

    rhs_evaluations: int = 0
    jacobian_evaluations: int = 0
    steps: int = 0
    segments: int = 0


@dataclass(frozen=True)
class Advance:
    """What one `Segment.run` returned: the states at the requested output times it
    reached, then the state where it stopped (t_stop, an event or a failure)."""

    t: NDArray[np.float64]  #: (n,) times after t0 [s]; the last is where it stopped
    y: NDArray[np.float64]  #: (n, n_states)
    ok: bool
    event: int | None  #: index of the event that stopped it
    message: str


@dataclass(frozen=True)
class Tolerances:
    """rtol and per-state atol."""

    rtol: float
    atol: NDArray[np.float64]
    max_step: float = 0.0
    max_steps: int = 2_000_000
    max_order: int = 2  #: BDF order limit (solver.max_order)


class Segment:
    """One CVODE integration from (t0, y0) with fixed model arguments and events.

    `packed` (callbacks.pack) holds the segment's model tables and event rows; every
    event is terminal, located in the direction `directions[k]` (-1 falling, +1 rising,
    0 either). `run` asks CVODE for one output time after the other. A Ctrl-C (Python
    runs its handler, which sets `interrupted[0]`, when CVODE returns at the next output
    time) ends the run there as the pseudo-event `interrupt_index`, so what was computed
    is kept. `progress(t)` is called after the output time at which every further
    PROGRESS_EVERY steps were done.
    """

    PROGRESS_EVERY = 2000

    def __init__(
        self,
        packed: cb.Packed,
        t0: float,
        y0: NDArray[np.float64],
        tol: Tolerances,
        bandwidth: tuple[int, int],
        directions: list[int],
        counters: Counters,
        interrupted: list[bool] | None = None,
        progress: Callable[[float], None] | None = None,
    ) -> None:
        self._packed = packed
        self._t0 = t0
        self._y0 = np.array(y0, dtype=float)
        self._tol = tol
        self._bands = bandwidth
        self._directions = np.array(directions, dtype=np.intc)
        self._counters = counters
        self._stop = interrupted if interrupted is not None else [False]
        self._progress = progress
        self.interrupt_index = len(directions)  #: the `event` of an interrupted run
        counters.segments += 1

    def run(self, times: NDArray[np.float64], t_stop: float) -> Advance:
        """Integrate to t_stop, returning the state at each of `times` (those strictly
        between t0 and t_stop) on the way, stopping early at an event or a failure."""
        inside = times[(times > self._t0) & (times < t_stop)]
        with _Cvode(self, t_stop) as solver:
            return solver.advance([*inside.tolist(), t_stop], t_stop)


class _Cvode:
    """The SUNDIALS objects of one segment, freed on exit."""

    def __init__(self, seg: Segment, t_stop: float) -> None:
        self.lib = lib = sd.library()
        self.seg = seg
        n = len(seg._y0)
        self.ctx = ctypes.c_void_p()
        _check(lib.SUNContext_Create(0, ctypes.byref(self.ctx)), "SUNContext_Create")
        lib.SUNContext_ClearErrHandlers(self.ctx)  # failures come back as return flags
        self.y = lib.N_VNew_Serial(n, self.ctx)
        self.atol = lib.N_VNew_Serial(n, self.ctx)
        self.y_np = sd.vector_array(lib, self.y, n)
        self.y_np[:] = seg._y0
        sd.vector_array(lib, self.atol, n)[:] = seg._tol.atol
        ml, mu = seg._bands
        self.a = lib.SUNBandMatrix(n, mu, ml, self.ctx)
        self.ls = lib.SUNLinSol_Band(self.y, self.a, self.ctx)
        self.mem = ctypes.c_void_p(lib.CVodeCreate(sd.CV_BDF, self.ctx))
        table = seg._packed.table
        table[cb.M_NV_OFF], table[cb.M_BAND_OFF] = lib.nvector_data_offset, lib.band_data_offset
        table[cb.M_LDIM] = lib.SUNBandMatrix_LDim(self.a)
        table[cb.M_SMU] = lib.SUNBandMatrix_StoredUpperBandwidth(self.a)
        table[cb.M_ML], table[cb.M_MU] = ml, mu
        mem, tol, n_ev = self.mem, seg._tol, len(seg._directions)
        _check(lib.CVodeInit(mem, cb.rhs_callback.address, seg._t0, self.y), "CVodeInit")
        _check(lib.CVodeSetUserData(mem, seg._packed.address), "CVodeSetUserData")
        _check(lib.CVodeSVtolerances(mem, tol.rtol, self.atol), "CVodeSVtolerances")
        _check(lib.CVodeSetLinearSolver(mem, self.ls, self.a), "CVodeSetLinearSolver")
        _check(lib.CVodeSetJacFn(mem, cb.jacobian_callback.address), "CVodeSetJacFn")
        _check(lib.CVodeSetMaxOrd(mem, tol.max_order), "CVodeSetMaxOrd")
        _check(lib.CVodeSetMaxNumSteps(mem, tol.max_steps), "CVodeSetMaxNumSteps")
        _check(lib.CVodeSetMaxStep(mem, tol.max_step), "CVodeSetMaxStep")
        _check(lib.CVodeSetStopTime(mem, t_stop), "CVodeSetStopTime")
        if n_ev:
            _check(lib.CVodeRootInit(mem, n_ev, cb.root_callback.address), "CVodeRootInit")
            dirs = seg._directions.ctypes.data_as(ctypes.POINTER(ctypes.c_int))
            _check(lib.CVodeSetRootDirection(mem, dirs), "CVodeSetRootDirection")
            lib.CVodeSetNoInactiveRootWarn(mem)

    def __enter__(self) -> "_Cvode":
        return self

    def __exit__(self, *exc: object) -> None:
        self.count()
        lib = self.lib
        lib.CVodeFree(ctypes.byref(self.mem))
        lib.SUNLinSolFree(self.ls)
        lib.SUNMatDestroy(self.a)
        lib.N_VDestroy(self.y)
        lib.N_VDestroy(self.atol)
        lib.SUNContext_Free(ctypes.byref(self.ctx))

    def steps(self) -> int:
        n = ctypes.c_long()
        self.lib.CVodeGetNumSteps(self.mem, ctypes.byref(n))
        return n.value

    def count(self) -> None:
        lib, c, n = self.lib, self.seg._counters, ctypes.c_long()
        c.steps += self.steps()
        lib.CVodeGetNumRhsEvals(self.mem, ctypes.byref(n))
        c.rhs_evaluations += n.value
        lib.CVodeGetNumJacEvals(self.mem, ctypes.byref(n))
        c.jacobian_evaluations += n.value

    def advance(self, outputs: list[float], t_stop: float) -> Advance:
        seg, lib = self.seg, self.lib
        t_out = np.empty(len(outputs) + 1)
        y_out = np.empty((len(outputs) + 1, len(self.y_np)))
        k = 0
        t_ret = ctypes.c_double(seg._t0)
        event: int | None = None
        ok, message = True, ""
        every, base = seg.PROGRESS_EVERY, seg._counters.steps
        reported = base // every
        for tout in outputs:
            flag = lib.CVode(self.mem, tout, self.y, ctypes.byref(t_ret), sd.CV_NORMAL)
            t_out[k], y_out[k] = t_ret.value, self.y_np
            k += 1
            if flag < 0:
                ok, message = False, sd.MESSAGES.get(flag, f"CVODE flag {flag}")
                break
            if flag == sd.CV_ROOT_RETURN:
                found = np.zeros(len(seg._directions), dtype=np.intc)
                lib.CVodeGetRootInfo(self.mem, found.ctypes.data_as(ctypes.POINTER(ctypes.c_int)))
                event = int(np.flatnonzero(found)[0])
                break
            if flag == sd.CV_TSTOP_RETURN or tout >= t_stop:
                break
            if seg._stop[0]:  # that sample is kept; the run stops where it was taken
                t_out[k], y_out[k] = t_out[k - 1], y_out[k - 1]
                k += 1
                event = seg.interrupt_index
                break
            if seg._progress is not None and (base + self.steps()) // every > reported:
                reported = (base + self.steps()) // every
                seg._progress(t_ret.value)
        return Advance(t_out[:k], y_out[:k], ok, event, message)


def _check(flag: int, what: str) -> None:
    if flag < 0:
        raise sd.SundialsError(f"{what} failed: {sd.MESSAGES.get(flag, f'flag {flag}')}")
