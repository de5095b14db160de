"""Ctrl-C during a run: the driver stops at the next output time and keeps every
sample it computed, marked incomplete (the brief: a run that fails part-way keeps what it
computed)."""

import os
import signal
import threading

import numpy as np

from flighttrain.model.build import build_model
from flighttrain.scenario.load import load_scenario
from flighttrain.sim.driver import integrate


def test_sigint_stops_the_run_and_keeps_its_samples() -> None:
    sc = load_scenario("mars-deployment")
    short = sc.model_copy(update={"solver": sc.solver.model_copy(update={"t_end": 0.5})})
    integrate(build_model(short))  # compiled or loaded: the timer below hits the run
    model = build_model(sc)
    timer = threading.Timer(1.5, lambda: os.kill(os.getpid(), signal.SIGINT))
    timer.start()
    try:
        run = integrate(model)
    finally:
        timer.cancel()
    assert not run.complete
    assert run.message.startswith("interrupted by the user at t = ")
    t_stop = float(run.message.split("t = ")[1].split(" s")[0])
    assert 0.0 < t_stop < sc.solver.t_end
    # every output sample up to the interrupt, on the grid, none after it
    rate = sc.solver.output_rate
    expected = np.arange(int(np.floor(t_stop * rate + 1e-9)) + 1) / rate
    np.testing.assert_allclose(run.t, expected, atol=1e-9)
    assert np.all(np.isfinite(run.y))
    # the default handler is back: a second Ctrl-C would interrupt Python again
    assert signal.getsignal(signal.SIGINT) is signal.default_int_handler


def test_ctrl_c_between_two_segments_ends_the_run_there() -> None:
    """A SIGINT handled between two solver calls (where no root can see it) stops the
    run before the next segment, keeping everything computed so far."""
    from flighttrain.sim import driver

    sc = load_scenario("mars-deployment")
    sc = sc.model_copy(update={"solver": sc.solver.model_copy(update={"t_end": 300.0})})
    it = driver._Integration(build_model(sc), None)
    it.segment()
    t_first = it.t
    assert 0.0 < t_first < 300.0
    it.interrupted[0] = True  # what the handler does
    while it.running and it.t < it.t_end and not it.stop_if_interrupted():
        it.segment()
    run = it.finish()
    assert not run.complete and run.message.startswith("interrupted by the user")
    assert run.t[-1] <= t_first + 1e-9
