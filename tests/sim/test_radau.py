"""The compiled Radau IIA(5) (solver.method = "radau5", sim/radau.py) on equations with
published solutions, beside the problems every method is asked in
tests/sim/test_solver_problems.py (Robertson at t = 40, the linear stiff system, the
falling ball's root):

- HIRES, Schaefer's 8-species plant-physiology kinetics (Hairer and Wanner, Solving
  Ordinary Differential Equations II, 2nd ed., 1996, sec. IV.10), against the reference
  at t = 321.8122 of the IVP test set of Mazzia and Magherini (problem HIRES, 16 digits;
  scipy's Radau at rtol 1e-12 reproduces it to 8e-13 relative);
- Robertson to t = 1e11 (the same test set's ROBER);
- the method's state carried across calls: a run cut into chunks of a few steps, as a
  Ctrl-C check or a step budget cuts it, gives the same numbers bit for bit, and a run
  stopped by its step budget ends on the exact solution.
"""

from typing import Any

import numpy as np
import pytest
from test_solver_problems import (
    K_ROBERTSON,
    REF_1E11,
    A,
    _compile,
    _exact,
    _lin_jac,
    _lin_rhs,
    _run,
    _tolerances,
    robertson,  # noqa: F401  (a fixture)
)  # fmt: skip

from flighttrain.sim import callback_api as api
from flighttrain.sim import radau
from flighttrain.sim.integrator import Solver, System

HIRES_T = 321.8122
#: Mazzia and Magherini, IVP test set, HIRES: y(321.8122)
HIRES_REF = (
    0.7371312573325668e-3, 0.1442485726316185e-3, 0.5888729740967575e-4,
    0.1175651343283149e-2, 0.2386356198831331e-2, 0.6238968252742796e-2,
    0.2849998395185769e-2, 0.2850001604814231e-2,
)  # fmt: skip
HIRES_Y0 = [1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0057]


def _hires_rhs(t: float, y_v: Any, ydot_v: Any, user: Any) -> int:
    h = api.header(user)
    y, f = api.state(h, y_v), api.state(h, ydot_v)
    f[0] = -1.71 * y[0] + 0.43 * y[1] + 8.32 * y[2] + 0.0007
    f[1] = 1.71 * y[0] - 8.75 * y[1]
    f[2] = -10.03 * y[2] + 0.43 * y[3] + 0.035 * y[4]
    f[3] = 8.32 * y[1] + 1.71 * y[2] - 1.12 * y[3]
    f[4] = -1.745 * y[4] + 0.43 * y[5] + 0.43 * y[6]
    f[5] = -280.0 * y[5] * y[7] + 0.69 * y[3] + 1.71 * y[4] - 0.43 * y[5] + 0.69 * y[6]
    f[6] = 280.0 * y[5] * y[7] - 1.81 * y[6]
    f[7] = -f[6]
    return 0


def _hires_jac(t: float, y_v: Any, fy: Any, jac_m: Any, user: Any, a: Any, b: Any, c: Any) -> int:
    h = api.header(user)
    y, jac = api.state(h, y_v), api.band(h, jac_m)
    entries = (
        (0, 0, -1.71), (0, 1, 0.43), (0, 2, 8.32), (1, 0, 1.71), (1, 1, -8.75),
        (2, 2, -10.03), (2, 3, 0.43), (2, 4, 0.035), (3, 1, 8.32), (3, 2, 1.71),
        (3, 3, -1.12), (4, 4, -1.745), (4, 5, 0.43), (4, 6, 0.43),
        (5, 3, 0.69), (5, 4, 1.71), (5, 5, -280.0 * y[7] - 0.43), (5, 6, 0.69),
        (5, 7, -280.0 * y[5]), (6, 5, 280.0 * y[7]), (6, 6, -1.81), (6, 7, 280.0 * y[5]),
        (7, 5, -280.0 * y[7]), (7, 6, 1.81), (7, 7, -280.0 * y[5]),
    )  # fmt: skip
    for i, j, v in entries:
        jac.cols[j, jac.smu + i - j] = v
    return 0


@pytest.fixture(scope="module")
def hires() -> System:
    rhs = _compile(_hires_rhs, api.RHS_SIGNATURE)
    return System(8, rhs, (3, 2), jacobian=_compile(_hires_jac, api.JACOBIAN_SIGNATURE))


