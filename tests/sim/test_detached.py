"""Released parts integrated as their own system (sim/detached.py): a detached part
still follows the laws it would in the train's system, it leaves only when nothing joins
it to the train, and loosening a tolerance never costs more work."""

import math

import numpy as np
import pytest
from test_timeline import RECONTACT

from flighttrain.model.build import build_model
from flighttrain.scenario.load import load_scenario, parse_scenario
from flighttrain.scenario.schema import Scenario
from flighttrain.sim import detached
from flighttrain.sim.driver import Run, integrate
from flighttrain.sim.integrator import System, Tolerances

G0 = 9.80665  # Earth standard gravity (USSA76), uniform in these runs

#: a drag-free payload on a tether under a balloon of fixed size; the tether is cut at
#: its top at 0.5 s and the payload with the tether below the cut falls on its own
DROP = {
    "name": "drop",
    "environment": "earth",
    "train": [
        {"type": "point_mass", "name": "payload", "mass": 2.0},
        {"type": "tether", "name": "lower", "length": 4.0, "segments": 4,
         "linear_density": 0.01, "axial_stiffness": 1e4, "damping_ratio": 0.05},
        {"type": "point_mass", "name": "hook", "mass": 0.5},
        {"type": "tether", "name": "upper", "length": 2.0, "segments": 2,
         "linear_density": 0.01, "axial_stiffness": 1e4, "damping_ratio": 0.05},
        {"type": "balloon", "name": "balloon", "envelope_mass": 5.0,
         "inflation": {"kind": "radius", "times": [0.0], "values": [2.0]},
         "shedding_coefficient": 0.0},
    ],
    "initial": {"altitude": 1000.0, "velocity": [0.0, 0.0, 0.0]},
    "timeline": [
        {"name": "cut", "conditions": [{"kind": "elapsed", "value": 0.5}],
         "actions": [{"kind": "cut", "target": "upper"}]},
    ],
    "solver": {"t_end": 1.5, "output_rate": 100.0, "rtol": 1e-9, "atol_position": 1e-10,
               "atol_velocity": 1e-10},
}  # fmt: skip


def _with(scenario: Scenario, **solver: object) -> Scenario:
    return scenario.model_copy(update={"solver": scenario.solver.model_copy(update=solver)})


def test_a_detached_part_falls_freely_and_the_train_goes_on() -> None:
    """After the cut the part below it (payload, lower tether, hook and the cut
    segment's lower half) is its own system; drag-free, its momentum follows
    P(t) = P(t_c) - M g (t - t_c) (Newton; no impulse at the cut), to 1e-6 of M g.
    Against one coupled run at 1e-2 of the tolerances, the part's and the train's
    positions are no further off (within 1.5 times) than the same run's in one coupled
    system."""
    model = build_model(parse_scenario(DROP))
    run = integrate(model)
    assert run.complete, run.message
    assert [name for name, *_ in run.detached] == ["hook"]
    ((_, t_c, y_c),) = run.fired
    off = model.layout.node_offset
    part = [model.node_index("payload"), *range(1, model.node_index("hook") + 1)]
    m = model.node_f[part, 0]
    vz = run.y[:, off[part] + 5] @ m
    after = run.t > t_c
    expected = y_c[off[part] + 5] @ m - m.sum() * G0 * (run.t[after] - t_c)
    assert np.max(np.abs(vz[after] - expected)) < 1e-6 * m.sum() * G0
    assert run.part_counters.steps > 0
    coupled = integrate(build_model(_with(parse_scenario(DROP), detach_released=False)))
    assert coupled.detached == [] and coupled.part_counters.steps == 0
    s = parse_scenario(DROP).solver
    tighter = {k: getattr(s, k) * 1e-2 for k in ("rtol", "atol_position", "atol_velocity")}
    tight = _with(parse_scenario(DROP), detach_released=False, **tighter)
    ref = integrate(build_model(tight))
    train = [i for i in range(model.n_nodes) if i not in part]
    for nodes in (part, train):
        idx = (off[nodes][:, None] + np.arange(3)).ravel()
        own, one = (np.abs(r.y[:, idx] - ref.y[:, idx]).max() for r in (run, coupled))
        assert own <= 1.5 * one, (nodes, own, one)


