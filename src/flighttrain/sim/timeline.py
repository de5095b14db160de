"""The flight sequence: timeline events that change the train while the run goes on
(docs/model.md; paper Sec. I, the six steps of the Mars deployment).

Each `TimelineEvent` of the scenario is armed once the event it comes `after` has fired
and its `delay` has passed; it then fires at the first (or once all) of its conditions
hold, carries out its actions on the tables of the next segment (a cut link, a deployed
tether, a balloon whose inflation clock starts) and begins its phase. State conditions
are roots the integrator locates (`sim.events`); time conditions are segment ends. The
scenario's `release` section is the timeline event "release" (its two conditions, the
balloon reaching the parachute's altitude and the slack riser, cut the riser), so the
paper's Sec. V.A rule and a user's timeline are one mechanism.

Nothing here is in the hot path: it runs at segment starts and events.
"""

from dataclasses import dataclass, field

import numpy as np
from numpy.typing import NDArray

from flighttrain.model import layout as lay
from flighttrain.model.build import Model
from flighttrain.scenario.schema import Action, Condition, Release, Scenario, TimelineEvent
from flighttrain.sim import events as ev

#: times closer than this are one time [s]
T_EPS = 1e-9

#: suffix of the logged event name per condition kind ("release_slack", ...)
_TAG = {
    "elapsed": "elapsed",
    "altitude_below": "altitude_below",
    "altitude_above": "altitude_above",
    "speed_below": "speed_below",
    "altitude_reached": "altitude",
    "slack": "slack",
    "separation_above": "separation",
    "inflation_complete": "inflation_complete",
}


def release_event(release: Release) -> TimelineEvent:
    """The scenario's `release` section as the timeline event "release" (docs/model.md)."""
    conds = []
    if release.on_altitude:
        conds.append(
            Condition(kind="altitude_reached", body=release.balloon, other=release.parachute)
        )
    if release.on_slack:
        conds.append(Condition(kind="slack", link=release.link, arm_tension=release.arm_tension))
    return TimelineEvent(
        name="release",
        conditions=conds,
        actions=[Action(kind="cut", target=release.link)],
        phase="after release",
    )


def specs(scenario: Scenario) -> list[TimelineEvent]:
    """The timeline events of a scenario: its `[[timeline]]`, then its `[release]`."""
    out = list(scenario.timeline)
    if scenario.release is not None:
        out.append(release_event(scenario.release))
    return out


def cut_link(model: Model, target: str) -> int:
    """The link a `cut` of the tether or ripstitch `target` cuts: its lowest segment."""
    return model.item_links[target][0]


@dataclass
class _Cond:
    """Run-time state of one condition."""

    spec: Condition
    loaded: bool = False  #: `slack`: the link has carried arm_tension


@dataclass
class _Step:
    """Run-time state of one timeline event."""

    spec: TimelineEvent
    conds: list[_Cond]
    armed_at: float | None = None  #: when it is (or will be) armed [s]
    fired_at: float | None = None


@dataclass
class Fired:
    """A timeline event that fired: when, why, and the phase it began."""

    time: float
    name: str
    reason: str
    phase: str | None


@dataclass
class Tables:
    """The model tables a timeline event may change (copied before any change)."""

    link_f: NDArray[np.float64]
    bal_f: NDArray[np.float64]


