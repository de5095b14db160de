"""The one quaternion convention of flighttrain (docs/model.md).

A gondola attitude is a unit quaternion q = (q0, q1, q2, q3), **scalar first**, that
rotates body (G) components into inertial (N) components: v_N = R(q) v_G. Products are
Hamilton's; the kinematics are dq/dt = 0.5 q (x) (0, omega) with omega in G components
(Markley and Crassidis, Fundamentals of Spacecraft Attitude Determination and Control,
2014, Eq. 3.20 with the scalar moved first). No other module converts attitudes.
"""

import math

import numpy as np
from numpy.typing import NDArray

from flighttrain.physics.jit import jit

Quat = tuple[float, float, float, float]


@jit
def multiply(a: Quat, b: Quat) -> Quat:
    """Hamilton product a (x) b of scalar-first quaternions."""
    a0, a1, a2, a3 = a
    b0, b1, b2, b3 = b
    return (
        a0 * b0 - a1 * b1 - a2 * b2 - a3 * b3,
        a0 * b1 + a1 * b0 + a2 * b3 - a3 * b2,
        a0 * b2 - a1 * b3 + a2 * b0 + a3 * b1,
        a0 * b3 + a1 * b2 - a2 * b1 + a3 * b0,
    )


@jit
def conjugate(q: Quat) -> Quat:
    """Inverse rotation of a unit quaternion."""
    return (q[0], -q[1], -q[2], -q[3])


@jit
def normalized(q: Quat) -> Quat:
    """q / |q|."""
    n = math.sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3])
    return (q[0] / n, q[1] / n, q[2] / n, q[3] / n)


@jit
def rotate(q: Quat, v: tuple[float, float, float]) -> tuple[float, float, float]:
    """R(q) v: body components to N, v_N = q (x) (0, v) (x) q* (unit q)."""
    r = multiply(multiply(q, (0.0, v[0], v[1], v[2])), conjugate(q))
    return r[1], r[2], r[3]


@jit
def rotate_back(q: Quat, v: tuple[float, float, float]) -> tuple[float, float, float]:
    """R(q)^T v: N components to body axes (unit q)."""
    return rotate(conjugate(q), v)


@jit
def to_dcm(q: Quat, out: NDArray[np.float64]) -> None:
    """Fill out (3, 3) with R(q), G -> N components, for a unit q."""
    q0, q1, q2, q3 = q
    out[0, 0] = 1.0 - 2.0 * (q2 * q2 + q3 * q3)
    out[0, 1] = 2.0 * (q1 * q2 - q0 * q3)
    out[0, 2] = 2.0 * (q1 * q3 + q0 * q2)
    out[1, 0] = 2.0 * (q1 * q2 + q0 * q3)
    out[1, 1] = 1.0 - 2.0 * (q1 * q1 + q3 * q3)
    out[1, 2] = 2.0 * (q2 * q3 - q0 * q1)
    out[2, 0] = 2.0 * (q1 * q3 - q0 * q2)
    out[2, 1] = 2.0 * (q2 * q3 + q0 * q1)
    out[2, 2] = 1.0 - 2.0 * (q1 * q1 + q2 * q2)


@jit
def rate(q: Quat, wx: float, wy: float, wz: float) -> Quat:
    """dq/dt = 0.5 q (x) (0, omega), omega in body components [rad/s]."""
    d = multiply(q, (0.0, wx, wy, wz))
    return (0.5 * d[0], 0.5 * d[1], 0.5 * d[2], 0.5 * d[3])


@jit
def rotation_vector(q: Quat) -> tuple[float, float, float]:
    """Eigenaxis times angle [rad] of q, the angle in [0, pi] (shorter way round)."""
    s = math.sqrt(q[1] * q[1] + q[2] * q[2] + q[3] * q[3])
    if s < 1e-300:
        return 0.0, 0.0, 0.0
    sign = 1.0 if q[0] >= 0.0 else -1.0
    angle = 2.0 * math.atan2(s, abs(q[0]))
    k = sign * angle / s
    return k * q[1], k * q[2], k * q[3]


def from_axis_angle(axis: NDArray[np.float64], angle: float) -> NDArray[np.float64]:
    """Unit quaternion of a rotation by `angle` [rad] about `axis` (any non-zero length)."""
    a = np.asarray(axis, dtype=float)
    a = a / np.linalg.norm(a)
    return np.array([math.cos(angle / 2.0), *(math.sin(angle / 2.0) * a)])


def dcm(q: NDArray[np.float64]) -> NDArray[np.float64]:
    """R(q) for one quaternion (4,) or a stack (..., 4) -> (..., 3, 3), normalising q."""
    q = np.asarray(q, dtype=float)
    q = q / np.linalg.norm(q, axis=-1, keepdims=True)
    q0, q1, q2, q3 = np.moveaxis(q, -1, 0)
    r = np.empty((*q.shape[:-1], 3, 3))
    r[..., 0, 0] = 1.0 - 2.0 * (q2 * q2 + q3 * q3)
    r[..., 0, 1] = 2.0 * (q1 * q2 - q0 * q3)
    r[..., 0, 2] = 2.0 * (q1 * q3 + q0 * q2)
    r[..., 1, 0] = 2.0 * (q1 * q2 + q0 * q3)
    r[..., 1, 1] = 1.0 - 2.0 * (q1 * q1 + q3 * q3)
    r[..., 1, 2] = 2.0 * (q2 * q3 - q0 * q1)
    r[..., 2, 0] = 2.0 * (q1 * q3 - q0 * q2)
    r[..., 2, 1] = 2.0 * (q2 * q3 + q0 * q1)
    r[..., 2, 2] = 1.0 - 2.0 * (q1 * q1 + q2 * q2)
    return r


def from_dcm(r: NDArray[np.float64]) -> NDArray[np.float64]:
    """Unit quaternion (scalar first, q0 >= 0) of a rotation matrix (Shepperd's method)."""
    tr = np.trace(r)
    cands = np.array([tr, r[0, 0], r[1, 1], r[2, 2]])
    k = int(np.argmax(cands))
    if k == 0:
        q = np.array([1.0 + tr, r[2, 1] - r[1, 2], r[0, 2] - r[2, 0], r[1, 0] - r[0, 1]])
    elif k == 1:
        q = np.array(
            [r[2, 1] - r[1, 2], 1 + 2 * r[0, 0] - tr, r[0, 1] + r[1, 0], r[0, 2] + r[2, 0]]
        )
    elif k == 2:
        q = np.array(
            [r[0, 2] - r[2, 0], r[0, 1] + r[1, 0], 1 + 2 * r[1, 1] - tr, r[1, 2] + r[2, 1]]
        )
    else:
        q = np.array(
            [r[1, 0] - r[0, 1], r[0, 2] + r[2, 0], r[1, 2] + r[2, 1], 1 + 2 * r[2, 2] - tr]
        )
    q = q / np.linalg.norm(q)
    return q if q[0] >= 0.0 else -q
