"""Figure of a ripstitch run (paper Sec. III, Figs. 4-5): tension against elongation, the
curve a tensile test records, and torn length and absorbed energy over time."""

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import xarray as xr

from flighttrain.plots.common import save_figure


def force_elongation(ds: xr.Dataset, path: Path) -> Path:
    """(a) tension vs elongation dx of each ripstitch (paper Fig. 4b); (b) its torn
    length and (c) the energy it absorbed, vs time."""
    fig = plt.figure(figsize=(9.5, 5.5))
    grid = fig.add_gridspec(2, 2, width_ratios=(1.3, 1))
    ax_f = fig.add_subplot(grid[:, 0])
    ax_torn = fig.add_subplot(grid[0, 1])
    ax_energy = fig.add_subplot(grid[1, 1], sharex=ax_torn)
    t = ds.time.values
    for r, name in enumerate(ds.ripstitch.values):
        link = int(ds.ripstitch_link.values[r])
        force = ds.link_tension.values[:, link]
        ax_f.plot(ds.ripstitch_elongation.values[:, r], force, lw=0.8, label=str(name))
        ax_torn.plot(t, ds.ripstitch_torn_length.values[:, r], lw=0.8, label=str(name))
        ax_energy.plot(t, ds.ripstitch_absorbed_energy.values[:, r], lw=0.8, label=str(name))
    ax_f.set_xlabel("elongation dx = l - l0 [m]")
    ax_f.set_ylabel("tension [N]")
    ax_f.set_title("a) tension vs elongation (paper Fig. 4b)", fontsize=9, loc="left")
    ax_torn.set_ylabel("torn length [m]")
    ax_torn.set_title("b) torn length", fontsize=9, loc="left")
    ax_energy.set_ylabel("absorbed energy [J]")
    ax_energy.set_xlabel("time [s]")
    ax_energy.set_title("c) work less recoverable elastic energy", fontsize=9, loc="left")
    for ax in (ax_f, ax_torn, ax_energy):
        ax.grid(alpha=0.3)
    ax_f.legend(fontsize=8)
    return save_figure(fig, path, ds)
