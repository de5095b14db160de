"""The driver: integrates a compiled model through its events and breakpoints.

It composes the integrator wrapper (`sim.integrator`), the event table (`sim.events`)
and a fixed output grid. The right-hand side never sees any of this: a cut link is a
changed `link_f` argument for the next segment, never a flag inside the model.

A discrete controller (`sim.control`) works the same way: its ticks are segment ends,
and at each one it writes the held torques into the next segment's ctl_f.
"""

import bisect
import signal
from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import NDArray

from flighttrain.model import layout as lay
from flighttrain.model.build import Model
from flighttrain.model.control_setup import control_array
from flighttrain.model.evaluations import gust_jump
from flighttrain.model.initial import initial_state
from flighttrain.model.lookup import table_range
from flighttrain.sim import contact_events as cse
from flighttrain.sim import detached as dt
from flighttrain.sim import events as ev
from flighttrain.sim import ripstitch_events as rse
from flighttrain.sim import topology as tp
from flighttrain.sim.callbacks import SegmentData, system
from flighttrain.sim.control import DiscreteController
from flighttrain.sim.integrator import Advance, Counters, Solver, Tolerances
from flighttrain.sim.timeline import T_EPS, Tables, Timeline


@dataclass
class EventRecord:
    """An event that happened: when, what, and why."""

    time: float
    name: str
    reason: str
    y: NDArray[np.float64]  #: the state at the event (located by the root finder)


@dataclass
class Run:
    """Everything the driver computed: samples, events, work, and how it ended."""

    t: NDArray[np.float64]
    y: NDArray[np.float64]  #: (n_samples, n_states)
    link_active: NDArray[np.bool_]  #: (n_samples, n_links)
    events: list[EventRecord] = field(default_factory=list)
    counters: Counters = field(default_factory=Counters)
    complete: bool = True
    message: str = "reached t_end"
    wall_time: float = 0.0
    #: (n_samples, n_links, 3): the ripstitch state columns (L_TORN, L_TEARING) and the
    #: unstretched length L_L0 in force
    link_state: NDArray[np.float64] = field(default_factory=lambda: np.zeros((0, 0, 3)))
    #: the controller table the run started with (model.control.CF_*); a discrete
    #: controller's held torques are in the tick log below, not here
    ctl_f: NDArray[np.float64] = field(default_factory=lambda: np.zeros(0))
    #: discrete controller ticks [s] (empty in continuous mode); the torques of tick i
    #: act on [control_times[i], control_times[i + 1])
    control_times: NDArray[np.float64] = field(default_factory=lambda: np.zeros(0))
    #: (n_ticks, 5) held torques: wheels 1-3, tau_theta, tau_phi [N m] (before the limits)
    control_torques: NDArray[np.float64] = field(default_factory=lambda: np.zeros((0, 5)))
    #: (n_ticks, 7) the estimator's output at each tick: quaternion (scalar first,
    #: G -> N) and angular velocity (G axes) [rad/s]
    control_estimates: NDArray[np.float64] = field(default_factory=lambda: np.zeros((0, 7)))
    #: the balloon table at the end (a timeline event may have started an inflation
    #: clock, B_T0; before that time the table reads as not started, so it holds for
    #: every sample)
    bal_f: NDArray[np.float64] = field(default_factory=lambda: np.zeros((0, 0)))
    #: (phase, start time [s]) of the flight phases (sim.timeline)
    phases: list[tuple[str, float]] = field(default_factory=list)
    #: (name, time [s], state) of every timeline event that fired, in order
    fired: list[tuple[str, float, NDArray[np.float64]]] = field(default_factory=list)
    #: (top node, time [s], states) of each released part integrated as its own system
    #: from then on (sim.detached), and the work of their solvers (not in `counters`)
    detached: list[tuple[str, float, int]] = field(default_factory=list)
    part_counters: Counters = field(default_factory=Counters)
    #: the contact pairs' located onsets, peaks and ends and the changes of their table
    #: (sim.contact_events); None without contact pairs
    contacts: cse.Contacts | None = None


