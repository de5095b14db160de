"""The solver (sim.integrator.Solver) on equations that are not flight trains, with
published or exact solutions: it knows only the System it is given.

- Robertson's chemical kinetics, the classical stiff test (Hairer and Wanner, Solving
  Ordinary Differential Equations II, 2nd ed., 1996, sec. IV.1 and IV.10); reference
  values at t = 40 and 1e11 from the IVP test set of Mazzia and Magherini (problem
  ROBER, computed there with RADAU5 at tolerance 1e-12), and the large-t law of y1
  between them, derived in `test_robertson_follows_its_large_time_law`.
- a linear stiff system y' = A y with eigenvalues -1, -1e3, -1e6 and exact solution
  S exp(L t) S^-1 y0, with the analytic band Jacobian;
- a falling ball with a located root: exact impact time (v0 + sqrt(v0^2 + 2 g h)) / g;
  it has no Jacobian function, so CVODE's own difference quotients serve.

Effort is guarded with counts, as scipy's solve_ivp tests do, never with seconds: the
budgets are about twice what CVODE 7.x takes here, so a stiffness regression (a lost
Jacobian, a wrong band) fails loudly.
"""

import math
from typing import Any

import numba
import numpy as np
import pytest
from numpy.typing import NDArray

from flighttrain.sim import arkode
from flighttrain.sim import callback_api as api
from flighttrain.sim.integrator import METHODS, Advance, Solver, System, Tolerances

#: ARKODE's methods run where its library is (CI installs it; docs/speed.md)
needs_arkode = pytest.mark.skipif(not arkode.available(), reason="no ARKODE library here")
#: every method, ARKODE's marked
ALL_METHODS = [
    m if m in ("bdf", "radau5") else pytest.param(m, marks=needs_arkode) for m in METHODS
]

# --- Robertson: k = (k1, k2, k3) = (0.04, 3e7, 1e4) is the caller's data -------------

K_ROBERTSON = np.array([0.04, 3e7, 1e4])
#: Mazzia and Magherini, IVP test set, ROBER (10 digits, as widely reproduced)
REF_40 = (0.7158270687, 9.185534764e-6, 0.2841637457)
REF_1E11 = (0.2083340149701255e-7, 0.8333360770334713e-13, 0.9999999791665050)


def _rob_rhs(t: float, y_v: Any, ydot_v: Any, user: Any) -> int:
    h = api.header(user)
    y, f, k = api.state(h, y_v), api.state(h, ydot_v), api.data_array(h, 3)
    f[0] = -k[0] * y[0] + k[2] * y[1] * y[2]
    f[2] = k[1] * y[1] * y[1]
    f[1] = -f[0] - f[2]
    return 0


def _rob_jac(t: float, y_v: Any, fy: Any, jac_m: Any, user: Any, a: Any, b: Any, c: Any) -> int:
    h = api.header(user)
    y, k, jac = api.state(h, y_v), api.data_array(h, 3), api.band(h, jac_m)
    rows = (
        (-k[0], k[2] * y[2], k[2] * y[1]),
        (k[0], -k[2] * y[2] - 2.0 * k[1] * y[1], -k[2] * y[1]),
        (0.0, 2.0 * k[1] * y[1], 0.0),
    )
    for i in range(3):
        for j in range(3):
            jac.cols[j, jac.smu + i - j] = rows[i][j]
    return 0


def _compile(fn: Any, signature: Any) -> int:
    return int(numba.cfunc(signature)(fn).address)


@pytest.fixture(scope="module")
def robertson() -> System:
    return System(
        3,
        _compile(_rob_rhs, api.RHS_SIGNATURE),
        (2, 2),
        jacobian=_compile(_rob_jac, api.JACOBIAN_SIGNATURE),
    )


def _tolerances(
    n: int, rtol: float, atol: float | list[float], steps: int = 100_000, method: str = "bdf"
) -> Tolerances:
    a = np.broadcast_to(np.asarray(atol, dtype=float), (n,)).copy()
    return Tolerances(rtol=rtol, atol=a, max_steps=steps, max_order=5, method=method)


