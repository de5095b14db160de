"""The contract between the solver (sim.integrator.Solver) and the compiled callbacks of
the system it integrates, which may be any ODE dy/dt = f(t, y).

A system gives the solver three C functions (Numba cfuncs of the signatures below; the
Jacobian and root functions are optional):

    int rhs(double t, N_Vector y, N_Vector ydot, void *user)
    int jacobian(double t, N_Vector y, N_Vector fy, SUNMatrix J, void *user,
                 N_Vector tmp1, N_Vector tmp2, N_Vector tmp3)      (band J)
    int roots(double t, N_Vector y, double *g, void *user)

`user` points to the solver's header (H_* words below), which carries what the callbacks
need to read SUNDIALS' objects through the library's own accessors and, in H_DATA, the
address the caller gave for the segment (for example a record table, sim.native).
Inside a callback, `header(user)` reads it, `state(h, v)` is a vector's data as an
(n,) array, `band(h, J)` the band matrix's storage as model.band.Band, `roots_out(h, g)`
the root values as an (n_roots,) array and `data(h)` the caller's address. A callback
returns 0 for success, a positive value for a recoverable failure, a negative one to
stop.
"""

from typing import Any

import numba
import numpy as np
from numba import carray, types
from numpy.typing import NDArray

from flighttrain.model.band import Band
from flighttrain.sim import sundials as sd
from flighttrain.sim.native import call_p_p, pointer

H_N = 0  #: number of states
H_GET_DATA = 1  #: address of N_VGetArrayPointer
H_BAND_DATA = 2  #: address of SUNBandMatrix_Data
H_LDIM = 3  #: band storage: leading dimension (stored rows per column)
H_SMU = 4  #: band storage: stored upper bandwidth
H_ML = 5  #: lower bandwidth
H_MU = 6  #: upper bandwidth
H_DATA = 7  #: the caller's address for the segment
H_NROOTS = 8  #: number of root functions of the segment
H_SIZE = 9


def header_words(
    lib: sd.Library, n: int, matrix: int | None, ml: int, mu: int
) -> NDArray[np.int64]:
    """The header for a system of n states whose band matrix (SUNBandMatrix, or None
    without one) has bandwidths ml, mu; H_DATA is left 0."""
    h = np.zeros(H_SIZE, dtype=np.int64)
    h[H_N] = n
    h[H_GET_DATA] = lib.address("N_VGetArrayPointer")
    h[H_BAND_DATA] = lib.address("SUNBandMatrix_Data")
    if matrix is not None:
        h[H_LDIM] = lib.SUNBandMatrix_LDim(matrix)
        h[H_SMU] = lib.SUNBandMatrix_StoredUpperBandwidth(matrix)
    h[H_ML], h[H_MU] = ml, mu
    return h


RHS_SIGNATURE = types.int32(types.float64, types.voidptr, types.voidptr, types.voidptr)
JACOBIAN_SIGNATURE = types.int32(
    types.float64, types.voidptr, types.voidptr, types.voidptr, types.voidptr,
    types.voidptr, types.voidptr, types.voidptr,
)  # fmt: skip
ROOTS_SIGNATURE = types.int32(types.float64, types.voidptr, types.voidptr, types.voidptr)


@numba.njit(inline="always")
def header(user: Any) -> NDArray[np.int64]:
    """The solver's header words that `user` points to."""
    return carray(user, (H_SIZE,), np.int64)


@numba.njit(inline="always")
def state(h: NDArray[np.int64], v: Any) -> NDArray[np.float64]:
    """The data of the N_Vector v as an (n,) array (a view)."""
    return carray(pointer(call_p_p(h[H_GET_DATA], v)), (h[H_N],), np.float64)


@numba.njit(inline="always")
def band(h: NDArray[np.int64], jac: Any) -> Band:
    """The band SUNMatrix jac as model.band.Band (a view of its storage)."""
    cols = carray(pointer(call_p_p(h[H_BAND_DATA], jac)), (h[H_N], h[H_LDIM]), np.float64)
    return Band(cols, h[H_SMU], h[H_ML], h[H_MU])


@numba.njit(inline="always")
def roots_out(h: NDArray[np.int64], g: Any) -> NDArray[np.float64]:
    """The root function values g as an (n_roots,) array (a view)."""
    return carray(g, (h[H_NROOTS],), np.float64)


@numba.njit(inline="always")
def data(h: NDArray[np.int64]) -> int:
    """The caller's address for the segment."""
    return h[H_DATA]


@numba.njit(inline="always")
def data_array(h: NDArray[np.int64], n: int) -> NDArray[np.float64]:
    """The caller's data as n float64 values (a view), for a system whose data is a
    plain parameter array."""
    return carray(pointer(h[H_DATA]), (n,), np.float64)
