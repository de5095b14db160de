"""Every preset's result.nc follows the CF conventions: the IOOS compliance checker
(cf:1.8) reports no error, offline, and the dataset says which integrator settings the
run used; nodes and links are selected by name."""

import json
from pathlib import Path

import numpy as np
import pytest
import xarray as xr

import flighttrain
from flighttrain.results.dataset import load_result
from flighttrain.results.io import write_netcdf
from flighttrain.scenario.load import list_presets, load_scenario

#: simulated time of each preset's check run [s]: the variables, attributes and
#: coordinates a file carries do not depend on how long the run is
T_CHECK = 0.1


def _short(name: str) -> xr.Dataset:
    sc = load_scenario(name)
    sc = sc.model_copy(update={"solver": sc.solver.model_copy(update={"t_end": T_CHECK})})
    return flighttrain.simulate(sc)


@pytest.fixture(scope="module")
def offline(monkeypatch_module: pytest.MonkeyPatch) -> None:
    """The checker must not reach the network (its standard-name table is packaged)."""
    import requests

    def refuse(*args: object, **kwargs: object) -> None:
        raise AssertionError(f"network access attempted: {args}")

    monkeypatch_module.setattr(requests.Session, "request", refuse)


@pytest.fixture(scope="module")
def monkeypatch_module() -> pytest.MonkeyPatch:
    mp = pytest.MonkeyPatch()
    yield mp  # type: ignore[misc]
    mp.undo()


@pytest.mark.parametrize("preset", list_presets())
def test_cf_checker_finds_no_error(preset: str, tmp_path: Path, offline: None) -> None:
    from compliance_checker.runner import CheckSuite, ComplianceChecker

    path = write_netcdf(_short(preset), tmp_path / "result.nc")
    CheckSuite.load_all_available_checkers()
    report = tmp_path / "cf.json"
    ComplianceChecker.run_checker(
        str(path), ["cf:1.8"], 0, "normal", output_filename=str(report), output_format="json"
    )
    checks = json.loads(report.read_text())["cf:1.8"]["high_priorities"]
    errors = [(c["name"], c["msgs"]) for c in checks if c["value"][0] < c["value"][1]]
    assert errors == []


def test_names_select_links_and_nodes_and_time_reads_back_in_seconds(tmp_path: Path) -> None:
    ds = _short("descent-fast")
    np.testing.assert_array_equal(
        ds.link_tension.sel(link="tether[0]").values, ds.link_tension.isel(link=0).values
    )
    k = [str(n) for n in ds.node_name.values].index("balloon")
    np.testing.assert_array_equal(
        ds.node_position.sel(node="balloon", axis="z").values, ds.node_position.values[:, k, 2]
    )
    back = load_result(write_netcdf(ds, tmp_path / "r.nc"))
    np.testing.assert_array_equal(back.time.values, ds.time.values)
    assert back.time.attrs["units"].startswith("seconds since")


def test_integrator_attribute_names_the_settings_used() -> None:
    ds = _short("pointing-gust")  # max_order 5, rtol 1e-8 in the preset
    text = ds.attrs["integrator"]
    assert "max order 5" in text and "rtol 1e-08" in text and "1e-09 rad" in text
    ds = _short("descent-fast")  # the default max order 2, rtol 1e-6
    assert "max order 2" in ds.attrs["integrator"] and "rtol 1e-06" in ds.attrs["integrator"]
