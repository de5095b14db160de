"""The band LU of sim/band_lu.py against NumPy's dense solve (LAPACK's gesv), on random
band matrices, real and complex, that need pivoting, and on a singular one."""

import numpy as np
import pytest

from flighttrain.sim import band_lu


def _band(dense: np.ndarray, ml: int, mu: int) -> np.ndarray:
    """The storage of band_lu (entry (i, j) at [j, ml + mu + i - j]) of a dense matrix."""
    n = dense.shape[0]
    smu = ml + mu
    a = np.zeros((n, 2 * ml + mu + 1), dtype=dense.dtype)
    for j in range(n):
        for i in range(max(0, j - mu), min(n, j + ml + 1)):
            a[j, smu + i - j] = dense[i, j]
    return a


def _random_band(rng: np.random.Generator, n: int, ml: int, mu: int, dtype: type) -> np.ndarray:
    m = rng.standard_normal((n, n))
    if dtype is complex:
        m = m + 1j * rng.standard_normal((n, n))
    i, j = np.indices((n, n))
    return np.where((i - j <= ml) & (j - i <= mu), m, 0.0)  # no diagonal dominance: pivots


@pytest.mark.parametrize("dtype", [float, complex])
@pytest.mark.parametrize(
    ("n", "ml", "mu"), [(1, 0, 0), (3, 2, 2), (12, 3, 1), (40, 12, 8), (9, 0, 4)]
)
def test_band_solve_matches_the_dense_solve(n: int, ml: int, mu: int, dtype: type) -> None:
    rng = np.random.default_rng(n * 100 + ml * 10 + mu)
    dense = _random_band(rng, n, ml, mu, dtype)
    b = rng.standard_normal(n) + (1j * rng.standard_normal(n) if dtype is complex else 0.0)
    a = _band(dense, ml, mu)
    piv = np.zeros(n, dtype=np.int64)
    assert band_lu.factor(a, ml, ml + mu, piv) == 0
    x = b.copy()
    band_lu.solve(a, ml, ml + mu, piv, x)
    expected = np.linalg.solve(dense, b)
    cond = np.linalg.cond(dense)
    np.testing.assert_allclose(x, expected, rtol=0, atol=1e-13 * cond * np.abs(expected).max())
    np.testing.assert_allclose(dense @ x, b, rtol=0, atol=1e-12 * cond * np.abs(b).max())


def test_a_singular_band_matrix_is_reported() -> None:
    dense = np.diag([1.0, 2.0, 0.0, 4.0])
    piv = np.zeros(4, dtype=np.int64)
    assert band_lu.factor(_band(dense, 1, 1), 1, 2, piv) == 3  # the third pivot is zero


@pytest.mark.parametrize("dtype", [float, complex])
def test_a_band_declared_wider_than_filled_gives_the_same_bits(dtype: type) -> None:
    """The Radau method factors on the band its Jacobian fills, not the declared one: with
    partial pivoting, L stays within the lower band and U within ml + mu (Golub and Van
    Loan, Matrix Computations, sec. 4.3, band elimination with partial pivoting), so
    the same pivots and the same solution, bit for bit, come from either storage."""
    rng = np.random.default_rng(7)
    n, ml, mu = 40, 3, 2
    dense = _random_band(rng, n, ml, mu, dtype)
    b = rng.standard_normal(n) + (1j * rng.standard_normal(n) if dtype is complex else 0.0)
    out = []
    for wide_l, wide_u in ((ml, mu), (ml + 4, mu + 5)):
        a, piv, x = _band(dense, wide_l, wide_u), np.zeros(n, dtype=np.int64), b.copy()
        assert band_lu.factor(a, wide_l, wide_l + wide_u, piv) == 0
        band_lu.solve(a, wide_l, wide_l + wide_u, piv, x)
        out.append((piv, x))
    assert (out[0][0] != np.arange(n)).sum() > 5  # rows were swapped
    np.testing.assert_array_equal(out[0][0], out[1][0])
    assert out[0][1].tobytes() == out[1][1].tobytes()
