"""The one wrapper around the stiff integrator: SUNDIALS CVODE (BDF, orders 1-5, the
method family of MATLAB's ode15s that the paper used) with a band linear solver fed by
the analytic Jacobian and CVODE's own root finding.

CVODE is driven through its C API (sim/sundials.py) and calls the compiled callbacks of
sim/callbacks.py directly, so no Python runs inside an integration step. A run has one
`Solver`; each of its segments is a restart (`Solver.run` re-initialises CVODE at the
segment's start): discontinuities (cut links, inflation knots, controller ticks) end a
segment and the driver opens a new one from the state there, so the BDF history never
spans a kink.
"""

import ctypes
import weakref
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from flighttrain.sim import callbacks as cb
from flighttrain.sim import sundials as sd

_INT_P = ctypes.POINTER(ctypes.c_int)


@dataclass
class Counters:
    """Work done by the integrator, summed over segments (CVODE's own counters)."""

    rhs_evaluations: int = 0
    jacobian_evaluations: int = 0
    steps: int = 0
    segments: int = 0


@dataclass(frozen=True)
class Advance:
    """What one `Solver.run` returned: the states at the requested output times it
    reached, then the state where it stopped (t_stop, an event, an interrupt or a
    failure)."""

    t: NDArray[np.float64]  #: (n,) times after t0 [s]; the last is where it stopped
    y: NDArray[np.float64]  #: (n, n_states)
    ok: bool
    message: str
    interrupted: bool = False  #: stopped by Ctrl-C (the last row is where it stopped)
    #: indices of the events that stopped it, all at that time (two roots can meet)
    events: tuple[int, ...] = ()


@dataclass(frozen=True)
class Tolerances:
    """rtol and per-state atol."""

    rtol: float
    atol: NDArray[np.float64]
    max_step: float = 0.0
    max_steps: int = 2_000_000
    max_order: int = 2  #: BDF order limit (solver.max_order)


