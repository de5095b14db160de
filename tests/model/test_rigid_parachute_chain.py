"""The rigid parachute as the top body of a train (model/parachute.py wired into
model.forces.rhs, the Jacobian, the initial state and the driver).

Held at zero angle of attack (a vertical descent with no lateral force) it is the
point-mass parachute of the same mass, C_D = C_T(0), area and axial added mass
(MODEL.md sec. 4): the two trains must give the same trajectory, to the integration
tolerance, and the same terminal speed to round-off.
"""

from typing import Any

import numpy as np
import pytest

from flighttrain.model import layout as lay
from flighttrain.model.build import build_model
from flighttrain.model.forces import rhs
from flighttrain.model.initial import terminal_descent_speed
from flighttrain.model.jacobian import dense_jacobian
from flighttrain.results.dataset import build_dataset
from flighttrain.scenario.load import load_scenario
from flighttrain.scenario.schema import Scenario
from flighttrain.sim.driver import bandwidth, integrate


def _pair(t_end: float, tilt_deg: float = 0.0) -> tuple[Scenario, Scenario]:
    """descent-slow without shedding, with its point-mass parachute and a rigid twin."""
    d: dict[str, Any] = load_scenario("descent-slow").model_dump()
    d["solver"].update(t_end=t_end, rtol=1e-9, atol_position=1e-9, atol_velocity=1e-9)
    d["initial"]["tilt_deg"] = tilt_deg
    for it in d["train"]:
        if it["type"] == "balloon":
            it["shedding_coefficient"] = 0.0
    d["train"][-1]["added_mass_coefficient"] = 1.07
    point = Scenario.model_validate(d)
    d["train"][-1] = {
        "type": "rigid_parachute",
        "name": "parachute",
        "mass": 1.0,
        "radius": 2.0,
        "transverse_inertia": 2.0,
        "axial_inertia": 3.0,
        "confluence": [0.0, 0.0, 0.0],  # the riser at the mass centre, as on a point
        "drag_coefficient": 0.75,
        "axial_added_mass_coefficient": 1.07,
    }
    return point, Scenario.model_validate(d)


def test_held_at_zero_incidence_it_is_the_point_mass_parachute() -> None:
    point, rigid = _pair(t_end=20.0)
    mp, mr = build_model(point), build_model(rigid)
    assert terminal_descent_speed(mr) == pytest.approx(terminal_descent_speed(mp), rel=1e-12)
    rp, rr = integrate(mp), integrate(mr)
    assert rp.complete and rr.complete
    for name in ("gondola", "balloon", "parachute"):
        zp = rp.y[:, mp.layout.node_offset[mp.node_index(name)] + 2]
        zr = rr.y[:, mr.layout.node_offset[mr.node_index(name)] + 2]
        assert np.max(np.abs(zp - zr)) < 1e-5, name
    o = mr.layout.node_offset[-1]
    q = rr.y[:, o + lay.PS_QUAT : o + lay.PS_QUAT + 4]
    assert np.max(np.abs(q - [1.0, 0.0, 0.0, 0.0])) < 1e-12  # it never turned


def test_jacobian_matches_finite_differences_in_the_parachute_block() -> None:
    """Every column that couples the parachute to the train, at a perturbed taut state."""
    _, rigid = _pair(t_end=1.0, tilt_deg=8.0)
    model = build_model(rigid)
    from flighttrain.model.initial import initial_state

    rng = np.random.default_rng(3)
    y = initial_state(model)
    # every link 1 % stretched: taut by far more than the difference steps (a link at
    # exactly its unstretched length sits on the slack kink)
    pos = model.layout.positions(y)
    for i, o in enumerate(model.layout.node_offset):
        y[o : o + 3] = pos[0] + 1.01 * (pos[i] - pos[0])
    o = model.layout.node_offset[-1]
    y[o + 10 : o + 13] = rng.normal(0.0, 0.3, 3)  # tumbling a little
    y[o + 3 : o + 6] += rng.normal(0.0, 1.0, 3)
    n = len(y)
    core = model.core()
    jac = dense_jacobian(0.0, y, core, bandwidth(model))
    cols = list(range(int(model.layout.node_offset[-2]), n))
    f_p, f_m = np.zeros(n), np.zeros(n)
    fd = np.zeros((n, len(cols)))
    for c, k in enumerate(cols):
        h = 1e-6 * max(1.0, abs(y[k]))
        yp, ym = y.copy(), y.copy()
        yp[k] += h
        ym[k] -= h
        rhs(0.0, yp, f_p, core)
        rhs(0.0, ym, f_m, core)
        fd[:, c] = (f_p - f_m) / (2 * h)
    # each row against its own largest entry (what a Newton step on that row sees): the
    # model's columns here are forward differences with steps 1.5e-8 max(1, |y|), so
    # their round-off is about 1e-16 |f_row| / 1.5e-8 (|f_row| up to 1e5 m/s^2 on a stiff
    # tether node) and their truncation about the step over a segment length: 1.5e-5 m
    # at 1 km altitude against 1-m segments
    row_scale = np.maximum(np.abs(fd).max(axis=1), 1.0)
    err = np.abs(jac[:, cols] - fd) / row_scale[:, None]
    assert err.max() < 1e-4


def test_tilted_rigid_parachute_turns_back_into_the_flow(tmp_path: Any) -> None:
    """Released at 8 deg from the vertical with a statically stable default table, the
    angle of attack comes down; the riser stays taut and the run completes."""
    _, rigid = _pair(t_end=10.0, tilt_deg=8.0)
    d = rigid.model_dump()
    d["train"][-1]["confluence"] = [0.0, 0.0, -2.0]
    d["train"][-1]["pitch_damping"] = -0.5
    model = build_model(Scenario.model_validate(d))
    run = integrate(model)
    assert run.complete, run.message
    alpha = build_dataset(model, run).parachute_angle_of_attack_deg.values
    assert alpha[0] == pytest.approx(8.0, abs=0.5)  # it starts tilted, in a vertical flow
    assert max(alpha[-50:]) < 0.5 * max(alpha)
