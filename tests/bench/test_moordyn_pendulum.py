"""MoorDyn and flighttrain on the shared elastic pendulum (bench/moordyn_pendulum.py).

Both must give the analytic period of an elastic pendulum with a massive line (to the
order the formula keeps) and the same trajectory. Skipped without the `bench` extra.
"""

import math
import sys
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

pytest.importorskip("moordyn")
sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "bench"))

import moordyn_pendulum as mp

CASE = replace(mp.Pendulum(), segments=10, t_end=10.0)


@pytest.fixture(scope="module", params=mp.RELEASES)
def release(request: pytest.FixtureRequest) -> str:
    return str(request.param)


@pytest.fixture(scope="module")
def runs(release: str) -> tuple[mp.Trajectory, mp.Trajectory]:
    case = replace(CASE, release=release)
    return mp.run_moordyn(case), mp.run_flighttrain(case, 1e-8)


def test_both_start_where_the_release_puts_the_bob(
    runs: tuple[mp.Trajectory, mp.Trajectory], release: str
) -> None:
    """MoorDyn starts from `Pendulum.nodes` (derived in the bench), flighttrain from its
    own initial state (`initial.stretch`): the same bob position to round-off."""
    md, ft = runs
    np.testing.assert_allclose(ft.bob[0], md.bob[0], rtol=0, atol=1e-12)
    # taut: the line stretched by sum_i T_i l0 / EA, T_i = (M + (i + 1/2) m_seg) g cos(a)
    c = CASE
    m_line = c.linear_density * c.length
    strain = (c.mass + m_line / 2) * mp.G * math.cos(math.radians(c.angle_deg)) / c.axial_stiffness
    expected = c.length * strain if release == "taut" else 0.0
    assert np.linalg.norm(ft.bob[0]) - c.length == pytest.approx(expected, rel=1e-9, abs=1e-12)


def test_periods_match_the_elastic_pendulum(runs: tuple[mp.Trajectory, mp.Trajectory]) -> None:
    expected = mp.analytic_period(CASE)
    # the formula drops terms of order theta0^4 (3e-6) and (m_line / M)^2 (4e-5);
    # the measured periods (zero crossings, one half swing apart) carry 1e-5 of error
    for tr in runs:
        assert abs(mp.measured_period(tr) / expected - 1.0) < 2e-4, tr.code


def test_trajectories_agree(runs: tuple[mp.Trajectory, mp.Trajectory]) -> None:
    md, ft = runs
    # same discrete equations: over 10 s MoorDyn's RK4 at CFL 0.2 is within 1e-6 m of a
    # tight flighttrain run, flighttrain at rtol 1e-8 within 2e-5 m (docs/speed.md)
    assert mp.position_error(md, ft) < 2e-4
    # from the first step on: MoorDyn has no tension output before it has stepped
    top = ft.top_tension[1:]
    assert abs(md.top_tension[1:] - top).max() < 0.01 * top.max()


def test_the_fixed_tolerance_is_the_documented_default() -> None:
    """The comparison's one tolerance is what a user gets without tuning: the schema's
    default, for every segment count (fixed in the bench, not chosen from a ladder)."""
    from flighttrain.scenario.solver_schema import Solver

    solver = mp.scenario(replace(CASE, segments=80), mp.FIXED_TOL).solver
    for name in ("rtol", "atol_position", "atol_velocity"):
        assert Solver.model_fields[name].default == mp.FIXED_TOL == getattr(solver, name)


def test_both_sides_report_set_up_and_run_apart(
    runs: tuple[mp.Trajectory, mp.Trajectory],
) -> None:
    """Each run carries its set-up, its run and their total, wall and CPU (the values
    are the machine's; only their bookkeeping is checked)."""
    for tr in runs:
        for clock in ("wall", "cpu"):
            parts = tr.timing[f"setup_{clock}_s"] + tr.timing[f"run_{clock}_s"]
            assert parts == pytest.approx(tr.timing[f"total_{clock}_s"], rel=1e-9, abs=1e-12)