class Solver:
    """CVODE for one run of n states: the SUNDIALS objects are made once and freed by
    `close` (or on leaving a `with` block, or when the Solver is collected); every
    segment re-initialises them.

    Every event of a segment is terminal, located in the direction `directions[k]`
    (-1 falling, +1 rising, 0 either). A compiled loop calls CVode for each output time
    (`callbacks.advance_outputs`), for at most CHUNK steps in all; between two such
    calls the solver checks for a Ctrl-C (Python runs its handler, which sets
    `interrupted[0]`, only between C calls), for the run's step budget
    (`Tolerances.max_steps`) and calls `progress(t)` after every further PROGRESS_EVERY
    steps. An interrupt ends the segment there, so what was computed is kept; one seen
    at the end of a segment is the driver's to act on.
    """

    PROGRESS_EVERY = 2000
    #: steps per output-loop call (0.5-5 ms of work): how soon a Ctrl-C or the budget is seen
    CHUNK = 500

    def __init__(
        self,
        n: int,
        tol: Tolerances,
        bandwidth: tuple[int, int],
        counters: Counters,
        interrupted: list[bool] | None = None,
        progress: Callable[[float], None] | None = None,
    ) -> None:
        if len(tol.atol) != n:
            raise ValueError(f"atol has {len(tol.atol)} entries for {n} states")
        self.lib = lib = sd.library()
        self.callbacks = cb.compiled()
        self.tables = cb.Tables(n)
        self._counters = counters
        self._stop = interrupted if interrupted is not None else [False]
        self._progress = progress
        self._started = False
        #: the output loop's C entry points, and its scratch for t and the step count
        self._fns = np.zeros(cb.F_SIZE, dtype=np.int64)
        for k, name in ((cb.F_CVODE, "CVode"), (cb.F_GET_STEPS, "CVodeGetNumSteps"),
                        (cb.F_SET_MAX_STEPS, "CVodeSetMaxNumSteps"),
                        (cb.F_GET_TIME, "CVodeGetCurrentTime")):  # fmt: skip
            self._fns[k] = ctypes.cast(getattr(lib, name), ctypes.c_void_p).value or 0
        self._tret = np.zeros(2)
        self._count_buf = np.zeros(1, dtype=np.int64)
        self._tol = tol
        h = self._handles = _Handles()
        self._free = weakref.finalize(self, _free, lib, h)  # whatever gets made is freed
        _check(lib.SUNContext_Create(0, ctypes.byref(h.ctx)), "SUNContext_Create")
        lib.SUNContext_ClearErrHandlers(h.ctx)  # failures come back as return flags
        h.y = _made(lib.N_VNew_Serial(n, h.ctx), "N_VNew_Serial")
        h.atol = _made(lib.N_VNew_Serial(n, h.ctx), "N_VNew_Serial")
        self.y_np = sd.vector_array(lib, h.y, n)
        sd.vector_array(lib, h.atol, n)[:] = tol.atol
        ml, mu = bandwidth
        h.a = _made(lib.SUNBandMatrix(n, mu, ml, h.ctx), "SUNBandMatrix")
        h.ls = _made(lib.SUNLinSol_Band(h.y, h.a, h.ctx), "SUNLinSol_Band")
        h.mem.value = _made(lib.CVodeCreate(sd.CV_BDF, h.ctx), "CVodeCreate")
        table = self.tables.table
        table[cb.M_NV_OFF], table[cb.M_BAND_OFF] = lib.nvector_data_offset, lib.band_data_offset
        table[cb.M_LDIM] = lib.SUNBandMatrix_LDim(h.a)
        table[cb.M_SMU] = lib.SUNBandMatrix_StoredUpperBandwidth(h.a)
        table[cb.M_ML], table[cb.M_MU] = ml, mu

    def _start(self, t0: float) -> None:
        """The first segment: CVodeInit and the settings that hold for the run."""
        lib, h, tol = self.lib, self._handles, self._tol
        mem = h.mem
        _check(lib.CVodeInit(mem, self.callbacks.rhs.address, t0, h.y), "CVodeInit")
        _check(lib.CVodeSetUserData(mem, self.tables.address), "CVodeSetUserData")
        _check(lib.CVodeSVtolerances(mem, tol.rtol, h.atol), "CVodeSVtolerances")
        _check(lib.CVodeSetLinearSolver(mem, h.ls, h.a), "CVodeSetLinearSolver", linear=True)
        _check(lib.CVodeSetJacFn(mem, self.callbacks.jacobian.address), "CVodeSetJacFn", True)
        _check(lib.CVodeSetMaxOrd(mem, tol.max_order), "CVodeSetMaxOrd")
        _check(lib.CVodeSetMaxStep(mem, tol.max_step), "CVodeSetMaxStep")
        lib.CVodeSetNoInactiveRootWarn(mem)
        self._started = True

    def __enter__(self) -> "Solver":
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    def close(self) -> None:
        """Free the SUNDIALS objects (once)."""
        self._free()

    def run(
        self,
        args: tuple[NDArray[np.float64], ...],
        events: tuple[NDArray[np.int64], NDArray[np.float64]],
        directions: list[int],
        t0: float,
        y0: NDArray[np.float64],
        times: NDArray[np.float64],
        t_stop: float,
    ) -> Advance:
        """One segment from (t0, y0) with model arguments `args` (`Model.args`) and the
        event rows `events` (`events.event_table`): integrate to t_stop, returning the
        state at each of `times` (those strictly between t0 and t_stop) on the way,
        stopping early at an event, an interrupt or a failure."""
        if not self._free.alive:
            raise sd.SundialsError("the solver is closed")
        if len(directions) != len(events[1]):
            raise ValueError(f"{len(events[1])} events but {len(directions)} directions")
        lib, h = self.lib, self._handles
        self.tables.bind(args, *events)
        self.y_np[:] = y0
        if not self._started:
            self._start(t0)
        else:
            _check(lib.CVodeReInit(h.mem, t0, h.y), "CVodeReInit")
        dirs = np.array(directions, dtype=np.intc)  # CVODE copies them
        root = self.callbacks.root.address
        _check(lib.CVodeRootInit(h.mem, len(dirs), root), "CVodeRootInit")
        if len(dirs):
            _check(lib.CVodeSetRootDirection(h.mem, dirs.ctypes.data_as(_INT_P)), "root direction")
        _check(lib.CVodeSetStopTime(h.mem, t_stop), "CVodeSetStopTime")
        self._counters.segments += 1
        inside = times[(times > t0) & (times < t_stop)]
        try:
            return self._advance(np.append(inside, t_stop), t0, len(dirs))
        finally:
            self._count()

    def _steps(self) -> int:
        n = ctypes.c_long()
        self.lib.CVodeGetNumSteps(self._handles.mem, ctypes.byref(n))
        return n.value

    def _count(self) -> None:
        """Add the segment's work to the counters (CVODE resets its own at a restart)."""
        lib, c, n, mem = self.lib, self._counters, ctypes.c_long(), self._handles.mem
        c.steps += self._steps()
        lib.CVodeGetNumRhsEvals(mem, ctypes.byref(n))
        c.rhs_evaluations += n.value
        lib.CVodeGetNumJacEvals(mem, ctypes.byref(n))
        c.jacobian_evaluations += n.value

    def _advance(self, outputs: NDArray[np.float64], t0: float, n_ev: int) -> Advance:
        """The output loop (`callbacks.advance_outputs`, compiled) in calls of at most
        CHUNK steps; between two, the step budget, the progress report and Ctrl-C."""
        mem, y = self._handles.mem.value, self._handles.y
        assert mem is not None and y is not None  # made in __init__, freed only by close
        t_out = np.empty(len(outputs) + 1)
        y_out = np.empty((len(outputs) + 1, len(self.y_np)))
        tret = self._tret
        tret[0] = t0
        hits: tuple[int, ...] = ()
        ok, message, interrupted = True, "", False
        every, budget = self.PROGRESS_EVERY, self._tol.max_steps
        steps = self._counters.steps
        reported = steps // every
        i = k = 0
        t_stop = float(outputs[-1])
        while i < len(outputs):
            i, k, flag, taken = cb.advance_outputs(
                self._fns, mem, y, self.y_np, tret, self._count_buf, outputs, i, t_out, y_out,
                k, max(0, min(self.CHUNK, budget - steps)), t_stop,
            )  # fmt: skip
            steps += taken
            if self._progress is not None and steps // every > reported:
                reported = steps // every
                self._progress(float(tret[0]))
            if flag == sd.CV_TOO_MUCH_WORK:  # a chunk of steps done, outputs left
                if steps >= budget:  # the run's budget is used up: stop where it got to
                    t_out[k], y_out[k] = tret[0], self.y_np
                    k += 1
                    ok, message = False, sd.MESSAGES[sd.CV_TOO_MUCH_WORK]
                    break
                if self._stop[0]:
                    t_out[k], y_out[k] = tret[0], self.y_np
                    k += 1
                    interrupted = True
                    break
                continue
            if flag < 0:
                ok, message = False, sd.MESSAGES.get(flag, f"CVODE flag {flag}")
                break
            if flag == sd.CV_ROOT_RETURN:
                found = np.zeros(n_ev, dtype=np.intc)
                self.lib.CVodeGetRootInfo(mem, found.ctypes.data_as(_INT_P))
                hits = tuple(int(e) for e in np.flatnonzero(found))
                break
            if flag == sd.CV_TSTOP_RETURN or i == len(outputs):
                break
        return Advance(t_out[:k], y_out[:k], ok, message, interrupted, hits)


