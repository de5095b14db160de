"""The benchmark suite: every case, the peers, the speed targets (docs/speed.md), in one command.

Run: `make bench`, or `.venv/bin/python bench/suite.py [--quick] [CASE ...]` where CASE
is one of the flighttrain cases (`descent-fast`, `descent-slow`, `pointing-gust-paper`,
`pointing-gust`, `descent-fast-{10,20,40,80,160}seg`) or `baseline`, `moordyn`,
`fresh-process`; none names them all. Prints a table and saves bench/results/suite.json
(machine, versions, git commit and every figure); a quick or partial run goes to
bench/results/runs/ with its time in the name, never over the full record. Metrics and
the reference runs: bench/measure.py; docs/speed.md explains them and records the
measured figures.

--quick: one timing per case instead of the best of three, the scaling series over 50 s,
the researcher baseline over 1 s, MoorDyn at 10 and 20 segments over 5 s.
"""

import argparse
import sys
import time
from dataclasses import replace
from typing import Any

import numpy as np

import cases
import measure
from flighttrain.model.build import build_model

PEERS = ("baseline", "moordyn", "fresh-process")
#: simulated window of the researcher baseline [s] (its full 200 s takes minutes to hours)
BASELINE_WINDOW = 3.0
MOORDYN_SEGMENTS = (10, 20, 40, 80)
MOORDYN_WINDOW = 10.0


def flighttrain_case(name: str, repeats: int, t_end: float | None) -> dict[str, Any]:
    """Time one case (best of `repeats`) and measure its error against the reference."""
    scenario, factor = cases.case(name)
    if t_end is not None:
        scenario = cases.with_solver(scenario, t_end=t_end)
    model = build_model(scenario)
    warm = measure.warm_up(scenario)
    wall, run = measure.timed_runs(model, repeats)
    tether = cases.first_tether(scenario)
    ref = measure.reference(build_model(cases.tightened(scenario, factor)), tether)
    c = run.counters
    simulated = float(run.t[-1])
    segments = model.item_links[tether]
    return {
        "case": name,
        "segments": len(segments),
        "states": model.layout.size,
        "simulated_s": simulated,
        "wall_s": wall,
        "real_time_factor": simulated / wall,
        "wall_per_simulated_s": wall / simulated,
        "steps": c.steps,
        "rhs_evaluations": c.rhs_evaluations,
        "jacobian_evaluations": c.jacobian_evaluations,
        "us_per_rhs": 1e6 * wall / c.rhs_evaluations,
        "complete": run.complete,
        "warm_up_s": warm,
        "reference_tolerance_factor": factor,
        "error": measure.errors(measure.observables(model, run, tether), ref),
    }


def scaling(rows: list[dict[str, Any]]) -> dict[str, Any] | None:
    """Wall time per simulated second against segment count: the log-log slope (1 =
    linear) and the 160/10 ratio (16 = linear)."""
    series = sorted(
        (r for r in rows if r["case"].startswith("descent-fast-")), key=lambda r: r["segments"]
    )
    if len(series) < 2:
        return None
    n = np.array([r["segments"] for r in series], dtype=float)
    w = np.array([r["wall_per_simulated_s"] for r in series])
    slope = float(np.polyfit(np.log(n), np.log(w), 1)[0])
    return {
        "segments": n.tolist(),
        "wall_per_simulated_s": w.tolist(),
        "steps": [r["steps"] for r in series],
        "us_per_rhs": [r["us_per_rhs"] for r in series],
        "loglog_slope": slope,
        "ratio_last_first": float(w[-1] / w[0]),
        "segments_ratio": float(n[-1] / n[0]),
    }


