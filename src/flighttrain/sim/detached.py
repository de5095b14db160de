"""Released parts integrated on their own (docs/architecture.md, "Released parts").

Once a cut leaves a part joined to the main train by nothing (no link, no contact pair,
no timeline event still to fire that names it), the part leaves the train's coupled
system: it is integrated as its own small system with its own solver, so its stiff,
lightly loaded nodes (a released parachute's riser node of a gram or two) set neither
the train's step size nor its Newton iteration. In the train's system its nodes are
frozen (fixed, at rest), and its own samples replace theirs in the results.

A part stays coupled when it holds the rigid gondola, a balloon, a ripstitch, a
scheduled anchor, a node of a contact pair, or an item a pending timeline event names.

What the two systems no longer see of each other is found afterwards from both sampled
trajectories: a released parachute's recontact with the balloon, located on the cubic
Hermite interpolants of the two positions (each sample's position and velocity).
"""

from dataclasses import dataclass, field

import numpy as np
from numpy.typing import NDArray

from flighttrain.model import layout as lay
from flighttrain.model.build import Model
from flighttrain.model.evaluations import gust_jump
from flighttrain.model.lookup import table_range
from flighttrain.sim import events as ev
from flighttrain.sim import topology as tp
from flighttrain.sim.callbacks import SegmentData, system
from flighttrain.sim.integrator import Counters, Solver, Tolerances
from flighttrain.sim.timeline import T_EPS

#: a sample time and a time within this of each other are the same [s]
ON_GRID = 1e-12
#: interior points per sample interval at which a recontact gap is also checked (a dip
#: below the reach between two samples that are both outside it)
_PROBES = 4


def coupled_nodes(model: Model, pending: set[str]) -> set[int]:
    """The nodes whose part must stay in the train's system: the rigid gondola, the
    balloons, a scheduled anchor, every node of a contact pair, and the nodes (and a
    link's end nodes) of the items in `pending` (named by a timeline event to come)."""
    out = {int(b) for b in model.bal_i[:, lay.BI_NODE]}
    if model.rigid:
        out.add(0)
    out.update(node for node, _, _ in model.anchor_schedule)
    for row in model.con_i:
        out.add(int(row[lay.CI_NODE]))
        if row[lay.CI_OTHER] >= 0:
            out.add(int(row[lay.CI_OTHER]))
    for name in pending:
        out.update(model.item_nodes.get(name, []))
        for j in model.item_links.get(name, []):
            out.update(int(n) for n in model.link_i[j])
    return out


def detachable(
    model: Model,
    main: int,
    link_f: NDArray[np.float64],
    node_f: NDArray[np.float64],
    keep: set[int],
) -> list[NDArray[np.int64]]:
    """The parts (node indices, bottom to top) joined to the main train's node `main`
    by no active link that may leave its system: none of their nodes in `keep`, none
    all at rest already, and every link inside them a plain tether segment."""
    label = tp.components(model, link_f[:, lay.L_ACTIVE] != 0.0)
    out = []
    for part in np.unique(label):
        if part == label[main]:
            continue
        nodes = np.flatnonzero(label == part)
        if keep.intersection(nodes.tolist()) or np.all(node_f[nodes, lay.N_FIXED] != 0.0):
            continue
        inside = np.isin(model.link_i, nodes).all(axis=1)
        if np.any(link_f[inside, lay.L_KIND] != lay.LINK_TETHER):
            continue
        out.append(nodes)
    return out


