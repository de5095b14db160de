"""S1 study: residual gondola swing for fast vs slow inflation, paper-literal and presets.

Run: `.venv/bin/python studies/s1_inflation.py` (about 6 minutes: the literal fast case
goes into slack-tether whipping and needs millions of steps). Writes
studies/results/s1_inflation.json and docs/figures/s1-inflation.png; docs/validation.md
quotes the numbers.
"""

import json
import sys
from pathlib import Path

import flighttrain
from flighttrain.plots.descent import compare
from flighttrain.results.summary import summarize

PAIRS = {
    "paper-literal": ("descent-fast-paper", "descent-slow-paper"),
    "presets": ("descent-fast", "descent-slow"),
}
HERE = Path(__file__).parent


def main() -> int:
    """Run the four cases, print the table and save it with a figure."""
    rows = {}
    datasets = {}
    for label, (fast, slow) in PAIRS.items():
        for name in (fast, slow):
            ds = flighttrain.simulate(name)
            datasets[name] = ds
            s = summarize(ds)
            slack = [t for n, t in s.events if n.startswith("release_")]
            rows[name] = {
                "status": s.status,
                "release_events": [(n, t) for n, t in s.events if n != "release_armed"],
                "max_swing_deg": s.max_swing_deg,
                "residual_swing_deg": s.residual_swing_deg,
                "residual_window_s": s.residual_window,
                "peak_tension_N": s.peak_tension,
                "slack_samples_lower_tether": int((ds.link_tension.isel(link=0) == 0).sum()),
                "wall_time_s": s.wall_time_s,
                "steps": s.steps,
            }
            print(
                f"{name:<20} cut {slack} max {s.max_swing_deg:7.2f} residual "
                f"{s.residual_swing_deg:7.2f} deg  wall {s.wall_time_s:7.1f} s  {s.steps} steps"
            )
        r = rows[slow]["residual_swing_deg"] / rows[fast]["residual_swing_deg"]
        rows[f"{label}: residual slow/fast"] = r
        print(f"{label}: residual swing slow/fast = {r:.3g}")
    out = HERE / "results" / "s1_inflation.json"
    out.write_text(json.dumps(rows, indent=2))
    compare(datasets, HERE.parent / "docs" / "figures" / "s1-inflation.png")
    print(f"saved {out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
