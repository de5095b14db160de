"""The S1 map's results: the JSON file, the printed tables and the figures
(studies/s1_inflation_map.py runs the sweeps and calls `report`)."""

import json
import math
import os
from pathlib import Path
from typing import Any

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np
import pandas as pd
from matplotlib.colors import LogNorm
from s1_inflation_map import BODY, CUTS, DAMP, DRAG, DUR, FIGS, HERE, RADIUS, RTOL, SEG, SHED

#: the numbers kept per case, short name -> column
METRICS = {
    "residual_swing_deg": "residual_swing_deg",
    "max_swing_deg": "max_swing_deg",
    "peak_tension_N": "peak_tension_N.tether",
    "snap_tension_N": "snap_tension_N.tether",
    "slack_time_s": "slack_time_s.tether",
    "slack_after_inflation_s": "slack_time_after_inflation_s.tether",
    "slack_events": "slack_events.tether",
    "whipping": "flag_whipping",
    "past_horizontal": "flag_past_horizontal",
}
SHORT = {BODY: "body", DUR: "inflation_s", DRAG: "drag_area_m2", DAMP: "damping_ratio",
         SHED: "shedding_coefficient", RADIUS: "final_radius_m", RTOL: "rtol",
         SEG: "segments"}  # fmt: skip
CUT_LABELS = {DAMP: "tether damping ratio", SHED: "lateral shedding coefficient",
              RADIUS: "final balloon radius [m]"}  # fmt: skip


def _flag(r: pd.Series, column: str) -> bool:
    """A flag of a stored case; False for a case not stored (NaN)."""
    v = r.get(column, False)
    return isinstance(v, bool | np.bool_) and bool(v)


def _value(v: Any) -> Any:
    if isinstance(v, np.bool_ | bool):
        return bool(v)
    if isinstance(v, np.integer):
        return int(v)
    if isinstance(v, float | np.floating):
        return None if not math.isfinite(float(v)) else float(f"{float(v):.6g}")
    return v


def case_rows(t: pd.DataFrame) -> list[dict[str, Any]]:
    """One JSON row per case: role, parameters, status and the kept metrics (None for a
    case not complete: a capped or missing case is not a number)."""
    rows = []
    for _, r in t.iterrows():
        row: dict[str, Any] = {"case": int(r["case"]), "role": r["role"], "status": r["status"]}
        row.update({s: _value(r[p]) for p, s in SHORT.items() if p in r})
        done = r["status"] == "complete"
        for s, c in METRICS.items():
            v = r.get(c, np.nan)
            # whipping is a fact of the part that ran, even of a capped run
            row[s] = _value(v) if (done or s == "whipping") and c in r else None
        row["t_final_s"] = _value(r.get("t_final_s", np.nan))
        row["wall_time_s"] = _value(r.get("wall_time_s", np.nan))
        if r["status"] != "complete":
            row["message"] = str(r.get("message", ""))
        rows.append(row)
    return rows


def _same(t: pd.DataFrame, p: dict[str, Any]) -> pd.DataFrame:
    sel = np.ones(len(t), dtype=bool)
    for k, v in p.items():
        sel &= (t[k] == v).to_numpy()
    return t[sel]


def map_cells(t: pd.DataFrame, body: str) -> pd.DataFrame:
    """The map's cases of one balloon body at the base solver settings and cut levels."""
    m = t[(t["role"] == "map") & (t[BODY] == body)]
    return m.sort_values([DRAG, DUR])


