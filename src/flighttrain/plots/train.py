"""The train in the x-z plane at chosen samples (paper Fig. 6): panels that follow the
attached train, on one scale, with every body drawn to scale where it has a size (the
balloon at its current radius, a parachute at its nominal radius) and named in a legend.

"Attached" is the part of the train joined to the balloon (without one, to the bottom
body) through connected links; released parts are drawn faint where they fall inside
the panel, and the axes do not follow them.
"""

import tomllib

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np
import xarray as xr
from matplotlib.lines import Line2D
from matplotlib.patches import Arc, Circle
from matplotlib.ticker import MaxNLocator
from numpy.typing import NDArray
from scipy.sparse import coo_matrix
from scipy.sparse.csgraph import connected_components

#: marker of each body type (those without a size)
_MARKERS = {"point_mass": "s", "rigid_gondola": "s", "anchor": "^", "parachute": "v"}


def _components(
    n_nodes: int, ends: NDArray[np.int64], active: NDArray[np.bool_]
) -> NDArray[np.int32]:
    """Connected-component label of every node through the active links (ends: (links,
    2) lower and upper node)."""
    pairs = ends[active]
    graph = coo_matrix((np.ones(len(pairs)), (pairs[:, 0], pairs[:, 1])), (n_nodes, n_nodes))
    return connected_components(graph, directed=False)[1]


def _parachute_radii(ds: xr.Dataset) -> dict[str, float]:
    data = tomllib.loads(str(ds.attrs.get("scenario_toml", "")))
    return {
        str(it["name"]): float(it["radius"])
        for it in data.get("train", [])
        if it.get("type") in ("parachute", "rigid_parachute") and "radius" in it
    }


class TrainView:
    """What the panels of one dataset share: names, kinds, links and the attached part."""

    def __init__(self, ds: xr.Dataset) -> None:
        self.ds = ds
        self.names = [str(n) for n in ds.node_name.values]
        self.kinds = [str(k) for k in ds.node_kind.values]
        #: (links, 2): each link's lower and upper node
        self.ends = np.stack([ds.link_lower_node.values, ds.link_upper_node.values], axis=1)
        self.ends = self.ends.astype(np.int64)
        self.pos = ds.node_position.values
        self.active = ds.link_active.values.astype(bool)
        self.bodies = [i for i, k in enumerate(self.kinds) if k != "tether"]
        self.main = self.kinds.index("balloon") if "balloon" in self.kinds else 0
        self.chute_radius = _parachute_radii(ds)

    def attached(self, k: int) -> NDArray[np.bool_]:
        """Nodes joined to the main body at sample k."""
        label = _components(len(self.names), self.ends, self.active[k])
        return np.asarray(label == label[self.main])

    def radius(self, k: int, node: int) -> float:
        """Drawn size of a node's body [m] (0: a marker)."""
        kind = self.kinds[node]
        if kind == "balloon":
            r = float(self.ds.balloon_radius.values[k])
            return r if np.isfinite(r) else 0.0
        if kind in ("parachute", "rigid_parachute"):
            return self.chute_radius.get(self.names[node], 0.0)
        return 0.0

    def extent(self, k: int) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        """(lower-left, upper-right) corners of the attached train in (x, z) at sample k [m]."""
        on = self.attached(k)
        xz = self.pos[k][:, [0, 2]]
        r = np.array([self.radius(k, i) for i in range(len(self.names))])
        return (xz[on] - r[on, None]).min(axis=0), (xz[on] + r[on, None]).max(axis=0)

    def draw(self, ax: plt.Axes, k: int, centre: NDArray[np.float64]) -> None:
        """The train at sample k, shifted so that `centre` (x, z) is at the origin."""
        on = self.attached(k)
        xz = self.pos[k][:, [0, 2]] - centre
        links = self.ends[self.active[k]]
        joined = on[links[:, 0]] & on[links[:, 1]]
        for pick, color in ((~joined, "0.75"), (joined, "k")):  # released first, beneath
            if pick.any():  # one line per colour, its links apart at NaN breaks
                ends = xz[links[pick]]  # (links, 2 ends, x z)
                gaps = np.full((len(ends), 1, 2), np.nan)
                path = np.concatenate([ends, gaps], axis=1).reshape(-1, 2)
                ax.plot(path[:, 0], path[:, 1], color=color, lw=0.8)
        for c, i in enumerate(self.bodies):
            alpha = 1.0 if on[i] else 0.3
            color = f"C{c % 10}"
            r = self.radius(k, i)
            if self.kinds[i] == "balloon" and r > 0.0:
                ax.add_patch(Circle(tuple(xz[i]), r, fc=color, ec=color, alpha=0.3 * alpha))
            elif self.kinds[i] in ("parachute", "rigid_parachute") and r > 0.0:
                ax.add_patch(
                    Arc(
                        tuple(xz[i] - [0.0, 0.5 * r]),
                        2 * r,
                        2 * r,
                        theta1=20,
                        theta2=160,
                        color=color,
                        lw=1.5,
                        alpha=alpha,
                    )
                )
            ax.plot(*xz[i], _MARKERS.get(self.kinds[i], "o"), color=color, ms=4, alpha=alpha)

    def legend_handles(self) -> list[Line2D]:
        """One entry per body, in the colours `draw` uses."""
        out = []
        for c, i in enumerate(self.bodies):
            marker = "o" if self.kinds[i] == "balloon" else _MARKERS.get(self.kinds[i], "o")
            label = self.names[i] + (
                " (to scale; links attach at its centre)" if self.kinds[i] == "balloon" else ""
            )
            out.append(Line2D([], [], ls="", marker=marker, color=f"C{c % 10}", label=label))
        out.append(Line2D([], [], color="k", lw=0.8, label="links"))
        out.append(Line2D([], [], color="0.75", lw=0.8, label="released"))
        return out