def baseline(window: float, repeats: int, full: bool) -> dict[str, Any]:
    """The researcher baseline (BDF, and Radau as in docs/speed.md) and flighttrain on
    the same window of descent-fast; with `full`, Radau and flighttrain over the whole
    run too."""
    import reference_descent as rd

    scenario = cases.with_solver(cases.case("descent-fast")[0], t_end=window)
    model = build_model(scenario)
    measure.warm_up(scenario)
    ft_wall, _ = measure.timed_runs(model, repeats)
    out: dict[str, Any] = {"window_s": window, "flighttrain_wall_s": ft_wall}
    for method in ("BDF", "Radau"):
        r = rd.simulate(scenario, window, scenario.solver.rtol, scenario.solver.atol_position,
                        method=method)  # fmt: skip
        out[method] = {
            "wall_s": r.wall_s,
            "real_time_factor": window / r.wall_s,
            "steps": r.steps,
            "rhs_evaluations": r.nfev,
            "jacobian_evaluations": r.njev,
            "lu_decompositions": r.nlu,
            "speedup_of_flighttrain": r.wall_s / ft_wall,
        }
    out["flighttrain_real_time_factor"] = window / ft_wall
    if full:  # Radau is quick enough for the whole descent (BDF would take hours)
        scenario = cases.case("descent-fast")[0]
        t_end = scenario.solver.t_end
        ft_wall, _ = measure.timed_runs(build_model(scenario), repeats)
        sc = scenario.solver
        r = rd.simulate(scenario, t_end, sc.rtol, sc.atol_position, method="Radau")
        out["Radau_full_run"] = {
            "window_s": t_end,
            "wall_s": r.wall_s,
            "real_time_factor": t_end / r.wall_s,
            "steps": r.steps,
            "rhs_evaluations": r.nfev,
            "flighttrain_wall_s": ft_wall,
            "speedup_of_flighttrain": r.wall_s / ft_wall,
        }
    return out


def moordyn(segments: tuple[int, ...], window: float, repeats: int) -> dict[str, Any]:
    """MoorDyn against flighttrain on the elastic pendulum (bench/moordyn_pendulum.py)."""
    try:
        import moordyn_pendulum as mp
    except ImportError as exc:  # pragma: no cover - the bench extra is missing
        return {"skipped": str(exc)}
    try:
        import moordyn as _  # noqa: F401
    except ImportError:
        return {"skipped": "moordyn not installed (pip install -e '.[bench]')"}
    cases = [
        replace(mp.Pendulum(), segments=n, t_end=window, release=release)
        for release in mp.RELEASES
        for n in segments
    ]
    return {
        "window_s": window, "cfl": mp.MOORDYN_CFL, "scheme": "RK4", "tolerance": mp.FIXED_TOL,
        # the comparison: one tolerance fixed beforehand, set-up counted on both sides
        "fixed": [mp.fixed_tolerance(p, max(repeats, 1)) for p in cases],
        # readings of flighttrain's error-against-cost curve (its tolerance ladder)
        "cases": [mp.compare(p, repeats) for p in cases],
    }  # fmt: skip


def fresh(repeats: int) -> list[dict[str, Any]]:
    """Import plus first run of the presets in fresh processes."""
    from fresh_process import fresh_process

    return [fresh_process(p, repeats) for p in ("descent-fast", "pointing-gust-paper")]


def targets(result: dict[str, Any]) -> list[dict[str, Any]]:
    """Each speed target with its measured figure."""
    rows = {r["case"]: r for r in result.get("cases", [])}
    out = []

    def add(name: str, value: float | None, goal: str, ok: bool | None) -> None:
        out.append({"target": name, "measured": value, "goal": goal, "met": ok})

    for case, goal in (("descent-fast", 200.0), ("pointing-gust-paper", 50.0)):
        if case in rows:
            rtf = rows[case]["real_time_factor"]
            add(f"{case} real-time factor", rtf, f">= {goal:g}", rtf >= goal)
    if "baseline" in result:
        for method in ("BDF", "Radau"):
            s = result["baseline"][method]["speedup_of_flighttrain"]
            w = result["baseline"]["window_s"]
            add(f"speed-up over the {method} baseline, first {w:g} s", s, ">= 100", s >= 100.0)
        full = result["baseline"].get("Radau_full_run")
        if full:
            s = full["speedup_of_flighttrain"]
            w = full["window_s"]
            add(f"speed-up over the Radau baseline, whole {w:g} s", s, ">= 100", s >= 100.0)
    sc = result.get("scaling")
    if sc:
        add(
            "wall/sim-s log-log slope in segments",
            sc["loglog_slope"],
            "<= 1",
            sc["loglog_slope"] <= 1.0,
        )
    for r in result.get("moordyn", {}).get("fixed", []):
        case = f"MoorDyn, {r['release']} release, {r['segments']} seg"
        tol = r["flighttrain"]["rtol"]
        s = r["ratio_cpu"]
        add(f"CPU speed-up over {case}, tolerance {tol:g}, set-up counted", s, ">= 10", s >= 10.0)
    md = result.get("moordyn", {}).get("cases")
    if md:  # the ladder's readings, picked after the runs: not targets
        for r in md:
            case = f"MoorDyn, {r.get('release', 'slack')} release, {r['segments']} seg"
            s = r["speedup_at_matched_accuracy"]  # None: no rtol of the ladder got there
            add(f"ladder reading: speed-up over {case}, equal error", s, "(reading)", None)
            e = r.get("finest_error_at_a_tenth_m")
            add(f"finest error in a tenth of {case} [m]", e, "(reading)", None)
    for r in result.get("fresh_process", []):
        add(f"fresh process {r['preset']} [s]", r["total_s"], "< 3", r["total_s"] < 3.0)
    return out


