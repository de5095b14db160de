"""3-vector algebra for the compiled core, on tuples of floats (no allocation).

Matrices are read from rows of a 2-d array or from 9 row-major values of a flat one,
so the rigid bodies (model.gondola, model.parachute, model.control) use one set of
helpers.
"""

import numpy as np
from numpy.typing import NDArray

from flighttrain.physics.jit import jit

Vec3 = tuple[float, float, float]


@jit
def cross(a: Vec3, b: Vec3) -> Vec3:
    """a x b."""
    return (a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0])


@jit
def dot(a: Vec3, b: Vec3) -> float:
    """a . b."""
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]


@jit
def matvec(m: NDArray[np.float64], r0: int, v: Vec3) -> Vec3:
    """m[r0:r0+3, 0:3] @ v."""
    return (
        m[r0, 0] * v[0] + m[r0, 1] * v[1] + m[r0, 2] * v[2],
        m[r0 + 1, 0] * v[0] + m[r0 + 1, 1] * v[1] + m[r0 + 1, 2] * v[2],
        m[r0 + 2, 0] * v[0] + m[r0 + 2, 1] * v[1] + m[r0 + 2, 2] * v[2],
    )


@jit
def mat_t_vec(m: NDArray[np.float64], r0: int, v: Vec3) -> Vec3:
    """m[r0:r0+3, 0:3].T @ v."""
    return (
        m[r0, 0] * v[0] + m[r0 + 1, 0] * v[1] + m[r0 + 2, 0] * v[2],
        m[r0, 1] * v[0] + m[r0 + 1, 1] * v[1] + m[r0 + 2, 1] * v[2],
        m[r0, 2] * v[0] + m[r0 + 1, 2] * v[1] + m[r0 + 2, 2] * v[2],
    )


@jit
def vec(a: NDArray[np.float64], k: int) -> Vec3:
    """(a[k], a[k + 1], a[k + 2])."""
    return a[k], a[k + 1], a[k + 2]


@jit
def inertia_times(a: NDArray[np.float64], k: int, v: Vec3) -> Vec3:
    """(3x3 row-major matrix stored at a[k:k+9]) @ v."""
    return (
        a[k] * v[0] + a[k + 1] * v[1] + a[k + 2] * v[2],
        a[k + 3] * v[0] + a[k + 4] * v[1] + a[k + 5] * v[2],
        a[k + 6] * v[0] + a[k + 7] * v[1] + a[k + 8] * v[2],
    )


@jit
def body_point(
    y: NDArray[np.float64], o: int, p: Vec3, v: Vec3
) -> tuple[float, float, float, float, float, float]:
    """Position and velocity (N) of a point fixed on a rigid body whose reference point's
    position and velocity are y[o:o+6]: p = R r is the point's offset and v = R (w x r)
    its velocity relative to the reference point, both in N [m, m/s] (rigid-body
    kinematics, e.g. Kane and Levinson, Dynamics: Theory and Applications, 1985, eq. 2.7.1)."""
    return (
        y[o] + p[0],
        y[o + 1] + p[1],
        y[o + 2] + p[2],
        y[o + 3] + v[0],
        y[o + 4] + v[1],
        y[o + 5] + v[2],
    )
