"""initial.stretch = "taut": the train starts with every link at the tension that moves it
as one body (model.initial.taut_tensions).

The references are d'Alembert's principle, derived here: a straight train moving as one
rigid body has every node accelerating equally along its line, and held by an anchor,
none at all. The model supplies only the right-hand side at the initial state.
"""

import math
import tomllib

import numpy as np
import pytest

import flighttrain
from conftest import (
    G0,
    anchor,
    balloon,
    hanging_train,
    lumped_node_masses,
    make_scenario,
    parachute,
    point_mass,
    scenario_dict,
    tether,
)
from flighttrain.model.build import Model, build_model
from flighttrain.model.forces import rhs
from flighttrain.model.initial import initial_state
from flighttrain.model.layout import L_EA, L_L0
from flighttrain.scenario.load import ScenarioError, parse_scenario, preset_text
from flighttrain.scenario.schema import Scenario


def _taut(train: list[dict[str, object]], **kwargs: object) -> Scenario:
    data = scenario_dict(train, **kwargs)  # type: ignore[arg-type]
    data["initial"]["stretch"] = "taut"
    return parse_scenario(data)


def _along_line_acceleration(model: Model, tilt_deg: float) -> np.ndarray:
    """Each node's acceleration at t = 0 along the train's line (upward) [m/s^2]."""
    y = initial_state(model)
    ydot = np.zeros_like(y)
    rhs(0.0, y, ydot, model.core())
    tilt = math.radians(tilt_deg)
    up = np.array([math.sin(tilt), 0.0, math.cos(tilt)])
    acc = np.array([ydot[o + 3 : o + 6] for o in model.layout.node_offset])
    return acc @ up


def _tensions(model: Model) -> np.ndarray:
    """Link tensions [N] at the initial state, from the stretched lengths (EA strain)."""
    y = initial_state(model)
    pos = model.layout.positions(y[None, :])[0]
    strain = np.linalg.norm(np.diff(pos, axis=0), axis=1) / model.link_f[:, L_L0] - 1.0
    return model.link_f[:, L_EA] * strain


def _round_off(ea: float, l0: float, m_node: float) -> float:
    """Acceleration [m/s^2] that the round-off of positions near the 1-km start altitude
    (a few ulp) makes on a line node: ulp(z) times its stiffness 2 EA / l0 over its mass."""
    return 4 * np.spacing(1000.0) * 2 * ea / (l0 * m_node)


@pytest.mark.parametrize("tilt", [0.0, 10.0, 35.0])
def test_pendulum_released_taut_carries_the_weight_component(tilt: float) -> None:
    m, length, segments, rho_l, ea = 5.0, 20.0, 10, 0.0015, 66000.0
    train = hanging_train(m, length, segments, rho_l, ea)
    model = build_model(_taut(train, tilt_deg=tilt))
    # released from rest: link j holds the nodes 0..j below it against g cos(tilt),
    # the rigid pendulum's tension at release (no centripetal term at rest)
    below = np.cumsum(lumped_node_masses(m, length, segments, rho_l)[:-1])
    expected = below * G0 * math.cos(math.radians(tilt))
    np.testing.assert_allclose(_tensions(model), expected, rtol=1e-9)
    # and so no node accelerates along the line at release, to the round-off of the
    # positions (a few ulp of the 1-km altitude) times a node's stiffness over its mass
    acc = _along_line_acceleration(model, tilt)
    l0 = length / segments
    round_off = _round_off(ea, l0, rho_l * l0)
    assert round_off < 1e-5 * G0
    assert np.abs(acc).max() < round_off


def test_unstretched_release_is_a_drop() -> None:
    """The default (stretch = "none") starts every node in free fall along the line."""
    train = hanging_train(5.0, 20.0, 4, 0.0015, 66000.0)
    model = build_model(make_scenario(train))
    np.testing.assert_allclose(_along_line_acceleration(model, 0.0)[:-1], -G0, rtol=1e-12)


def test_free_train_accelerates_as_one_body() -> None:
    # a parachute pulling a bob up through still air faster than it can hold: the train
    # is not in equilibrium, so the tensions must split its acceleration F / M
    train = [point_mass("bob", 5.0), tether("riser", 10.0, 4, 0.01, 5e4), parachute("chute")]
    for tilt in (0.0, 20.0):
        model = build_model(_taut(train, velocity=(0.0, 0.0, -8.0), tilt_deg=tilt))
        acc = _along_line_acceleration(model, tilt)
        assert abs(acc[0]) > 1.0  # the case has a net force: a genuine check of the split
        # equal to the round-off of the positions times a node's stiffness over its mass
        l0, m_node = 10.0 / 4, 0.01 * 10.0 / 4
        np.testing.assert_allclose(acc, acc[0], rtol=0, atol=_round_off(5e4, l0, m_node))
        assert (_tensions(model) > 0.0).all()


def test_tethered_balloon_above_its_anchor() -> None:
    # anchor at the bottom: the link holds the net lift of everything above it
    train = [anchor("winch"), tether("line", 30.0, 6, 0.02, 2e4), balloon("balloon")]
    model = build_model(_taut(train, tilt_deg=5.0))
    acc = _along_line_acceleration(model, 5.0)
    assert np.abs(acc[1:]).max() < _round_off(2e4, 5.0, 0.02 * 5.0)
    tension = _tensions(model)
    assert (tension > 100.0).all()  # 2-m helium balloon: about 300 N of lift
    # each segment holds one interior node's weight component less than the one above
    m_seg = 0.02 * 30.0 / 6
    np.testing.assert_allclose(
        np.diff(tension), m_seg * G0 * math.cos(math.radians(5.0)), rtol=1e-6
    )