@dataclass
class Part:
    """A released part integrated on its own from `t0`: its states are `states` of the
    train's y; `rows[k]` its state at output time k (NaN until reached)."""

    model: Model
    nodes: NDArray[np.int64]
    states: NDArray[np.int64]
    core: lay.Core  #: its record without the segment's window and events
    solver: Solver
    t_grid: NDArray[np.float64]
    t: float
    y: NDArray[np.float64]
    rows: NDArray[np.float64]
    k0: int  #: the first output row that is its own
    t0: float
    stops: list[float]
    #: the train's whole state where the part left its system (set by the driver)
    origin: NDArray[np.float64] | None = None
    failed: str | None = None
    interrupted: bool = False
    edges_done: set[float] = field(default_factory=set)

    @classmethod
    def start(
        cls,
        model: Model,
        nodes: NDArray[np.int64],
        t: float,
        y: NDArray[np.float64],
        tables: tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64]],
        tol: Tolerances,
        work: tuple[Counters, list[bool]],
        grid: tuple[NDArray[np.float64], int],
    ) -> "Part":
        """The part `nodes` at (t, y) of the train, with the train's tables (link_f,
        node_f, ctl_f), the train's unscaled tolerances, counters and interrupt flag,
        and the output times with the first row not stored yet."""
        link_f, node_f, ctl_f = tables
        off, block = model.layout.node_offset, model.layout.block
        states = np.concatenate([np.arange(off[i], off[i] + block[i]) for i in nodes])
        sizes = block[nodes]
        sub_off = np.concatenate([[0], np.cumsum(sizes)[:-1]]).astype(np.int64)
        index = {int(n): k for k, n in enumerate(nodes)}
        inside = np.flatnonzero(np.isin(model.link_i, nodes).all(axis=1))
        link_i = np.array(
            [[index[int(a)] for a in model.link_i[j]] for j in inside], dtype=np.int64
        ).reshape(-1, lay.LI_COLS)
        top = model.rigid_top and int(nodes[-1]) == model.n_nodes - 1
        n = len(states)
        core = model.core(link_f[inside], ctl_f, node_f=node_f[nodes].copy())._replace(
            node_off=sub_off, link_i=link_i,
            bal_i=np.zeros((0, lay.BI_COLS), np.int64), bal_f=np.zeros((0, lay.B_COLS)),
            gon_f=np.zeros(0), par_f=model.par_f if top else np.zeros(0),
            work=np.zeros((len(nodes), lay.WK_COLS)), ya=np.zeros(n), yb=np.zeros(n),
            con_i=np.zeros((0, lay.CI_COLS), np.int64), con_f=np.zeros((0, lay.C_COLS)),
        )  # fmt: skip
        bands = tp.bandwidth(sub_off, link_i, n, False, top, -1)
        # BDF whatever the train's method: a released parachute's riser node whips slack
        # and taut below it, and there Radau's simplified Newton iteration took 30
        # right-hand sides a step (descent-fast: 547,050 for 18,447 steps), BDF's 2-3
        method = "bdf" if tol.method == "radau5" else tol.method
        own = Tolerances(tol.rtol, tol.atol[states], tol.max_step, tol.max_steps,
                         tol.max_order, method)  # fmt: skip
        counters, stop = work
        t_grid, k = grid
        rows = np.full((len(t_grid), n), np.nan)
        if k < len(t_grid) and abs(t_grid[k] - t) <= ON_GRID:
            rows[k] = y[states]
        t_end = model.scenario.solver.t_end
        stops = sorted({s for s in [*model.breakpoints, t_end] if s > t + T_EPS})
        return cls(
            model, nodes, states, core, Solver(system(n, bands), own, counters, stop),
            t_grid, t, y[states].copy(), rows, k, t, stops,
        )  # fmt: skip

    def advance(self, t_to: float) -> list[tuple[float, str, str, NDArray[np.float64]]]:
        """Integrate to t_to [s] (the train's time), segment by segment (its own stops:
        the model's breakpoints, its nodes' landing); returns its events (time, name,
        reason, its state)."""
        out = []
        while self.t < t_to - T_EPS and self.failed is None and not self.interrupted:
            t_stop = min([t_to, *(s for s in self.stops if s > self.t + T_EPS)])
            core = self._segment_core(t_stop)
            watched = self._watched(core)
            ev_i, ev_v = ev.event_table(watched)
            core = core._replace(ev_i=ev_i, ev_v=ev_v)
            data = SegmentData(core, [e.direction for e in watched])
            k = int(np.searchsorted(self.t_grid, self.t + ON_GRID, side="right"))
            step = self.solver.run(self.t, self.y, self.t_grid[k:], t_stop, data.address,
                                   data.directions)  # fmt: skip
            self._store(step.t, step.y)
            self.t, self.y = float(step.t[-1]), step.y[-1].copy()
            self.failed = self._failure(step.ok, step.message)
            self.interrupted = step.interrupted
            for e in step.events:
                hit = watched[e]
                o = int(self.core.node_off[hit.a])
                rigid = self.core.par_f.shape[0] > 0 and hit.a == len(self.nodes) - 1
                tp.at_rest(self.core.node_f, self.y, hit.a, o, rigid, hit.value)
                full = ev.Event(hit.name, hit.kind, a=int(self.nodes[hit.a]), value=hit.value)
                out.append((self.t, hit.name, str(tp.reason(self.model, full)), self.y.copy()))
            self._store(np.array([self.t]), self.y[None])  # the post-event state
        return out

    def _segment_core(self, t_stop: float) -> lay.Core:
        """The record of the segment [t, t_stop], with the gust edge's velocity jump at t
        applied (once) and a rigid parachute's quaternion renormalised."""
        m = self.model
        core = m.core(self.core.link_f, self.core.ctl_f, (self.t, t_stop), node_f=self.core.node_f)
        core = core._replace(**{f: getattr(self.core, f) for f in _OWN})
        if self.core.par_f.shape[0] > 0:
            o = int(self.core.node_off[-1]) + lay.PS_QUAT
            self.y[o : o + 4] /= np.linalg.norm(self.y[o : o + 4])
        if self.t not in self.edges_done and gust_jump(self.t, self.y, core) > 0.0:
            self.edges_done.add(self.t)
        return core

    def _watched(self, core: lay.Core) -> list[ev.Event]:
        """Each free node's landing (the ground altitude, falling)."""
        ground = self.model.scenario.ground_altitude
        free = np.flatnonzero(core.node_f[:, lay.N_FIXED] == 0.0)
        return [ev.Event("landed", ev.ALTITUDE, a=int(i), value=ground, direction=-1)
                for i in free]  # fmt: skip

    def _store(self, t: NDArray[np.float64], y: NDArray[np.float64]) -> None:
        k = np.minimum(np.searchsorted(self.t_grid, t - ON_GRID), len(self.t_grid) - 1)
        on = np.abs(self.t_grid[k] - t) <= ON_GRID
        self.rows[k[on]] = y[on]

    def _failure(self, ok: bool, message: str) -> str | None:
        names = ", ".join(self.model.node_names[int(i)] for i in self.nodes[-1:])
        if not ok:
            return f"integration of the released {names} failed at t = {self.t:.6g} s: {message}"
        if not np.all(np.isfinite(self.y)):
            return f"state of the released {names} became non-finite at t = {self.t:.6g} s"
        z = self.y[self.core.node_off + 2]
        h_lo, h_hi = table_range(self.model.atm)
        if z.min() < h_lo or z.max() > h_hi:
            return (
                f"the released {names} left the atmosphere table [{h_lo:g}, {h_hi:g}] m "
                f"at t = {self.t:.6g} s"
            )
        return None

    def close(self) -> None:
        self.solver.close()


