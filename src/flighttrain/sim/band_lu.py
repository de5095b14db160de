"""LU factorisation with partial pivoting of a band matrix, and the solve with it, for
real and complex matrices alike (the Radau method's two Newton matrices, sim/radau.py).

Storage is LINPACK's and SUNDIALS' (model/band.py): entry (i, j) of the (n, n) matrix is
a[j, smu + i - j], with smu = ml + mu stored upper diagonals, so the factors' fill-in
has room. The algorithm is LINPACK's DGBFA / DGBSL (Dongarra, Bunch, Moler and Stewart,
LINPACK Users' Guide, SIAM 1979, ch. 2) written by column: at step k the pivot is the
largest entry of column k on or below the diagonal, rows k and p are swapped in the
columns the band reaches, and the multipliers l_ik = a_ik / a_kk are kept below the
diagonal. The tests compare it with a dense solve (tests/sim/test_band_lu.py).
"""

from typing import Any

import numpy as np
from numpy.typing import NDArray

from flighttrain.physics.jit import jit


@jit
def factor(a: NDArray[Any], ml: int, smu: int, piv: NDArray[np.int64]) -> int:
    """Factor the band matrix a (n, 2 ml + mu + 1) in place, smu = ml + mu; piv[k] is the
    row swapped with row k. Returns 0, or k + 1 if the k-th pivot is exactly zero."""
    n = a.shape[0]
    for k in range(n - 1):
        last = min(n - 1, k + ml)
        p = k
        best = abs(a[k, smu])
        for i in range(k + 1, last + 1):
            v = abs(a[k, smu + i - k])
            if v > best:
                best, p = v, i
        piv[k] = p
        if best == 0.0:
            return k + 1
        last_col = min(n - 1, k + smu)
        if p != k:
            for j in range(k, last_col + 1):
                x = a[j, smu + k - j]
                a[j, smu + k - j] = a[j, smu + p - j]
                a[j, smu + p - j] = x
        m = last - k
        inv = 1.0 / a[k, smu]
        mult = a[k, smu + 1 : smu + 1 + m]  # the multipliers l_ik, i = k + 1 ... last
        for r in range(m):
            mult[r] *= inv
        for j in range(k + 1, last_col + 1):
            base = smu + k - j  # a[j, base + r] is row k + r of column j
            akj = a[j, base]
            if akj != 0.0:
                col = a[j, base + 1 : base + 1 + m]
                for r in range(m):
                    col[r] -= mult[r] * akj
    piv[n - 1] = n - 1
    return n if a[n - 1, smu] == 0.0 else 0


@jit
def solve(a: NDArray[Any], ml: int, smu: int, piv: NDArray[np.int64], b: NDArray[Any]) -> None:
    """Solve A x = b in place (b becomes x) with the factors `factor` left in a."""
    n = a.shape[0]
    for k in range(n - 1):
        p = piv[k]
        t = b[p]
        if p != k:
            b[p] = b[k]
            b[k] = t
        m = min(n - 1, k + ml) - k
        mult, rows = a[k, smu + 1 : smu + 1 + m], b[k + 1 : k + 1 + m]
        for r in range(m):
            rows[r] -= mult[r] * t
    for k in range(n - 1, -1, -1):
        b[k] /= a[k, smu]
        t = b[k]
        lo = max(0, k - smu)
        col, rows = a[k, smu + lo - k : smu], b[lo:k]
        for r in range(k - lo):
            rows[r] -= col[r] * t
