"""Analytic Jacobian against central finite differences of the right-hand side.

`jacobian.jacobian_add` claims to be exact for tether tension and for quadratic drag in
velocity, and to omit density vs altitude, the added-mass rate, tether cross-flow drag
and vortex shedding. A train with no balloon, no drag and no added mass has none of the
omitted terms: there the whole matrix must match. In the descent preset only the entries
touched by the omitted terms are left out of the comparison.
"""

import numpy as np
import pytest

from conftest import anchor, make_scenario, point_mass, tether
from flighttrain.model import layout as lay
from flighttrain.model.build import Model, build_model
from flighttrain.model.forces import rhs
from flighttrain.model.jacobian import dense_jacobian
from flighttrain.scenario.load import load_scenario
from flighttrain.sim.driver import bandwidth

H = 1e-6  # central-difference step [m] and [m/s]


def _fd_jacobian(model: Model, t: float, y: np.ndarray) -> np.ndarray:
    core = model.core()
    n = len(y)
    out = np.zeros((n, n))
    fp = np.zeros(n)
    fm = np.zeros(n)
    for k in range(n):
        yp = y.copy()
        ym = y.copy()
        yp[k] += H
        ym[k] -= H
        rhs(t, yp, fp, core)
        rhs(t, ym, fm, core)
        out[:, k] = (fp - fm) / (2 * H)
    return out


def _analytic(model: Model, t: float, y: np.ndarray) -> np.ndarray:
    # in the band the solver uses: an entry it would drop fails the comparison
    return dense_jacobian(t, y, model.core(), bandwidth(model))


def _raw_tensions(model: Model, y: np.ndarray) -> np.ndarray:
    """K eps + C eps_dot of every link, from node states (computed here, not by the model)."""
    pos = model.layout.positions(y)
    vel = model.layout.velocities(y)
    out = []
    for (lo, hi), f in zip(model.link_i, model.link_f, strict=True):
        d = pos[hi] - pos[lo]
        length = np.linalg.norm(d)
        rate = d @ (vel[hi] - vel[lo]) / length
        l0 = f[lay.L_L0]
        out.append(f[lay.L_EA] * (length - l0) / l0 + f[lay.L_DAMP] * rate / l0)
    return np.array(out)


def _random_taut_state(model: Model, rng: np.random.Generator, v_mean: np.ndarray) -> np.ndarray:
    """Chain from the bottom body up, each segment stretched 1e-4..1e-3, tilted <~ 0.2 rad."""
    off = model.layout.node_offset
    y = np.zeros(model.layout.size)
    y[off[0] + 2] = model.scenario.initial.altitude
    pos = y[off[0] : off[0] + 3].copy()
    for j, (_, hi) in enumerate(model.link_i):
        d = np.array([0.0, 0.0, 1.0]) + 0.2 * rng.standard_normal(3)
        d /= np.linalg.norm(d)
        pos = pos + model.link_f[j, lay.L_L0] * (1.0 + rng.uniform(1e-4, 1e-3)) * d
        y[off[hi] : off[hi] + 3] = pos
    for i, o in enumerate(off):
        if model.node_f[i, lay.N_FIXED] == 0.0:  # anchors stay at rest
            y[o + 3 : o + 6] = v_mean + rng.normal(0.0, 1e-3, 3)
    y[model.layout.phase_index] = rng.uniform(0.0, 2 * np.pi, len(model.layout.phase_index))
    return y


def _assert_rows_match(jac: np.ndarray, fd: np.ndarray, mask: np.ndarray, model: Model) -> None:
    """Per node's block of rows: |J - J_fd| <= 1e-5 max|J_fd| over the compared entries."""
    for i, o in enumerate(model.layout.node_offset):
        for rows, what in ((slice(o, o + 3), "position"), (slice(o + 3, o + 6), "velocity")):
            m = mask[rows]
            ref = np.abs(fd[rows][m]).max(initial=0.0)
            err = np.abs(jac[rows][m] - fd[rows][m]).max(initial=0.0)
            # central differences with h = 1e-6: truncation ~ h^2 T'''/T' and round-off
            # ~ 1e-16 |f| / h ~ 1e-8 relative to entries ~ EA/(l0 m); 1e-5 is the bound
            assert err <= 1e-5 * ref + 1e-9, (
                f"{model.node_names[i]} {what} rows: max |J - J_fd| = {err:.3g}, scale {ref:.3g}"
            )


CHAIN_CASES = {
    # segments, damping ratio, end-mass drag area [m^2]
    "1seg-undamped": (1, 0.0, 0.0),
    "5seg-damped": (5, 0.05, 0.0),
    "8seg-damped-bob-drag": (8, 0.2, 0.5),
}