#: the fields of a part's record that differ from the train's
_OWN = ("node_off", "link_i", "bal_i", "bal_f", "gon_f", "par_f", "work", "ya", "yb",
        "con_i", "con_f")  # fmt: skip


def splice(parts: list[Part], y: NDArray[np.float64]) -> int:
    """Each part's own samples into its columns of the run's samples y, in place; the
    number of rows every part reached (a part interrupted or failed stops short)."""
    n = len(y)
    for p in parts:
        p.close()
        short = np.flatnonzero(np.isnan(p.rows[p.k0 : n]).any(axis=1))
        if len(short):
            n = p.k0 + int(short[0])
    for p in parts:
        y[p.k0 : n, p.states] = p.rows[p.k0 : n]
    return n


def part_recontacts(
    model: Model,
    part: Part,
    t: NDArray[np.float64],
    y: NDArray[np.float64],
    topo: tp.Topology,
) -> list[tuple[float, tuple[int, int, float], NDArray[np.float64]]]:
    """The root the coupled system would have located for each released parachute of
    `part` (sim.topology.watched: within reach of the balloon, falling), from the run's
    spliced samples (t, y) after the part left: (time, (node, balloon, reach), state)."""
    if topo.balloon is None or part.origin is None:
        return []
    later = np.flatnonzero(t > part.t0 + ON_GRID)
    ts = np.concatenate([[part.t0], t[later]])
    ys = np.concatenate([part.origin[None], y[later]])
    out: list[tuple[float, tuple[int, int, float], NDArray[np.float64]]] = []
    for node, reach in topo.parachutes:
        if node in part.nodes:
            pair = (node, topo.balloon, reach)
            out.extend((tc, pair, state) for tc, state in recontacts(model, ts, ys, pair))
    return out


