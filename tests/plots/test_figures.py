"""What the figures show, checked on hand-made datasets: no empty panel, the snapshot
axes follow the attached train, a comparison shows what the runs share, the sequence
gets its own time axis."""

import matplotlib.pyplot as plt
import numpy as np
import pytest
import xarray as xr

from flighttrain.plots.compare import common_series
from flighttrain.plots.deployment import sequence_window
from flighttrain.plots.descent import history_panels
from flighttrain.plots.train import train_panels
from synthetic_results import dataset, with_pointing


def test_history_panels_are_those_the_run_has_data_for() -> None:
    ds = dataset([5.0, 10.0, 5.0])
    assert history_panels(ds) == ["radius", "swing", "tether", "riser"]
    # a tensile test: no balloon, nothing swings; only the link's tension
    bare = ds.drop_vars(["swing_deg", "body", "swing_support"])
    bare["balloon_radius"] = bare.balloon_radius * np.nan
    assert history_panels(bare) == ["tether", "riser"]


def test_snapshot_axes_hold_the_attached_train_not_the_released_parachute() -> None:
    active = np.ones((3, 4), bool)
    active[1:, 2:] = False  # the riser is cut from t = 1 s
    ds = dataset([0.0, 10.0, 20.0], active=active)
    pos = ds.node_position.values.copy()
    pos[1:, 3:, 2] += 1000.0  # the released parachute and riser node, 1 km away
    ds["node_position"] = (("time", "node", "axis"), pos)
    fig = train_panels(ds, [0.0, 1.0, 2.0])
    axes = fig.axes
    lo, hi = axes[2].get_ylim()
    # z from the gondola: the balloon 20 m cos(20 deg) = 18.8 m up, radius 2 m, inside;
    # the parachute 1 km up, outside
    assert lo <= 0.0 and 18.8 + 2.0 <= hi < 100.0
    # one scale for all panels
    assert {a.get_ylim() for a in axes[:3]} == {axes[0].get_ylim()}
    labels = [t.get_text() for t in fig.legends[0].get_texts()]
    assert labels[:3] == ["gondola", "balloon (to scale; links attach at its centre)", "parachute"]
    plt.close(fig)


def test_compare_shows_pointing_only_when_every_run_has_it() -> None:
    plain = dataset([1.0, 2.0, 3.0])
    pointing = with_pointing(dataset([1.0, 2.0, 3.0]), 0.2, 1e-3, "noisy")
    both = [s.label for s in common_series({"a": pointing, "b": pointing.copy()})]
    mixed = [s.label for s in common_series({"a": pointing, "b": plain})]
    assert "pointing error [arcsec]" in both
    assert "pointing error [arcsec]" not in mixed
    # radius and tensions are constant in these runs: flat panels are left out
    assert mixed == ["swing [deg]"]


def test_the_sequence_axis_ends_just_after_the_last_timeline_event() -> None:
    # a 95-s sequence in a 1500-s run: the axis ends 15 % after it, at 109.25 s
    ds = xr.Dataset(coords={"time": np.linspace(0.0, 1500.0, 301)})
    ds.attrs["sequence_duration_s"] = 95.0
    assert sequence_window(ds) == pytest.approx((0.0, 109.25), abs=1e-12)
