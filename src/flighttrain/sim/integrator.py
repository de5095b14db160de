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
    event: int | None  #: index of the event that stopped it
    message: str
    interrupted: bool = False  #: stopped by Ctrl-C (the last two rows are one sample)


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
    `close` (or on leaving a `with` block); every segment re-initialises them.

    Every event of a segment is terminal, located in the direction `directions[k]`
    (-1 falling, +1 rising, 0 either). A Ctrl-C (Python runs its handler, which sets
    `interrupted[0]`, when CVODE returns at the next output time) ends the segment there,
    so what was computed is kept. `progress(t)` is called after the output time at which
    every further PROGRESS_EVERY steps were done.
    """

    PROGRESS_EVERY = 2000

    def __init__(
        self,
        n: int,
        tol: Tolerances,
        bandwidth: tuple[int, int],
        counters: Counters,
        interrupted: list[bool] | None = None,
        progress: Callable[[float], None] | None = None,
    ) -> None:
        self.lib = lib = sd.library()
        self.callbacks = cb.compiled()
        self.tables = cb.Tables(n)
        self._counters = counters
        self._stop = interrupted if interrupted is not None else [False]
        self._progress = progress
        self._started = False
        self.ctx = ctypes.c_void_p()
        _check(lib.SUNContext_Create(0, ctypes.byref(self.ctx)), "SUNContext_Create")
        lib.SUNContext_ClearErrHandlers(self.ctx)  # failures come back as return flags
        self.y = lib.N_VNew_Serial(n, self.ctx)
        self.atol = lib.N_VNew_Serial(n, self.ctx)
        self.y_np = sd.vector_array(lib, self.y, n)
        sd.vector_array(lib, self.atol, n)[:] = tol.atol
        ml, mu = bandwidth
        self.a = lib.SUNBandMatrix(n, mu, ml, self.ctx)
        self.ls = lib.SUNLinSol_Band(self.y, self.a, self.ctx)
        self.mem = ctypes.c_void_p(lib.CVodeCreate(sd.CV_BDF, self.ctx))
        table = self.tables.table
        table[cb.M_NV_OFF], table[cb.M_BAND_OFF] = lib.nvector_data_offset, lib.band_data_offset
        table[cb.M_LDIM] = lib.SUNBandMatrix_LDim(self.a)
        table[cb.M_SMU] = lib.SUNBandMatrix_StoredUpperBandwidth(self.a)
        table[cb.M_ML], table[cb.M_MU] = ml, mu
        self._tol = tol
        self._free = weakref.finalize(
            self, _free, lib, self.mem, self.ls, self.a, self.y, self.atol, self.ctx
        )

    def _start(self, t0: float) -> None:
        """The first segment: CVodeInit and the settings that hold for the run."""
        lib, mem, tol = self.lib, self.mem, self._tol
        _check(lib.CVodeInit(mem, self.callbacks.rhs.address, t0, self.y), "CVodeInit")
        _check(lib.CVodeSetUserData(mem, self.tables.address), "CVodeSetUserData")
        _check(lib.CVodeSVtolerances(mem, tol.rtol, self.atol), "CVodeSVtolerances")
        _check(lib.CVodeSetLinearSolver(mem, self.ls, self.a), "CVodeSetLinearSolver")
        _check(lib.CVodeSetJacFn(mem, self.callbacks.jacobian.address), "CVodeSetJacFn")
        _check(lib.CVodeSetMaxOrd(mem, tol.max_order), "CVodeSetMaxOrd")
        _check(lib.CVodeSetMaxNumSteps(mem, tol.max_steps), "CVodeSetMaxNumSteps")
        _check(lib.CVodeSetMaxStep(mem, tol.max_step), "CVodeSetMaxStep")
        lib.CVodeSetNoInactiveRootWarn(mem)
        self._started = True

    def __enter__(self) -> "Solver":
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    def close(self) -> None:
        """Free the SUNDIALS objects (once; also done when the Solver is collected)."""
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
        lib, mem = self.lib, self.mem
        self.tables.bind(args, *events)
        self.y_np[:] = y0
        if not self._started:
            self._start(t0)
        else:
            _check(lib.CVodeReInit(mem, t0, self.y), "CVodeReInit")
        dirs = np.array(directions, dtype=np.intc)
        _check(lib.CVodeRootInit(mem, len(dirs), self.callbacks.root.address), "CVodeRootInit")
        if len(dirs):
            _check(lib.CVodeSetRootDirection(mem, dirs.ctypes.data_as(_INT_P)), "root direction")
        _check(lib.CVodeSetStopTime(mem, t_stop), "CVodeSetStopTime")
        self._counters.segments += 1
        inside = times[(times > t0) & (times < t_stop)]
        try:
            return self._advance([*inside.tolist(), t_stop], t0, t_stop, len(dirs))
        finally:
            self._count()

    def _steps(self) -> int:
        n = ctypes.c_long()
        self.lib.CVodeGetNumSteps(self.mem, ctypes.byref(n))
        return n.value

    def _count(self) -> None:
        """Add the segment's work to the counters (CVODE resets its own at a restart)."""
        lib, c, n = self.lib, self._counters, ctypes.c_long()
        c.steps += self._steps()
        lib.CVodeGetNumRhsEvals(self.mem, ctypes.byref(n))
        c.rhs_evaluations += n.value
        lib.CVodeGetNumJacEvals(self.mem, ctypes.byref(n))
        c.jacobian_evaluations += n.value

    def _advance(self, outputs: list[float], t0: float, t_stop: float, n_ev: int) -> Advance:
        lib = self.lib
        t_out = np.empty(len(outputs) + 1)
        y_out = np.empty((len(outputs) + 1, len(self.y_np)))
        k = 0
        t_ret = ctypes.c_double(t0)
        event: int | None = None
        ok, message, interrupted = True, "", False
        every, base = self.PROGRESS_EVERY, self._counters.steps
        reported = base // every
        for tout in outputs:
            flag = lib.CVode(self.mem, tout, self.y, ctypes.byref(t_ret), sd.CV_NORMAL)
            t_out[k], y_out[k] = t_ret.value, self.y_np
            k += 1
            if flag < 0:
                ok, message = False, sd.MESSAGES.get(flag, f"CVODE flag {flag}")
                break
            if flag == sd.CV_ROOT_RETURN:
                found = np.zeros(n_ev, dtype=np.intc)
                lib.CVodeGetRootInfo(self.mem, found.ctypes.data_as(_INT_P))
                event = int(np.flatnonzero(found)[0])
                break
            if flag == sd.CV_TSTOP_RETURN or tout >= t_stop:
                break
            if self._stop[0]:  # that sample is kept; the run stops where it was taken
                t_out[k], y_out[k] = t_out[k - 1], y_out[k - 1]
                k += 1
                interrupted = True
                break
            if self._progress is not None and (base + self._steps()) // every > reported:
                reported = (base + self._steps()) // every
                self._progress(t_ret.value)
        return Advance(t_out[:k], y_out[:k], ok, event, message, interrupted)


def _free(
    lib: sd.Library, mem: ctypes.c_void_p, ls: int, a: int, y: int, atol: int, ctx: ctypes.c_void_p
) -> None:
    lib.CVodeFree(ctypes.byref(mem))
    lib.SUNLinSolFree(ls)
    lib.SUNMatDestroy(a)
    lib.N_VDestroy(y)
    lib.N_VDestroy(atol)
    lib.SUNContext_Free(ctypes.byref(ctx))


def _check(flag: int, what: str) -> None:
    if flag < 0:
        raise sd.SundialsError(f"{what} failed: {sd.MESSAGES.get(flag, f'flag {flag}')}")
