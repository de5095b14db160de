"""Figures of a sweep: stability maps, one-parameter trends, Monte Carlo histograms.

Each function draws what `flighttrain.sweep.analysis` computed; one figure per call,
one panel per metric. `labels` maps a column (parameter path or metric) to its axis
label with the unit (`flighttrain.sweep.labels`); a column without one is shown as is.
"""

import math
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np
import pandas as pd
from matplotlib.colors import LogNorm

from flighttrain.sweep import analysis


def _panels(n: int) -> tuple[plt.Figure, list[plt.Axes]]:
    cols = min(n, 3)
    rows = math.ceil(n / cols)
    fig, axes = plt.subplots(rows, cols, figsize=(4.6 * cols, 4.2 * rows), squeeze=False)
    flat = list(axes.ravel())
    for ax in flat[n:]:
        ax.set_visible(False)
    return fig, flat[:n]


def _log_if_wide(ax: plt.Axes, levels: np.ndarray) -> None:
    """A log x axis ticked at the levels, for positive levels spanning more than a
    decade (a log_range grid)."""
    if levels.size > 2 and levels.min() > 0 and levels.max() / levels.min() > 10:
        ax.set_xscale("log")
        ax.minorticks_off()
        ax.set_xticks(levels, [f"{v:.3g}" for v in levels])


def _save(fig: plt.Figure, path: Path) -> Path:
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


Labels = dict[str, str]


def _label(labels: Labels | None, column: str) -> str:
    return (labels or {}).get(column, column)


def stability_maps(
    table: pd.DataFrame,
    px: str,
    py: str,
    metrics: list[str],
    path: Path,
    labels: Labels | None = None,
) -> Path:
    """Each metric's cell mean over (px, py), one cell per level pair (a log colour
    scale when positive and spanning more than three decades); a white X where a case
    failed or ended incomplete (no mean: blank), a red ring where a case carries a
    failure flag."""
    fig, axes = _panels(len(metrics))
    for ax, metric in zip(axes, metrics, strict=True):
        m = analysis.stability_map(table, px, py, metric)
        # one even cell per level (levels of a log_range are not evenly spaced)
        finite = m.z[np.isfinite(m.z)]
        wide = finite.size > 0 and finite.min() > 0 and finite.max() > 1e3 * finite.min()
        mesh = ax.pcolormesh(m.z, cmap="viridis", norm=LogNorm() if wide else None)
        fig.colorbar(mesh, ax=ax, label=_label(labels, metric))
        if m.flagged.any():
            gy, gx = np.nonzero(m.flagged)
            ax.scatter(
                gx + 0.5,
                gy + 0.5,
                s=90,
                facecolors="none",
                edgecolors="red",
                label="failure flag or past horizontal",
            )
        if m.failed.any():
            gy, gx = np.nonzero(m.failed)
            ax.scatter(
                gx + 0.5, gy + 0.5, s=60, marker="x", color="white", label="failed / incomplete"
            )
        ax.set_xticks(np.arange(m.x.size) + 0.5, [f"{v:.3g}" for v in m.x], fontsize=7)
        ax.set_yticks(np.arange(m.y.size) + 0.5, [f"{v:.3g}" for v in m.y], fontsize=7)
        ax.set_xlabel(_label(labels, px))
        ax.set_ylabel(_label(labels, py))
        if m.flagged.any() or m.failed.any():
            ax.legend(fontsize=7, loc="upper center", bbox_to_anchor=(0.5, -0.18), ncols=2)
    return _save(fig, path)


def trends(
    table: pd.DataFrame,
    parameter: str,
    metrics: list[str],
    path: Path,
    labels: Labels | None = None,
) -> Path:
    """Each metric against one grid parameter: mean over the other parameters and
    samples, with the min-max band."""
    fig, axes = _panels(len(metrics))
    for ax, metric in zip(axes, metrics, strict=True):
        s = analysis.level_stats(table, parameter, metric)
        x = s.index.to_numpy(dtype=float)
        ax.fill_between(x, s["min"], s["max"], alpha=0.25, label="min-max")
        ax.plot(x, s["mean"], "o-", label="mean")
        bad = s["not_complete"] > 0
        if bad.any():
            ax.plot(x[bad.to_numpy()], s["mean"][bad], "kx", ms=9, label="not complete")
        _log_if_wide(ax, x)
        ax.set_xlabel(_label(labels, parameter))
        ax.set_ylabel(_label(labels, metric))
        ax.legend(fontsize=7)
    return _save(fig, path)


def histograms(
    table: pd.DataFrame, metrics: list[str], path: Path, labels: Labels | None = None
) -> Path:
    """Each metric's distribution over the completed cases, with the 5th, 50th and
    95th percentiles marked (named in the legend, so no label leaves the panel)."""
    fig, axes = _panels(len(metrics))
    ok = analysis.completed(table)
    for ax, metric in zip(axes, metrics, strict=True):
        v = ok[metric].to_numpy(dtype=float)
        v = v[np.isfinite(v)]
        ax.hist(v, bins=max(5, min(40, int(np.sqrt(v.size)) + 1)), color="0.6")
        pct = analysis.percentiles(table, metric)
        for p, style in ((5, ":"), (50, "-"), (95, "--")):
            ax.axvline(pct[p], color="C3", ls=style, lw=1, label=f"P{p} {pct[p]:.3g}")
        ax.set_xlabel(_label(labels, metric))
        ax.set_ylabel("cases")
        ax.legend(fontsize=7)
    return _save(fig, path)