def draw_map(ax: plt.Axes, m: pd.DataFrame, title: str, norm: LogNorm) -> Any:
    """Residual swing per (inflation, drag) cell; whipping hatched with an x, a capped
    case grey with 'cap', a missing one blank with '?'."""
    durs = sorted(m[DUR].unique())
    drags = sorted(m[DRAG].unique())
    grid = np.full((len(drags), len(durs)), np.nan)
    for _, r in m.iterrows():
        i, j = drags.index(r[DRAG]), durs.index(r[DUR])
        if r["status"] == "complete":
            grid[i, j] = max(float(r["residual_swing_deg"]), norm.vmin)
    im = ax.pcolormesh(np.arange(len(durs) + 1), np.arange(len(drags) + 1), grid,
                       norm=norm, cmap="viridis")  # fmt: skip
    for _, r in m.iterrows():
        i, j = drags.index(r[DRAG]), durs.index(r[DUR])
        whip = _flag(r, "flag_whipping")
        done = r["status"] == "complete"
        res = max(float(r["residual_swing_deg"]), norm.vmin) if done else norm.vmin
        if done:
            txt = f"{r['residual_swing_deg']:.3g}\n({r['max_swing_deg']:.0f})"
        elif r["status"] == "missing":
            txt = "?"
        else:
            txt = "cap"
            ax.add_patch(plt.Rectangle((j, i), 1, 1, color="0.8"))
        if whip:
            ax.add_patch(plt.Rectangle((j, i), 1, 1, fill=False, hatch="xx", ec="red", lw=0))
        ax.text(j + 0.5, i + 0.5, txt, ha="center", va="center", fontsize=7.5,
                color="white" if done and norm(res) < 0.6 else "black",
                fontweight="bold" if whip else "normal")  # fmt: skip
    ax.set_xticks(np.arange(len(durs)) + 0.5, [f"{d:g}" for d in durs])
    ax.set_yticks(np.arange(len(drags)) + 0.5, [f"{g:g}" for g in drags])
    ax.set_xlabel("inflation duration [s]")
    ax.set_ylabel("gondola drag area [m$^2$]")
    ax.set_title(title, fontsize=10)
    return im


def map_figure(t: pd.DataFrame, path: Path, name: str) -> None:
    """Point and sphere panels of one sweep's map."""
    fig, axes = plt.subplots(1, 2, figsize=(12, 4.8), layout="constrained")
    done = t[(t["role"] == "map") & (t["status"] == "complete")]["residual_swing_deg"]
    lo = max(0.1, float(done.min())) if len(done) else 0.1
    norm = LogNorm(vmin=lo, vmax=max(float(done.max()) if len(done) else 180.0, 2 * lo))
    im = None
    for ax, body in zip(axes, ("point", "sphere"), strict=True):
        im = draw_map(ax, map_cells(t, body), f"{name}, {body} balloon", norm)
    fig.colorbar(im, ax=axes, label="residual swing [deg] (last quarter of the run)")
    fig.suptitle("each cell: residual (maximum) gondola swing [deg]; red x hatching: whipping "
                 "(tether slack > 1 s after the inflation); cap: step cap reached; ?: not run",
                 fontsize=9)  # fmt: skip
    fig.savefig(path, dpi=110, bbox_inches="tight")
    plt.close(fig)


def base_level(t: pd.DataFrame, path: str) -> float:
    return float(t[t["role"] == "map"][path].iloc[0])