def test_under_radau_a_detached_part_is_integrated_with_bdf_and_falls_freely(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    """The train on solver.method radau5, the released part on its own BDF system
    (sim/detached.py says why); the part's momentum follows Newton's free fall as above."""
    methods: list[str] = []

    class Recording(detached.Solver):
        def __init__(self, system: System, tol: Tolerances, *args: object) -> None:
            methods.append(tol.method)
            super().__init__(system, tol, *args)  # type: ignore[arg-type]

    monkeypatch.setattr(detached, "Solver", Recording)
    model = build_model(_with(parse_scenario(DROP), method="radau5"))
    run = integrate(model)
    assert run.complete, run.message
    assert methods == ["bdf"]  # the part's; the train's Solver is the driver's
    ((_, t_c, y_c),) = run.fired
    off = model.layout.node_offset
    part = [model.node_index("payload"), *range(1, model.node_index("hook") + 1)]
    m = model.node_f[part, 0]
    after = run.t > t_c
    vz = run.y[after][:, off[part] + 5] @ m
    expected = y_c[off[part] + 5] @ m - m.sum() * G0 * (run.t[after] - t_c)
    assert np.max(np.abs(vz - expected)) < 1e-6 * m.sum() * G0


def test_a_part_with_a_contact_pair_stays_in_the_train() -> None:
    """A released parachute that may strike the balloon (a balloon-parachute contact
    pair) is coupled to it by that pair: it stays in the train's system."""
    data = {
        **DROP,
        "train": [
            *DROP["train"],  # type: ignore[list-item]
            {"type": "tether", "name": "riser", "length": 3.0, "segments": 2,
             "linear_density": 0.002, "axial_stiffness": 5e4},
            {"type": "parachute", "name": "chute", "mass": 3.0, "radius": 0.3},
        ],
        "timeline": [
            {"name": "cut", "conditions": [{"kind": "elapsed", "value": 0.2}],
             "actions": [{"kind": "cut", "target": "riser"}]},
        ],
        "contact": {"balloon_parachute": {}},
    }  # fmt: skip
    run = integrate(build_model(parse_scenario(data)))
    assert run.detached == []
    data.pop("contact")
    run = integrate(build_model(parse_scenario(data)))
    assert [name for name, *_ in run.detached] == ["chute"]


def _work(run: Run, model_size: int) -> float:
    """Steps weighted by the states each solver integrates (a step's cost is linear in
    them: docs/speed.md): the train's at its size, each released part's at its own."""
    part_states = sum(n for _, _, n in run.detached)
    return run.counters.steps * model_size + run.part_counters.steps * part_states


@pytest.mark.parametrize("preset", ["descent-fast", "descent-slow"])
def test_loosening_a_tolerance_never_costs_more_work(preset: str) -> None:
    """Each tolerance (rtol, atol_position, atol_velocity) times 10, alone and all
    together: the work of the run (steps times states) is no larger than at the
    preset's own tolerances. In one coupled system it was: atol_velocity x10 took 1.7
    and 3.5 times the steps."""
    base = load_scenario(preset)
    s = base.solver
    model = build_model(base)
    work = _work(integrate(model), model.layout.size)
    knobs = ("rtol", "atol_position", "atol_velocity")
    for change in [*({k: getattr(s, k) * 10} for k in knobs),
                   {k: getattr(s, k) * 10 for k in knobs}]:  # fmt: skip
        loose = build_model(_with(base, **change))
        run = integrate(loose)
        assert run.complete, run.message
        assert _work(run, loose.layout.size) <= work, change


def test_recontact_of_a_detached_parachute_is_located_on_both_trajectories() -> None:
    """A heavy parachute released above a rising balloon falls onto it. It is its own
    system, so the recontact is found afterwards on the two sampled trajectories: the
    distance at the located time equals balloon radius + parachute radius (2.3 m) to
    1e-6 m, and the time agrees with the coupled system's located root to 1e-6 s."""
    times, gaps = [], []
    for detach in (True, False):
        scenario = _with(parse_scenario(RECONTACT), detach_released=detach)
        model = build_model(scenario)
        run = integrate(model)
        assert bool(run.detached) is detach
        (hit,) = [e for e in run.events if e.name == "recontact"]
        off = model.layout.node_offset
        a, b = model.node_index("parachute"), model.node_index("balloon")
        gaps.append(math.dist(hit.y[off[a] : off[a] + 3], hit.y[off[b] : off[b] + 3]))
        times.append(hit.time)
    assert gaps == pytest.approx([2.3, 2.3], abs=1e-6)
    assert times[0] == pytest.approx(times[1], abs=1e-6)
