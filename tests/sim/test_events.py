"""Events: the cut rule of the descent preset (MODEL.md sec. 7), and failed runs.

The event times CVODE reports are checked against an independent integrator: scipy's
DOP853 restarted from the last sample before the event, run on the same right-hand side,
locates the same condition computed here from the node states (not by the package).
"""

import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp

import flighttrain
from conftest import anchor, scenario_dict, tether
from flighttrain.model.build import Model, build_model
from flighttrain.model.forces import rhs
from flighttrain.results.dataset import build_dataset
from flighttrain.scenario.load import load_scenario, parse_scenario
from flighttrain.scenario.schema import Scenario
from flighttrain.sim.driver import Run, integrate

# the preset's riser: 2 m in 2 segments, 1.5 g/m, EA = 66 kN, zeta = 0.02 per segment
RISER_L0, RISER_EA, RISER_RHO_L, RISER_ZETA = 1.0, 66000.0, 0.0015, 0.02
RISER_C = 2 * RISER_ZETA * math.sqrt(RISER_EA / RISER_L0 * RISER_RHO_L * RISER_L0) * RISER_L0


def _preset(t_end: float, rtol: float | None = None, on_slack: bool = True) -> Scenario:
    data = load_scenario("descent-fast-paper").model_dump(mode="json", exclude_none=True)
    data["solver"]["t_end"] = t_end
    if rtol is not None:
        data["solver"].update(rtol=rtol, atol_position=rtol, atol_velocity=rtol)
    data["release"]["on_slack"] = on_slack
    return parse_scenario(data)


def _riser_tension(model: Model, y: np.ndarray) -> float:
    """K eps + C eps_dot of the lowest riser segment (balloon to riser[1]), signed."""
    off = model.layout.node_offset
    lo, hi = off[model.node_index("balloon")], off[model.item_nodes["riser"][0]]
    d = y[hi : hi + 3] - y[lo : lo + 3]
    dv = y[hi + 3 : hi + 6] - y[lo + 3 : lo + 6]
    length = float(np.linalg.norm(d))
    return RISER_EA * (length - RISER_L0) / RISER_L0 + RISER_C * float(d @ dv) / length / RISER_L0


def _altitude_gap(model: Model, y: np.ndarray) -> float:
    """Parachute altitude minus balloon altitude [m]."""
    off = model.layout.node_offset
    return float(
        y[off[model.node_index("parachute")] + 2] - y[off[model.node_index("balloon")] + 2]
    )


def _locate(model: Model, run: Run, t_event: float, g, direction: int):  # type: ignore[no-untyped-def]
    """Restart from the last sample before t_event with DOP853; return (t_root, dense)."""
    k = int(np.searchsorted(run.t, t_event)) - 1
    core = model.core()

    def f(t: float, y: np.ndarray) -> np.ndarray:
        out = np.zeros_like(y)
        rhs(t, y, out, core)
        return out

    def event(t: float, y: np.ndarray) -> float:
        return g(model, y)

    event.terminal = True  # type: ignore[attr-defined]
    event.direction = direction  # type: ignore[attr-defined]
    sol = solve_ivp(
        f, (run.t[k], run.t[k] + 0.1), run.y[k], method="DOP853",
        rtol=1e-11, atol=1e-12, events=event, dense_output=True,
    )  # fmt: skip
    assert sol.status == 1, "DOP853 did not find the condition within 0.1 s"
    return float(sol.t_events[0][0]), sol.sol


@pytest.fixture(scope="module", params=[1e-6, 1e-9], ids=["preset-rtol1e-6", "rtol1e-9"])
def slack_run(request: pytest.FixtureRequest) -> tuple[Model, Run]:
    model = build_model(_preset(3.0, None if request.param == 1e-6 else request.param))
    return model, integrate(model)


