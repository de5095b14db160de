"""The results dataset: the public names exist with units, and agree with the states."""

import numpy as np
import pytest
import xarray as xr

import flighttrain
from flighttrain.scenario.load import load_scenario


@pytest.fixture(scope="module")
def ds() -> xr.Dataset:
    sc = load_scenario("descent-fast-paper")
    sc = sc.model_copy(update={"solver": sc.solver.model_copy(update={"t_end": 6.0})})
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
    # radius table 0.01 -> 12 m over 5 s, linear, then held: R = min(0.01 + 11.99 t / 5, 12)
    expected = np.minimum(0.01 + 11.99 * ds.time.values / 5.0, 12.0)
    np.testing.assert_allclose(ds.balloon_radius.values, expected, rtol=1e-12)
    assert ds.time.values[-1] == 6.0


@pytest.mark.parametrize("angle_deg", [0.0, 1e-4, 10.0, 89.0, 135.0])
@pytest.mark.parametrize("azimuth_deg", [0.0, 90.0, 210.0])
def test_swing_angle_of_a_known_geometry(angle_deg: float, azimuth_deg: float) -> None:
    # balloon placed at polar angle theta, azimuth psi from the gondola: the angle from
    # the vertical is theta; in the x-z plane the gondola is displaced by -x of the line
    from flighttrain.model.build import build_model
    from flighttrain.results.diagnostics import swing_angles

    model = build_model(load_scenario("descent-fast"))
    th, ps = np.radians(angle_deg), np.radians(azimuth_deg)
    y = np.zeros((1, model.layout.size))
    top = model.layout.node_offset[model.node_index("balloon")]
    y[0, top : top + 3] = 20.0 * np.array(
        [np.sin(th) * np.cos(ps), np.sin(th) * np.sin(ps), np.cos(th)]
    )
    angle, planar = swing_angles(model, y)
    assert angle[0] == pytest.approx(angle_deg, abs=1e-12)
    dx, dz = np.sin(th) * np.cos(ps), np.cos(th)
    assert planar[0] == pytest.approx(np.degrees(np.arctan2(-dx, dz)), abs=1e-12)


def test_netcdf_round_trip(ds: xr.Dataset, tmp_path) -> None:  # type: ignore[no-untyped-def]
    from flighttrain.results.io import write_netcdf

    back = xr.load_dataset(write_netcdf(ds, tmp_path / "r.nc"))
    np.testing.assert_array_equal(back.node_position.values, ds.node_position.values)
    assert back.attrs["status"] == "complete"
