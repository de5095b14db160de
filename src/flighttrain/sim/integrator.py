"""The one wrapper around the stiff integrator, for any ODE dy/dt = f(t, y): SUNDIALS
CVODE (BDF, orders 1-5, the method family of MATLAB's ode15s that the paper used) with a
band linear solver fed by the system's Jacobian and CVODE's own root finding.

The solver knows nothing of flight trains. A `System` gives it the state count, the
band of the Jacobian and the C addresses of compiled callbacks (the contract is
sim/callback_api.py); each `Solver.run` integrates one segment with the caller's data
address for that segment. CVODE is driven through its C API (sim/sundials.py) and calls
the callbacks directly, and the output loop is compiled too (sim/output_loop.py), so no
Python runs inside an integration step. A run has one `Solver`; each segment is a
restart (CVODE re-initialised at the segment's start), so a caller ends a segment at
every discontinuity and the BDF history never spans a kink. The method-specific calls
all sit in `Solver`'s construction, `_start`, `run`, `_count` and the output loop's
entry points, so a second method (ARKODE's, whose calls have the same forms) can sit
beside BDF without touching any system; a third, the compiled Radau IIA(5) of
sim/radau.py, takes its own branch (`_run_radau`, `_chunk`) over the same SUNDIALS
vectors, band matrix and callbacks.
"""

import ctypes
import weakref
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from flighttrain.sim import arkode as ark
from flighttrain.sim import callback_api as api
from flighttrain.sim import output_loop as loop
from flighttrain.sim import radau, radau_roots
from flighttrain.sim import sundials as sd

_INT_P = ctypes.POINTER(ctypes.c_int)


@dataclass
class Counters:
    """Work done by the integrator, summed over segments (the method's own counters:
    CVODE's, ARKODE's or sim.radau's)."""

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
    #: "bdf" (CVODE), an ARKODE ESDIRK of sim.arkode.TABLES, or "radau5" (sim.radau)
    method: str = "bdf"


@dataclass(frozen=True)
class System:
    """An ODE for the solver: its size, the band of its Jacobian and the C addresses of
    its compiled callbacks (sim/callback_api.py; `cfunc.address`)."""

    size: int
    rhs: int  #: int rhs(t, y, ydot, user)
    bandwidth: tuple[int, int]  #: (lower, upper) bandwidth of the Jacobian
    jacobian: int | None = None  #: its band Jacobian; None: CVODE's difference quotients
    roots: int | None = None  #: its root functions; None: it has none


#: a method's name -> the prefix of its library's calls, and its step function
_PREFIX = {"bdf": ("CVode", "CVode"), **{m: ("ARKStep", "ARKStepEvolve") for m in ark.TABLES}}
#: the compiled Radau IIA(5) of sim.radau: SUNDIALS' vectors and band matrix, its own steps
RADAU = "radau5"
METHODS = (*_PREFIX, RADAU)