class _Handles:
    """The SUNDIALS objects of a Solver (None until made)."""

    def __init__(self) -> None:
        self.ctx = ctypes.c_void_p()
        self.mem = ctypes.c_void_p()
        self.y: int | None = None
        self.atol: int | None = None
        self.a: int | None = None
        self.ls: int | None = None


def _free(lib: sd.Library, h: _Handles) -> None:
    if h.mem.value:
        lib.CVodeFree(ctypes.byref(h.mem))
    if h.ls:
        lib.SUNLinSolFree(h.ls)
    if h.a:
        lib.SUNMatDestroy(h.a)
    for v in (h.y, h.atol):
        if v:
            lib.N_VDestroy(v)
    if h.ctx.value:
        lib.SUNContext_Free(ctypes.byref(h.ctx))


def _made(handle: int | None, what: str) -> int:
    if not handle:
        raise sd.SundialsError(f"{what} returned NULL (out of memory?)")
    return handle


def _check(flag: int, what: str, linear: bool = False) -> None:
    """Raise on a negative return flag; `linear`: a CVLS function, whose flags differ."""
    if flag < 0:
        why = f"flag {flag}" if linear else sd.MESSAGES.get(flag, f"flag {flag}")
        raise sd.SundialsError(f"{what} failed: {why}")
