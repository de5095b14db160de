"""The attitude estimator of the discrete controller (`control.estimator` of a scenario).

At every controller tick the driver hands the true state y to `Estimator.update`, which
returns y_est: y with the gondola quaternion and angular velocity replaced by their
estimates. Gimbal angles and rates, positions, velocities and wheel rates stay exact
(encoders, GNSS).

- kind "ideal": y_est = y.
- kind "noisy": six standard normals per tick from a numpy Generator seeded with `seed`,
  in this order (so a run is reproducible): n_g (3) for the gyro, d (3) for the star
  tracker.
  - Gyro (a strapdown rate-integrating gyro, which gives both outputs): the rate
    omega_m = omega(t_k) + b + sigma_g n_g [rad/s] and the angle increment over the tick
    dtheta_m = dtheta + (b + sigma_g n_g) dt, where dtheta is the true body-axis
    rotation vector of q(t_k-1)^-1 (x) q(t_k), i.e. dtheta_m / dt is the tick's mean rate
    with the same bias and noise.
  - Star tracker: q_m = q (x) exp(sigma_st d), per-axis sigma_st in G axes [rad].
  - Complementary filter: q_pred = q_est (x) exp(dtheta_m) (exact exponential), then
    q_est = normalised((1 - k) q_pred + k q_m) (normalised linear interpolation, gain
    k = filter_gain); omega_est = omega_m. At the first tick q_est = q (that tick's
    star-tracker draw is made and discarded, to keep the draw order fixed).

Why the increment and not exp(omega_m dt): propagating with one rate sample per tick is
wrong by about alpha dt^2 / 2 per tick (alpha the angular acceleration), and the filter
accumulates it to (1 - k) / k times that. In `pointing-gust` at 100 Hz (the wheels
saturate and the gondola swings at up to 1 rad/s) that was 236 arcsec of pointing
error with zero sensor noise, against 0.016 arcsec ideal; the trapezoidal mean of two
rate samples still left 1.4 arcsec. With the increment a noise-free gyro is exact.

For small errors e (the rotation vector of q^-1 (x) q_est, G axes) the filter is the
first-order recursion e_k = (1 - k)(e_k-1 + dt sigma_g n_g,k) + k sigma_st d_k, whose
steady standard deviation per axis is
sqrt((k^2 sigma_st^2 + (1 - k)^2 dt^2 sigma_g^2) / (k (2 - k))), i.e.
sigma_st sqrt(k / (2 - k)) when the gyro noise is negligible (`steady_error_std`); a
constant gyro bias b adds the steady offset (1 - k) b dt / k (the filter does not
estimate the bias).

Quaternion conventions are those of `physics.quaternion` (scalar first, G -> N,
body-axis rates); the only local helper is `_exp_body`.
"""

import math

import numpy as np
from numpy.typing import NDArray

from flighttrain.model import layout as lay
from flighttrain.physics import quaternion as quat
from flighttrain.scenario.schema import Estimator as EstimatorSpec

ARCSEC = math.pi / (180.0 * 3600.0)  #: one arcsecond [rad]


def _exp_body(v: NDArray[np.float64]) -> NDArray[np.float64]:
    """exp of the rotation vector v [rad] in body (G) axes as a scalar-first unit
    quaternion: q (x) _exp_body(v) is q followed by the rotation v about G axes (for a
    constant rate omega, q(t + dt) = q(t) (x) _exp_body(omega dt) exactly)."""
    angle = float(np.linalg.norm(v))
    if angle == 0.0:
        return np.array([1.0, 0.0, 0.0, 0.0])
    return quat.from_axis_angle(v, angle)


def _times(a: NDArray[np.float64], b: NDArray[np.float64]) -> NDArray[np.float64]:
    return np.array(quat.multiply(tuple(a), tuple(b)))


def error_vector(q_true: NDArray[np.float64], q_est: NDArray[np.float64]) -> NDArray[np.float64]:
    """Estimation error [rad]: the rotation vector of q_true^-1 (x) q_est (G axes)."""
    d = quat.multiply(quat.conjugate(tuple(q_true)), tuple(q_est))
    return np.array(quat.rotation_vector(d))


def steady_error_std(spec: EstimatorSpec, interval: float) -> float:
    """Predicted steady per-axis std [rad] of the noisy filter's attitude error for a
    still gondola (see the module docstring)."""
    k = spec.filter_gain
    s_st = spec.star_tracker_noise_arcsec * ARCSEC
    s_g = spec.gyro_noise * interval
    return math.sqrt((k * k * s_st * s_st + (1.0 - k) ** 2 * s_g * s_g) / (k * (2.0 - k)))


class Estimator:
    """Estimated state at the controller ticks; `offset` is the gondola's node offset."""

    def __init__(self, spec: EstimatorSpec | None, offset: int) -> None:
        self.spec = spec if spec is not None else EstimatorSpec()
        self.noisy = self.spec.kind == "noisy"
        self._oq = offset + lay.RS_QUAT
        self._ow = offset + lay.RS_OMEGA
        self._rng = np.random.default_rng(self.spec.seed)
        self._bias = np.asarray(self.spec.gyro_bias, dtype=float)
        self._st = self.spec.star_tracker_noise_arcsec * ARCSEC
        self._q = np.zeros(4)  #: the estimate
        self._q_true = np.zeros(4)  #: the true attitude at the last tick (gyro increment)
        self._t: float | None = None

    def update(self, t: float, y: NDArray[np.float64]) -> NDArray[np.float64]:
        """Take the measurements at tick time t [s] of the true state y; return y_est."""
        y_est = y.copy()
        if not self.noisy:
            return y_est
        q = y[self._oq : self._oq + 4] / np.linalg.norm(y[self._oq : self._oq + 4])
        n = self._rng.standard_normal(6)
        gyro_error = self._bias + self.spec.gyro_noise * n[:3]  # [rad/s]
        if self._t is None:
            self._q = q.copy()
        else:
            dtheta = error_vector(self._q_true, q) + gyro_error * (t - self._t)
            q_pred = _times(self._q, _exp_body(dtheta))
            q_m = _times(q, _exp_body(self._st * n[3:]))
            if q_m @ q_pred < 0.0:
                q_m = -q_m  # the same rotation on q_pred's hemisphere
            k = self.spec.filter_gain
            self._q = np.array(quat.normalized(tuple((1.0 - k) * q_pred + k * q_m)))
        self._q_true = q
        self._t = t
        y_est[self._oq : self._oq + 4] = self._q
        y_est[self._ow : self._ow + 3] += gyro_error
        return y_est

    @property
    def quaternion(self) -> NDArray[np.float64]:
        """The current attitude estimate (scalar first, G -> N)."""
        return self._q.copy()
