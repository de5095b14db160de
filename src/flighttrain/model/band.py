"""Band matrices in the storage SUNDIALS' band linear solver uses, so the Jacobian is
written where the solver reads it and memory is O(n (ml + mu)), never O(n^2).

Column j of an (n, n) matrix with lower and upper bandwidths ml, mu is the row
`cols[j]` of an (n, ldim) array: entry (i, j), for j - mu <= i <= j + ml, is
cols[j, smu + i - j] (SUNDIALS, SUNMatrix_Band: SM_ELEMENT_B; smu >= mu leaves room
for the LU factors' fill-in).
"""

from typing import NamedTuple

import numpy as np
from numpy.typing import NDArray

from flighttrain.model.layout import F2
from flighttrain.physics.jit import jit


class Band(NamedTuple):
    """An (n, n) band matrix: `cols` (n, ldim), stored upper bandwidth smu >= mu."""

    cols: F2
    smu: int
    ml: int
    mu: int


@jit
def add(a: Band, i: int, j: int, value: float) -> None:
    """a[i, j] += value (inside the band)."""
    a.cols[j, a.smu + i - j] += value


@jit
def put(a: Band, i: int, j: int, value: float) -> None:
    """a[i, j] = value (inside the band)."""
    a.cols[j, a.smu + i - j] = value


@jit
def rows(a: Band, j: int) -> tuple[int, int]:
    """(first, one past the last) row of column j inside the band."""
    n = a.cols.shape[0]
    return max(0, j - a.mu), min(n, j + a.ml + 1)


def empty(n: int, ml: int, mu: int) -> Band:
    """An all-zero (n, n) band matrix with bandwidths ml, mu (no fill-in room)."""
    return Band(np.zeros((n, ml + mu + 1)), mu, ml, mu)


def to_dense(a: Band) -> NDArray[np.float64]:
    """The (n, n) dense matrix."""
    n = a.cols.shape[0]
    out = np.zeros((n, n))
    for j in range(n):
        lo, hi = max(0, j - a.mu), min(n, j + a.ml + 1)
        out[lo:hi, j] = a.cols[j, a.smu + lo - j : a.smu + hi - j]
    return out