def test_release_slack_fires_once_after_arming(slack_run: tuple[Model, Run]) -> None:
    model, run = slack_run
    names = [e.name for e in run.events]
    # MODEL.md sec. 7: armed by load, cut once when the link goes slack; no altitude cut
    assert names == ["release_armed", "release_slack"]
    t_arm, t_cut = (e.time for e in run.events)
    link = model.item_links["riser"][0]
    before = (run.t > t_arm) & (run.t < t_cut)
    # loaded all the way from arming to the cut: no earlier slack the root finder missed
    assert min(_riser_tension(model, y) for y in run.y[before]) > 0.0
    assert (
        run.link_active[run.t < t_cut, link].all()
        and not run.link_active[run.t > t_cut, link].any()
    )
    # the public dataset says the same: one 'release_slack', riser[0] loaded just before
    # it and carrying nothing in every sample after it
    ds = build_dataset(model, run)
    assert list(ds.event_name.values).count("release_slack") == 1
    riser0 = ds.link_tension.isel(link=list(ds.link_name.values).index("riser[0]")).values
    assert riser0[run.t < t_cut][-1] > 0.0
    assert np.all(riser0[run.t > t_cut] == 0.0)


@pytest.mark.parametrize(
    ("which", "threshold", "direction"), [(0, 1.0, 1), (1, 0.0, -1)], ids=["armed", "slack"]
)
def test_release_events_where_riser_tension_crosses(
    slack_run: tuple[Model, Run], which: int, threshold: float, direction: int
) -> None:
    model, run = slack_run
    t_event = run.events[which].time
    t_root, dense = _locate(
        model, run, t_event, lambda m, y: _riser_tension(m, y) - threshold, direction
    )
    tension = _riser_tension(model, dense(t_event))
    name = run.events[which].name
    print(f"{name}: dt = {t_event - t_root:.2e} s, T - T* = {tension - threshold:.2e} N")
    # the state CVODE hands over carries its integration error (node positions at 1 km are
    # good to ~ rtol |z|, but neighbours' errors largely cancel in the stretch); the test
    # asks the cut to sit where the independent trajectory's tension is within 1 % of the
    # 1 N arming threshold of the crossing ...
    assert abs(tension - threshold) < 0.01
    # ... and within 1 % of the riser's fastest axial period (2 pi sqrt(m_seg l0 / EA)
    # ~ 1e-3 s) of its time: a wrong crossing (clipped tension, another link, detection on
    # the output grid) is off by a period or more
    assert abs(t_event - t_root) < 1e-5


@pytest.mark.parametrize("rtol", [1e-6, 1e-9], ids=["preset-rtol1e-6", "rtol1e-9"])
def test_release_on_altitude(rtol: float) -> None:
    model = build_model(_preset(2.5, None if rtol == 1e-6 else rtol, on_slack=False))
    run = integrate(model)
    assert [e.name for e in run.events] == ["release_altitude"]  # once, and only that one
    t_event = run.events[0].time
    t_root, dense = _locate(model, run, t_event, _altitude_gap, -1)
    gap = _altitude_gap(model, dense(t_event))
    print(f"release_altitude: dt = {t_event - t_root:.2e} s, gap = {gap:.2e} m")
    # altitude ~ 1000 m with rtol and atol: each z is good to rtol |z| + atol; the issue
    # asks for "a few mm" (2 mm at the preset's rtol 1e-6)
    s = model.scenario.solver
    tol = 2 * (s.rtol * 1000.0 + s.atol_position)
    assert abs(gap) < tol
    # the riser is cut at the event and stays cut
    link = model.item_links["riser"][0]
    assert (
        run.link_active[run.t < t_event, link].all()
        and not run.link_active[run.t > t_event, link].any()
    )


