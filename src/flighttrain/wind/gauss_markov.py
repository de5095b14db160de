"""First-order Gauss-Markov (Ornstein-Uhlenbeck) wind turbulence (paper Sec. IV;
docs/wind.md).

Per axis, dv/dt = -beta v + sigma sqrt(2 beta) w(t), w white with unit intensity, so
v is stationary with standard deviation sigma [m/s] and autocorrelation
sigma^2 exp(-|tau| / T), T = 1 / beta [s] the correlation time. The series is generated
once, seeded, on a uniform grid, and looked up later by interpolation: an adaptive
integrator then sees the same wind at the same t (the paper's reason; no random
generator inside a right-hand side).

Two discretisations of step dt, both started from the stationary law W_0 ~ N(0, sigma^2):

- "exact": W_{k+1} = rho W_k + sigma sqrt(1 - rho^2) w_k, rho = exp(-beta dt): the
  process sampled at the grid points, stationary variance sigma^2 for any dt;
- "euler": W_{k+1} = W_k - beta W_k dt + sigma sqrt(2 beta dt) w_k: the paper's Eq. (4)
  as it should have been printed; its stationary variance is sigma^2 / (1 - beta dt / 2)
  (`euler_stationary_variance`), stable only for beta dt < 2.

Random numbers: one `numpy.random.default_rng(seed)` and a single draw
`standard_normal((n, n_axes))`; row 0 is W_0 / sigma, row k >= 1 is w_{k-1}, the columns
are the axes in the order x, y, z. So the same seed gives the same series, and a longer
duration (same dt, seed, sigma, T) extends a shorter one sample for sample.
"""

import math
from collections.abc import Sequence
from typing import Literal

import numpy as np
from numpy.typing import NDArray
from scipy.signal import lfilter

from flighttrain.wind.series import AXES, WindError, WindSeries

Array = NDArray[np.float64]
Method = Literal["exact", "euler"]
METHODS: tuple[Method, ...] = ("exact", "euler")
#: largest series generated (samples times axes): 1e8 doubles are 800 MB
MAX_VALUES = 100_000_000
#: relative slack when counting the grid points in `duration` (so 10 / 0.1 gives 101)
_GRID_RTOL = 1e-9


def _per_axis(value: float | Sequence[float], name: str) -> list[float]:
    try:
        values = [float(v) for v in np.atleast_1d(np.asarray(value, dtype=np.float64))]
    except (TypeError, ValueError):
        raise WindError(f"{name} = {value!r}: expected a number or a list of numbers") from None
    if not 1 <= len(values) <= len(AXES):
        raise WindError(f"{name}: {len(values)} values; give one, or one per axis (up to 3)")
    return values


