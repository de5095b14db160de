"""Initial state: the train laid out straight at zero tension, moving as one body."""

import math

import numpy as np
from numpy.typing import NDArray
from scipy.optimize import brentq

from flighttrain.model.build import Model
from flighttrain.model.forces import assemble
from flighttrain.model.layout import L_L0, LI_UPPER
from flighttrain.scenario.load import ScenarioError
from flighttrain.scenario.schema import Anchor


def _straight(model: Model, velocity: NDArray[np.float64]) -> NDArray[np.float64]:
    init = model.scenario.initial
    tilt = math.radians(init.tilt_deg)
    up = np.array([math.sin(tilt), 0.0, math.cos(tilt)])
    y = np.zeros(model.layout.size)
    pos = np.array([0.0, 0.0, init.altitude])
    offsets = model.layout.node_offset
    y[offsets[0] : offsets[0] + 3] = pos
    # links are stored bottom to top, each from node k to node k + 1 of the chain
    for j in range(len(model.link_i)):
        pos = pos + model.link_f[j, L_L0] * up
        o = offsets[model.link_i[j, LI_UPPER]]
        y[o : o + 3] = pos
    for o in offsets:
        y[o + 3 : o + 6] = velocity
    for item in model.scenario.train:
        if isinstance(item, Anchor):
            o = offsets[model.node_index(item.name)]
            y[o + 3 : o + 6] = item.velocity
    return y


def net_vertical_force(model: Model, descent_speed: float) -> float:
    """Sum of external vertical forces [N] on the train moving straight down at a speed [m/s]."""
    y = _straight(model, np.array([0.0, 0.0, -descent_speed]))
    n = model.n_nodes
    force = np.zeros((n, 3))
    mass = np.zeros(n)
    phase_rate = np.zeros(len(model.bal_i))
    nf, no, li, lf, bi, bf, infl, atm, wnd, _ = model.args()
    assemble(0.0, y, nf, no, li, lf, bi, bf, infl, atm, wnd, force, mass, phase_rate)
    return float(force[:, 2].sum())


def terminal_descent_speed(model: Model) -> float:
    """Speed [m/s] at which drag balances net weight (sum of vertical forces zero)."""
    f0 = net_vertical_force(model, 0.0)
    if f0 >= 0.0:
        raise ScenarioError(
            f"initial.velocity = 'terminal': the train is lighter than air at the start "
            f"(net force at rest {f0:.3g} N upward); give a velocity vector instead"
        )
    hi = 1.0
    while net_vertical_force(model, hi) < 0.0:
        hi *= 2.0
        if hi > 1e5:
            raise ScenarioError(
                "initial.velocity = 'terminal': the train has no drag to balance its weight; "
                "give a velocity vector instead"
            )
    return float(brentq(lambda v: net_vertical_force(model, v), 0.0, hi, xtol=1e-12, rtol=1e-12))


def initial_state(model: Model) -> NDArray[np.float64]:
    """y0: the train straight (tilted by initial.tilt_deg), every node at the same velocity."""
    init = model.scenario.initial
    if init.velocity == "terminal":
        velocity = np.array([0.0, 0.0, -terminal_descent_speed(model)])
    else:
        velocity = np.asarray(init.velocity, dtype=float)
    return _straight(model, velocity)