@pytest.mark.parametrize("seed", [0, 1, 2])
@pytest.mark.parametrize("case", sorted(CHAIN_CASES))
def test_anchor_tether_mass_full_matrix(case: str, seed: int) -> None:
    segments, zeta, cds = CHAIN_CASES[case]
    train = [
        point_mass("bob", 2.0, drag_area=cds),
        tether("tether", 5.0, segments, 0.01, 5e4, damping_ratio=zeta),
        anchor("top"),
    ]
    model = build_model(make_scenario(train, altitude=1000.0, t_end=1.0))
    rng = np.random.default_rng(seed)
    y = _random_taut_state(model, rng, v_mean=np.array([0.5, -0.2, -3.0]))
    # every link taut by far more than one FD step changes it (EA/l0 * H ~ 0.05 N)
    assert _raw_tensions(model, y).min() > 1.0
    jac = _analytic(model, 0.0, y)
    fd = _fd_jacobian(model, 0.0, y)
    mask = np.ones_like(jac, dtype=bool)
    if cds > 0.0:
        # drag depends on altitude through density, which the Jacobian omits (docstring)
        o = model.layout.node_offset[0]
        mask[o + 3 : o + 6, o + 2] = False
    _assert_rows_match(jac, fd, mask, model)


def _preset_mask(model: Model) -> np.ndarray:
    """Entries of the descent preset the docstring claims exact."""
    n = model.layout.size
    mask = np.ones((n, n), dtype=bool)
    off = model.layout.node_offset
    for b in range(len(model.bal_i)):
        o = off[model.bal_i[b, lay.BI_NODE]]
        # balloon: buoyancy, gas and added mass vs altitude; shedding and the added-mass
        # rate vs its own velocity and its shedding phase
        mask[o + 3 : o + 6, o + 2 : o + 6] = False
        mask[o + 3 : o + 6, model.layout.phase_index[b]] = False
        mask[model.layout.phase_index[b], :] = False  # phase rate vs speed
    for i, o in enumerate(off):
        if model.node_f[i, lay.N_CDS] > 0.0 or model.node_f[i, lay.N_ADDVOL] > 0.0:
            mask[o + 3 : o + 6, o + 2] = False  # drag vs density vs altitude
    return mask


@pytest.mark.parametrize("t", [2.0, 7.0], ids=["inflating-t2s", "inflated-t7s"])
@pytest.mark.parametrize("seed", [0, 1])
def test_descent_preset_stiff_blocks(t: float, seed: int) -> None:
    model = build_model(load_scenario("descent-fast-paper"))
    rng = np.random.default_rng(100 + seed)
    y = _random_taut_state(model, rng, v_mean=np.array([0.0, 0.0, -4.0]))
    assert _raw_tensions(model, y).min() > 1.0  # taut by far more than an FD step
    jac = _analytic(model, t, y)
    fd = _fd_jacobian(model, t, y)
    mask = _preset_mask(model)
    _assert_rows_match(jac, fd, mask, model)
    # the stiff tether blocks are really in the comparison: d(a_i)/d(x_j) ~ EA/(l0 m) ~ 4e7
    assert np.abs(fd[mask]).max() > 1e7


@pytest.mark.parametrize("law", ["zigzag", "stateful"])
@pytest.mark.parametrize("dx", [0.01, 0.062, 0.31, 1.9])  # elastic, falling, rising, strap
def test_ripstitch_link_jacobian_matches_finite_differences(law: str, dx: float) -> None:
    rs = {
        "type": "ripstitch",
        "name": "rs",
        "length": 0.5,
        "law": law,
        "f_min": 3000.0,
        "f_max": 5000.0,
        "dx_stitch": 0.1,
        "dx_max": 1.75,
        "elastic_stiffness": 2e5,
        "damping": 100.0,
    }
    model = build_model(make_scenario([point_mass("bob", 100.0), rs, anchor()]))
    y = np.zeros(model.layout.size)
    o = model.layout.node_offset
    y[o[1] + 2] = 10.0
    y[o[0] : o[0] + 3] = [0.01, -0.02, 10.0 - 0.5 - dx]  # slightly off the vertical
    y[o[0] + 3 : o[0] + 6] = [0.1, 0.05, -2.0]  # stretching at about 2 m/s
    fd = _fd_jacobian(model, 0.0, y)
    an = _analytic(model, 0.0, y)
    # central differences of piecewise-linear laws: exact away from kinks (none within H)
    np.testing.assert_allclose(an, fd, rtol=1e-6, atol=1e-6 * np.abs(fd).max())