def axis_parameters(
    sigma: float | Sequence[float], t_corr: float | Sequence[float]
) -> tuple[Array, Array]:
    """(sigma [m/s], T [s]) per axis: one value or one per axis (1 to 3) each, a single
    value broadcast to the other's length. Raises WindError on a negative or non-finite
    sigma, a non-positive or non-finite T, or lengths that do not match."""
    s = _per_axis(sigma, "sigma")
    tc = _per_axis(t_corr, "correlation_time")
    if len(s) != len(tc) and 1 not in (len(s), len(tc)):
        raise WindError(
            f"sigma has {len(s)} values and correlation_time {len(tc)}; give one value or "
            "one per axis for each"
        )
    n = max(len(s), len(tc))
    s, tc = s * (n // len(s)), tc * (n // len(tc))
    for j, v in enumerate(s):
        if not (math.isfinite(v) and v >= 0.0):
            raise WindError(f"sigma[{j}] = {v!r}: must be a finite standard deviation >= 0 m/s")
    for j, v in enumerate(tc):
        if not (math.isfinite(v) and v > 0.0):
            raise WindError(f"correlation_time[{j}] = {v!r}: must be a finite time > 0 s")
    return np.array(s), np.array(tc)


def _check_grid(dt: float, duration: float) -> None:
    if not (math.isfinite(dt) and dt > 0.0):
        raise WindError(f"dt = {dt!r}: must be a finite time step > 0 s")
    if not (math.isfinite(duration) and duration >= dt):
        raise WindError(f"duration = {duration!r}: must be finite and at least dt = {dt!r} s")


def grid(dt: float, duration: float) -> Array:
    """The sample times 0, dt, ..., (n - 1) dt with n - 1 = floor(duration / dt) [s]."""
    _check_grid(dt, duration)
    n = math.floor(duration / dt * (1.0 + _GRID_RTOL)) + 1
    return np.arange(n, dtype=np.float64) * dt


def ar1_coefficients(beta_dt: Array, sigma: Array, method: Method) -> tuple[Array, Array]:
    """(a, b) of W_{k+1} = a W_k + b w_k for each axis: exact a = exp(-beta dt),
    b = sigma sqrt(1 - a^2); Euler a = 1 - beta dt, b = sigma sqrt(2 beta dt)
    (docs/model.md). beta dt dimensionless, sigma [m/s], b [m/s]."""
    if method == "exact":
        a = np.exp(-beta_dt)
        return a, sigma * np.sqrt(-np.expm1(-2.0 * beta_dt))
    if method == "euler":
        return 1.0 - beta_dt, sigma * np.sqrt(2.0 * beta_dt)
    raise WindError(f"method = {method!r}: expected one of {', '.join(METHODS)}")


def euler_stationary_variance(sigma: float, beta_dt: float) -> float:
    """Stationary variance of the Euler recursion [m^2/s^2]: with a = 1 - beta dt,
    b^2 = 2 beta dt sigma^2, V = b^2 / (1 - a^2) = sigma^2 / (1 - beta dt / 2), for
    0 < beta dt < 2 (docs/wind.md derives it)."""
    if not 0.0 < beta_dt < 2.0:
        raise WindError(f"beta dt = {beta_dt!r}: the Euler recursion is stable for 0 < beta dt < 2")
    return sigma**2 / (1.0 - 0.5 * beta_dt)


def generate(
    sigma: float | Sequence[float],
    t_corr: float | Sequence[float],
    dt: float,
    duration: float,
    seed: int,
    method: Method = "exact",
) -> WindSeries:
    """A seeded Gauss-Markov wind series (paper Sec. IV; docs/model.md).

    Parameters
    ----------
    sigma : standard deviation sigma_V per axis (one value or 1 to 3). [m/s]
    t_corr : correlation time T_V = 1 / beta per axis (one value or 1 to 3). [s]
    dt : sampling step. [s]
    duration : the series spans [0, floor(duration / dt) dt]. [s]
    seed : seed of `numpy.random.default_rng` (an integer >= 0).
    method : "exact" (default) or "euler" (see the module docstring).

    Returns
    -------
    WindSeries with t (n,) [s], u (n, n_axes) [m/s] and the parameters in `metadata`.
    Raises WindError on bad parameters, an unstable Euler step (beta dt >= 2) or more
    than MAX_VALUES samples.
    """
    s, tc = axis_parameters(sigma, t_corr)
    if method not in METHODS:
        raise WindError(f"method = {method!r}: expected one of {', '.join(METHODS)}")
    if isinstance(seed, bool) or not isinstance(seed, (int, np.integer)) or seed < 0:
        raise WindError(f"seed = {seed!r}: must be an integer >= 0")
    _check_grid(dt, duration)
    if (duration / dt + 1.0) * s.size > MAX_VALUES:
        raise WindError(
            f"duration / dt = {duration / dt:.4g} steps on {s.size} axes: more than "
            f"{MAX_VALUES:.0e} values; use a longer dt or a shorter duration"
        )
    t = grid(dt, duration)
    beta_dt = dt / tc
    if method == "euler" and np.any(beta_dt >= 2.0):
        j = int(np.argmax(beta_dt >= 2.0))
        raise WindError(
            f"method 'euler': beta dt = dt / correlation_time[{j}] = {beta_dt[j]:.4g} >= 2 "
            "makes the recursion unstable; use method 'exact' or a smaller dt"
        )
    a, b = ar1_coefficients(beta_dt, s, method)
    z = np.random.default_rng(int(seed)).standard_normal((t.size, s.size))
    u = np.empty_like(z)
    for j in range(s.size):
        u[0, j] = s[j] * z[0, j]
        if t.size > 1:
            # W_k = a W_{k-1} + b w_{k-1} as a one-pole filter, W_0 as its initial state
            u[1:, j] = lfilter([b[j]], [1.0, -a[j]], z[1:, j], zi=[a[j] * u[0, j]])[0]
    return WindSeries(
        t,
        u,
        {
            "model": "gauss-markov",
            "method": method,
            "sigma_m_s": s.tolist(),
            "correlation_time_s": tc.tolist(),
            "dt_s": float(dt),
            "duration_s": float(t[-1]),
            "seed": int(seed),
            "axes": list(AXES[: s.size]),
            "reference": "first-order Gauss-Markov, paper Sec. IV / docs/model.md",
        },
    )
