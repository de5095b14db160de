"""The results dataset: the public names exist with units, and agree with the states."""

import numpy as np
import pytest
import xarray as xr

import flighttrain
from flighttrain.scenario.load import load_scenario


@pytest.fixture(scope="module")
def ds() -> xr.Dataset:
    sc = load_scenario("descent-fast")
    sc = sc.model_copy(update={"solver": sc.solver.model_copy(update={"t_end": 1.0})})
    return flighttrain.simulate(sc)


PUBLIC = {
    "node_position": ("m", ("time", "node", "axis")),
    "node_velocity": ("m s-1", ("time", "node", "axis")),
    "balloon_radius": ("m", ("time",)),
    "link_tension": ("N", ("time", "link")),
    "swing_angle_deg": ("degree", ("time",)),
    "event_time": ("s", ("event",)),
}


@pytest.mark.parametrize("name", sorted(PUBLIC))
def test_public_variable(ds: xr.Dataset, name: str) -> None:
    units, dims = PUBLIC[name]
    assert ds[name].dims == dims
    assert ds[name].attrs["units"] == units
    assert ds[name].attrs["long_name"]


def test_names_bottom_to_top(ds: xr.Dataset) -> None:
    # preset: gondola, 19 interior tether nodes, balloon, 1 riser node, parachute
    names = [str(n) for n in ds.node_name.values]
    assert names[0] == "gondola" and names[20] == "balloon" and names[-1] == "parachute"
    assert len(names) == 23
    assert [str(n) for n in ds.link_name.values][:2] == ["tether[0]", "tether[1]"]
    assert list(ds.axis.values) == ["x", "y", "z"]
    assert (
        "scenario_toml" in ds.attrs and ds.attrs["flighttrain_version"] == flighttrain.__version__
    )


def test_radius_follows_the_inflation_table(ds: xr.Dataset) -> None:
    # radius table 0.01 -> 12 m over 5 s, linear: R(t) = 0.01 + 11.99 t / 5
    expected = 0.01 + 11.99 * ds.time.values / 5.0
    np.testing.assert_allclose(ds.balloon_radius.values, expected, rtol=1e-12)


def test_swing_angle_from_positions(ds: xr.Dataset) -> None:
    # independent recomputation of the gondola-balloon angle from node positions
    d = ds.node_position.isel(node=20).values - ds.node_position.isel(node=0).values
    angle = np.degrees(np.arctan2(np.hypot(d[:, 0], d[:, 1]), d[:, 2]))
    np.testing.assert_allclose(ds.swing_angle_deg.values, angle, atol=1e-9)


def test_netcdf_round_trip(ds: xr.Dataset, tmp_path) -> None:  # type: ignore[no-untyped-def]
    from flighttrain.results.io import write_netcdf

    back = xr.load_dataset(write_netcdf(ds, tmp_path / "r.nc"))
    np.testing.assert_array_equal(back.node_position.values, ds.node_position.values)
    assert back.attrs["status"] == "complete"
