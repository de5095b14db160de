"""What every figure shares: the run's title, labelled event lines, link groups, the file."""

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np
import xarray as xr

#: events a time axis does not mark: bookkeeping, not something that happened to the train
HIDDEN_EVENTS = ("_armed",)


def run_title(ds: xr.Dataset) -> str:
    """The run's title and status, for a figure's heading."""
    return f"{ds.attrs.get('title', '')} ({ds.attrs.get('status', '')})"


def save_figure(
    fig: plt.Figure,
    path: Path,
    ds: xr.Dataset | None = None,
    rect: tuple[float, float, float, float] | None = None,
) -> Path:
    """Title `fig` with the run's title (if `ds`), lay it out (inside `rect` of the figure,
    leaving room for a figure legend), write it at 120 dpi, close it."""
    if ds is not None:
        fig.suptitle(run_title(ds), fontsize=10)
    fig.tight_layout(rect=rect)
    fig.savefig(path, dpi=120)
    plt.close(fig)
    return path


def shown_events(
    ds: xr.Dataset, t0: float = -np.inf, t1: float = np.inf
) -> list[tuple[str, float]]:
    """(name, time) of the events a time axis marks within [t0, t1]: every event but the
    bookkeeping ones; of repeated ones (a ripstitch's tear steps) the first only."""
    seen: set[str] = set()
    out = []
    for name, t in zip(ds.event_name.values, ds.event_time.values, strict=True):
        n, tv = str(name), float(t)
        kind = n.split("_")[0] if n.startswith("ripstitch_") else n
        if n.endswith(HIDDEN_EVENTS) or kind in seen or not t0 <= tv <= t1:
            continue
        seen.add(kind)
        out.append((n, tv))
    return out


def mark_events(
    axes: list[plt.Axes], ds: xr.Dataset, t0: float = -np.inf, t1: float = np.inf
) -> None:
    """A vertical line per shown event on every axis; labelled (name and time) in a
    legend of the first axis, so labels never overlap."""
    for k, (name, t) in enumerate(shown_events(ds, t0, t1)):
        color = f"C{(k + 3) % 10}"
        for i, ax in enumerate(axes):
            label = f"{name} ({t:.4g} s)" if i == 0 else None
            ax.axvline(t, color=color, lw=0.9, ls=(0, (4, 2)), label=label)


def link_groups(ds: xr.Dataset) -> list[str]:
    """The names of the links (tethers, ripstitches) in train order."""
    return list(dict.fromkeys(str(n).split("[")[0] for n in ds.link_name.values))


def group_max(ds: xr.Dataset, prefix: str) -> xr.DataArray:
    """Largest tension over the segments of link `prefix` at each sample [N]."""
    names = [str(n) for n in ds.link_name.values]
    idx = [i for i, n in enumerate(names) if n.startswith(prefix + "[")]
    return ds.link_tension.isel(link=idx).max("link") if idx else xr.zeros_like(ds.time)


def has_data(da: xr.DataArray | None) -> bool:
    """The variable exists and has a finite, non-constant-NaN sample."""
    return da is not None and bool(np.isfinite(da.values).any())
