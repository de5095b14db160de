"""The Markdown tables of docs/speed.md, printed from a saved suite run.

Run: `python bench/tables.py [bench/results/suite.json]`. The docs quote these tables; a
new full suite run is brought into the docs by pasting them, not by retyping figures.
"""

import json
import sys
from pathlib import Path
from typing import Any

from measure import RESULTS


def _sig(x: float | None, digits: int = 2) -> str:
    if x is None:
        return "-"
    return f"{x:.{digits}g}" if abs(x) < 1e4 else f"{x:,.0f}"


def _sci(x: float | None) -> str:
    return "-" if x is None else f"{x:.1e}"


def cases(r: dict[str, Any]) -> str:
    out = [
        "| case | segments | sim s | wall s | RTF | steps | rhs | jac | us/rhs | pos. err m "
        "| swing err deg | T err rel |",
        "|---|---|---|---|---|---|---|---|---|---|---|---|",
    ]
    for c in r["cases"]:
        e = c["error"]
        out.append(
            f"| {c['case']} | {c['segments']} | {c['simulated_s']:.0f} | {c['wall_s']:.2f} "
            f"| {c['real_time_factor']:.0f} | {c['steps']:,} | {c['rhs_evaluations']:,} "
            f"| {c['jacobian_evaluations']:,} | {c['us_per_rhs']:.1f} "
            f"| {_sci(e['bottom_position_m'])} | {_sci(e['swing_deg'])} "
            f"| {_sci(e['tension_rel'])} |"
        )
    return "\n".join(out)


def targets(r: dict[str, Any]) -> str:
    out = ["| target | measured | goal | |", "|---|---|---|---|"]
    for t in r["targets"]:
        flag = {True: "met", False: "not met", None: ""}[t["met"]]
        m = t["measured"]
        value = _sci(m) if m is not None and abs(m) < 1e-2 else _sig(m, 3)
        out.append(f"| {t['target']} | {value} | {t['goal']} | {flag} |")
    return "\n".join(out)


def moordyn_fixed(r: dict[str, Any]) -> str:
    """The comparison at one tolerance fixed beforehand, set-up counted on both sides."""
    out = [
        "| release | segments | flighttrain CPU s | MoorDyn CPU s | ratio CPU (wall) "
        "| flighttrain error m | MoorDyn error m |",
        "|---|---|---|---|---|---|---|",
    ]
    for c in r["moordyn"]["fixed"]:
        f, m = c["flighttrain"], c["moordyn"]
        out.append(
            f"| {c['release']} | {c['segments']} | {f['total_cpu_s']:.4f} | {m['total_cpu_s']:.3f} "
            f"| {c['ratio_cpu']:.3g} ({c['ratio_wall']:.3g}) | {_sci(f['error_m'])} "
            f"| {_sci(m['error_m'])} |"
        )
    return "\n".join(out)


def moordyn(r: dict[str, Any]) -> str:
    md = r["moordyn"]["cases"]
    out = [
        "| release | segments | MoorDyn dt s | steps | wall s | error m | flighttrain at 1 mm: "
        "rtol, wall s, error m, steps | speed-up at 1 mm | finest error in MoorDyn's time / 10 |",
        "|---|---|---|---|---|---|---|---|---|",
    ]
    for c in md:
        m, a = c["moordyn"], c["at_accuracy"]["flighttrain"]
        at = "-" if a is None else (
            f"{a['tol']:g}, {a['wall_s']:.4f}, {_sci(a['error_m'])}, {a['steps']:,}"
        )  # fmt: skip
        out.append(
            f"| {c['release']} | {c['segments']} | {m['dt_s']:.1e} | {m['steps']:,} "
            f"| {m['wall_s']:.3f} | {_sci(m['error_m'])} | {at} "
            f"| {_sig(c['speedup_at_accuracy'], 3)} | {_sci(c.get('finest_error_at_a_tenth_m'))} |"
        )
    out += ["", "flighttrain over the tolerance ladder (wall s / error m):", ""]
    tols = [f["tol"] for f in md[0]["flighttrain"]]
    out.append("| release | segments | " + " | ".join(f"{t:g}" for t in tols) + " |")
    out.append("|---|---|" + "---|" * len(tols))
    for c in md:
        cells = " | ".join(f"{f['wall_s']:.3g} / {_sci(f['error_m'])}" for f in c["flighttrain"])
        out.append(f"| {c['release']} | {c['segments']} | {cells} |")
    return "\n".join(out)


def main(argv: list[str]) -> int:
    path = Path(argv[0]) if argv else RESULTS / "suite.json"
    r = json.loads(path.read_text())
    p = r["provenance"]
    print(f"<!-- {path.name}: commit {p['git_commit'][:7]}, {p['date']} -->\n")
    print(cases(r), targets(r), sep="\n\n")
    if "moordyn" in r and "fixed" in r["moordyn"]:
        print(moordyn_fixed(r))
    if "moordyn" in r and "cases" in r["moordyn"]:
        print()
        print(moordyn(r))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
