"""Figures of the pointing study (paper Sec. V.B, Figs. 9-10)."""

from collections.abc import Sequence
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np
import xarray as xr

from flighttrain.plots.common import save_figure
from flighttrain.results.summary import PAPER_POST_GUST_ARCSEC


def _shade_gusts(ax: plt.Axes, ds: xr.Dataset, label: bool = False) -> None:
    end = ds.attrs.get("disturbance_end_s")
    if end is not None:
        ax.axvline(
            float(end),
            color="0.5",
            lw=0.8,
            ls="--",
            label=f"end of the last gust ({float(end):.3g} s)" if label else None,
        )


def _error_panel(ax: plt.Axes, ds: xr.Dataset) -> None:
    """Pointing error on a log axis, with the solver's resolution floor and the paper's
    post-gust bound: a curve under the floor is the integrator's error."""
    t = ds.time.values
    err = ds.pointing_error_arcsec.values
    floor = float(ds.pointing_error_arcsec.attrs.get("resolution_floor_arcsec", np.nan))
    positive = err[err > 0.0]
    low = min(
        np.percentile(positive, 1) if positive.size else 1.0, floor if np.isfinite(floor) else 1.0
    )
    ax.semilogy(t, np.maximum(err, 0.1 * low), lw=0.8, label="pointing error")
    ax.set_ylim(0.3 * low, 3.0 * max(PAPER_POST_GUST_ARCSEC, float(np.nanmax(err))))
    if np.isfinite(floor):
        ax.axhline(
            floor, color="C3", lw=0.9, ls=":", label=f"solver resolution floor ({floor:.2g})"
        )
    ax.axhline(
        PAPER_POST_GUST_ARCSEC,
        color="k",
        lw=0.9,
        ls="-.",
        label=f"paper: within {PAPER_POST_GUST_ARCSEC} after the gust",
    )
    sensing = (
        "ideal sensing" if ds.attrs.get("control_estimator") == "ideal" else "gyro + star tracker"
    )
    ax.set_ylabel("pointing error [arcsec]")
    ax.set_title(f"a) camera pointing error, {sensing} (paper Fig. 9a)", fontsize=9, loc="left")


def pointing_histories(ds: xr.Dataset, path: Path) -> Path:
    """Paper Fig. 9: (a) pointing error [arcsec], (b) tension in the first link above
    the gondola; plus the camera inertial angle, the gondola's swing and wheel speeds."""
    t = ds.time.values
    fig, ax = plt.subplots(5, 1, figsize=(7, 11), sharex=True)
    _error_panel(ax[0], ds)
    ax[1].plot(t, ds.link_tension.isel(link=0).values)
    ax[1].set_ylabel("tension [N]")
    ax[1].set_title("b) first tether link above the gondola (Fig. 9b)", fontsize=9, loc="left")
    ax[2].plot(t, ds.camera_inertial_angle_deg.values, label="camera")
    ax[2].plot(t, ds.commanded_angle_deg.values, "--", label="command")
    ax[2].set_ylabel("inertial angle [deg]")
    ax[2].legend(fontsize=8)
    ax[3].plot(t, ds.swing_angle_xz_deg.values)
    ax[3].set_ylabel("gondola swing x-z [deg]")
    for k, name in enumerate(["b1", "b2", "b3"]):
        ax[4].plot(t, ds.wheel_speed.values[:, k], label=name)
    ax[4].set_ylabel("wheel speed [rad/s]")
    ax[4].legend(fontsize=8)
    ax[4].set_xlabel("time [s]")
    ax[4].set_xlim(t[0], t[-1])
    for k, a in enumerate(ax):
        _shade_gusts(a, ds, label=k == 0)
        a.grid(alpha=0.3)
    ax[0].legend(fontsize=6.5, loc="lower right", ncols=2)
    return save_figure(fig, path, ds)


def inertial_angle_compare(runs: Sequence[tuple[str, xr.Dataset]], path: Path, title: str) -> Path:
    """Paper Fig. 10: camera inertial angle vs time for several runs, with each run's
    gondola swing below it (the train's oscillation that the camera rides out)."""
    fig, ax = plt.subplots(2, 1, figsize=(7, 6), sharex=True)
    for label, ds in runs:
        ax[0].plot(ds.time.values, ds.camera_inertial_angle_deg.values, label=label)
        ax[1].plot(ds.time.values, ds.swing_angle_xz_deg.values, label=label)
    ax[0].set_ylabel("camera inertial angle [deg]")
    ax[1].set_ylabel("gondola swing x-z [deg]")
    ax[1].set_xlabel("time [s]")
    ax[0].legend(fontsize=8)
    ax[0].set_title(title, fontsize=9, loc="left")
    return save_figure(fig, path)


def model_compare(runs: Sequence[tuple[str, xr.Dataset]], path: Path, title: str) -> Path:
    """One flight in several models: the balloon's along-wind speed against the wind at
    the balloon, the gondola's swing, and the tension in the first link above the
    gondola, run over run (the side-by-side of docs/validation.md, S3)."""
    fig, ax = plt.subplots(3, 1, figsize=(7, 8), sharex=True)
    for k, (label, ds) in enumerate(runs):
        t = ds.time.values
        u = ds.node_velocity.sel(node="balloon").isel(axis=0).values
        ax[0].plot(t, u, color=f"C{k}", label=label)
        ax[1].plot(t, ds.swing_angle_xz_deg.values, color=f"C{k}", lw=0.9)
        ax[2].plot(t, ds.link_tension.isel(link=0).values, color=f"C{k}", lw=0.8)
    t0, w0 = runs[0][1].time.values, runs[0][1].wind_balloon.isel(axis=0).values
    ax[0].plot(t0, w0, "k--", lw=0.9, label="wind at the balloon (first run)")
    ax[0].set_ylabel("balloon speed along x [m/s]")
    ax[1].set_ylabel("gondola swing x-z [deg]")
    ax[2].set_ylabel("first-link tension [N]")
    ax[2].set_yscale("symlog", linthresh=100.0)
    ax[2].set_xlabel("time [s]")
    ax[0].legend(fontsize=7)
    ax[0].set_title(title, fontsize=9, loc="left")
    for a in ax:
        a.grid(alpha=0.3)
    return save_figure(fig, path)