def test_taut_release_does_not_bounce() -> None:
    """Released taut, a hanging mass stays at its static stretch; released unstretched it
    drops and oscillates about it with amplitude delta = m g l / EA (undamped)."""
    m, ea, length = 2.0, 1000.0, 1.0
    delta = m * G0 * length / ea
    period = 2 * math.pi * math.sqrt(m * length / ea)
    train = hanging_train(m, length, 1, 1e-9, ea)
    runs = {
        "none": flighttrain.simulate(make_scenario(train, t_end=3 * period, output_rate=400)),
        "taut": flighttrain.simulate(_taut(train, t_end=3 * period, output_rate=400)),
    }
    z_eq = {}
    for k, ds in runs.items():
        assert ds.attrs["status"] == "complete", ds.attrs["message"]
        pos = ds.node_position.values
        z_eq[k] = pos[:, 0, 2] - (pos[0, -1, 2] - length - delta)
    assert np.abs(z_eq["none"]).max() == pytest.approx(delta, rel=1e-3)
    assert np.abs(z_eq["taut"]).max() < 1e-5 * delta


def test_two_anchors_are_refused() -> None:
    train = [anchor("low"), tether("line", 10.0, 2), point_mass("mid"), tether("t2"), anchor("hi")]
    with pytest.raises(ScenarioError, match=r"initial.stretch = \"taut\": the anchors"):
        initial_state(build_model(_taut(train)))


def test_ripstitch_over_its_tearing_force_is_refused() -> None:
    rip = {
        "type": "ripstitch", "name": "rs", "length": 0.5, "f_min": 10.0, "f_max": 20.0,
        "dx_stitch": 0.01, "dx_max": 0.3, "elastic_stiffness": 1e4,
    }  # fmt: skip
    model = build_model(_taut([point_mass("bob", 5.0), rip, anchor()]))
    with pytest.raises(ScenarioError, match=r"ripstitch 'rs.*' would start at 49.03 N"):
        initial_state(model)


def test_rigid_gondola_train_is_refused() -> None:
    data = tomllib.loads(preset_text("pointing-gust"))
    data["initial"] = {"altitude": 1000.0, "velocity": [0.0, 0.0, 0.0], "stretch": "taut"}
    with pytest.raises(ScenarioError, match=r"initial.stretch = \"taut\" is for trains"):
        initial_state(build_model(parse_scenario(data)))


def test_a_link_that_would_push_goes_slack_and_the_parts_move_apart() -> None:
    # two parachutes with a bob between, descending fast: the lower chute's drag would
    # push the bob up through its riser, so that riser goes slack, and the two parts
    # then move on their own, each as one body (a review's counter-example)
    train = [
        parachute("low", mass=1.0, radius=2.0),
        tether("t1", 5.0, 2, 0.01, 5e4),
        point_mass("bob", 10.0),
        tether("t2", 5.0, 2, 0.01, 5e4),
        parachute("top", mass=1.0, radius=3.0),
    ]
    model = build_model(_taut(train, velocity=(0.0, 0.0, -15.0)))
    tension = _tensions(model)
    slack = np.abs(tension) < 1e-6
    assert slack[0] and not slack[1:].any()  # the lower riser's bottom segment only
    acc = _along_line_acceleration(model, 0.0)
    l0, m_node = 2.5, 0.01 * 2.5
    atol = _round_off(5e4, l0, m_node)
    # the part above the slack link (nodes 1..5) moves as one; node 0 falls on its own
    np.testing.assert_allclose(acc[1:], acc[1], rtol=0, atol=atol)
    assert abs(acc[0] - acc[1]) > 1.0


def test_an_anchored_train_must_move_with_its_anchor() -> None:
    line = tether("line", 10.0, 2, 0.01, 1e4)
    train = [point_mass("bob", 5.0), line, anchor("winch", (0.0, 0.0, -2.0))]
    with pytest.raises(ScenarioError, match=r"is not the velocity \[0.0, 0.0, -2.0\]"):
        initial_state(build_model(_taut(train)))
    model = build_model(_taut(train, velocity=(0.0, 0.0, -2.0)))  # moving with it: held
    assert np.abs(_along_line_acceleration(model, 0.0)[:-1]).max() < _round_off(1e4, 5.0, 0.05)


def test_float_refuses_a_ripstitch_that_would_start_torn() -> None:
    # the static stretch of a float start uses the same ripstitch law (f_max check)
    rip = {
        "type": "ripstitch", "name": "rs", "length": 0.5, "f_min": 10.0, "f_max": 20.0,
        "dx_stitch": 0.01, "dx_max": 0.3, "elastic_stiffness": 1e4,
    }  # fmt: skip
    data = scenario_dict([point_mass("bob", 5.0), rip, balloon("balloon", radius=3.0)])
    data["initial"] = {"altitude": "float"}
    with pytest.raises(ScenarioError, match=r"ripstitch 'rs.*' would start at 4.*N"):
        initial_state(build_model(parse_scenario(data)))