#: link_f columns that change during a run and are saved with every sample: the
#: ripstitch state and the unstretched length (a stowed tether's grows at its deploy)
_STATE_COLS = [lay.L_TORN, lay.L_TEARING, lay.L_L0]


def bandwidth(model: Model) -> tuple[int, int]:
    """Lower and upper bandwidth of the Jacobian from the link topology
    (sim.topology.bandwidth)."""
    return tp.bandwidth(
        model.layout.node_offset, model.link_i, model.layout.chain_size, model.rigid,
        model.rigid_top, model.sphere,
    )  # fmt: skip


def tolerances(model: Model, counted: int | None = None) -> Tolerances:
    """Per-state absolute tolerances from the scenario (positions, velocities, phase),
    scaled for an error norm whose states with an error are `counted` of all (default:
    the chain's; see below)."""
    s = model.scenario.solver
    atol = np.empty(model.layout.size)
    for o in model.layout.node_offset:
        atol[o : o + 3] = s.atol_position
        atol[o + 3 : o + 6] = s.atol_velocity
    atol[model.layout.phase_index] = 1e-3  # a shedding phase error of 1 mrad is invisible
    if model.rigid:
        o = int(model.layout.node_offset[0])
        atol[o + lay.RS_QUAT : o + lay.RS_QUAT + 4] = s.atol_angle / 2.0  # |dq| = angle / 2
        atol[o + lay.RS_OMEGA : o + lay.RS_OMEGA + 3] = s.atol_angle
        atol[o + lay.RS_WHEEL_ANGLE : o + lay.RS_WHEEL_ANGLE + 3] = 1e3  # never read
        atol[o + lay.RS_WHEEL_RATE : o + lay.RS_WHEEL_RATE + 3] = 1e3 * s.atol_angle
        atol[o + lay.RS_THETA : o + lay.RS_PHI_RATE + 1] = s.atol_angle
    if model.rigid_top:
        o = int(model.layout.node_offset[-1])
        atol[o + lay.PS_QUAT : o + lay.PS_QUAT + 4] = s.atol_angle / 2.0
        atol[o + lay.PS_OMEGA : o + lay.PS_OMEGA + 3] = s.atol_angle
    if model.sphere >= 0:
        o = int(model.layout.node_offset[model.sphere])
        atol[o + lay.BS_QUAT : o + lay.BS_QUAT + 4] = s.atol_angle / 2.0
        atol[o + lay.BS_OMEGA : o + lay.BS_OMEGA + 3] = s.atol_angle
    # contact accumulators [N s, J]: atol_velocity, the impulse that moves 1 kg by it
    atol[model.layout.chain_size :] = s.atol_velocity
    # the error norm (CVODE's, ARKODE's) is an RMS over all states: n_acc accumulators
    # with no error (no contact) would shrink it by sqrt(chain / size) and loosen the
    # chain's test. Tolerances scaled by that factor keep the chain's test what it is
    # without contact
    # (and the states of a released part frozen in the train's system, `counted`)
    scale = np.sqrt((model.layout.chain_size if counted is None else counted) / model.layout.size)
    return Tolerances(
        rtol=s.rtol * scale, atol=atol * scale, max_step=s.max_step, max_steps=s.max_steps,
        max_order=s.max_order, method=s.method,
    )  # fmt: skip


def _watched(
    model: Model,
    topo: tp.Topology,
    tables: tuple[NDArray[np.float64], NDArray[np.float64]],
    contacts: cse.Contacts,
    t: float,
    y: NDArray[np.float64],
) -> list[ev.Event]:
    """Every root of a segment starting at (t, y) with the tables (link_f, bal_f) but
    the timeline's: topology, ripstitch, then contact."""
    link_f, bal_f = tables
    return [
        *tp.watched(model, topo, link_f),
        *rse.watched(link_f),
        *cse.watched(model, contacts, t, y, (link_f, bal_f)),
    ]


