"""What a run changes in the train's topology, and the roots that watch it
(docs/model.md; docs/deployment.md): which nodes are still joined to the main train, ground
contact (the main train's stops the run; a released part's nodes land and stay), and
recontact of a released parachute with the balloon.
"""

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from flighttrain.model import layout as lay
from flighttrain.model.build import Model
from flighttrain.scenario.schema import PARACHUTE_TYPES, Balloon
from flighttrain.sim import events as ev


def components(model: Model, active: NDArray[np.bool_]) -> NDArray[np.int64]:
    """Connected-component label of every node through the links where `active`."""
    label = np.arange(model.n_nodes)
    changed = True
    while changed:
        changed = False
        for j in np.flatnonzero(active):
            lo, hi = model.link_i[j]
            m = min(label[lo], label[hi])
            if label[lo] != m or label[hi] != m:
                label[lo] = label[hi] = m
                changed = True
    return label


@dataclass
class Topology:
    """What the run has changed in the train so far."""

    node_f: NDArray[np.float64]  #: a landed part's nodes are fixed (N_FIXED)
    main: int  #: a node of the main train: the balloon, or the bottom body without one
    balloon: int | None
    parachutes: list[tuple[int, float]]  #: (node, recontact distance [m])


def topology(model: Model) -> Topology:
    """The train as built: nothing released, nothing landed."""
    items = model.scenario.train
    balloon = next((it.name for it in items if isinstance(it, Balloon)), None)
    bnode = None if balloon is None else model.node_index(balloon)
    radius = 0.0
    if balloon is not None:
        bal = next(it for it in items if isinstance(it, Balloon))
        if bal.max_radius is not None:
            radius = bal.max_radius
        elif bal.inflation.kind == "radius":
            radius = max(bal.inflation.values)
    chutes = [
        (model.node_index(it.name), radius + it.radius)
        for it in items
        if isinstance(it, PARACHUTE_TYPES)
    ]
    return Topology(model.node_f.copy(), 0 if bnode is None else bnode, bnode, chutes)


def watched(model: Model, topo: Topology, link_f: NDArray[np.float64]) -> list[ev.Event]:
    """Ground contact (the main train's bottom node; every node of a released part) and
    recontact of a released parachute with the balloon; not for the nodes and
    parachutes that have contact pairs (sim.contact_events watches those)."""
    ground = model.scenario.ground_altitude
    label = components(model, link_f[:, lay.L_ACTIVE] != 0.0)
    main = label[topo.main]
    fixed = topo.node_f[:, lay.N_FIXED] != 0.0
    out = []
    bottom = int(np.flatnonzero(label == main)[0])
    kinds, bodies = model.con_i[:, lay.CI_KIND], model.con_i[:, lay.CI_NODE]
    grounded = set(bodies[kinds == lay.CONTACT_GROUND].tolist())
    struck = set(bodies[kinds == lay.CONTACT_SPHERES].tolist())
    for i in range(model.n_nodes):
        if (label[i] == main and i != bottom) or (label[i] != main and fixed[i]):
            continue
        if i in grounded:
            continue
        name = "ground_contact" if label[i] == main else "landed"
        out.append(ev.Event(name, ev.ALTITUDE, a=i, value=ground, direction=-1))
    if topo.balloon is not None:
        for node, reach in topo.parachutes:
            if label[node] != label[topo.balloon] and not fixed[node] and node not in struck:
                out.append(
                    ev.Event("recontact", ev.DISTANCE, a=node, b=topo.balloon, value=reach,
                             direction=-1)
                )  # fmt: skip
    return out


def reason(model: Model, event: ev.Event) -> str | None:
    """Why a topology event happened, in words (None: not one of them)."""
    if event.name == "ground_contact":
        return "the train reached the ground altitude"
    if event.name == "landed":
        return f"{model.node_names[event.a]} (released) reached the ground and stays there"
    if event.name == "recontact":
        return (
            f"released {model.node_names[event.a]} came within {event.value:.3g} m of "
            f"{model.node_names[event.b]}"
        )
    return None


def land(topo: Topology, event: ev.Event, y: NDArray[np.float64], model: Model) -> None:
    """A released part's node (a rigid body: its mass centre, where the events measure
    bodies) reached the ground: it stays there (a fixed node)."""
    topo.node_f = topo.node_f.copy()
    top = model.rigid_top and event.a == model.n_nodes - 1
    at_rest(topo.node_f, y, event.a, int(model.layout.node_offset[event.a]), top,
            model.scenario.ground_altitude)  # fmt: skip


def at_rest(
    node_f: NDArray[np.float64],
    y: NDArray[np.float64],
    node: int,
    offset: int,
    rigid_body: bool,
    ground: float,
) -> None:
    """Node `node` (states from y[offset]) on the ground altitude [m] at rest, fixed in
    node_f; a rigid parachute (`rigid_body`) also stops turning."""
    node_f[node, lay.N_FIXED] = 1.0
    y[offset + 2] = ground
    y[offset + 3 : offset + 6] = 0.0
    if rigid_body:
        y[offset + lay.PS_OMEGA : offset + lay.PS_OMEGA + 3] = 0.0


def bandwidth(
    node_off: NDArray[np.int64],
    link_i: NDArray[np.int64],
    end: int,
    rigid: bool,
    rigid_top: bool,
    sphere: int,
) -> tuple[int, int]:
    """Lower and upper bandwidth of the Jacobian of a chain whose node i starts at
    node_off[i] of `end` chain states, from its links `link_i` (a rigid gondola's block
    couples all its 23 states with the first node above it; a rigid parachute's 13 with
    the node below it; a finite balloon's 13 with the nodes either side of it)."""
    n = len(node_off)
    width = 6
    for lo, hi in link_i:
        width = max(width, abs(int(node_off[hi]) - int(node_off[lo])) + 5)
    if rigid:
        width = max(width, (int(node_off[2]) if n > 2 else end) - 1)
    if rigid_top:
        width = max(width, end - 1 - int(node_off[n - 2]))
    if sphere >= 0:
        stop = int(node_off[sphere + 2]) if sphere + 2 < n else end
        width = max(width, stop - 1 - int(node_off[max(sphere - 1, 0)]))
    return width, width
