"""Each summary metric against a case worked out by hand (results/swing.py,
results/summary.py, results/resolution.py): the geometry is set, not simulated."""

import numpy as np
import pytest

from flighttrain.results.resolution import held_tolerances, pointing_floor_arcsec
from flighttrain.results.summary import format_summary, summarize
from flighttrain.results.swing import suspensions
from synthetic_results import dataset, with_pointing


def test_residual_is_the_largest_swing_of_the_last_quarter() -> None:
    # attached over t = 0..4 s: the last quarter is t >= 3 s, samples 5 and 8 deg
    s = summarize(dataset([10.0, 40.0, 20.0, 5.0, 8.0]))
    assert s.headline_body == "gondola"
    assert s.max_swing_deg == pytest.approx(40.0, abs=1e-9)
    assert s.residual_swing_deg == pytest.approx(8.0, abs=1e-9)
    assert s.residual_window == (3.0, 4.0)
    assert s.past_horizontal == []


def test_a_released_body_has_no_swing_after_its_release() -> None:
    # tether[0] cut from t = 2 s; afterwards the gondola falls away at 80 deg, which
    # must not count: max 30 deg (t = 1 s), residual over the last quarter of 0..1 s
    angles = [20.0, 30.0, 80.0, 80.0, 80.0]
    active = np.ones((5, 4), bool)
    active[2:, 0] = False
    ds = dataset(angles, active=active)
    assert np.isnan(ds.swing_deg.sel(body="gondola").values[2:]).all()
    s = summarize(ds)
    g = next(r for r in s.swing if r.body == "gondola")
    assert g.max_deg == pytest.approx(30.0, abs=1e-9)
    assert g.attached_until_s == 1.0
    assert g.residual_deg == pytest.approx(30.0, abs=1e-9)  # window [0.75, 1]: t = 1 s
    assert g.residual_deg <= g.max_deg
    # released before the end: the headline is the lowest body attached at the end
    assert s.headline_body == "balloon"


def test_a_landed_body_has_no_swing_once_on_the_ground() -> None:
    # on the ground at rest from t = 3 s (links still connected): its 85 deg there is
    # not a swing
    ds = dataset([5.0, 15.0, 10.0, 85.0, 85.0], landed_from=3)
    g = next(r for r in summarize(ds).swing if r.body == "gondola")
    assert g.max_deg == pytest.approx(15.0, abs=1e-9)
    assert g.attached_until_s == 2.0
    assert g.residual_deg == pytest.approx(10.0, abs=1e-9)  # t >= 1.5 s: sample at 2 s


def test_a_body_past_horizontal_is_flagged() -> None:
    # the gondola goes over the top of its balloon: 120 deg from the upward vertical
    s = summarize(dataset([30.0, 120.0, 60.0, 10.0]))
    assert s.max_swing_deg == pytest.approx(120.0, abs=1e-9)
    assert s.past_horizontal == ["gondola"]
    assert "gondola went past horizontal" in format_summary(s)


def test_swing_in_the_x_z_plane_is_signed() -> None:
    # the balloon toward +x of the gondola: the gondola is displaced toward -x
    ds = dataset([25.0, -25.0])
    assert ds.swing_angle_xz_deg.values == pytest.approx([-25.0, 25.0], abs=1e-9)
    assert ds.swing_angle_deg.values == pytest.approx([25.0, 25.0], abs=1e-9)


@pytest.mark.parametrize(
    ("kinds", "expected"),
    [
        # the Mars deployment train: everything below the balloon hangs from it
        (
            [
                "point_mass",
                "tether",
                "point_mass",
                "point_mass",
                "tether",
                "balloon",
                "tether",
                "parachute",
            ],
            {0: 5, 2: 5, 3: 5, 5: 7},
        ),
        # the ripstitch drop: payload and ring hang from the anchor
        (["point_mass", "point_mass", "tether", "anchor"], {0: 3, 1: 3}),
        # a tensile test between two anchors: nothing swings
        (["anchor", "anchor"], {}),
        # no lifting body: the top body holds the chain
        (["point_mass", "tether", "point_mass"], {0: 2}),
    ],
    ids=["deployment", "ripstitch-drop", "tensile-test", "plain-chain"],
)
def test_each_body_hangs_from_the_nearest_support_above(
    kinds: list[str], expected: dict[int, int]
) -> None:
    n = len(kinds)
    lower, upper = np.arange(n - 1), np.arange(1, n)
    got = suspensions([f"n{i}" for i in range(n)], kinds, lower, upper)
    assert {s.node: s.support_node for s in got} == expected
    for s in got:  # the links between a body and its support, in order
        assert s.links == list(range(s.node, s.support_node))


def test_resolution_floor_by_hand() -> None:
    # rtol 1e-8, atol 1e-9 rad, gimbal excursions summing to 0.1745 rad (10 deg):
    # ((2 + 0.1745) 1e-8 + 3e-9) rad = 2.4745e-8 rad = 5.1040e-3 arcsec
    # (206264.80625 arcsec per rad)
    assert pointing_floor_arcsec(1e-8, 1e-9, 0.1745) == pytest.approx(
        2.4745e-8 * 206264.80625, rel=1e-9
    )


def test_the_radau_method_holds_radau5s_transformed_tolerances() -> None:
    # RADAU5 (Hairer and Wanner): rtol' = 0.1 rtol^(2/3), atol' = atol rtol' / rtol; by
    # hand at rtol 1e-8: (1e-8)^(2/3) = 10^(-16/3) = 4.6416e-6, so rtol' = 4.6416e-7 and
    # atol' = 1e-9 x 46.416 = 4.6416e-8
    assert held_tolerances("bdf", 1e-8, 1e-9) == (1e-8, 1e-9)
    rtol, atol = held_tolerances("radau5", 1e-8, 1e-9)
    assert rtol == pytest.approx(4.6416e-7, rel=1e-4)
    assert atol == pytest.approx(4.6416e-8, rel=1e-4)


def test_a_pointing_error_below_the_floor_is_not_compared_with_the_paper() -> None:
    ds = with_pointing(dataset([0.0, 0.0, 0.0]), error_arcsec=5e-6, floor=7e-3, estimator="ideal")
    text = format_summary(summarize(ds))
    assert "below the solver's resolution floor: not resolved" in text
    assert "within the paper" not in text


def test_a_pointing_error_above_the_floor_is_compared_with_the_paper() -> None:
    ds = with_pointing(dataset([0.0, 0.0, 0.0]), error_arcsec=0.3, floor=7e-3, estimator="noisy")
    s = summarize(ds)
    assert s.pointing is not None and s.pointing["post_gust_error_arcsec"] == 0.3
    assert "within the paper's bound of 0.5 arcsec" in format_summary(s)
    ds = with_pointing(dataset([0.0, 0.0, 0.0]), error_arcsec=0.7, floor=7e-3, estimator="noisy")
    assert "above the paper's bound" in format_summary(summarize(ds))