def test_hires_reaches_the_reference_and_its_error_follows_rtol(hires: System) -> None:
    errors = {}
    for rtol in (1e-6, 1e-9):
        tol = _tolerances(8, rtol, 1e-4 * rtol, method="radau5")
        step, solver = _run(hires, tol, HIRES_Y0, [1.0, 10.0, HIRES_T])
        assert step.ok and step.t[-1] == HIRES_T
        errors[rtol] = np.abs(step.y[-1] / np.array(HIRES_REF) - 1.0).max()
        # RADAU5's tolerance transformation (sim.radau.internal_tolerances) is there to
        # make the global error track rtol: within ten times it
        assert errors[rtol] < 10.0 * rtol, errors
    # a thousand times tighter, at least a hundred times closer (measured: 190)
    assert errors[1e-9] < errors[1e-6] / 100.0, errors
    # 415 steps at 1e-9 here; a lost Jacobian or a wrong band costs thousands
    assert solver.counters.steps < 1_000, solver.counters


def test_the_newton_matrices_are_factored_on_the_band_the_jacobian_fills(
    hires: System,
) -> None:
    """HIRES' Jacobian (Hairer and Wanner, sec. IV.10) reaches 2 below and 2 above the
    diagonal; declared as 3 and 2, or as the full 7 and 7, the factors are taken on that
    filled band, and the run is the same to the last bit (that the filled band's factors
    are the declared band's is tests/sim/test_band_lu.py's)."""
    tol = _tolerances(8, 1e-8, 1e-12, method="radau5")
    runs = []
    for bands in ((3, 2), (7, 7)):
        system = System(8, hires.rhs, bands, jacobian=hires.jacobian)
        step, solver = _run(system, tol, HIRES_Y0, [1.0, 10.0, HIRES_T])
        assert step.ok
        iv = solver._work.iv
        assert (iv[radau.I_LU_ML], iv[radau.I_LU_MU]) == (2, 2)
        runs.append(step)
    np.testing.assert_array_equal(runs[0].y, runs[1].y)
    np.testing.assert_array_equal(runs[0].t, runs[1].t)


def test_robertson_to_1e11(robertson: System) -> None:  # noqa: F811
    tol = _tolerances(3, 1e-8, [1e-20, 1e-24, 1e-12], method="radau5")
    times = [40.0 * 10.0**k for k in range(10)] + [1e11]
    step, solver = _run(robertson, tol, [1.0, 0.0, 0.0], times, K_ROBERTSON.ctypes.data)
    assert step.ok and step.t[-1] == 1e11
    np.testing.assert_allclose(step.y[-1], REF_1E11, rtol=2e-5)
    assert abs(step.y[-1].sum() - 1.0) < 1e-12  # mass is conserved (the rhs sums to 0)
    assert solver.counters.steps < 2_000, solver.counters  # 810 here


def test_chunks_of_a_few_steps_give_the_same_numbers(hires: System) -> None:
    tol = _tolerances(8, 1e-8, 1e-12, method="radau5")
    times = np.linspace(0.0, HIRES_T, 41)[1:]
    whole, _ = _run(hires, tol, HIRES_Y0, list(times))
    with Solver(hires, tol) as solver:
        solver.CHUNK = 3  # the output loop returns to Python every 3 steps
        cut = solver.run(0.0, np.array(HIRES_Y0), times, HIRES_T)
    np.testing.assert_array_equal(cut.t, whole.t)
    np.testing.assert_array_equal(cut.y, whole.y)


def test_a_step_budget_stops_on_the_solution() -> None:
    rhs = _compile(_lin_rhs, api.RHS_SIGNATURE)
    system = System(3, rhs, (2, 2), jacobian=_compile(_lin_jac, api.JACOBIAN_SIGNATURE))
    a = np.ascontiguousarray(A.ravel())
    y0 = np.array([1.0, 2.0, -1.0])
    tol = _tolerances(3, 1e-9, 1e-12, steps=40, method="radau5")
    step, solver = _run(system, tol, list(y0), [1e-3, 5.0], a.ctypes.data)
    assert not step.ok and "too much work" in step.message
    assert solver.counters.steps == 40
    t_end = step.t[-1]
    assert 0.0 < t_end < 5.0
    np.testing.assert_allclose(step.y[-1], _exact(t_end, y0), rtol=0, atol=1e-8)