def cut_figure(t: pd.DataFrame, path: Path) -> None:
    """Residual swing against each cut parameter, one line per (inflation, drag)."""
    fig, axes = plt.subplots(1, 3, figsize=(13, 4.0))
    point = t[t[BODY] == "point"]
    base = {p: base_level(t, p) for p in CUTS}
    for ax, (param, levels) in zip(axes, CUTS.items(), strict=True):
        for d in (5.0, 100.0):
            for g in (0.0, 0.25):
                xs, ys, whips = [], [], []
                for v in sorted([*levels, base[param]]):
                    p = {**{q: base[q] for q in CUTS}, param: v, DUR: d, DRAG: g,
                         RTOL: 1e-6, SEG: 20}  # fmt: skip
                    r = _same(point, p)
                    if len(r) and r["status"].iloc[0] == "complete":
                        xs.append(v)
                        ys.append(max(float(r["residual_swing_deg"].iloc[0]), 0.01))
                        whips.append(bool(r["flag_whipping"].iloc[0]))
                ax.plot(xs, ys, "o-", label=f"{d:g}-s inflation, drag {g:g} m$^2$")
                wx = [x for x, w in zip(xs, whips, strict=True) if w]
                wy = [y for y, w in zip(ys, whips, strict=True) if w]
                ax.plot(wx, wy, "x", color="red", ms=12, mew=2)
        ax.set_yscale("log")
        ax.set_xlabel(CUT_LABELS[param])
        ax.axvline(base[param], color="0.7", lw=0.8)
        ax.set_ylabel("residual swing [deg]")
    axes[0].legend(fontsize=7)
    fig.suptitle("paper's literal set-up (point balloon), one parameter at a time "
                 "(grey: the preset's value; red x: whipping; a zero swing drawn at 0.01)",
                 fontsize=9)  # fmt: skip
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def convergence(t: pd.DataFrame) -> list[dict[str, Any]]:
    """Each convergence case against the same case at rtol 1e-6, 20 segments: the
    differences of each metric and whether the whipping classification agrees."""
    out = []
    for _, r in t[t["role"] == "convergence"].iterrows():
        key = {p: r[p] for p in SHORT if p in r and p not in (RTOL, SEG)}
        ref = _same(t, {**key, RTOL: 1e-6, SEG: 20})
        row: dict[str, Any] = {s: _value(r[p]) for p, s in SHORT.items() if p in r}
        row["status"] = r["status"]
        if not len(ref) or r["status"] != "complete" or ref["status"].iloc[0] != "complete":
            row["difference"] = None
            out.append(row)
            continue
        b = ref.iloc[0]
        row["reference"] = {s: _value(b[c]) for s, c in METRICS.items()}
        row["value"] = {s: _value(r[c]) for s, c in METRICS.items()}
        diff: dict[str, Any] = {}
        for s, c in METRICS.items():
            if s in ("whipping", "past_horizontal"):
                diff[f"{s}_agrees"] = bool(r[c]) == bool(b[c])
            else:
                diff[s] = _value(float(r[c]) - float(b[c]))
        row["difference"] = diff
        row["wall_time_s"] = _value(r["wall_time_s"])
        out.append(row)
    return out


def ratios(t: pd.DataFrame, body: str) -> dict[str, Any]:
    """Residual swing at the slowest over the fastest inflation, per gondola drag area."""
    m = map_cells(t, body)
    out = {}
    for g, grp in m.groupby(DRAG):
        grp = grp.sort_values(DUR)
        fast, slow = grp.iloc[0], grp.iloc[-1]
        ok = fast["status"] == slow["status"] == "complete"
        out[f"{g:g}"] = (
            _value(slow["residual_swing_deg"] / fast["residual_swing_deg"]) if ok else None
        )
    return out


def _print_map(name: str, t: pd.DataFrame) -> None:
    for body in ("point", "sphere"):
        m = map_cells(t, body)
        durs = sorted(m[DUR].unique())
        print(f"\n{name}, {body} balloon: residual swing [deg] (W: whipping; cap; ?: missing)")
        print("drag \\ inflation " + " ".join(f"{d:>9g}" for d in durs))
        for g, grp in m.groupby(DRAG):
            cells = []
            for d in durs:
                r = grp[grp[DUR] == d].iloc[0]
                w = "W" if _flag(r, "flag_whipping") else " "
                if r["status"] == "complete":
                    cells.append(f"{r['residual_swing_deg']:8.3g}{w}")
                else:
                    cells.append(f"{'cap' if r['status'] == 'incomplete' else '?':>8}{w}")
            print(f"{g:<17g} " + " ".join(cells))


def report(tables: dict[str, pd.DataFrame], timings: dict[str, Any]) -> int:
    """Write the JSON results and figures; print the maps."""
    FIGS.mkdir(parents=True, exist_ok=True)
    names = {"paper": "literal set-up (descent-fast-paper)",
             "defaults": "documented defaults (descent-fast)"}  # fmt: skip
    result: dict[str, Any] = {"timings": timings, "load_average_at_report": os.getloadavg()}
    for which, t in tables.items():
        _print_map(names[which], t)
        map_figure(t, FIGS / f"s1-map-{which}.png", names[which])
        done = t[t["status"] != "missing"]
        result[which] = {
            "statuses": t["status"].value_counts().to_dict(),
            "cpu_time_of_cases_s": _value(done["wall_time_s"].sum()),
            "slow_over_fast_residual": {b: ratios(t, b) for b in ("point", "sphere")},
            "convergence": convergence(t),
            "cases": case_rows(t),
        }
    cut_figure(tables["paper"], FIGS / "s1-cuts.png")
    print(markdown(tables))
    out = HERE / "results" / "s1_inflation_map.json"
    out.write_text(json.dumps(result, indent=1))
    print(f"\nsaved {out}")
    return 0


