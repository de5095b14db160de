"""Figures of a run over time and in space (paper Sec. V.A, Figs. 6-8): the time
histories of what the run has (balloon radius, swing of each body, tension of each
link) and snapshots of the train in the x-z plane."""

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np
import xarray as xr

from flighttrain.plots.common import group_max, has_data, link_groups, mark_events, save_figure
from flighttrain.plots.compare import compare as compare
from flighttrain.plots.train import train_panels


def _swing_panel(ax: plt.Axes, ds: xr.Dataset) -> None:
    for b, name in enumerate(ds.body.values):
        s = ds.swing_deg.values[:, b]
        if np.isfinite(s).any():
            ax.plot(ds.time.values, s, lw=0.8, label=f"{name} about {ds.swing_support.values[b]}")
    ax.set_ylabel("swing [deg]")
    ax.legend(fontsize=7, loc="upper right")


def history_panels(ds: xr.Dataset) -> list[str]:
    """The panels of `time_histories`, top down: "radius" if the run has a balloon,
    "swing" if some body swings, then each link's name (its tension)."""
    panels: list[str] = []
    if has_data(ds.get("balloon_radius")):
        panels.append("radius")
    if "swing_deg" in ds and has_data(ds.swing_deg):
        panels.append("swing")
    return panels + link_groups(ds)


def time_histories(ds: xr.Dataset, path: Path) -> Path:
    """Paper Figs. 7/8: balloon radius (with a balloon), the swing of each body about its
    support (if any body swings), the tension of each link; events marked and named."""
    groups = link_groups(ds)
    panels = history_panels(ds)[: -len(groups) or None]
    n = len(panels) + len(groups)
    fig, axes = plt.subplots(n, 1, figsize=(7.5, 1.9 * n + 1.2), sharex=True, squeeze=False)
    ax_list = list(axes[:, 0])
    t = ds.time.values
    for ax, panel in zip(ax_list, panels, strict=False):
        if panel == "radius":
            ax.plot(t, ds.balloon_radius.values)
            ax.set_ylabel("balloon radius [m]")
        else:
            _swing_panel(ax, ds)
    for ax, g in zip(ax_list[len(panels) :], groups, strict=True):
        ax.plot(t, group_max(ds, g).values, lw=0.8)
        ax.set_ylabel(f"{g} tension [N]")
    mark_events(ax_list, ds)
    if ax_list[0].get_legend_handles_labels()[0]:
        ax_list[0].legend(fontsize=7, loc="upper right")
    for ax in ax_list:
        ax.grid(alpha=0.3)
    ax_list[-1].set_xlabel("time [s]")
    ax_list[-1].set_xlim(t[0], t[-1])
    return save_figure(fig, path, ds)


def snapshots(ds: xr.Dataset, path: Path, times: list[float] | None = None) -> Path:
    """Paper Fig. 6: the attached train in the x-z plane at chosen times (default: nine,
    evenly spaced), one scale for all panels, bodies to scale and named."""
    t = ds.time.values
    chosen = list(np.linspace(t[0], t[-1], 9)) if times is None else times
    fig = train_panels(ds, chosen)
    return save_figure(fig, path, ds, rect=(0, 0.07, 1, 1))