@dataclass
class _SegmentTables:
    """The model tables of one segment (what events and the controller change)."""

    link_f: NDArray[np.float64]
    ctl_f: NDArray[np.float64]
    bal_f: NDArray[np.float64]
    node_f: NDArray[np.float64]


def _event_values(
    model: Model,
    tables: _SegmentTables,
    t: float,
    y: NDArray[np.float64],
    watched: list[ev.Event],
) -> NDArray[np.float64]:
    """The root functions of `watched` at (t, y) (as the integrator sees them)."""
    out = np.zeros(len(watched))
    if watched:
        core = model.core(
            tables.link_f, tables.ctl_f, (0.0, 0.0), tables.bal_f, tables.node_f,
            events=ev.event_table(watched),
        )  # fmt: skip
        ev.event_values(t, y, core, out)
    return out


def _failure(
    model: Model, t: float, y: NDArray[np.float64], step: Advance, counters: Counters
) -> str | None:
    """Why the run cannot go on after `step` left the state (t, y), or None."""
    budget = model.scenario.solver.max_steps
    if counters.steps > budget or (not step.ok and "max_num_steps" in step.message):
        return f"step budget solver.max_steps = {budget} used up at t = {t:.6g} s"
    if not step.ok:
        return f"integration failed at t = {t:.6g} s: {step.message}"
    if not np.all(np.isfinite(y)):
        return f"state became non-finite at t = {t:.6g} s"
    if _first_bad(model, y[None, :]) is not None:
        h_lo, h_hi = table_range(model.atm)
        return f"altitude left the atmosphere table [{h_lo:g}, {h_hi:g}] m at t = {t:.6g} s"
    return None


def _first_bad(model: Model, y: NDArray[np.float64]) -> int | None:
    """Index of the first row of y that is non-finite or outside the atmosphere table."""
    h_lo, h_hi = table_range(model.atm)
    z = y[:, model.layout.node_offset + 2]
    bad = ~np.all(np.isfinite(y), axis=1) | (z.min(axis=1) < h_lo) | (z.max(axis=1) > h_hi)
    rows = np.flatnonzero(bad)
    return int(rows[0]) if len(rows) else None


def _reason(model: Model, event: ev.Event) -> str:
    if event.name in rse.REASONS:
        return f"{model.link_names[event.a]}: {rse.REASONS[event.name]}"
    why = tp.reason(model, event)
    assert why is not None, event.name
    return why


def _anchor_velocities(model: Model, t: float, y: NDArray[np.float64]) -> None:
    """Set each scheduled anchor's velocity to the one in force from t on (a restart
    at each change keeps the jump out of the integrator's history)."""
    for node, times, vels in model.anchor_schedule:
        k = int(np.searchsorted(times, t + _T_EPS, side="right")) - 1
        if k >= 0:
            o = int(model.layout.node_offset[node])
            y[o + 3 : o + 6] = vels[k]


def _renormalise(model: Model, y: NDArray[np.float64]) -> None:
    """Project the gondola's, the parachute's and a finite balloon's quaternions back onto
    |q| = 1 at a restart (docs/model.md)."""
    if model.rigid:
        o = int(model.layout.node_offset[0]) + lay.RS_QUAT
        y[o : o + 4] /= np.linalg.norm(y[o : o + 4])
    if model.rigid_top:
        o = int(model.layout.node_offset[-1]) + lay.PS_QUAT
        y[o : o + 4] /= np.linalg.norm(y[o : o + 4])
    if model.sphere >= 0:
        o = int(model.layout.node_offset[model.sphere]) + lay.BS_QUAT
        y[o : o + 4] /= np.linalg.norm(y[o : o + 4])


#: times closer than this are one time [s] (ticks that coincide with breakpoints)
_T_EPS = T_EPS