def _run(system: System, tol: Tolerances, y0: list[float], times: list[float], data: int = 0,
         directions: list[int] | None = None) -> tuple[Advance, Solver]:  # fmt: skip
    solver = Solver(system, tol)
    with solver:
        out = solver.run(0.0, np.array(y0, dtype=float), np.array(times), times[-1], data,
                         directions)  # fmt: skip
    return out, solver


@pytest.mark.parametrize("method", ALL_METHODS)
def test_robertson_reaches_the_reference_at_t_40(robertson: System, method: str) -> None:
    tol = _tolerances(3, 1e-10, [1e-14, 1e-18, 1e-14], method=method)
    step, solver = _run(robertson, tol, [1.0, 0.0, 0.0], [0.4, 4.0, 40.0], K_ROBERTSON.ctypes.data)
    assert step.ok and step.t[-1] == 40.0
    # the reference has 10 digits; at rtol 1e-10 the global error is a few 1e-9 relative
    np.testing.assert_allclose(step.y[-1], REF_40, rtol=2e-8)
    assert abs(step.y[-1].sum() - 1.0) < 1e-12  # mass is conserved (the rhs sums to 0)
    c = solver.counters
    if method == "bdf":
        assert c.steps < 2_000 and c.rhs_evaluations < 4_000 and c.jacobian_evaluations < 300
    elif method == "radau5":  # three stages solved together: 255 steps, 85 Jacobians here
        assert c.steps < 600 and c.jacobian_evaluations < 200
    else:  # a 6- or 7-stage method: about 3 and 5 times BDF5's steps here (1816, 2637)
        assert c.steps < 6_000 and c.jacobian_evaluations < 1_200


def test_robertson_reaches_the_reference_at_t_1e11(robertson: System) -> None:
    tol = _tolerances(3, 1e-8, [1e-20, 1e-24, 1e-12])
    times = [40.0 * 10.0**k for k in range(10)] + [1e11]
    step, solver = _run(robertson, tol, [1.0, 0.0, 0.0], times, K_ROBERTSON.ctypes.data)
    assert step.ok and step.t[-1] == 1e11
    np.testing.assert_allclose(step.y[-1], REF_1E11, rtol=2e-5)
    c = solver.counters
    assert c.steps < 3_000 and c.rhs_evaluations < 6_000 and c.jacobian_evaluations < 500


def test_robertson_follows_its_large_time_law(robertson: System) -> None:
    """For large t, y2 is quasi-steady: 0.04 y1 = 1e4 y2 y3 + 3e7 y2^2 with y3 -> 1 gives
    y2 = 4e-6 y1 to leading order, so dy1/dt = -3e7 y2^2 = -k1^2 k2 / k3^2 y1^2 =
    -4.8e-4 y1^2 and y1 -> 1 / (4.8e-4 t): at t = 4e10 (CVODE's cvRoberts_dns example
    ends there) y1 t = 2083.33 and y2 / y1 = 4e-6, to the size of the neglected terms
    (the offset 1/y1(0)-like constant over 4.8e-4 t, below 1e-5)."""
    tol = _tolerances(3, 1e-8, [1e-20, 1e-24, 1e-12])
    times = [40.0 * 10.0**k for k in range(10)]  # ... 4e9, 4e10
    step, _ = _run(robertson, tol, [1.0, 0.0, 0.0], times, K_ROBERTSON.ctypes.data)
    y1, y2, _ = step.y[-1]
    k1, k2, k3 = K_ROBERTSON
    assert y1 * 4e10 == pytest.approx(k3 * k3 / (k1 * k1 * k2), rel=3e-5)
    assert y2 / y1 == pytest.approx(k1 / k3, rel=3e-5)


# --- a linear stiff system with an exact solution ------------------------------------

EIGEN = np.array([-1.0, -1e3, -1e6])
S = np.array([[1.0, 1.0, 0.0], [0.0, 1.0, 1.0], [1.0, 0.0, 1.0]])
A = S @ np.diag(EIGEN) @ np.linalg.inv(S)  # dense, so the band is the whole matrix


def _lin_rhs(t: float, y_v: Any, ydot_v: Any, user: Any) -> int:
    h = api.header(user)
    y, f, a = api.state(h, y_v), api.state(h, ydot_v), api.data_array(h, 9)
    for i in range(3):
        f[i] = a[3 * i] * y[0] + a[3 * i + 1] * y[1] + a[3 * i + 2] * y[2]
    return 0


