"""Band storage (model/band.py) against a dense matrix: the layout SUNDIALS' band matrix
uses, entry (i, j) at cols[j, smu + i - j] (SUNMatrix_Band, SM_ELEMENT_B)."""

import numpy as np
import pytest

from flighttrain.model import band as bd


@pytest.mark.parametrize(("n", "ml", "mu"), [(7, 2, 3), (5, 0, 0), (4, 3, 3), (9, 1, 4)])
def test_band_round_trips_a_dense_band_matrix(n: int, ml: int, mu: int) -> None:
    rng = np.random.default_rng(n + 10 * ml + 100 * mu)
    dense = rng.standard_normal((n, n))
    i, j = np.indices((n, n))
    dense[(i - j > ml) | (j - i > mu)] = 0.0  # a band matrix
    a = bd.empty(n, ml, mu)
    for col in range(n):
        lo, hi = bd.rows(a, col)
        assert (lo, hi) == (max(0, col - mu), min(n, col + ml + 1))
        for row in range(lo, hi):
            bd.put(a, row, col, 0.5 * dense[row, col])
            bd.add(a, row, col, 0.5 * dense[row, col])  # put, then add: the sum
    np.testing.assert_array_equal(bd.to_dense(a), dense)


def test_a_band_with_room_for_fill_in_stores_at_its_stored_upper_bandwidth() -> None:
    """CVODE's matrix keeps smu = ml + mu rows above the diagonal for the LU factors:
    (i, j) then sits smu - mu rows further down its column."""
    n, ml, mu = 6, 2, 1
    smu = ml + mu
    a = bd.Band(np.zeros((n, smu + ml + 1)), smu, ml, mu)
    bd.put(a, 3, 2, 7.0)  # one below the diagonal
    assert a.cols[2, smu + 1] == 7.0 and np.count_nonzero(a.cols) == 1
    assert bd.to_dense(a)[3, 2] == 7.0
