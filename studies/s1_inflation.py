"""S1 study: residual gondola swing for fast vs slow inflation, paper-literal and presets.

Run: `.venv/bin/python studies/s1_inflation.py` (about 10 minutes: the literal 5-s case
goes into slack-tether whipping and needs about 17 million steps). Writes
studies/results/s1_inflation.json and docs/figures/s1-inflation.png; docs/validation.md
quotes the numbers. Besides the four presets it runs the literal case with 20-s and
50-s inflation, to show where the whipping response begins.

`--spread` instead runs the literal 5-s case at rtol 1e-5 and 1e-7 (about 15 minutes)
into studies/results/s1_inflation_spread.json: that response is chaotic, so its
numbers are one realisation each and the spread says how far to trust them.
"""

import json
import sys
from pathlib import Path
from typing import Any

import xarray as xr

import flighttrain
from flighttrain.plots.descent import compare
from flighttrain.results.summary import summarize
from flighttrain.scenario.schema import Balloon, Scenario

PAIRS = {
    "paper-literal": ("descent-fast-paper", "descent-slow-paper"),
    "presets": ("descent-fast", "descent-slow"),
}
EXTRA_DURATIONS = [20.0, 50.0]  #: inflation times [s] for the literal case
HERE = Path(__file__).parent


def with_inflation_time(scenario: Scenario, duration: float) -> Scenario:
    """The scenario with its balloon's radius table stretched to `duration` seconds."""
    train = []
    for item in scenario.train:
        if isinstance(item, Balloon):
            times = [0.0, duration]
            item = item.model_copy(
                update={"inflation": item.inflation.model_copy(update={"times": times})}
            )
        train.append(item)
    name = f"{scenario.name}-{duration:g}s"
    return scenario.model_copy(update={"train": train, "name": name})


def row(ds: xr.Dataset) -> dict[str, Any]:
    """The numbers the docs quote for one run."""
    s = summarize(ds)
    return {
        "status": s.status,
        "message": s.message,
        "release_events": [(n, t) for n, t in s.events if n != "release_armed"],
        "max_swing_deg": s.max_swing_deg,
        "residual_swing_deg": s.residual_swing_deg,
        "residual_window_s": s.residual_window,
        "peak_tension_N": s.peak_tension,
        "slack_samples_lower_tether": int((ds.link_tension.isel(link=0) == 0).sum()),
        "samples": int(ds.sizes["time"]),
        "wall_time_s": s.wall_time_s,
        "steps": s.steps,
    }


def _print(name: str, r: dict[str, Any]) -> None:
    print(
        f"{name:<26} {r['status']:<10} cut {r['release_events']} "
        f"max {r['max_swing_deg']:7.2f} residual {r['residual_swing_deg']:7.2f} deg, "
        f"slack samples {r['slack_samples_lower_tether']}, "
        f"wall {r['wall_time_s']:6.1f} s, {r['steps']} steps",
        flush=True,
    )


def spread() -> int:
    """The literal 5-s case at other tolerances."""
    rows: dict[str, Any] = {}
    base = flighttrain.load_scenario("descent-fast-paper")
    for rtol in (1e-5, 1e-7):
        solver = base.solver.model_copy(update={"rtol": rtol})
        sc = base.model_copy(update={"solver": solver, "name": f"descent-fast-paper-rtol{rtol:g}"})
        r = rows[sc.name] = row(flighttrain.simulate(sc))
        _print(sc.name, r)
    out = HERE / "results" / "s1_inflation_spread.json"
    out.write_text(json.dumps(rows, indent=2))
    print(f"saved {out}")
    return 0


def main() -> int:
    """Run the cases, print the table and save it with a figure."""
    rows: dict[str, Any] = {}
    datasets = {}
    runs: list[Scenario] = [flighttrain.load_scenario(n) for pair in PAIRS.values() for n in pair]
    literal = flighttrain.load_scenario("descent-slow-paper")
    runs += [with_inflation_time(literal, d) for d in EXTRA_DURATIONS]
    for sc in runs:
        ds = flighttrain.simulate(sc)
        datasets[sc.name] = ds
        _print(sc.name, row(ds))
        rows[sc.name] = row(ds)
    for label, (fast, slow) in PAIRS.items():
        ratio = rows[slow]["residual_swing_deg"] / rows[fast]["residual_swing_deg"]
        rows[f"{label}: residual slow/fast"] = ratio
        print(f"{label}: residual swing slow/fast = {ratio:.3g}")
    out = HERE / "results" / "s1_inflation.json"
    out.write_text(json.dumps(rows, indent=2))
    compare(
        {n: datasets[n] for pair in PAIRS.values() for n in pair},
        HERE.parent / "docs" / "figures" / "s1-inflation.png",
    )
    print(f"saved {out}")
    return 0


if __name__ == "__main__":
    sys.exit(spread() if "--spread" in sys.argv[1:] else main())