def _stops(model: Model, clock: DiscreteController | None) -> list[float]:
    """Segment ends: breakpoints, controller ticks and t_end, sorted; times within
    _T_EPS of each other are merged into the latest of them."""
    t_end = model.scenario.solver.t_end
    ticks = [] if clock is None else [float(s) for s in clock.times]
    out: list[float] = []
    for s in sorted([*model.breakpoints, *ticks, t_end]):
        if s <= _T_EPS or s > t_end:
            continue
        if out and s - out[-1] <= _T_EPS:
            out[-1] = s
        else:
            out.append(s)
    return out


def _next_stop(stops: list[float], t: float) -> float:
    """The first stop after t (a discrete controller makes thousands: bisect)."""
    i = bisect.bisect_right(stops, t + _T_EPS)
    return stops[min(i, len(stops) - 1)]


class _Integration:
    """One run in progress: the state, the tables in force, the samples and the log."""

    def __init__(
        self,
        model: Model,
        progress: Callable[[float], None] | None,
        y0: NDArray[np.float64] | None = None,
    ) -> None:
        solver = model.scenario.solver
        self.model = model
        self.progress = progress
        self.t_end = solver.t_end
        self.n_out = int(np.floor(self.t_end * solver.output_rate + 1e-9)) + 1
        self.t_grid = np.arange(self.n_out) / solver.output_rate
        self.t = 0.0
        self.y = initial_state(model) if y0 is None else np.array(y0, dtype=float)
        self.tabs = _SegmentTables(
            model.link_f.copy(), control_array(model, self.y), model.bal_f.copy(),
            model.node_f.copy(),
        )  # fmt: skip
        self.timeline = Timeline.of(model)
        self.topo = tp.topology(model)
        self.contacts = cse.Contacts.of(model)
        self.tol = tolerances(model)
        self.bands = bandwidth(model)
        #: the output samples in blocks: times, states, the link table in force
        self.chunks: list[tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64]]]
        self.chunks = []
        self.k_out = 0
        self.run = Run(
            t=np.zeros(0), y=np.zeros((0, len(self.y))), link_active=np.zeros((0, 0), dtype=bool)
        )
        self.run.ctl_f = self.tabs.ctl_f
        self.clock = DiscreteController.of(model, self.tabs.ctl_f)
        self.stops = _stops(model, self.clock)
        self.running = True
        self.edges_done: set[float] = set()  #: gust edges whose velocity jump is applied
        self.interrupted = [False]  #: set by Ctrl-C (SIGINT) while integrating
        self.parts: list[dt.Part] = []  #: released parts integrated on their own
        #: (active links, timeline events fired) when `detach` last looked for parts
        self.looked: tuple[bytes, int] | None = None
        self.solver = Solver(
            system(model.layout.size, self.bands), self.tol, self.run.counters,
            self.interrupted, self.progress,
        )  # fmt: skip
        self.add_stops(self.timeline.stops(self.tabs.bal_f))
        self.advance_timeline()  # what fires at t = 0 is in the first sample
        self.store_due()

    def add_stops(self, times: list[float]) -> None:
        """New segment ends (timeline arming times, inflation knots) after t."""
        for s in times:
            if self.t + _T_EPS < s <= self.t_end and all(abs(s - x) > _T_EPS for x in self.stops):
                bisect.insort(self.stops, s)

    def store_due(self) -> None:
        """Store the current state as every output sample due at or before t."""
        while self.k_out < self.n_out and self.t_grid[self.k_out] <= self.t + 1e-12:
            self.chunks.append((np.array([self.t]), self.y[None].copy(), self.tabs.link_f.copy()))
            self.k_out += 1
            if self.progress is not None and self.k_out > 1:
                self.progress(self.t)

    def store_rows(self, t: NDArray[np.float64], y: NDArray[np.float64]) -> None:
        """Store the states y at times t, a segment's samples at the next output times,
        as one block."""
        k, m = self.k_out, len(t)
        if m == 0:
            return
        if not np.array_equal(t, self.t_grid[k : k + m]):  # not on the grid: one by one
            for i in range(m):
                self.t, self.y = float(t[i]), y[i].copy()
                self.store_due()
            return
        self.chunks.append((t, y, self.tabs.link_f.copy()))
        self.k_out += m
        if self.progress is not None:
            self.progress(float(t[-1]))

    def state(self) -> NDArray[np.float64]:
        """The whole state at t: the train's, with each released part's own (every
        part is at t between segments)."""
        y = self.y.copy()
        for p in self.parts:
            y[p.states] = p.y
        return y

    def log(self, name: str, reason: str) -> None:
        self.run.events.append(EventRecord(self.t, name, reason, self.state()))

    def advance_timeline(self, hit: tuple[int, int] | None = None) -> None:
        """Fire what the timeline says is due at t; log it; new tables and stops."""
        tl = self.timeline.watched(self.t)
        vals = _event_values(self.model, self.tabs, self.t, self.y, [e for e, _, _ in tl])
        values = {(i, k): float(v) for (_, i, k), v in zip(tl, vals, strict=True)}
        new, records = self.timeline.update(
            self.t, values, Tables(self.tabs.link_f, self.tabs.bal_f), hit
        )
        for name, reason in records:
            self.log(name, reason)
        for f in self.timeline.fired[len(self.run.fired) :]:
            self.run.fired.append((f.name, f.time, self.state()))
        self.tabs.link_f, self.tabs.bal_f = new.link_f, new.bal_f
        self.add_stops(
            self.timeline.stops(self.tabs.bal_f) + self.timeline.inflation_knots(self.tabs.bal_f)
        )

    def detach(self) -> None:
        """Released parts that nothing joins to the train any more leave its system
        (sim.detached): their nodes frozen at rest in it, each integrated on its own."""
        model, tabs = self.model, self.tabs
        seen = ((tabs.link_f[:, lay.L_ACTIVE] != 0.0).tobytes(), len(self.timeline.fired))
        if not model.scenario.solver.detach_released or seen == self.looked:
            return
        self.looked = seen
        keep = dt.coupled_nodes(model, self.timeline.pending_items())
        keep.update(int(n) for p in self.parts for n in p.nodes)
        found = dt.detachable(model, self.topo.main, tabs.link_f, self.topo.node_f, keep)
        for nodes in found:
            own = tolerances(model, counted=model.layout.size)
            part = dt.Part.start(
                model, nodes, self.t, self.y, (tabs.link_f, self.topo.node_f, tabs.ctl_f),
                own, (self.run.part_counters, self.interrupted), (self.t_grid, self.k_out),
            )  # fmt: skip
            part.origin = self.state()
            self.parts.append(part)
            self.topo.node_f = self.topo.node_f.copy()
            self.topo.node_f[nodes, lay.N_FIXED] = 1.0
            off = model.layout.node_offset
            for i in nodes:  # at rest in the train's system
                o = int(off[i])
                self.y[o + 3 : o + int(model.layout.block[i])] = 0.0
                if model.rigid_top and i == model.n_nodes - 1:
                    self.y[o + lay.PS_QUAT] = 1.0  # a unit quaternion, frozen
            self.run.detached.append((model.node_names[int(nodes[-1])], self.t, len(part.states)))
        if found:
            counted = model.layout.chain_size - sum(len(p.states) for p in self.parts)
            self.solver.set_tolerances(tolerances(model, counted=counted))

    def advance_parts(self, t0: float, y0: NDArray[np.float64], step: Advance) -> None:
        """Each released part to the train's t; its events logged with the train's state
        at their time between the segment's samples (sim.detached.hermite)."""
        times = np.concatenate([[t0], step.t])
        rows = np.concatenate([y0[None], step.y])
        for p in self.parts:
            for te, name, reason, own in p.advance(self.t):
                k = int(np.clip(np.searchsorted(times, te) - 1, 0, len(times) - 2))
                full = dt.hermite(times[k], rows[k], times[k + 1], rows[k + 1], te,
                                  self.model.layout)  # fmt: skip
                full[p.states] = own
                self.run.events.append(EventRecord(te, name, reason, full))
            if p.failed is not None:
                self.run.complete, self.run.message, self.running = False, p.failed, False
            elif p.interrupted:
                self.run.complete = False
                self.run.message = f"interrupted by the user at t = {p.t:.6g} s"
                self.running = False

    def on_event(self, hit: ev.Event) -> None:
        """A located root that is not the timeline's."""
        self.log(hit.name, _reason(self.model, hit))
        if hit.name in rse.REASONS:
            self.tabs.link_f = rse.apply(hit, self.tabs.link_f, self.t, self.y, self.model)
        elif hit.name == "landed":
            tp.land(self.topo, hit, self.y, self.model)
        elif hit.name == "ground_contact":
            self.run.message = f"ground contact at t = {self.t:.6g} s"
            self.running = False

    def on_contact(self, hit: ev.Event) -> None:
        """A located contact event (sim.contact_events: onset, peak, end, clearing):
        what it changes in the contact table, and what the run logs."""
        tables = (self.tabs.link_f, self.tabs.bal_f)
        for name, reason in cse.apply(
            self.model, self.contacts, hit, self.t, self.y, tables, self.topo.main
        ):
            self.log(name, reason)

    def gust_edge(self, t_stop: float) -> None:
        """At a rectangular gust edge, the jump of the velocities of the bodies with a
        volume (model.evaluations.gust_jump), once, logged."""
        if self.t in self.edges_done:
            return
        tabs = self.tabs
        core = self.model.core(tabs.link_f, tabs.ctl_f, (self.t, t_stop), tabs.bal_f, tabs.node_f)
        dv = gust_jump(self.t, self.y, core)
        if dv > 0.0:
            self.edges_done.add(self.t)
            self.log(
                "gust_edge",
                f"rectangular gust edge: bodies with a volume take up the flow's impulse "
                f"(velocity jump up to {dv:.3g} m/s)",
            )

    def stop_if_interrupted(self) -> bool:
        """A Ctrl-C that arrived between two segments (outside any solver step, where no
        root can see it) ends the run here."""
        if self.interrupted[0]:
            self.run.complete = False
            self.run.message = f"interrupted by the user at t = {self.t:.6g} s"
            self.running = False
        return self.interrupted[0]

    def segment(self) -> None:
        """Open a segment at t and integrate it to its stop or its first event."""
        model, tabs, y, t = self.model, self.tabs, self.y, self.t
        self.advance_timeline()
        self.detach()
        for name, reason in cse.arm(model, self.contacts, t, y, (tabs.link_f, tabs.bal_f)):
            self.log(name, reason)
        base = _watched(model, self.topo, (tabs.link_f, tabs.bal_f), self.contacts, t, y)
        tl_watch = self.timeline.watched(t)
        watched = base + [e for e, _, _ in tl_watch]
        t_stop = _next_stop(self.stops, t)
        _renormalise(model, y)
        _anchor_velocities(model, t, y)
        self.gust_edge(t_stop)
        tabs.link_f, unloaded = rse.restart(model, tabs.link_f, t, y)
        for e in unloaded:
            self.log(e.name, _reason(model, e))
        if self.clock is not None:
            tabs.ctl_f = self.clock.hold(t, y, tabs.link_f, tabs.ctl_f, (t, t_stop))
        tabs.node_f = self.topo.node_f
        if self.stop_if_interrupted():
            return
        core = model.core(
            tabs.link_f, tabs.ctl_f, (t, t_stop), tabs.bal_f, tabs.node_f,
            events=ev.event_table(watched), con_f=self.contacts.con_f,
        )  # fmt: skip
        data = SegmentData(core, [e.direction for e in watched])
        # an event that fell on an output time: that sample is the post-event state
        self.store_due()
        k = self.k_out
        grid = self.t_grid[k:] if k < self.n_out else self.t_grid[:0]
        step = self.solver.run(t, y, grid, t_stop, data.address, data.directions)
        bad = _first_bad(model, step.y)
        if bad is not None:  # it failed there: keep the samples before it, stop there
            step = Advance(step.t[: bad + 1], step.y[: bad + 1], True, step.message)
        self.store_rows(step.t[:-1], step.y[:-1])
        self.t, self.y = float(step.t[-1]), step.y[-1].copy()
        self.advance_parts(t, y, step)
        if not step.events and bad is None:
            self.store_due()
        why = _failure(model, self.t, self.y, step, self.run.counters)
        if why is not None:
            self.run.complete, self.run.message, self.running = False, why, False
            return
        if step.interrupted:
            self.run.complete = False
            self.run.message = f"interrupted by the user at t = {self.t:.6g} s"
            self.running = False
        else:  # every root located at this time (two can meet), the topology's first
            for k in step.events:
                if k >= len(base):
                    _, i, j = tl_watch[k - len(base)]
                    self.advance_timeline(hit=(i, j))
                elif watched[k].name in cse.EVENTS:
                    self.on_contact(watched[k])
                else:
                    self.on_event(watched[k])

    def finish(self) -> Run:
        self.solver.close()
        run = self.run
        counts = [len(t) for t, _, _ in self.chunks]
        run.t = np.concatenate([t for t, _, _ in self.chunks])
        run.y = np.concatenate([y for _, y, _ in self.chunks])
        links = np.array([f for _, _, f in self.chunks])
        run.link_active = np.repeat(links[:, :, lay.L_ACTIVE] != 0.0, counts, axis=0)
        run.link_state = np.repeat(links[:, :, _STATE_COLS], counts, axis=0)
        self.splice_parts(run)
        run.bal_f = self.tabs.bal_f
        run.phases = self.timeline.phases()
        if len(self.model.con_i):
            run.contacts = self.contacts
        log = None if self.clock is None else self.clock.log()
        if log is not None:
            run.control_times, run.control_torques, run.control_estimates = log
        return run

    def splice_parts(self, run: Run) -> None:
        """Each released part's own samples in its columns of y (sim.detached.splice: a
        part that stopped short ends the run's samples there); a released parachute's
        recontacts with the balloon, found from both trajectories; events in time order."""
        n = dt.splice(self.parts, run.y[: len(run.t)])
        if n < len(run.t):
            run.t, run.y = run.t[:n], run.y[:n]
            run.link_active, run.link_state = run.link_active[:n], run.link_state[:n]
            run.complete = False
        for p in self.parts:
            hits = dt.part_recontacts(self.model, p, run.t, run.y, self.topo)
            for tc, (node, balloon, reach), state in hits:
                hit = ev.Event("recontact", ev.DISTANCE, a=node, b=balloon, value=reach)
                run.events.append(EventRecord(tc, "recontact", _reason(self.model, hit), state))
        run.events.sort(key=lambda e: e.time)


def integrate(
    model: Model,
    progress: Callable[[float], None] | None = None,
    y0: NDArray[np.float64] | None = None,
) -> Run:
    """Integrate `model` from its initial state (or from the state y0 given, of
    model.layout.size) to t_end, through its events.

    Returns what was computed even if the integration fails part-way or is interrupted
    (Ctrl-C); `complete` and `message` say how it ended.
    """
    it = _Integration(model, progress, y0)

    def on_sigint(signum: int, frame: object) -> None:
        it.interrupted[0] = True  # the segment stops within Solver.CHUNK steps, samples kept

    try:
        previous = signal.signal(signal.SIGINT, on_sigint)
    except ValueError:  # not the main thread (a sweep worker): no Ctrl-C to catch
        previous = None
    try:
        while it.running and it.t < it.t_end and not it.stop_if_interrupted():
            it.segment()
        if it.running:
            it.store_due()  # an event at t_end itself leaves its sample to here
            if it.clock is not None:  # a tick at t_end itself: logged
                it.clock.hold(it.t, it.y, it.tabs.link_f, it.tabs.ctl_f, (it.t, it.t))
    finally:
        if previous is not None:
            signal.signal(signal.SIGINT, previous)
    return it.finish()