def hermite(
    ta: float, ya: NDArray[np.float64], tb: float, yb: NDArray[np.float64], t: float,
    layout: lay.StateLayout,
) -> NDArray[np.float64]:  # fmt: skip
    """The state at t in [ta, tb] between two samples: every node's position on the
    cubic Hermite interpolant of the two positions and velocities (de Boor, A Practical
    Guide to Splines, 1978, ch. IV), every other state linearly."""
    h = tb - ta
    s = 0.0 if h <= 0.0 else (t - ta) / h
    out = ya + s * (yb - ya)
    pos = (layout.node_offset[:, None] + np.arange(3)[None, :]).ravel()
    out[pos] = _cubic(ya[pos], ya[pos + 3], yb[pos], yb[pos + 3], h, s)
    return out


def recontacts(
    model: Model,
    t: NDArray[np.float64],
    y: NDArray[np.float64],
    pair: tuple[int, int, float],
) -> list[tuple[float, NDArray[np.float64]]]:
    """Each time the released parachute node a comes within `reach` [m] of the balloon
    node b, falling through it as the coupled system's root would, (time, state), from
    the samples (t, y) of both (the first: where the part left the train's system), on
    the Hermite interpolant of their separation (the difference of theirs)."""
    from scipy.optimize import brentq  # loaded when a part has left the system

    a, b, reach = pair
    off = model.layout.node_offset
    r = y[:, off[a] : off[a] + 3] - y[:, off[b] : off[b] + 3]
    v = y[:, off[a] + 3 : off[a] + 6] - y[:, off[b] + 3 : off[b] + 6]
    h = np.diff(t)[:, None, None]
    s = np.linspace(0.0, 1.0, _PROBES + 2)[None, :, None]

    def gap(k: int, tk: float) -> float:
        q = (tk - t[k]) / (t[k + 1] - t[k])
        return float(np.linalg.norm(_cubic(r[k], v[k], r[k + 1], v[k + 1], t[k + 1] - t[k], q)))

    g = np.linalg.norm(_cubic(r[:-1, None], v[:-1, None], r[1:, None], v[1:, None], h, s),
                       axis=2) - reach  # fmt: skip
    falls = (g[:, :-1] > 0.0) & (g[:, 1:] <= 0.0) & (h[:, :, 0] > 0.0)
    out = []
    for k in (int(i) for i in np.flatnonzero(falls.any(axis=1))):
        j = int(np.argmax(falls[k]))
        lo, hi = t[k] + s[0, j, 0] * h[k, 0, 0], t[k] + s[0, j + 1, 0] * h[k, 0, 0]
        tc = float(brentq(lambda x, k=k: gap(k, x) - reach, lo, hi, xtol=1e-12))
        out.append((tc, hermite(t[k], y[k], t[k + 1], y[k + 1], tc, model.layout)))
    return out


def _cubic(
    pa: NDArray[np.float64], va: NDArray[np.float64], pb: NDArray[np.float64],
    vb: NDArray[np.float64], h: NDArray[np.float64] | float, s: NDArray[np.float64] | float,
) -> NDArray[np.float64]:  # fmt: skip
    """The cubic Hermite interpolant at fraction s of an interval of length h with end
    values pa, pb and slopes va, vb (de Boor, A Practical Guide to Splines, 1978)."""
    h00, h10 = 2 * s**3 - 3 * s**2 + 1, s**3 - 2 * s**2 + s
    h01, h11 = -2 * s**3 + 3 * s**2, s**3 - s**2
    return np.asarray(h00 * pa + h10 * h * va + h01 * pb + h11 * h * vb)