class Solver:
    """CVODE (or ARKODE, or sim.radau: `Tolerances.method`) for one run of a `System` of n
    states:
    the SUNDIALS objects are made once and freed by `close` (or on leaving a `with`
    block, or when the Solver is collected); every segment re-initialises them.

    Every root of a segment is terminal, located in the direction `directions[k]`
    (-1 falling, +1 rising, 0 either). A compiled loop calls CVode for each output time
    (`output_loop.advance_outputs`), for at most CHUNK steps in all; between two such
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
        system: System,
        tol: Tolerances,
        counters: Counters | None = None,
        interrupted: list[bool] | None = None,
        progress: Callable[[float], None] | None = None,
    ) -> None:
        n = system.size
        if len(tol.atol) != n:
            raise ValueError(f"atol has {len(tol.atol)} entries for {n} states")
        ml, mu = system.bandwidth
        if ml < 0 or mu < 0:
            raise ValueError(f"bandwidth {system.bandwidth}: must be >= 0")
        if tol.method not in METHODS:
            raise ValueError(f"method {tol.method!r}: one of {', '.join(METHODS)}")
        self._radau = tol.method == RADAU
        self.lib = lib = sd.library() if tol.method in ("bdf", RADAU) else ark.library()
        self._cvode = tol.method == "bdf"
        self._pre, step = _PREFIX.get(tol.method, _PREFIX["bdf"])
        self.system = system
        self.counters = self._counters = counters if counters is not None else Counters()
        self._stop = interrupted if interrupted is not None else [False]
        self._progress = progress
        self._started = False
        #: the output loop's C entry points, and its scratch for t and the step count
        self._fns = np.zeros(loop.F_SIZE, dtype=np.int64)
        for k, name in ((loop.F_STEP, step), (loop.F_GET_STEPS, self._pre + "GetNumSteps"),
                        (loop.F_SET_MAX_STEPS, self._pre + "SetMaxNumSteps"),
                        (loop.F_GET_TIME, self._pre + "GetCurrentTime")):  # fmt: skip
            self._fns[k] = lib.address(name)
        self._tret = np.zeros(2)
        self._count_buf = np.zeros(1, dtype=np.int64)
        self._tol = tol
        h = self._handles = _Handles(self._pre)
        self._free = weakref.finalize(self, _free, lib, h)  # whatever gets made is freed
        _check(lib.SUNContext_Create(0, ctypes.byref(h.ctx)), "SUNContext_Create")
        if self._cvode:  # failures come back as return flags (ARKODE's: ARKStepSetErrFile)
            lib.SUNContext_ClearErrHandlers(h.ctx)
        h.y = _made(lib.N_VNew_Serial(n, h.ctx), "N_VNew_Serial")
        h.atol = _made(lib.N_VNew_Serial(n, h.ctx), "N_VNew_Serial")
        self.y_np = sd.vector_array(lib, h.y, n)
        sd.vector_array(lib, h.atol, n)[:] = tol.atol
        h.a = _made(lib.SUNBandMatrix(n, mu, ml, h.ctx), "SUNBandMatrix")
        #: what the callbacks read through `user` (sim/callback_api.py)
        self.header = api.header_words(lib, n, h.a, ml, mu)
        if self._radau:
            self._work = self._radau_work(0)
            return
        h.ls = _made(lib.SUNLinSol_Band(h.y, h.a, h.ctx), "SUNLinSol_Band")
        if self._cvode:  # ARKStepCreate needs t0: the first segment's `_start`
            h.mem.value = _made(lib.CVodeCreate(sd.CV_BDF, h.ctx), "CVodeCreate")

    def _radau_work(self, n_roots: int) -> radau.Work:
        """sim.radau's state for this system, with room for n_roots root functions: the
        callbacks' y and ydot, three scratch vectors and the Jacobian are SUNDIALS' own
        objects, made once."""
        lib, h, n, system = self.lib, self._handles, self.system.size, self.system
        if not h.extra:
            h.extra = [_made(lib.N_VNew_Serial(n, h.ctx), "N_VNew_Serial") for _ in range(5)]
        assert h.a is not None  # made in __init__
        ml, mu = system.bandwidth
        smu = int(self.header[api.H_SMU])
        jac = sd.band_array(lib, h.a, n)
        wk = radau.work(n, ml, mu, jac, smu, n_roots, system.jacobian is not None)
        arg, out, *tmp = h.extra
        wk.fns[:] = [system.rhs, system.jacobian or 0, system.roots or 0,
                     self.header.ctypes.data, arg, out, h.a, *tmp]  # fmt: skip
        return wk._replace(arg=sd.vector_array(lib, arg, n), out=sd.vector_array(lib, out, n))

    def _call(self, name: str, *args: object, linear: bool = False) -> None:
        """The method's call `name` (CVode<name> or ARKStep<name>), its flag checked."""
        full = self._pre + name
        _check(getattr(self.lib, full)(self._handles.mem, *args), full, linear)

    def _start(self, t0: float) -> None:
        """The first segment: CVodeInit (ARKStepCreate) and the settings that hold for
        the run."""
        lib, h, tol, call = self.lib, self._handles, self._tol, self._call
        if self._cvode:
            _check(lib.CVodeInit(h.mem, self.system.rhs, t0, h.y), "CVodeInit")
            call("SetMaxOrd", tol.max_order)
        else:  # fully implicit: no explicit part
            h.mem.value = _made(
                lib.ARKStepCreate(None, self.system.rhs, t0, h.y, h.ctx), "ARKStepCreate"
            )
            call("SetErrFile", None)  # failures come back as return flags
            call("SetInterpolantType", ark.ARK_INTERP_LAGRANGE)
            call("SetTableName", ark.TABLES[tol.method].encode(), b"ARKODE_ERK_NONE")
            # the Newton matrix I - h gamma J rebuilt every step, not lagged over 20: with
            # the lagged one the stiff linear test (tests/sim/test_solver_problems.py) ends
            # 1e-6 off at rtol 1e-9, with it 6e-9
            call("SetLSetupFrequency", 1)
            # each stage's f(z) evaluated, not deduced from its Newton iterate
            # (ARKStepSetDeduceImplicitRhs, ARKODE's default): deduced, descent-fast took
            # 3.3 times fewer steps, but the Newton error it carries stopped ESDIRK5's
            # energy error near 3e-6 of m g l at any rtol (tests/sim/test_methods.py:
            # 1.5e-7 at rtol 1e-10 evaluated)
        call("SetUserData", self.header.ctypes.data)
        call("SVtolerances", tol.rtol, h.atol)
        call("SetLinearSolver", h.ls, h.a, linear=True)
        if self.system.jacobian is not None:
            call("SetJacFn", self.system.jacobian, linear=True)
        call("SetMaxStep", tol.max_step)
        getattr(lib, self._pre + "SetNoInactiveRootWarn")(h.mem)
        self._started = True

    def set_tolerances(self, tol: Tolerances) -> None:
        """New rtol and atol from the next segment on (a part left the system)."""
        if len(tol.atol) != self.system.size:
            raise ValueError(f"atol has {len(tol.atol)} entries for {self.system.size} states")
        self._tol, atol = tol, self._handles.atol
        assert atol is not None  # made in __init__
        sd.vector_array(self.lib, atol, self.system.size)[:] = tol.atol
        if self._started and not self._radau:
            self._call("SVtolerances", tol.rtol, atol)

    def __enter__(self) -> "Solver":
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    def close(self) -> None:
        """Free the SUNDIALS objects (once)."""
        self._free()

    def run(
        self,
        t0: float,
        y0: NDArray[np.float64],
        times: NDArray[np.float64],
        t_stop: float,
        data: int = 0,
        directions: list[int] | None = None,
    ) -> Advance:
        """One segment from (t0, y0): integrate to t_stop, returning the state at each
        of `times` (those strictly between t0 and t_stop) on the way, stopping early at
        a root, an interrupt or a failure. `data` is the address the callbacks read as
        `callback_api.data` during this segment (its memory must outlive the call);
        `directions[k]` the direction in which root k is located (-1 falling, +1
        rising, 0 either; one per root function value the system's `roots` writes,
        none without)."""
        if not self._free.alive:
            raise sd.SundialsError("the solver is closed")
        dirs = np.array(directions or [], dtype=np.intc)  # CVODE copies them
        if len(dirs) and self.system.roots is None:
            raise ValueError(f"{len(dirs)} root directions, but the system has no roots")
        lib, h = self.lib, self._handles
        self.header[api.H_DATA] = data
        self.header[api.H_NROOTS] = len(dirs)
        self.y_np[:] = y0
        if self._radau:
            return self._run_radau(t0, y0, times, t_stop, dirs)
        if not self._started:
            self._start(t0)
        elif self._cvode:
            _check(lib.CVodeReInit(h.mem, t0, h.y), "CVodeReInit")
        else:
            _check(lib.ARKStepReInit(h.mem, None, self.system.rhs, t0, h.y), "ARKStepReInit")
        self._call("RootInit", len(dirs), self.system.roots or 0)
        if len(dirs):
            self._call("SetRootDirection", dirs.ctypes.data_as(_INT_P))
        self._call("SetStopTime", t_stop)
        self._counters.segments += 1
        inside = times[(times > t0) & (times < t_stop)]
        try:
            return self._advance(np.append(inside, t_stop), t0, len(dirs))
        finally:
            self._count()

    def _run_radau(
        self,
        t0: float,
        y0: NDArray[np.float64],
        times: NDArray[np.float64],
        t_stop: float,
        dirs: NDArray[np.intc],
    ) -> Advance:
        """`run` by sim.radau: the segment's settings into its work record, a restart
        (`radau.start`), then the output loop."""
        if len(dirs) > len(self._work.dirs):
            self._work = self._radau_work(len(dirs))
        wk, tol = self._work, self._tol
        wk.y[:] = y0
        wk.s[radau.S_RTOL], wk.atol[:] = radau.internal_tolerances(tol.rtol, tol.atol)
        wk.s[radau.S_MAX_STEP] = tol.max_step
        wk.iv[radau.I_N_ROOTS] = len(dirs)
        wk.dirs[: len(dirs)] = dirs
        wk.iv[[radau.I_STEPS, radau.I_NFEV, radau.I_NJEV, radau.I_NLU]] = 0
        self._counters.segments += 1
        try:
            flag = radau.start(wk, t0, t_stop)
            if flag < 0:
                return Advance(np.array([t0]), y0[None, :].copy(), False, sd.MESSAGES[flag])
            inside = times[(times > t0) & (times < t_stop)]
            return self._advance(np.append(inside, t_stop), t0, len(dirs))
        finally:
            c, iv = self._counters, wk.iv
            c.steps += int(iv[radau.I_STEPS])
            c.rhs_evaluations += int(iv[radau.I_NFEV])
            c.jacobian_evaluations += int(iv[radau.I_NJEV])

    def _chunk(
        self,
        outputs: NDArray[np.float64],
        i: int,
        t_out: NDArray[np.float64],
        y_out: NDArray[np.float64],
        k: int,
        limit: int,
    ) -> tuple[int, int, int, int]:
        """At most `limit` steps of the method's output loop: (i, k, flag, steps); then
        self._tret[0] and self.y_np are where the method is."""
        t_stop = float(outputs[-1])
        if self._radau:
            wk = self._work
            out = radau_roots.advance(wk, outputs, i, t_out, y_out, k, limit, t_stop)
            if out[2] == sd.CV_ROOT_RETURN:  # where it stopped is the root, as CVODE's
                self._tret[0], self.y_np[:] = t_out[out[1] - 1], y_out[out[1] - 1]
            else:
                self._tret[0], self.y_np[:] = wk.s[radau.S_T], wk.y
            return out
        mem, y = self._handles.mem.value, self._handles.y
        assert mem is not None and y is not None  # made in __init__, freed only by close
        return loop.advance_outputs(
            self._fns, mem, y, self.y_np, self._tret, self._count_buf, outputs, i, t_out,
            y_out, k, limit, t_stop,
        )  # fmt: skip

    def _root_hits(self, n_ev: int) -> tuple[int, ...]:
        """The roots found at the time the method stopped at."""
        if self._radau:
            found: NDArray[np.int64] = self._work.hits[:n_ev]
        else:
            found = np.zeros(n_ev, dtype=np.intc)
            getattr(self.lib, self._pre + "GetRootInfo")(
                self._handles.mem, found.ctypes.data_as(_INT_P)
            )
        return tuple(int(e) for e in np.flatnonzero(found))

    def _steps(self) -> int:
        n = ctypes.c_long()
        getattr(self.lib, self._pre + "GetNumSteps")(self._handles.mem, ctypes.byref(n))
        return n.value

    def _count(self) -> None:
        """Add the segment's work to the counters (CVODE and ARKODE reset their own at a
        restart)."""
        lib, c, n, mem = self.lib, self._counters, ctypes.c_long(), self._handles.mem
        c.steps += self._steps()
        if self._cvode:
            lib.CVodeGetNumRhsEvals(mem, ctypes.byref(n))
        else:  # explicit and implicit part: only the implicit one is evaluated
            lib.ARKStepGetNumRhsEvals(mem, ctypes.byref(ctypes.c_long()), ctypes.byref(n))
        c.rhs_evaluations += n.value
        getattr(lib, self._pre + "GetNumJacEvals")(mem, ctypes.byref(n))
        c.jacobian_evaluations += n.value

    def _advance(self, outputs: NDArray[np.float64], t0: float, n_ev: int) -> Advance:
        """The output loop (`output_loop.advance_outputs`, compiled) in calls of at most
        CHUNK steps; between two, the step budget, the progress report and Ctrl-C."""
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
        while i < len(outputs):
            limit = max(0, min(self.CHUNK, budget - steps))
            i, k, flag, taken = self._chunk(outputs, i, t_out, y_out, k, limit)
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
                hits = self._root_hits(n_ev)
                break
            if flag == sd.CV_TSTOP_RETURN or i == len(outputs):
                break
        return Advance(t_out[:k], y_out[:k], ok, message, interrupted, hits)


class _Handles:
    """The SUNDIALS objects of a Solver (None until made)."""

    def __init__(self, prefix: str) -> None:
        self.prefix = prefix  #: "CVode" or "ARKStep": whose Free frees `mem`
        self.ctx = ctypes.c_void_p()
        self.mem = ctypes.c_void_p()
        self.y: int | None = None
        self.atol: int | None = None
        self.a: int | None = None
        self.ls: int | None = None
        self.extra: list[int] = []  #: sim.radau's vectors (the callbacks' y, ydot, scratch)


def _free(lib: sd.Library, h: _Handles) -> None:
    if h.mem.value:
        getattr(lib, h.prefix + "Free")(ctypes.byref(h.mem))
    if h.ls:
        lib.SUNLinSolFree(h.ls)
    if h.a:
        lib.SUNMatDestroy(h.a)
    for v in (h.y, h.atol, *h.extra):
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