def _print(result: dict[str, Any]) -> None:
    head = f"{'case':<22}{'seg':>4}{'sim s':>7}{'wall s':>8}{'RTF':>8}{'steps':>9}{'rhs':>9}"
    print(head + f"{'jac':>7}{'us/rhs':>8}{'pos err m':>11}{'swing deg':>11}{'T rel':>9}")
    for r in result.get("cases", []):
        e = r["error"]
        print(
            f"{r['case']:<22}{r['segments']:>4}{r['simulated_s']:>7.0f}{r['wall_s']:>8.2f}"
            f"{r['real_time_factor']:>8.1f}{r['steps']:>9}{r['rhs_evaluations']:>9}"
            f"{r['jacobian_evaluations']:>7}{r['us_per_rhs']:>8.1f}{e['bottom_position_m']:>11.2e}"
            f"{e['swing_deg']:>11.2e}{e['tension_rel']:>9.1e}"
        )
    print("\ntargets:")
    for t in result["targets"]:
        flag = {True: "met", False: "NOT met", None: "n/a"}[t["met"]]
        value = "-" if t["measured"] is None else f"{t['measured']:.3g}"
        print(f"  {t['target']:<60}{value:>10}  (goal {t['goal']}) {flag}")


def main(argv: list[str]) -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("names", nargs="*", metavar="CASE")
    p.add_argument("--quick", action="store_true")
    p.add_argument("--repeats", type=int, default=None, help="timings per case (best of)")
    a = p.parse_args(argv)
    names = a.names or [*cases.all_cases(), *PEERS]
    repeats = a.repeats or (1 if a.quick else 3)
    result: dict[str, Any] = {"provenance": measure.provenance(), "quick": a.quick}
    result["provenance"]["note"] = f"timings are best of {repeats} on a shared machine"
    start = time.perf_counter()
    series_t_end = 50.0 if a.quick else None
    result["cases"] = [
        flighttrain_case(n, repeats, series_t_end if "seg" in n else None)
        for n in names
        if n not in PEERS
    ]
    result["scaling"] = scaling(result["cases"])
    if "baseline" in names:
        result["baseline"] = baseline(1.0 if a.quick else BASELINE_WINDOW, repeats, not a.quick)
    if "moordyn" in names:
        segs = (10, 20) if a.quick else MOORDYN_SEGMENTS
        result["moordyn"] = moordyn(segs, 5.0 if a.quick else MOORDYN_WINDOW, repeats)
    if "fresh-process" in names:
        result["fresh_process"] = fresh(repeats)
    result["targets"] = targets(result)
    result["suite_wall_s"] = time.perf_counter() - start
    _print(result)
    # the full suite is the record (suite.json); a partial or quick run never replaces it
    full = not a.names and not a.quick
    stamp = time.strftime("%Y%m%dT%H%M%S", time.gmtime())
    print(f"saved {measure.save('suite.json' if full else f'runs/suite-{stamp}.json', result)}")
    md = result.get("moordyn", {}).get("cases")
    if md:  # the work-precision figure: docs/figures for the full record, else beside it
        import moordyn_pendulum as mp

        fig = (
            measure.ROOT / "docs" / "figures" / "speed-moordyn.png"
            if full
            else measure.RESULTS / "runs" / f"moordyn-{stamp}.png"
        )
        mp.plot_work_precision(md, str(fig), result["moordyn"].get("fixed"))
        print(f"saved {fig}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
