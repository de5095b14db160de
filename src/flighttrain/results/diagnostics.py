"""Quantities derived from saved states, never from flags inside the right-hand side."""

import numpy as np
from numpy.typing import NDArray

from flighttrain.model import layout as lay
from flighttrain.model.balloon_state import balloon_properties
from flighttrain.model.build import Model
from flighttrain.model.forces import link_force, link_view, sphere_of
from flighttrain.model.layout import L_L0, L_TEARING, L_TORN, Core
from flighttrain.model.wind_field import wind
from flighttrain.physics.jit import jit


def attachment_states(
    model: Model,
    y: NDArray[np.float64],
    t: NDArray[np.float64] | None = None,
    bal_f: NDArray[np.float64] | None = None,
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """(lower-end, upper-end) views of the states (n_samples, n_states) as the links see
    them (model.forces.link_view): a link's lower end is read from the first, its upper
    end from the second. With a rigid gondola node 0's position and velocity are those of
    its attachment point H1, with a rigid parachute the top node's those of its
    confluence point, with a finite balloon its bottom (upper ends) or top (lower ends)
    point, which needs the sample times t [s] and the run's balloon table `bal_f` (its
    radius: a timeline may have started its inflation clock, `Run.bal_f`)."""
    sphere = model.sphere >= 0
    if not (model.rigid or model.rigid_top or sphere):
        return y, y
    if sphere and t is None:
        raise ValueError("attachment_states: a finite balloon's points need the sample times")
    times = np.zeros(len(y)) if t is None else np.asarray(t, dtype=float)
    hi = np.empty_like(y)
    lo = np.empty_like(y) if sphere else hi
    table = model.bal_f if bal_f is None or len(bal_f) == 0 else bal_f
    _link_views(times, y, model.core(bal_f=table), hi, lo)
    return lo, hi


@jit
def _link_views(
    t: NDArray[np.float64],
    y: NDArray[np.float64],
    core: Core,
    hi: NDArray[np.float64],
    lo: NDArray[np.float64],
) -> None:
    """hi[k] (lo[k]) = `link_view` of sample k for upper (lower) link ends, in one
    compiled loop."""
    for k in range(y.shape[0]):
        hi[k] = link_view(t[k], y[k], core)
        if sphere_of(core)[0] >= 0:
            lo[k] = core.yb


def link_tensions(
    model: Model,
    y: NDArray[np.float64],
    active: NDArray[np.bool_],
    link_state: NDArray[np.float64] | None = None,
    t: NDArray[np.float64] | None = None,
    bal_f: NDArray[np.float64] | None = None,
) -> NDArray[np.float64]:
    """Tension of every link [N], shape (n_samples, n_links); zero where cut or slack.

    `link_state` (n_samples, n_links, 3) holds the ripstitch state columns (L_TORN,
    L_TEARING) and the unstretched length in force at each sample (`Run.link_state`);
    default: the initial ones. `t`, `bal_f`: the sample times [s] and the run's balloon
    table (needed with a finite balloon, `attachment_states`)."""
    ylo, yhi = attachment_states(model, y, t, bal_f)
    lo = model.link_i[:, lay.LI_LOWER]
    hi = model.link_i[:, lay.LI_UPPER]
    pos_lo, pos_hi = model.layout.positions(ylo), model.layout.positions(yhi)
    vel_lo, vel_hi = model.layout.velocities(ylo), model.layout.velocities(yhi)
    d = pos_hi[:, hi] - pos_lo[:, lo]
    length = np.linalg.norm(d, axis=-1)
    rate = np.einsum("tlk,tlk->tl", d / length[..., None], vel_hi[:, hi] - vel_lo[:, lo])
    out = np.zeros_like(length)
    state = link_state if link_state is not None and link_state.shape[1] else np.zeros((0, 0, 3))
    _tensions(model.core(link_f=model.link_f.copy()), state, length, rate, out)
    return np.where(active, out, 0.0)


@jit
def _tensions(
    core: Core,
    state: NDArray[np.float64],
    length: NDArray[np.float64],
    rate: NDArray[np.float64],
    out: NDArray[np.float64],
) -> None:
    """out[k, j] = the tension `link_force` gives link j at sample k [N], with the
    sample's ripstitch state and unstretched length from `state` when it has rows
    (written into core.link_f, a copy)."""
    table = core.link_f
    for k in range(length.shape[0]):
        if state.shape[0] > 0:
            for j in range(table.shape[0]):
                table[j, L_TORN] = state[k, j, 0]
                table[j, L_TEARING] = state[k, j, 1]
                if state.shape[2] > 2:
                    table[j, L_L0] = state[k, j, 2]
        for j in range(table.shape[0]):
            out[k, j] = link_force(table, j, length[k, j], rate[k, j])[0]


def balloon_radius(
    model: Model,
    t: NDArray[np.float64],
    y: NDArray[np.float64],
    bal_f: NDArray[np.float64] | None = None,
) -> NDArray[np.float64]:
    """Radius of the (single) balloon [m] at each sample; NaN if the train has none.
    `bal_f`: the run's balloon table (a timeline may have started the inflation clock)."""
    if len(model.bal_i) == 0:
        return np.full(len(t), np.nan)
    table = model.bal_f if bal_f is None or len(bal_f) == 0 else bal_f
    o = model.layout.node_offset[model.bal_i[0, lay.BI_NODE]]
    out = np.empty(len(t))
    _radii(t, y[:, o + 2], y[:, o + 5], model.core(bal_f=table), out)
    return out


@jit
def _radii(
    t: NDArray[np.float64],
    h: NDArray[np.float64],
    vz: NDArray[np.float64],
    core: Core,
    out: NDArray[np.float64],
) -> None:
    """out[k] = the radius `balloon_properties` gives the first balloon at sample k [m]
    (one compiled loop: a Python call per sample costs more than the sample)."""
    bi, bf = core.bal_i[0], core.bal_f[0]
    for k in range(len(t)):
        out[k] = balloon_properties(t[k], h[k], vz[k], bi, bf, core.infl, core.atm)[0]


def swing_top_node(model: Model) -> int:
    """Node at the top of the swing line: the balloon, else the top body."""
    return int(model.bal_i[0, lay.BI_NODE]) if len(model.bal_i) else model.n_nodes - 1


def swing_angles(
    model: Model, y: NDArray[np.float64]
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Angle of the gondola-balloon line from the vertical [deg] (paper Sec. V.A, Fig. 7b).

    The gondola is the bottom body, the balloon the first balloon (else the top body).
    Returns (angle from the vertical, 0..180; signed angle in the x-z plane, positive
    when the gondola is displaced toward +x below the balloon).
    """
    top = swing_top_node(model)
    pos = model.layout.positions(y)
    d = pos[:, top] - pos[:, 0]
    # atan2 keeps full precision near 0 deg, where arccos(cos) loses half the digits
    angle = np.degrees(np.arctan2(np.hypot(d[:, 0], d[:, 1]), d[:, 2]))
    planar = np.degrees(np.arctan2(-d[:, 0], d[:, 2]))
    return angle, planar


def wind_at_node(
    model: Model, t: NDArray[np.float64], y: NDArray[np.float64], node: int
) -> NDArray[np.float64]:
    """Wind velocity (n_samples, 3) [m/s] at a node's altitude, read from the same
    compiled table as the forces (model.wind_field)."""
    out = np.empty((len(t), 3))
    _winds(t, y[:, model.layout.node_offset[node] + 2], model.core(), out)
    return out


@jit
def _winds(
    t: NDArray[np.float64], z: NDArray[np.float64], core: Core, out: NDArray[np.float64]
) -> None:
    """out[k] = the wind `wind` gives at (t[k], z[k]) [m/s], in one compiled loop."""
    for k in range(len(t)):
        out[k, 0], out[k, 1], out[k, 2] = wind(core.wind, t[k], z[k])