def _cell(r: pd.Series) -> str:
    """A map cell for the docs: residual (max) swing [deg], W for whipping."""
    w = " W" if _flag(r, "flag_whipping") else ""
    if r["status"] == "complete":
        return f"{r['residual_swing_deg']:.3g} ({r['max_swing_deg']:.3g}){w}"
    return ("capped" if r["status"] == "incomplete" else "not run") + w


def cut_table(t: pd.DataFrame) -> list[str]:
    """The cuts as residual (max) swing per level and (inflation, drag) pair."""
    point = t[t[BODY] == "point"]
    base = {p: base_level(t, p) for p in CUTS}
    pairs = [(d, g) for d in (5.0, 100.0) for g in (0.0, 0.25)]
    lines = ["\ncuts (literal, point balloon): residual (max) swing [deg], W whipping\n"]
    lines.append("| parameter | " + " | ".join(f"{d:g} s, {g:g} m^2" for d, g in pairs) + " |")
    lines.append("|---" * (len(pairs) + 1) + "|")
    for param, levels in CUTS.items():
        for v in sorted([*levels, base[param]]):
            cells = []
            for d, g in pairs:
                p = {**base, param: v, DUR: d, DRAG: g, RTOL: 1e-6, SEG: 20}
                r = _same(point, p)
                cells.append(_cell(r.iloc[0]) if len(r) else "not run")
            lines.append(f"| {CUT_LABELS[param]} {v:g} | " + " | ".join(cells) + " |")
    return lines


def markdown(tables: dict[str, pd.DataFrame]) -> str:
    """The docs' tables: each map as residual (max) swing, and the convergence rows."""
    lines = []
    for which, t in tables.items():
        for body in ("point", "sphere"):
            m = map_cells(t, body)
            durs = sorted(m[DUR].unique())
            lines.append(f"\n{which}, {body} balloon: residual (max) swing [deg], W whipping\n")
            lines.append("| drag area | " + " | ".join(f"{d:g} s" for d in durs) + " |")
            lines.append("|---" * (len(durs) + 1) + "|")
            for g, grp in m.groupby(DRAG):
                by = {r[DUR]: r for _, r in grp.iterrows()}
                lines.append(f"| {g:g} m^2 | " + " | ".join(_cell(by[d]) for d in durs) + " |")
    lines += cut_table(tables["paper"])
    lines.append("\nconvergence: value at the variant - value at rtol 1e-6, 20 segments\n")
    keys = ["residual_swing_deg", "max_swing_deg", "peak_tension_N", "snap_tension_N",
            "slack_after_inflation_s"]  # fmt: skip
    lines.append("| case | variant | whipping (both) | " + " | ".join(keys) + " |")
    lines.append("|---" * (len(keys) + 3) + "|")
    for which, t in tables.items():
        for c in convergence(t):
            head = f"| {which} {c['inflation_s']:g} s, drag {c['drag_area_m2']:g} "
            var = f"| rtol {c['rtol']:g}, {c['segments']} seg "
            if c.get("difference") is None:
                lines.append(head + var + f"| {c['status']} |" + " |" * len(keys))
                continue
            d, ref = c["difference"], c["reference"]
            agree = "agrees" if d["whipping_agrees"] else "DIFFERS"
            vals = " | ".join("-" if d[k] is None else f"{d[k]:+.3g}" for k in keys)
            lines.append(head + var + f"| {ref['whipping']}, {agree} | {vals} |")
    return "\n".join(lines)
