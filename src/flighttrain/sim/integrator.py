"""The one wrapper around the third-party stiff integrator: SUNDIALS CVODE (BDF, orders
1-5, the method family of MATLAB's ode15s that the paper used) through scikit-sundae,
with a band linear solver fed by the analytic Jacobian and CVODE's own root finding.

Nothing else in flighttrain imports sksundae. A `Segment` is one restart: discontinuities
(cut links, inflation knots) end a segment and the driver opens a new one from the
state there, so the BDF history never spans a kink.
"""

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
import sksundae
from numpy.typing import NDArray

MAX_ORDER = 2
RhsFn = Callable[[float, NDArray[np.float64], NDArray[np.float64]], None]
JacFn = Callable[[float, NDArray[np.float64], NDArray[np.float64], NDArray[np.float64]], None]
EventFn = Callable[[float, NDArray[np.float64], NDArray[np.float64]], None]


@dataclass
class Counters:
    """Work done by the integrator, summed over segments."""

    rhs_evaluations: int = 0
    jacobian_evaluations: int = 0
    #: Internal steps, counted from CVODE's root-function calls: it evaluates them once at
    #: the end of every step, at every requested output time inside a step (not counted
    #: here: those calls come at exactly the requested time) and a few times while
    #: locating a root (counted: a few per event).
    steps: int = 0
    segments: int = 0


@dataclass(frozen=True)
class Advance:
    """What one call to `Segment.advance` returned."""

    t: float
    y: NDArray[np.float64]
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


class Segment:
    """One CVODE integration from (t0, y0) with fixed model arguments and events."""

    def __init__(
        self,
        fun: RhsFn,
        jac: JacFn,
        t0: float,
        y0: NDArray[np.float64],
        tol: Tolerances,
        bandwidth: tuple[int, int],
        events: EventFn,
        directions: list[int],
        counters: Counters,
    ) -> None:
        self._counters = counters
        self._target = t0
        self._t_stop = t0

        def counted_events(t: float, y: NDArray[np.float64], out: NDArray[np.float64]) -> None:
            # a call at exactly the requested output time is CVODE's interpolated check,
            # unless that time is also the stop time, where a real step ends
            if t != self._target or t == self._t_stop:
                counters.steps += 1
            events(t, y, out)

        n_events = len(directions)
        counted_events.terminal = [True] * n_events  # type: ignore[attr-defined]
        counted_events.direction = directions  # type: ignore[attr-defined]
        self._solver = sksundae.cvode.CVODE(
            fun,
            method="BDF",
            max_order=MAX_ORDER,
            jacfn=jac,
            linsolver="band",
            lband=bandwidth[0],
            uband=bandwidth[1],
            rtol=tol.rtol,
            atol=tol.atol,
            max_step=tol.max_step,
            max_num_steps=tol.max_steps,
            eventsfn=counted_events,
            num_events=n_events,
        )
        self._solver.init_step(t0, y0)
        counters.segments += 1
        self._seen = (0, 0)

    def advance(self, t: float, t_stop: float) -> Advance:
        """Integrate to t (never past t_stop), stopping early at an event or a failure."""
        self._target = t
        self._t_stop = t_stop
        r = self._solver.step(t, method="normal", tstop=t_stop)
        dn = (r.nfev - self._seen[0], r.njev - self._seen[1])
        self._seen = (r.nfev, r.njev)
        self._counters.rhs_evaluations += dn[0]
        self._counters.jacobian_evaluations += dn[1]
        t_out = float(np.atleast_1d(r.t)[-1])
        y_out = np.array(r.y, dtype=float).reshape(-1)
        event = None
        if r.status == 2 and r.i_events is not None:
            hits = np.flatnonzero(np.atleast_2d(r.i_events)[-1])
            event = int(hits[0]) if len(hits) else None
        return Advance(t=t_out, y=y_out, ok=bool(r.success), event=event, message=str(r.message))
