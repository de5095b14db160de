"""Event functions located by the integrator's root finder (MODEL.md sec. 7).

An event is a row of a small table (kind, a, b, value, direction); `event_values` is
compiled and fills g_k(t, y) for all rows. The driver decides what each event does.
"""

import math
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from flighttrain.model.forces import attachment_copy, link_geometry, link_tension
from flighttrain.model.layout import L_L0
from flighttrain.physics._jit import jit

#: g = z[a] - z[b]: node a comes down to (or b up to) the same altitude
ALTITUDE_DIFFERENCE = 0
#: g = signed tension of link a minus value [N]
LINK_TENSION = 1
#: g = z[a] - value [m]
ALTITUDE = 2
#: g = tension of link a as the model applies it (0 while l <= l0) minus value [N]
LINK_TENSION_APPLIED = 3
#: g = elongation l - l0 of link a minus value [m]
LINK_ELONGATION = 4
#: g = length rate of link a minus value [m/s]
LINK_RATE = 5
#: g = distance between nodes a and b minus value [m]
DISTANCE = 6
#: g = speed of node a minus value [m/s]
SPEED = 7


@dataclass(frozen=True)
class Event:
    """One watched condition; `name` is what the results call it."""

    name: str
    kind: int
    a: int
    b: int = 0
    value: float = 0.0
    direction: int = 0  #: -1 falling through zero, +1 rising, 0 either


def event_table(events: list[Event]) -> tuple[NDArray[np.int64], NDArray[np.float64]]:
    """Integer rows (kind, a, b) and values for `event_values`."""
    ints = np.array([[e.kind, e.a, e.b] for e in events], dtype=np.int64).reshape(-1, 3)
    vals = np.array([e.value for e in events], dtype=float)
    return ints, vals


@jit
def event_values(
    y: NDArray[np.float64],
    ya: NDArray[np.float64],
    out: NDArray[np.float64],
    ints: NDArray[np.int64],
    vals: NDArray[np.float64],
    node_off: NDArray[np.int64],
    link_i: NDArray[np.int64],
    link_f: NDArray[np.float64],
) -> None:
    """Fill out[k] = g_k for every event row: the body kinds (altitudes, distance, speed)
    from the states y, the link kinds (tension, elongation, rate) from ya, the states as
    the links see them (a rigid body's attachment point in its node's place)."""
    for k in range(ints.shape[0]):
        kind = ints[k, 0]
        if kind == ALTITUDE_DIFFERENCE:
            out[k] = y[node_off[ints[k, 1]] + 2] - y[node_off[ints[k, 2]] + 2]
        elif kind == LINK_TENSION or kind == LINK_TENSION_APPLIED:
            applied = kind == LINK_TENSION_APPLIED
            out[k] = link_tension(ya, node_off, link_i, link_f, ints[k, 1], applied) - vals[k]
        elif kind == LINK_ELONGATION or kind == LINK_RATE:
            j = ints[k, 1]
            _, _, _, length, rate = link_geometry(ya, node_off, link_i[j, 0], link_i[j, 1])
            g = length - link_f[j, L_L0] if kind == LINK_ELONGATION else rate
            out[k] = g - vals[k]
        elif kind == DISTANCE or kind == SPEED:
            a = node_off[ints[k, 1]] + (3 if kind == SPEED else 0)
            b = node_off[ints[k, 2]]
            s = 0.0
            for i in range(3):
                d = y[a + i] - (0.0 if kind == SPEED else y[b + i])
                s += d * d
            out[k] = math.sqrt(s) - vals[k]
        else:
            out[k] = y[node_off[ints[k, 1]] + 2] - vals[k]


@jit
def segment_events(
    args: tuple[NDArray[Any], ...],
    ints: NDArray[np.int64],
    vals: NDArray[np.float64],
    ya: NDArray[np.float64],
    r: NDArray[np.float64],
    y: NDArray[np.float64],
    out: NDArray[np.float64],
) -> None:
    """`event_values` of a segment with model arguments `args` (`Model.args`): the links
    see a rigid gondola or parachute through its attachment point
    (model.forces.attachment_copy, into ya); the body kinds read the bodies themselves
    (their mass centres)."""
    node_off, link_i, link_f, gon_f, par_f = args[1], args[2], args[3], args[9], args[15]
    if gon_f.shape[0] > 0 or par_f.shape[0] > 0:
        attachment_copy(y, ya, node_off, gon_f, par_f, r)
        event_values(y, ya, out, ints, vals, node_off, link_i, link_f)
    else:
        event_values(y, y, out, ints, vals, node_off, link_i, link_f)
