"""Figures of a flight sequence (paper Sec. I; results/deployment.py): the whole flight's
altitudes with the phases shaded, the deployment sequence itself on its own time axis
(altitudes and tensions, events named), and the train at the start of each phase."""

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np
import xarray as xr
from matplotlib.patches import Patch

from flighttrain.plots.common import group_max, link_groups, mark_events, save_figure
from flighttrain.plots.train import train_panels

#: time after the sequence's last event that its own axis still shows [fraction]
SEQUENCE_MARGIN = 0.15


def sequence_window(ds: xr.Dataset) -> tuple[float, float]:
    """The interval of the deployment sequence [s]: from the start to its last timeline
    event (`sequence_duration_s`) plus SEQUENCE_MARGIN of that, within the run."""
    t = ds.time.values
    end = float(ds.attrs.get("sequence_duration_s", t[-1]))
    if not np.isfinite(end) or end <= t[0]:
        end = float(t[-1])
    return float(t[0]), min(float(t[-1]), end + SEQUENCE_MARGIN * (end - float(t[0])))


def _shade_phases(ax: plt.Axes, ds: xr.Dataset) -> list[Patch]:
    starts = [float(v) for v in ds.phase_start.values]
    ends = [*starts[1:], float(ds.time.values[-1])]
    handles = []
    for k, (name, a, b) in enumerate(zip(ds.phase.values, starts, ends, strict=True)):
        ax.axvspan(a, b, color=f"C{k % 10}", alpha=0.12, lw=0)
        handles.append(Patch(color=f"C{k % 10}", alpha=0.3, label=str(name)))
    return handles


def _bodies(ds: xr.Dataset) -> list[tuple[int, str]]:
    return [
        (k, str(n))
        for k, (n, kind) in enumerate(zip(ds.node_name.values, ds.node_kind.values, strict=True))
        if str(kind) != "tether"
    ]


def sequence(ds: xr.Dataset, path: Path) -> Path:
    """(a) altitude of each body over the whole flight, phases shaded and named; (b) the
    same over the deployment sequence, and (c...) the peak tension of each link there,
    with the events marked and named."""
    groups = link_groups(ds)
    n = 2 + len(groups)
    fig = plt.figure(figsize=(8.5, 2.4 * 2 + 1.3 * len(groups) + 0.8))
    grid = fig.add_gridspec(n, 1, height_ratios=[2.2, 2.2] + [1.0] * len(groups))
    whole = fig.add_subplot(grid[0])
    zoom = [fig.add_subplot(grid[1])]
    zoom += [fig.add_subplot(grid[i], sharex=zoom[0]) for i in range(2, n)]
    t = ds.time.values
    ground = float(ds.attrs.get("ground_altitude_m", 0.0))
    t0, t1 = sequence_window(ds)
    inside = (t >= t0) & (t <= t1)
    for c, (k, name) in enumerate(_bodies(ds)):
        z = (ds.node_position.values[:, k, 2] - ground) / 1e3
        whole.plot(t, z, lw=1, color=f"C{c % 10}", label=name)
        zoom[0].plot(t[inside], z[inside], lw=1, color=f"C{c % 10}")
    phases = _shade_phases(whole, ds)
    _shade_phases(zoom[0], ds)
    whole.axvspan(t0, t1, fc="none", ec="k", lw=0.8, ls=":")
    whole.set_ylabel("altitude above\nground [km]", fontsize=8)
    whole.set_xlabel("time [s]", fontsize=8)
    whole.set_xlim(t[0], t[-1])
    whole.set_title("a) the whole flight (dotted box: the sequence below)", fontsize=9, loc="left")
    bodies = whole.get_legend_handles_labels()[0]
    whole.legend(handles=bodies + phases, fontsize=7, loc="upper left", bbox_to_anchor=(1.01, 1))
    zoom[0].set_ylabel("altitude above\nground [km]", fontsize=8)
    zoom[0].set_title("b) the deployment sequence", fontsize=9, loc="left")
    for ax, g in zip(zoom[1:], groups, strict=True):
        ax.plot(t[inside], group_max(ds, g).values[inside], lw=0.8)
        ax.set_ylabel(f"{g} [N]", fontsize=8)
    mark_events(zoom, ds, t0, t1)
    zoom[0].legend(fontsize=7, loc="upper left", bbox_to_anchor=(1.01, 1))
    for ax in [whole, *zoom]:
        ax.grid(alpha=0.3)
        ax.tick_params(labelsize=7)
    zoom[0].set_xlim(t0, t1)
    zoom[-1].set_xlabel("time [s]", fontsize=8)
    return save_figure(fig, path, ds)


def phase_snapshots(ds: xr.Dataset, path: Path) -> Path:
    """The attached train in the x-z plane just after each phase starts and at the end,
    on one scale (bodies to scale, released parts faint)."""
    times = [float(v) for v in ds.phase_start.values] + [float(ds.time.values[-1])]
    titles = [str(p) for p in ds.phase.values] + ["end"]
    fig = train_panels(ds, times, titles, after=True)
    return save_figure(fig, path, ds, rect=(0, 0.07, 1, 1))
