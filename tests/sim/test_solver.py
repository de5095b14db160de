"""The CVODE wrapper (sim/integrator.Solver) at its edges: roots that meet, the run's
step budget and Ctrl-C inside a long output interval, and misuse refused before it can
touch freed or too-small memory."""

import os
import signal

import numpy as np
import pytest

from flighttrain.model.build import Model, build_model
from flighttrain.model.initial import initial_state
from flighttrain.scenario.load import load_scenario
from flighttrain.sim import events as ev
from flighttrain.sim import sundials as sd
from flighttrain.sim.callbacks import SegmentData, system
from flighttrain.sim.driver import Run, bandwidth, integrate, tolerances
from flighttrain.sim.integrator import Solver


def _solver() -> tuple[Solver, Model, np.ndarray]:
    model = build_model(load_scenario("descent-fast"))
    solver = Solver(system(model.layout.size, bandwidth(model)), tolerances(model))
    return solver, model, initial_state(model)


def _segment(model: Model, rows: list[ev.Event]) -> SegmentData:
    return SegmentData(model.core(events=ev.event_table(rows)), [e.direction for e in rows])


def test_two_roots_at_once_are_both_reported() -> None:
    solver, model, y0 = _solver()
    z0 = float(y0[2])
    # the same condition twice: the gondola 0.5 m lower than it starts, falling
    rows = [ev.Event(n, ev.ALTITUDE, 0, value=z0 - 0.5, direction=-1) for n in ("a", "b")]
    data = _segment(model, rows)
    with solver:
        step = solver.run(0.0, y0, np.zeros(0), 5.0, data.address, data.directions)
    assert step.events == (0, 1)
    assert step.y[-1, 2] == pytest.approx(z0 - 0.5, abs=1e-6)  # located where it holds


def test_directions_must_match_the_events() -> None:
    _, model, _ = _solver()
    rows = [ev.Event("a", ev.ALTITUDE, 0, value=0.0)] * 3
    with pytest.raises(ValueError, match="3 events but 1 directions"):
        SegmentData(model.core(events=ev.event_table(rows)), [0])


def test_a_root_count_the_record_does_not_have_fails_the_integration() -> None:
    """The solver watching more roots than the record has events would read past the
    record's rows: the root callback refuses instead (CVODE: root function failed)."""
    solver, model, y0 = _solver()
    data = _segment(model, [ev.Event("a", ev.ALTITUDE, 0, value=0.0, direction=-1)])
    with solver:
        step = solver.run(0.0, y0, np.zeros(0), 1.0, data.address, [-1, -1])
    assert not step.ok and step.message == sd.MESSAGES[-12]


def test_a_closed_solver_refuses_to_run() -> None:
    solver, model, y0 = _solver()
    solver.close()
    solver.close()  # twice is harmless
    data = _segment(model, [])
    with pytest.raises(sd.SundialsError, match="closed"):
        solver.run(0.0, y0, np.zeros(0), 1.0, data.address)


def test_the_step_budget_holds_inside_a_segment() -> None:
    sc = load_scenario("descent-fast")
    sc = sc.model_copy(update={"solver": sc.solver.model_copy(update={"max_steps": 1000})})
    run = integrate(build_model(sc))
    assert not run.complete
    assert run.message.startswith("step budget solver.max_steps = 1000 used up at t = ")
    # the first segment (to the inflation knot at 5 s) needs about 6,000 steps; the
    # budget stops it inside, not at its end
    assert run.counters.steps == 1000  # exactly: the output loop gives CVODE what is left
    assert run.t[-1] < 5.0


def test_ctrl_c_inside_a_long_output_interval_stops_there() -> None:
    sc = load_scenario("descent-fast")
    solver = sc.solver.model_copy(update={"output_rate": 0.01, "t_end": 200.0})
    model = build_model(sc.model_copy(update={"solver": solver}))
    integrate(model)  # compiled or loaded beforehand

    def progress(t: float) -> None:  # after the first 2,000 steps: before any sample
        if t > 0.0:
            os.kill(os.getpid(), signal.SIGINT)

    run = integrate(model, progress=progress)
    assert not run.complete and run.message.startswith("interrupted by the user at t = ")
    t_stop = float(run.message.split("t = ")[1].split(" s")[0])
    assert 0.0 < t_stop < 100.0  # inside the first 100-s output interval
    np.testing.assert_array_equal(run.t, [0.0])  # only the sample at t = 0 was due
    assert run.counters.steps < 2000 + 2 * Solver.CHUNK


def test_ctrl_c_between_samples_stops_within_a_chunk() -> None:
    """At descent-fast's 50 Hz the compiled output loop passes many samples per call; a
    Ctrl-C is still seen after at most Solver.CHUNK further steps, with every sample up
    to there kept and consistent with an uninterrupted run."""
    model = build_model(load_scenario("descent-fast"))
    whole = integrate(model)

    def progress(t: float) -> None:  # first called after 2,000 steps, inside segment 1
        if t > 0.0:
            os.kill(os.getpid(), signal.SIGINT)

    run = integrate(model, progress=progress)
    assert not run.complete and run.message.startswith("interrupted by the user at t = ")
    assert 2000 <= run.counters.steps < 2000 + 2 * Solver.CHUNK
    n = len(run.t)
    assert 1 < n < len(whole.t)
    # the same step sequence up to the stop: the kept samples are the whole run's
    np.testing.assert_array_equal(run.t, whole.t[:n])
    np.testing.assert_array_equal(run.y, whole.y[:n])


def test_a_run_that_needs_exactly_its_budget_completes() -> None:
    """The samples after the last step need no step (CVODE interpolates them), so a
    budget equal to the steps a run takes is enough, and one less is not."""
    sc = load_scenario("ripstitch-pull")
    needed = integrate(build_model(sc)).counters.steps

    def run(budget: int) -> Run:
        solver = sc.solver.model_copy(update={"max_steps": budget})
        return integrate(build_model(sc.model_copy(update={"solver": solver})))

    exact, short = run(needed), run(needed - 1)
    assert exact.complete and exact.counters.steps == needed
    assert not short.complete and short.counters.steps == needed - 1
