"""Ripstitch outputs computed from saved states (paper Sec. III, Figs. 4-5).

- elongation dx = l - l0 between the two ends [m];
- torn length [m]: for the stateful law the torn state beyond the elastic rise,
  clip(d - dx_e, 0, dx_max) with d = dx while tearing; the paper's stateless zig-zag
  law has no torn state, so its torn length is the largest elongation reached beyond
  dx_e (what would have torn if stitches did not re-stitch on unloading);
- work [J]: the cumulative work done on the ripstitch, the trapezoidal integral of
  F d(dx) over the samples (resolve the run finely: its error is of order the force
  change between samples times the elongation step);
- absorbed energy [J]: the work minus the elastic energy that unloading would return,
  F_spring^2 / (2 k_e) with F_spring the force less its damper part.
"""

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from flighttrain.model import layout as lay
from flighttrain.model.build import Model
from flighttrain.physics.ripstitch import tear_start
from flighttrain.results.diagnostics import attachment_states


@dataclass(frozen=True)
class RipstitchSeries:
    """Per-sample quantities of each ripstitch link (columns in `links` order)."""

    links: list[int]
    elongation: NDArray[np.float64]  #: (n, k) [m]
    elongation_rate: NDArray[np.float64]  #: (n, k) [m/s]
    torn_length: NDArray[np.float64]  #: (n, k) [m]
    work: NDArray[np.float64]  #: (n, k) [J]
    absorbed: NDArray[np.float64]  #: (n, k) [J]


def ripstitch_links(model: Model) -> list[int]:
    """Indices of the ripstitch links of `model`."""
    return [int(j) for j in np.flatnonzero(model.link_f[:, lay.L_KIND] != lay.LINK_TETHER)]


def ripstitch_series(
    model: Model,
    y: NDArray[np.float64],
    tension: NDArray[np.float64],
    link_state: NDArray[np.float64],
    t: NDArray[np.float64] | None = None,
    bal_f: NDArray[np.float64] | None = None,
) -> RipstitchSeries:
    """Elongation, torn length, work and absorbed energy of every ripstitch link (`t`,
    `bal_f`: the sample times [s] and the run's balloon table, needed with a finite
    balloon)."""
    links = ripstitch_links(model)
    ylo, yhi = attachment_states(model, y, t, bal_f)
    pos_lo, vel_lo = model.layout.positions(ylo), model.layout.velocities(ylo)
    pos, vel = model.layout.positions(yhi), model.layout.velocities(yhi)
    n = len(y)
    out = {k: np.zeros((n, len(links))) for k in ("dx", "rate", "torn", "work", "abs")}
    for c, j in enumerate(links):
        f = model.link_f[j]
        lo, hi = model.link_i[j]
        d = pos[:, hi] - pos_lo[:, lo]
        length = np.linalg.norm(d, axis=-1)
        rate = np.einsum("nk,nk->n", d / length[:, None], vel[:, hi] - vel_lo[:, lo])
        dx = length - f[lay.L_L0]
        dx_e = tear_start(f[lay.L_FMAX], f[lay.L_KE])
        if f[lay.L_KIND] == lay.LINK_STATEFUL and link_state.shape[1]:
            state = np.where(link_state[:, j, 1] != 0.0, dx, link_state[:, j, 0])
        else:
            state = np.maximum.accumulate(dx)
        force = tension[:, j]
        spring = np.clip(force - f[lay.L_DAMP] * rate, 0.0, None)
        work = np.concatenate([[0.0], np.cumsum(0.5 * (force[1:] + force[:-1]) * np.diff(dx))])
        out["dx"][:, c] = dx
        out["rate"][:, c] = rate
        out["torn"][:, c] = np.clip(state - dx_e, 0.0, f[lay.L_DXMAX])
        out["work"][:, c] = work
        out["abs"][:, c] = work - spring**2 / (2.0 * f[lay.L_KE])
    return RipstitchSeries(
        links, out["dx"], out["rate"], out["torn"], out["work"], out["abs"]
    )  # fmt: skip
