"""S1 presets: how the headline numbers move with tolerance and tether discretisation.

Run: `.venv/bin/python studies/s1_convergence.py` (about a minute). Writes
studies/results/s1_convergence.json; docs/validation.md quotes it.
"""

import json
import sys
from pathlib import Path

import flighttrain
from flighttrain.results.summary import summarize
from flighttrain.scenario.schema import Scenario, Tether

HERE = Path(__file__).parent


def variant(name: str, rtol: float, segments: int) -> Scenario:
    """Preset `name` with the lower tether cut into `segments` and the given rtol."""
    sc = flighttrain.load_scenario(name)
    train = [
        it.model_copy(update={"segments": segments})
        if isinstance(it, Tether) and it.name == "tether"
        else it
        for it in sc.train
    ]
    solver = sc.solver.model_copy(update={"rtol": rtol})
    return sc.model_copy(update={"train": train, "solver": solver})


def main() -> int:
    """Run the grid and save it."""
    rows = []
    for name in ("descent-fast", "descent-slow"):
        for rtol, segments in ((1e-6, 20), (1e-8, 20), (1e-6, 10), (1e-6, 40)):
            s = summarize(flighttrain.simulate(variant(name, rtol, segments)))
            cut = next(t for n, t in s.events if n == "release_slack")
            r = {
                "case": name,
                "rtol": rtol,
                "segments": segments,
                "cut_s": cut,
                "max_swing_deg": s.max_swing_deg,
                "residual_swing_deg": s.residual_swing_deg,
                "peak_tether_N": s.peak_tension["tether"][0],
                "wall_s": s.wall_time_s,
                "steps": s.steps,
            }
            rows.append(r)
            print(
                f"{name:<13} rtol {rtol:g} n {segments:3d}: cut {cut:8.4f} s, max "
                f"{s.max_swing_deg:6.3f}, residual {s.residual_swing_deg:6.3f} deg, peak "
                f"{r['peak_tether_N']:7.2f} N, {s.wall_time_s:5.1f} s, {s.steps} steps",
                flush=True,
            )
    (HERE / "results" / "s1_convergence.json").write_text(json.dumps(rows, indent=2))
    return 0


if __name__ == "__main__":
    sys.exit(main())
