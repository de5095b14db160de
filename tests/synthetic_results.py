"""Hand-made results datasets: a few samples of a known geometry, so that a summary
metric can be checked against numbers worked out by hand."""

import numpy as np
import xarray as xr
from numpy.typing import NDArray

from flighttrain.results.dataset import add_swing

#: gondola - tether (one interior node) - balloon - riser (one interior node) - parachute
NAMES = ["gondola", "tether[1]", "balloon", "riser[1]", "parachute"]
KINDS = ["point_mass", "tether", "balloon", "tether", "parachute"]
LINKS = ["tether[0]", "tether[1]", "riser[0]", "riser[1]"]
LOWER = [0, 1, 2, 3]
UPPER = [1, 2, 3, 4]
L = 20.0  #: gondola-balloon distance [m]


def line_at(angle_deg: float, length: float = L) -> NDArray[np.float64]:
    """Balloon position relative to the gondola for a line `angle_deg` from the upward
    vertical, in the x-z plane (gondola displaced toward -x for a positive angle)."""
    a = np.radians(angle_deg)
    return length * np.array([np.sin(a), 0.0, np.cos(a)])


def dataset(
    gondola_angles_deg: list[float],
    active: NDArray[np.bool_] | None = None,
    landed_from: int | None = None,
    ground: float = 0.0,
) -> xr.Dataset:
    """Samples at t = 0, 1, 2, ... s: the balloon 1000 m up, the gondola at the given
    angles below it, the parachute 5 m straight above the balloon; link activity per
    sample (default all connected); from sample `landed_from` the gondola lies on the
    ground at rest."""
    n = len(gondola_angles_deg)
    pos = np.zeros((n, 5, 3))
    vel = np.ones((n, 5, 3))  # moving: not landed
    balloon = np.array([0.0, 0.0, 1000.0])
    for k, a in enumerate(gondola_angles_deg):
        pos[k, 2] = balloon
        pos[k, 0] = balloon - line_at(a)
        pos[k, 1] = 0.5 * (pos[k, 0] + pos[k, 2])
        pos[k, 4] = balloon + np.array([0.0, 0.0, 5.0])
        pos[k, 3] = balloon + np.array([0.0, 0.0, 2.5])
    if landed_from is not None:
        pos[landed_from:, 0, 2] = ground
        vel[landed_from:, 0] = 0.0
    act = np.ones((n, 4), dtype=np.int8) if active is None else active.astype(np.int8)
    ds = xr.Dataset(
        {
            "node_position": (("time", "node", "axis"), pos, {"units": "m"}),
            "node_velocity": (("time", "node", "axis"), vel, {"units": "m s-1"}),
            "link_active": (("time", "link"), act),
            "link_tension": (("time", "link"), np.full((n, 4), 50.0), {"units": "N"}),
            "link_lower_node": (("link",), np.array(LOWER)),
            "link_upper_node": (("link",), np.array(UPPER)),
            "balloon_radius": (("time",), np.full(n, 2.0), {"units": "m"}),
            "event_time": (("event",), np.zeros(0)),
        },
        coords={
            "time": np.arange(float(n)),
            "node": NAMES,
            "node_name": ("node", NAMES),
            "node_kind": ("node", KINDS),
            "axis": ["x", "y", "z"],
            "link": LINKS,
            "link_name": ("link", LINKS),
            "event_name": ("event", np.array([], dtype=str)),
        },
        attrs={"status": "complete", "message": "hand-made", "ground_altitude_m": ground},
    )
    add_swing(ds)
    return ds


def with_pointing(ds: xr.Dataset, error_arcsec: float, floor: float, estimator: str) -> xr.Dataset:
    """`ds` with a pointing error rising linearly to `error_arcsec` at the last sample,
    its resolution floor and the estimator kind."""
    n = ds.sizes["time"]
    zeros = np.zeros((n, 3))
    ds["pointing_error_arcsec"] = (
        ("time",),
        np.linspace(0.5, 1.0, n) * error_arcsec,
        {"units": "arcsec", "resolution_floor_arcsec": floor},
    )
    ds["wheel_torque"] = (("time", "body_axis"), zeros)
    ds["wheel_torque_commanded"] = (("time", "body_axis"), zeros)
    ds["wheel_speed"] = (("time", "body_axis"), zeros)
    ds.attrs["control_estimator"] = estimator
    ds.attrs["disturbance_end_s"] = 1.0
    return ds
