"""`flighttrain compare`: the time series that every run has, on shared axes."""

from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np
import xarray as xr

from flighttrain.plots.common import group_max, has_data, link_groups, save_figure


@dataclass(frozen=True)
class Series:
    """A panel of the comparison: how to read it from a run, and its axis label."""

    label: str
    read: Callable[[xr.Dataset], xr.DataArray | None]
    log: bool = False


def _var(name: str) -> Callable[[xr.Dataset], xr.DataArray | None]:
    return lambda ds: ds.get(name)


def _tension(group: str) -> Callable[[xr.Dataset], xr.DataArray | None]:
    return lambda ds: group_max(ds, group) if group in link_groups(ds) else None


#: the panels a comparison may show, in order; a panel is drawn when every run has it
CANDIDATES = (
    Series("balloon radius [m]", _var("balloon_radius")),
    Series("swing [deg]", _var("swing_angle_deg")),
    Series("pointing error [arcsec]", _var("pointing_error_arcsec"), log=True),
    Series("camera inertial angle [deg]", _var("camera_inertial_angle_deg")),
    Series(
        "wheel speed b2 [rad/s]",
        lambda ds: ds["wheel_speed"].isel(body_axis=1) if "wheel_speed" in ds else None,
    ),
)


def common_series(datasets: dict[str, xr.Dataset]) -> list[Series]:
    """The candidate panels every run has data for, then the tension of every link
    name they all have."""
    runs = list(datasets.values())
    groups = [g for g in link_groups(runs[0]) if all(g in link_groups(ds) for ds in runs[1:])]
    pool = [*CANDIDATES, *(Series(f"{g} tension [N]", _tension(g)) for g in groups)]
    shared = [s for s in pool if all(has_data(s.read(ds)) for ds in runs)]
    return [s for s in shared if not all(_constant(s.read(ds)) for ds in runs)]


def _constant(da: xr.DataArray | None) -> bool:
    """The same value at every sample: a panel that tells nothing over time."""
    v = np.asarray(da.values if da is not None else [], dtype=float)
    v = v[np.isfinite(v)]
    return v.size == 0 or bool(np.ptp(v) == 0.0)


def compare(datasets: dict[str, xr.Dataset], path: Path) -> Path:
    """The variables every run has (common_series), one panel each, one line per run.
    The swing is each run's headline body about its support (docs/results.md)."""
    panels = common_series(datasets)
    if not panels:
        panels = [Series("time [s]", lambda ds: ds.time)]
    fig, axes = plt.subplots(
        len(panels), 1, figsize=(7.5, 1.8 * len(panels) + 1.0), sharex=True, squeeze=False
    )
    for ax, series in zip(axes[:, 0], panels, strict=True):
        for label, ds in datasets.items():
            da = series.read(ds)
            assert da is not None
            ax.plot(ds.time.values, da.values, lw=0.8, label=label)
        if series.log:
            ax.set_yscale("log")
        ax.set_ylabel(series.label, fontsize=8)
        ax.grid(alpha=0.3)
    axes[0, 0].legend(fontsize=8, loc="upper right")
    axes[-1, 0].set_xlabel("time [s]")
    ends = [float(np.nanmax(ds.time.values)) for ds in datasets.values()]
    axes[-1, 0].set_xlim(0.0, max(ends))
    fig.suptitle("comparison: " + ", ".join(datasets), fontsize=10)
    return save_figure(fig, path)