# --- failed runs ------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("max_steps", "rate", "min_samples"),
    [(100, 1.0, 1), (1000, 50.0, 10)],
    ids=["cvode-gives-up-in-first-interval", "step-budget-used-up-later"],
)
def test_failed_run_is_incomplete_with_samples_so_far(
    max_steps: int, rate: float, min_samples: int
) -> None:
    data = _preset(3.0).model_dump(mode="json", exclude_none=True)
    data["solver"].update(max_steps=max_steps, output_rate=rate)
    ds = flighttrain.simulate(parse_scenario(data))
    assert ds.attrs["status"] == "incomplete"
    t = ds.time.values
    # the samples are a prefix of the output grid (nothing past the failure, no gaps);
    # CVODE interpolates to the grid times, so only round-off separates them
    np.testing.assert_allclose(t, np.arange(len(t)) / rate, rtol=0, atol=1e-12)
    assert min_samples <= len(t) and t[-1] < 3.0
    # and they are the samples an unbudgeted run computes: same steps up to the failure
    del data["solver"]["max_steps"]
    full = flighttrain.simulate(parse_scenario(data))
    assert full.attrs["status"] == "complete" and len(full.time) > len(t)
    # identical step sequences give identical states: round-off tolerance only
    np.testing.assert_allclose(
        ds.node_position.values, full.node_position.values[: len(t)], rtol=1e-12
    )


@pytest.mark.parametrize(
    ("length", "rate"),
    [(1.0, 50.0), (0.5, 4.0), (0.75, 4.0)],
    ids=["1m-50Hz", "0.5m-4Hz", "0.75m-4Hz"],
)
def test_event_on_an_output_time_keeps_the_grid(length: float, rate: float) -> None:
    # the top anchor comes down at 1 m/s onto the bottom one: they meet at t = L exactly,
    # which here is a sample time; the run must go on and keep every sample of the grid
    train = [anchor("bot"), tether("tether", length, 1, 1e-3, 1e4), anchor("top", (0, 0, -1.0))]
    release = {"link": "tether", "balloon": "bot", "parachute": "top", "on_slack": False}
    sc = parse_scenario(
        scenario_dict(train, altitude=1000.0, t_end=2.0, output_rate=rate, release=release)
    )
    run = integrate(build_model(sc))
    assert run.complete, run.message
    assert [e.name for e in run.events] == ["release_altitude"]
    assert run.events[0].time == pytest.approx(length, abs=1e-9)  # z_top - z_bot = L - t
    np.testing.assert_allclose(run.t, np.arange(int(2 * rate) + 1) / rate, atol=1e-9)
    # the sample at the event time is the post-event state: link already cut
    k = int(np.argmin(np.abs(run.t - length)))
    assert not run.link_active[k, 0] and run.link_active[k - 1, 0]


def test_step_count_does_not_depend_on_output_rate() -> None:
    # the same integration sampled 1000x more often takes the same internal steps; CVODE
    # needs at least one rhs evaluation per step, so steps <= rhs evaluations
    counts = {}
    for rate in (1.0, 1000.0):
        sc = load_scenario("descent-slow")
        solver = sc.solver.model_copy(update={"output_rate": rate, "t_end": 50.0})
        run = integrate(build_model(sc.model_copy(update={"solver": solver})))
        assert run.counters.steps <= run.counters.rhs_evaluations
        counts[rate] = run.counters.steps
    # 10 %: output times perturb CVODE's step sequence slightly (measured 5 %), while the
    # old count (one per root-function call) grew 2.5x from 1 Hz to 1 kHz
    assert abs(counts[1000.0] - counts[1.0]) < 0.1 * counts[1.0], counts


def test_event_state_is_where_the_event_condition_holds() -> None:
    # release on altitude: at the stored event state balloon and parachute are level
    sc = _preset(3.0, on_slack=False)
    ds = flighttrain.simulate(sc)
    k = list(ds.event_name.values).index("release_altitude")
    names = list(ds.node_name.values)
    z = ds.event_node_position.isel(event=k).sel(axis="z").values
    # 2 mm, as for the located event time above: the root finder's tolerance on g
    assert abs(z[names.index("parachute")] - z[names.index("balloon")]) < 2e-3