def _sample(t: NDArray[np.float64], tk: float) -> int:
    return int(np.argmin(np.abs(t - tk)))


def train_panels(
    ds: xr.Dataset, times: list[float], titles: list[str] | None = None, after: bool = False
) -> plt.Figure:
    """A figure of one panel per time, on one scale that holds the attached train of
    every panel; `after`: the first sample after each time (a phase's start)."""
    view = TrainView(ds)
    t = ds.time.values
    ks = [
        min(int(np.searchsorted(t, tk + 1e-9)), len(t) - 1) if after else _sample(t, tk)
        for tk in times
    ]
    boxes = [view.extent(k) for k in ks]
    width = max(float(hi[0] - lo[0]) for lo, hi in boxes)
    height = max(float(hi[1] - lo[1]) for lo, hi in boxes)
    half = 0.5 * max(width, 0.35 * height, 1.0) * 1.15
    pad = 0.08 * max(height, 1.0)
    n = len(ks)
    width_in = min(1.9 * n + 1.5, 18.0)
    aspect = (height + 2 * pad) / (2 * half)
    panel_in = min(max((width_in - 1.5) / n * aspect, 1.8), 6.0)
    fig, axes = plt.subplots(1, n, figsize=(width_in, panel_in + 1.6), sharey=True)
    axes = list(np.atleast_1d(axes))
    for i, (ax, k, (lo, hi)) in enumerate(zip(axes, ks, boxes, strict=True)):
        centre = np.array([0.5 * (lo[0] + hi[0]), lo[1]])
        view.draw(ax, k, centre)
        ax.set_xlim(-half, half)
        ax.set_ylim(-pad, height + pad)
        ax.set_aspect("equal", adjustable="box")
        ax.xaxis.set_major_locator(MaxNLocator(3))
        ax.tick_params(labelsize=7)
        ax.set_xlabel("x [m]", fontsize=8)
        head = f"{titles[i]}\n" if titles else ""
        ax.set_title(f"{head}t = {t[k]:.1f} s", fontsize=8)
    axes[0].set_ylabel("z above the lowest attached body [m]", fontsize=8)
    fig.legend(
        handles=view.legend_handles(), loc="lower center", ncols=8, fontsize=7, frameon=False
    )
    return fig