@dataclass
class Timeline:
    """The timeline of a run: arming, the watched roots, firing."""

    model: Model
    steps: list[_Step] = field(default_factory=list)
    fired: list[Fired] = field(default_factory=list)

    @classmethod
    def of(cls, model: Model) -> "Timeline":
        """The scenario's timeline plus its `release` section."""
        steps = [_Step(s, [_Cond(c) for c in s.conditions]) for s in specs(model.scenario)]
        tl = cls(model, steps)
        tl._arm()
        return tl

    # -- arming and time conditions -------------------------------------------------

    def _arm(self) -> None:
        """Set the arming time of every event whose predecessor has fired."""
        done = {s.spec.name: s.fired_at for s in self.steps if s.fired_at is not None}
        for s in self.steps:
            if s.armed_at is not None or s.fired_at is not None:
                continue
            if s.spec.after is None:
                s.armed_at = s.spec.delay
            elif s.spec.after in done:
                s.armed_at = done[s.spec.after] + s.spec.delay

    def _armed(self, s: _Step, t: float) -> bool:
        return s.fired_at is None and s.armed_at is not None and s.armed_at <= t + T_EPS

    def _due(self, s: _Step, c: Condition, bal_f: NDArray[np.float64]) -> float | None:
        """The time a time condition holds from [s] (None: not known yet)."""
        if c.kind == "elapsed":
            return None if s.armed_at is None else s.armed_at + c.value
        if c.kind == "inflation_complete":
            assert c.body is not None
            b = self._balloon(c.body)
            t0 = bal_f[b, lay.B_T0]
            if t0 >= lay.NOT_STARTED:
                return None
            last = self.model.bal_i[b, lay.BI_TAB0] + self.model.bal_i[b, lay.BI_TABN] - 1
            return float(t0 + self.model.infl[last, 0])
        return None

    def stops(self, bal_f: NDArray[np.float64]) -> list[float]:
        """Times at which a segment must end for the timeline: arming times and time
        conditions of events not fired yet."""
        out = []
        for s in self.steps:
            if s.fired_at is not None or s.armed_at is None:
                continue
            out.append(s.armed_at)
            for c in s.conds:
                due = self._due(s, c.spec, bal_f)
                if due is not None:
                    out.append(due)
        return out

    def _balloon(self, name: str) -> int:
        node = self.model.node_index(name)
        return int(np.flatnonzero(self.model.bal_i[:, lay.BI_NODE] == node)[0])

    # -- state conditions -------------------------------------------------------------

    def _root(self, s: _Step, k: int) -> ev.Event | None:
        """The root-finding event of condition k of step s (None for time conditions)."""
        c = s.conds[k]
        sp = c.spec
        m = self.model
        name = f"{s.spec.name}_{_TAG[sp.kind]}"
        if sp.kind in ("altitude_below", "altitude_above"):
            assert sp.body is not None
            d = -1 if sp.kind == "altitude_below" else 1
            return ev.Event(name, ev.ALTITUDE, a=m.node_index(sp.body), value=sp.value, direction=d)
        if sp.kind == "speed_below":
            assert sp.body is not None
            return ev.Event(name, ev.SPEED, a=m.node_index(sp.body), value=sp.value, direction=-1)
        if sp.kind == "altitude_reached":
            assert sp.body is not None and sp.other is not None
            a, b = m.node_index(sp.other), m.node_index(sp.body)
            return ev.Event(name, ev.ALTITUDE_DIFFERENCE, a=a, b=b, direction=-1)
        if sp.kind == "separation_above":
            assert sp.body is not None and sp.other is not None
            a, b = m.node_index(sp.body), m.node_index(sp.other)
            return ev.Event(name, ev.DISTANCE, a=a, b=b, value=sp.value, direction=1)
        if sp.kind == "slack":
            assert sp.link is not None
            j = m.item_links[sp.link][0]
            if not c.loaded:
                armed = f"{s.spec.name}_armed"
                return ev.Event(
                    armed, ev.LINK_TENSION_APPLIED, a=j, value=sp.arm_tension, direction=1
                )
            return ev.Event(name, ev.LINK_TENSION, a=j, value=0.0, direction=-1)
        return None

    def watched(self, t: float) -> list[tuple[ev.Event, int, int]]:
        """(event, step index, condition index) for every state condition to watch."""
        out = []
        for i, s in enumerate(self.steps):
            if not self._armed(s, t):
                continue
            for k in range(len(s.conds)):
                root = self._root(s, k)
                if root is not None:
                    out.append((root, i, k))
        return out

    def _holds(
        self, s: _Step, k: int, t: float, g: float | None, bal_f: NDArray[np.float64], hit: bool
    ) -> bool:
        """Whether condition k of s holds at t, given its root function's value g (`hit`:
        its root was just located, whatever the sign of g at the located time)."""
        c = s.conds[k]
        due = self._due(s, c.spec, bal_f)
        if c.spec.kind in ("elapsed", "inflation_complete"):
            return due is not None and t >= due - T_EPS
        if c.spec.kind == "slack" and not c.loaded:
            return False
        if hit:
            return True
        if g is None:
            return False
        root = self._root(s, k)
        assert root is not None
        return g <= 0.0 if root.direction < 0 else g >= 0.0

    # -- firing -------------------------------------------------------------------------

    def update(
        self,
        t: float,
        values: dict[tuple[int, int], float],
        tables: Tables,
        hit: tuple[int, int] | None = None,
    ) -> tuple[Tables, list[tuple[str, str]]]:
        """Bring the timeline up to date at t: mark a located root `hit`, arm `slack`
        conditions whose link is loaded, fire every armed event whose conditions hold
        (repeating while one firing arms another at t), and return the tables for the
        next segment and the (name, reason) of every record to log.

        `values` holds the root-function value of each watched (step, condition) at t.
        """
        log: list[tuple[str, str]] = []
        if hit is not None:
            s = self.steps[hit[0]]
            c = s.conds[hit[1]]
            if c.spec.kind == "slack" and not c.loaded:
                c.loaded = True
                log.append((f"{s.spec.name}_armed", f"{c.spec.link} loaded: slack test armed"))
                hit = None
        for i, s in enumerate(self.steps):  # a slack link already loaded at a restart
            if not self._armed(s, t):
                continue
            for k, c in enumerate(s.conds):
                if c.spec.kind == "slack" and not c.loaded and values.get((i, k), -1.0) >= 0.0:
                    c.loaded = True
                    log.append((f"{s.spec.name}_armed", f"{c.spec.link} loaded: slack test armed"))
        changed = True
        while changed:
            changed = False
            for i, s in enumerate(self.steps):
                if not self._armed(s, t):
                    continue
                held = [
                    self._holds(s, k, t, values.get((i, k)), tables.bal_f, hit == (i, k))
                    for k in range(len(s.conds))
                ]
                ok = (any(held) if s.spec.when == "first" else all(held)) or not held
                if not ok:
                    continue
                why = [_describe(c.spec) for c, h in zip(s.conds, held, strict=True) if h]
                tables = self._fire(s, t, tables)
                tag = self._tag(s, held)
                reason = "; ".join(why) if why else "armed"
                acts = ", ".join(f"{a.kind} {a.target}" for a in s.spec.actions)
                log.append((tag, f"{reason}{': ' + acts if acts else ''}"))
                self.fired.append(Fired(t, s.spec.name, reason, s.spec.phase))
                self._arm()
                changed = True
        return tables, log

    def _tag(self, s: _Step, held: list[bool]) -> str:
        """Logged name: the event's name with the first condition that held."""
        for c, h in zip(s.conds, held, strict=True):
            if h:
                return f"{s.spec.name}_{_TAG[c.spec.kind]}"
        return s.spec.name

    def _fire(self, s: _Step, t: float, tables: Tables) -> Tables:
        s.fired_at = t
        link_f = tables.link_f.copy()
        bal_f = tables.bal_f.copy()
        m = self.model
        for a in s.spec.actions:
            if a.kind == "cut":
                link_f[cut_link(m, a.target), lay.L_ACTIVE] = 0.0
            elif a.kind == "deploy":
                for j in m.item_links[a.target]:
                    link_f[j, lay.L_L0] = m.deployed_l0[j]
            else:
                bal_f[self._balloon(a.target), lay.B_T0] = t
        return Tables(link_f, bal_f)

    def pending_items(self) -> set[str]:
        """The train items (bodies, links, balloons) that an event still to fire names,
        in a condition or an action."""
        out: set[str] = set()
        for s in self.steps:
            if s.fired_at is None:
                out.update(a.target for a in s.spec.actions)
                for c in s.spec.conditions:
                    out.update(n for n in (c.body, c.other, c.link) if n is not None)
        return out

    def inflation_knots(self, bal_f: NDArray[np.float64]) -> list[float]:
        """Absolute times of the inflation knots of balloons started by the timeline."""
        out: list[float] = []
        for b in range(len(self.model.bal_i)):
            t0 = bal_f[b, lay.B_T0]
            if t0 < lay.NOT_STARTED:  # past knots are dropped by the driver
                a = self.model.bal_i[b, lay.BI_TAB0]
                n = self.model.bal_i[b, lay.BI_TABN]
                out.extend(float(t0 + tk) for tk in self.model.infl[a : a + n, 0])
        return out

    def phases(self) -> list[tuple[str, float]]:
        """(phase name, start time [s]) in order, from the scenario's first phase."""
        out = [(self.model.scenario.first_phase, 0.0)]
        out.extend((f.phase, f.time) for f in self.fired if f.phase is not None)
        return out


def _describe(c: Condition) -> str:
    """A condition in words, for the event log."""
    words = {
        "elapsed": f"{c.value:g} s elapsed",
        "altitude_below": f"{c.body} below {c.value:g} m",
        "altitude_above": f"{c.body} above {c.value:g} m",
        "speed_below": f"{c.body} slower than {c.value:g} m/s",
        "altitude_reached": f"{c.body} reached the altitude of {c.other}",
        "slack": f"{c.link} tension turned negative after loading",
        "separation_above": f"{c.body} and {c.other} more than {c.value:g} m apart",
        "inflation_complete": f"inflation of {c.body} complete",
    }
    return words[c.kind]