def _lin_jac(t: float, y_v: Any, fy: Any, jac_m: Any, user: Any, b: Any, c: Any, d: Any) -> int:
    h = api.header(user)
    a, jac = api.data_array(h, 9), api.band(h, jac_m)
    for i in range(3):
        for j in range(3):
            jac.cols[j, jac.smu + i - j] = a[3 * i + j]
    return 0


def _exact(t: float, y0: NDArray[np.float64]) -> NDArray[np.float64]:
    return S @ (np.exp(EIGEN * t) * np.linalg.solve(S, y0))


@pytest.mark.parametrize("method", ALL_METHODS)
def test_linear_stiff_system_follows_its_exact_solution(method: str) -> None:
    rhs = _compile(_lin_rhs, api.RHS_SIGNATURE)
    system = System(3, rhs, (2, 2), jacobian=_compile(_lin_jac, api.JACOBIAN_SIGNATURE))
    a = np.ascontiguousarray(A.ravel())
    y0 = np.array([1.0, 2.0, -1.0])
    times = [1e-7, 1e-5, 1e-3, 0.1, 1.0, 5.0]
    tol = _tolerances(3, 1e-9, 1e-12, method=method)
    step, solver = _run(system, tol, list(y0), times, a.ctypes.data)
    assert step.ok
    np.testing.assert_array_equal(step.t, times)
    for t, y in zip(step.t, step.y, strict=True):
        # the global error of a BDF code is some 1-100 times its rtol (1e-9) on the
        # solution's scale (2): 1e-7 bounds it (CVODE 7.x: 7e-9)
        np.testing.assert_allclose(y, _exact(t, y0), rtol=0.0, atol=1e-7 * np.abs(y0).max())
    # the 1e6 mode forces an implicit method: an explicit one would need ~1e6 * 5 / 2.8
    # steps; BDF with a Jacobian takes a few hundred
    assert solver.counters.steps < 1_500


# --- a falling ball: a located root ----------------------------------------------------


def _ball_rhs(t: float, y_v: Any, ydot_v: Any, user: Any) -> int:
    h = api.header(user)
    y, f, g = api.state(h, y_v), api.state(h, ydot_v), api.data_array(h, 1)
    f[0] = y[1]
    f[1] = -g[0]
    return 0


def _ball_roots(t: float, y_v: Any, g_out: Any, user: Any) -> int:
    h = api.header(user)
    api.roots_out(h, g_out)[0] = api.state(h, y_v)[0]  # the height
    return 0


@pytest.mark.parametrize("method", ALL_METHODS)
def test_the_ball_hits_the_ground_at_the_exact_time(method: str) -> None:
    system = System(
        2, _compile(_ball_rhs, api.RHS_SIGNATURE), (1, 1),
        roots=_compile(_ball_roots, api.ROOTS_SIGNATURE),
    )  # fmt: skip
    g = np.array([9.81])
    z0, v0 = 10.0, 3.0
    tol = _tolerances(2, 1e-10, 1e-12, method=method)
    step, _ = _run(system, tol, [z0, v0], [0.5, 1.0, 10.0], g.ctypes.data, directions=[-1])
    exact = (v0 + math.sqrt(v0 * v0 + 2.0 * g[0] * z0)) / g[0]
    assert step.events == (0,)
    np.testing.assert_array_equal(step.t[:2], [0.5, 1.0])  # the samples before it
    # CVODE locates the root of its interpolant to ~100 ulp of t; the interpolant's
    # height is off by the integration error, rtol z0 + atol = 1e-9 m per step, some
    # ten times that in all: 1e-8 m at the impact speed 14.5 m/s is 7e-10 s
    assert abs(step.t[-1] - exact) < 1e-9
    assert step.y[-1, 1] == pytest.approx(v0 - g[0] * exact, rel=1e-9)


def test_a_system_without_roots_refuses_root_directions() -> None:
    system = System(2, _compile(_ball_rhs, api.RHS_SIGNATURE), (1, 1))
    g = np.array([9.81])
    with pytest.raises(ValueError, match="1 root directions, but the system has no roots"):
        _run(system, _tolerances(2, 1e-6, 1e-9), [1.0, 0.0], [1.0], g.ctypes.data, [-1])
