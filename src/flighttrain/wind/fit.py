"""Fitting a Gauss-Markov model to a measured wind record (paper Sec. IV, Eqs. 5-6;
docs/model.md; docs/wind.md).

For each axis of a uniformly sampled record v_i (N samples at interval dt):

- sigma_V^2 by Eq. (5), the sample variance with the N - 1 divisor;
- the autocorrelation f(k) by Eq. (6), as printed: the lag-k sum of products of
  deviations from the mean over N - k terms divided by N - k - 1, so f(0) = sigma_V^2;
- T_V by a least-squares fit (scipy.optimize.curve_fit, unweighted, as the paper) of
  A exp(-t_k / T_V) to [t_k = k dt, f(k)] for k = 0..K, K the first lag where f falls
  below exp(-1) f(0) (FIT_THRESHOLD), and at least MIN_FIT_LAG; beta = 1 / T_V.

Intervals (CONFIDENCE, two-sided):

- sigma_V: chi-square with nu = N_eff - 1 degrees of freedom, N_eff =
  N (1 - rho^2) / (1 + rho^2), rho = exp(-dt / T_V): the sample variance of an AR(1)
  series has variance 2 sigma^4 / N_eff, that of nu + 1 independent samples; the
  interval is divided by the mean-removal factor c = E[s^2] / sigma^2
  (`mean_removal_factor`, 1 - 2 T_V / duration for long records), Eq. (5) itself is not;
- T_V (and beta): a parametric bootstrap. N_BOOT series of the same N and dt are drawn
  from the fitted model (exact recursion, seeded) and fitted the same way; the ratio
  R = T*/T_hat is treated as a pivot, giving [T_hat / R_hi, T_hat / R_lo] from the
  r-th smallest and largest R, r = (B + 1)(1 - confidence) / 2 (5 of 199 at 95 %).
  The asymptotic standard error of the AR(1) coefficient, var(rho_hat) = (1 - rho^2) / N,
  through the delta method T_V = -dt / ln(rho), is also reported (`t_corr_se_ar1`) but
  not used for the interval: the exponential fit is 1.4 to 1.6 times as spread as that
  efficient estimator (docs/wind.md gives the numbers).

A record shorter than MIN_DURATION_T correlation times or with fewer than MIN_SAMPLES
samples is refused, as is one whose correlation time is not resolved by its sampling.
"""

import math
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from numpy.typing import ArrayLike, NDArray
from scipy.optimize import curve_fit
from scipy.signal import lfilter
from scipy.stats import chi2

from flighttrain.wind.series import AXES, WindError, WindSeries, check_sampling, check_values

Array = NDArray[np.float64]

#: fewest samples accepted
MIN_SAMPLES = 100
#: shortest record accepted, in fitted correlation times ((N - 1) dt >= MIN_DURATION_T T_V)
MIN_DURATION_T = 20.0
#: below this many T_V the intervals cover less than stated (docs/wind.md): format_fit warns
SHORT_RECORD_T = 50.0
#: the fit window ends at the first lag where f(k) < FIT_THRESHOLD f(0) (exp(-1): at
#: t = T_V for the model; docs/wind.md compares exp(-1), exp(-2), exp(-3))
FIT_THRESHOLD = math.exp(-1.0)
#: the fit window spans at least lags 0..MIN_FIT_LAG
MIN_FIT_LAG = 4
#: two-sided confidence level of the reported intervals
CONFIDENCE = 0.95
#: parametric bootstrap replicates and the seed of their generator; (N_BOOT + 1) times
#: each tail probability should be an integer (`_tail_rank`)
N_BOOT = 199
BOOT_SEED = 0
#: bootstrap replicates generated at once (memory: N * _BOOT_CHUNK doubles)
_BOOT_CHUNK = 16


@dataclass(frozen=True, eq=False)
class GMFit:
    """A Gauss-Markov fit of one axis. Intervals are (low, high) at `confidence`."""

    axis: str  #: "x", "y" or "z"
    n_samples: int  #: N
    dt: float  #: sampling interval [s]
    mean: float  #: the mean removed, v-bar [m/s]
    sigma: float  #: sigma_V, Eq. (5) [m/s]
    sigma_ci: tuple[float, float]  #: chi-square interval with N_eff [m/s]
    n_eff: float  #: effective number of independent samples for the variance
    t_corr: float  #: T_V from the exponential fit [s]
    t_corr_ci: tuple[float, float]  #: parametric-bootstrap interval [s]
    t_corr_se_ar1: float  #: delta-method standard error of an AR(1) estimator [s]
    amplitude: float  #: A of the fit [m^2/s^2]
    lag_max: int  #: K: the fit used lags 0..K
    lags: Array  #: t_k = k dt for the lags computed (beyond K, for plots) [s]
    acf: Array  #: f(k) of Eq. (6) at `lags` [m^2/s^2]
    confidence: float
    n_boot: int  #: bootstrap replicates drawn
    source: str = ""

    @property
    def beta(self) -> float:
        """beta = 1 / T_V [1/s]."""
        return 1.0 / self.t_corr

    @property
    def beta_ci(self) -> tuple[float, float]:
        """Interval of beta from that of T_V [1/s]."""
        lo, hi = self.t_corr_ci
        return (1.0 / hi if hi > 0.0 else math.inf, 1.0 / lo if lo > 0.0 else math.inf)

    @property
    def duration(self) -> float:
        """Span of the record, (N - 1) dt [s]."""
        return (self.n_samples - 1) * self.dt

    def model_acf(self, lags: ArrayLike) -> Array:
        """The fitted A exp(-t / T_V) at lags t [s], [m^2/s^2]."""
        return self.amplitude * np.exp(-np.asarray(lags, dtype=np.float64) / self.t_corr)


# --- the estimator ----------------------------------------------------------------------------


def autocorrelation(v: ArrayLike, k_max: int) -> Array:
    """f(k), k = 0..k_max, of Eq. (6) for the columns of v (N,) or (N, m) [units of v^2]:
    sum_{i=1}^{N-k} (v_i - v-bar)(v_{i+k} - v-bar) / (N - k - 1), by FFT (zero-padded,
    so not circular). k_max <= N - 2."""
    x = np.asarray(v, dtype=np.float64)
    x = x - x.mean(axis=0)
    n = x.shape[0]
    if not 0 <= k_max <= n - 2:
        raise ValueError(f"k_max = {k_max} outside 0..{n - 2}")
    nfft = 1 << (2 * n - 1).bit_length()
    spec = np.fft.rfft(x, nfft, axis=0)
    r = np.fft.irfft(spec * np.conj(spec), nfft, axis=0)[: k_max + 1]
    div = (n - np.arange(k_max + 1) - 1).astype(np.float64)
    return r / (div if r.ndim == 1 else div[:, None])


def _exponential(t: Array, a: float, t_corr: float) -> Array:
    return a * np.exp(-t / t_corr)


@dataclass(frozen=True)
class _Core:
    t_corr: float
    amplitude: float
    lag_max: int  #: the end of the fit window (after MIN_FIT_LAG)
    k_below: int  #: first lag with f < FIT_THRESHOLD f(0)


class _NoDropError(Exception):
    """f(k) stays above the threshold over the lags searched."""


class _UnresolvedError(Exception):
    """f(1) is already below the threshold: T_V shorter than about dt."""


def _core(f: Array, dt: float) -> _Core:
    """The exponential fit on one autocorrelation f(0..k_search)."""
    below = np.flatnonzero(f < FIT_THRESHOLD * f[0])
    if below.size == 0:
        raise _NoDropError
    k_below = int(below[0])
    if k_below < 2:
        raise _UnresolvedError
    k = max(k_below, MIN_FIT_LAG)
    t_k = np.arange(k + 1) * dt
    t0 = k_below * dt / -math.log(FIT_THRESHOLD)
    popt, _ = curve_fit(
        _exponential,
        t_k,
        f[: k + 1],
        p0=(float(f[0]), t0),
        bounds=([0.0, 1e-6 * dt], [np.inf, np.inf]),
    )
    return _Core(float(popt[1]), float(popt[0]), k, k_below)


def _n_eff(n: int, rho: float) -> float:
    """N (1 - rho^2) / (1 + rho^2): var(s^2) of AR(1) = 2 sigma^4 / N_eff."""
    return n * (1.0 - rho * rho) / (1.0 + rho * rho)


def mean_removal_factor(n: int, rho: float) -> float:
    """E[s^2] / sigma^2 for N samples of a stationary AR(1) series (Eq. 5 subtracts the
    sample mean, whose variance is not sigma^2 / N): c = (N - g) / (N - 1), with
    g = N var(v-bar) / sigma^2 = (1 + rho) / (1 - rho) - 2 rho (1 - rho^N) / (N (1 - rho)^2)."""
    if rho == 0.0:
        return 1.0
    g = (1.0 + rho) / (1.0 - rho) - 2.0 * rho * (1.0 - rho**n) / (n * (1.0 - rho) ** 2)
    return (n - g) / (n - 1.0)


def _sigma_interval(s2: float, n: int, rho: float, confidence: float) -> tuple[float, float]:
    """nu s^2 / (c chi2_nu quantiles), nu = N_eff - 1, c = `mean_removal_factor` [m/s]."""
    nu = max(_n_eff(n, rho) - 1.0, 1.0)
    c = mean_removal_factor(n, rho)
    alpha = 1.0 - confidence
    lo = math.sqrt(nu * s2 / (c * float(chi2.ppf(1.0 - alpha / 2.0, nu))))
    hi = math.sqrt(nu * s2 / (c * float(chi2.ppf(alpha / 2.0, nu))))
    return lo, hi


def _ar1_se(t_corr: float, dt: float, n: int) -> float:
    """se(T_V) from var(rho_hat) = (1 - rho^2) / N and dT/drho = T^2 / (dt rho) [s]."""
    rho = math.exp(-dt / t_corr)
    return t_corr**2 / (dt * rho) * math.sqrt((1.0 - rho * rho) / n)


def _bootstrap_ratios(
    sigma: float, t_corr: float, dt: float, n: int, n_boot: int, seed: int
) -> Array:
    """T*/T_hat for n_boot series drawn from the fitted model and fitted like the data;
    a replicate whose f(k) never falls below the threshold counts as +inf, one that does
    not resolve T_V as 0 (the quantiles below use no interpolation)."""
    rng = np.random.default_rng(seed)
    rho = math.exp(-dt / t_corr)
    b = sigma * math.sqrt(-math.expm1(-2.0 * dt / t_corr))
    k_search = n // 2
    out = np.empty(n_boot)
    for start in range(0, n_boot, _BOOT_CHUNK):
        m = min(_BOOT_CHUNK, n_boot - start)
        z = rng.standard_normal((n, m))
        w = np.empty_like(z)
        w[0] = sigma * z[0]
        w[1:] = lfilter([b], [1.0, -rho], z[1:], axis=0, zi=(rho * w[0])[None, :])[0]
        f = autocorrelation(w, k_search)
        for j in range(m):
            try:
                out[start + j] = _core(f[:, j], dt).t_corr / t_corr
            except _NoDropError:
                out[start + j] = math.inf
            except (_UnresolvedError, RuntimeError):
                out[start + j] = 0.0
    return out


def _tail_rank(n_boot: int, confidence: float) -> int:
    """r = floor((B + 1) alpha / 2): the r-th smallest and r-th largest of B replicates
    bracket a further draw with probability 1 - 2 r / (B + 1), = confidence when
    (B + 1) alpha / 2 is an integer (B = 199 or 39 at 95 %)."""
    return math.floor((n_boot + 1) * (1.0 - confidence) / 2.0 + 1e-9)


def _t_corr_interval(t_hat: float, ratios: Array, confidence: float) -> tuple[float, float]:
    r = _tail_rank(ratios.size, confidence)
    ordered = np.sort(ratios)
    r_lo, r_hi = float(ordered[r - 1]), float(ordered[ratios.size - r])
    return (t_hat / r_hi if r_hi > 0.0 else 0.0, t_hat / r_lo if r_lo > 0.0 else math.inf)


def _inputs(t: ArrayLike, v: ArrayLike, name: str) -> tuple[Array, Array, float]:
    tt = np.asarray(t, dtype=np.float64)
    vv = np.asarray(v, dtype=np.float64)
    if tt.ndim != 1 or vv.shape != tt.shape:
        raise WindError(f"{name}: t has shape {tt.shape} and v {vv.shape}; expected equal (N,)")
    if tt.size < MIN_SAMPLES:
        raise WindError(f"{name}: {tt.size} samples; at least {MIN_SAMPLES} are needed for a fit")
    check_values(vv[:, None], name)
    dt = check_sampling(tt, name)
    return tt, vv, dt


def fit_gauss_markov(
    t: ArrayLike,
    v: ArrayLike,
    *,
    axis: str = "x",
    source: str = "",
    confidence: float = CONFIDENCE,
    n_boot: int = N_BOOT,
    boot_seed: int = BOOT_SEED,
) -> GMFit:
    """Fit sigma_V [m/s] and T_V [s] to one wind component (paper Sec. IV, Eqs. 5-6).

    Parameters
    ----------
    t : sample times, uniform and strictly increasing. [s]
    v : wind velocity at t. [m/s]
    axis, source : names used in the result and in error messages.
    confidence : two-sided level of the intervals.
    n_boot, boot_seed : parametric bootstrap replicates for the T_V interval, and the
        seed of their generator (the result is reproducible).

    Raises WindError (one line) on fewer than MIN_SAMPLES samples, non-finite values,
    non-uniform times, a constant record, a record shorter than MIN_DURATION_T T_V, or a
    correlation time not resolved by the sampling.
    """
    name = f"{source}: axis {axis}" if source else f"axis {axis}"
    if not 0.0 < confidence < 1.0:
        raise WindError(f"confidence = {confidence!r}: must lie strictly between 0 and 1")
    if _tail_rank(n_boot, confidence) < 1:
        need = math.ceil(2.0 / (1.0 - confidence) - 1.0 - 1e-9)
        raise WindError(
            f"{n_boot} bootstrap replicates: at least {need} are needed for "
            f"{100 * confidence:g} % intervals"
        )
    _, vv, dt = _inputs(t, v, name)
    n = vv.size
    span = (n - 1) * dt
    f = autocorrelation(vv, n // 2)
    s2 = float(f[0])  # Eq. (6) at k = 0 is Eq. (5)
    if not s2 > 0.0:
        raise WindError(f"{name}: the velocity is constant; nothing to fit")
    try:
        core = _core(f, dt)
    except _NoDropError:
        raise WindError(
            f"{name}: f(k) stays above exp(-1) f(0) up to lag {n // 2} ({n // 2 * dt:.4g} s): "
            f"the record ({span:.4g} s) is too short for its correlation time, or not "
            "stationary (remove a trend first)"
        ) from None
    except _UnresolvedError:
        raise WindError(
            f"{name}: f(1) < exp(-1) f(0): the correlation time is shorter than the sampling "
            f"interval {dt:.4g} s; sample faster"
        ) from None
    except RuntimeError as err:
        raise WindError(f"{name}: the exponential fit did not converge ({err})") from None
    if span < MIN_DURATION_T * core.t_corr:
        raise WindError(
            f"{name}: the record spans {span:.4g} s = {span / core.t_corr:.3g} T_V "
            f"(T_V = {core.t_corr:.4g} s); at least {MIN_DURATION_T:g} T_V are needed"
        )
    rho = math.exp(-dt / core.t_corr)
    n_eff = _n_eff(n, rho)
    ratios = _bootstrap_ratios(math.sqrt(s2), core.t_corr, dt, n, n_boot, boot_seed)
    k_plot = min(n // 2, max(2 * core.lag_max, math.ceil(4.0 * core.t_corr / dt)))
    return GMFit(
        axis=axis,
        n_samples=n,
        dt=dt,
        mean=float(vv.mean()),
        sigma=math.sqrt(s2),
        sigma_ci=_sigma_interval(s2, n, rho, confidence),
        n_eff=n_eff,
        t_corr=core.t_corr,
        t_corr_ci=_t_corr_interval(core.t_corr, ratios, confidence),
        t_corr_se_ar1=_ar1_se(core.t_corr, dt, n),
        amplitude=core.amplitude,
        lag_max=core.lag_max,
        lags=np.arange(k_plot + 1, dtype=np.float64) * dt,
        acf=f[: k_plot + 1].copy(),
        confidence=confidence,
        n_boot=n_boot,
        source=source,
    )


def fit_series(
    series: WindSeries,
    source: str = "",
    *,
    confidence: float = CONFIDENCE,
    n_boot: int = N_BOOT,
    boot_seed: int = BOOT_SEED,
) -> tuple[GMFit, ...]:
    """`fit_gauss_markov` on every axis of `series`, in the order x, y, z (the bootstrap
    seed is boot_seed + axis index, so the axes draw different replicates)."""
    name = source or str(series.metadata.get("source_file", ""))
    return tuple(
        fit_gauss_markov(
            series.t,
            series.u[:, j],
            axis=AXES[j],
            source=name,
            confidence=confidence,
            n_boot=n_boot,
            boot_seed=boot_seed + j,
        )
        for j in range(series.n_axes)
    )


# --- output --------------------------------------------------------------------------------------


def _g(v: float, digits: int = 4) -> str:
    return f"{v:.{digits}g}" if math.isfinite(v) else "inf"


def format_fit(fits: Sequence[GMFit]) -> str:
    """The fitted parameters with their intervals, as printed by `wind fit`."""
    first = fits[0]
    pct = f"{100 * first.confidence:g} %"
    lines = [
        f"Gauss-Markov fit of {first.source or 'the series'}: {first.n_samples} samples every "
        f"{first.dt:.6g} s ({first.duration:.6g} s), {pct} intervals"
    ]
    for fit in fits:
        lo, hi = fit.t_corr_ci
        blo, bhi = fit.beta_ci
        slo, shi = fit.sigma_ci
        lines += [
            f"  axis {fit.axis}: mean {fit.mean:.4g} m/s (removed), duration "
            f"{fit.duration / fit.t_corr:.3g} T_V",
            f"    sigma_V = {fit.sigma:.4g} m/s  [{_g(slo)}, {_g(shi)}]  "
            f"(Eq. 5; chi-square, N_eff = {fit.n_eff:.4g})",
            f"    T_V     = {fit.t_corr:.4g} s    [{_g(lo)}, {_g(hi)}]  "
            f"(Eq. 6 fit, lags 0..{fit.lag_max}; parametric bootstrap, {fit.n_boot} replicates)",
            f"    beta    = {fit.beta:.4g} 1/s  [{_g(blo)}, {_g(bhi)}]",
        ]
        if fit.duration < SHORT_RECORD_T * fit.t_corr:
            lines.append(
                f"    note: a record under {SHORT_RECORD_T:g} T_V: T_V tends to come out low and "
                "the intervals cover less than stated (docs/wind.md)"
            )
    return "\n".join(lines)


def _toml_list(values: Sequence[float]) -> str:
    return "[" + ", ".join(repr(float(f"{v:.6g}")) for v in values) + "]"


def toml_fragment(fits: Sequence[GMFit], seed: int = 0) -> str:
    """The `[wind.turbulence]` table of a scenario file with the fitted values."""
    src = fits[0].source or "the series"
    means = _toml_list([f.mean for f in fits])
    return (
        f"# Gauss-Markov turbulence fitted to {src}\n"
        f"# (mean wind removed by the fit, not part of this table: {means} m/s)\n"
        "[wind.turbulence]\n"
        'model = "gauss-markov"\n'
        f"sigma = {_toml_list([f.sigma for f in fits])}  # m/s per axis\n"
        f"correlation_time = {_toml_list([f.t_corr for f in fits])}  # s per axis\n"
        f"seed = {int(seed)}\n"
    )


def fit_plot_path(source: Path, out_dir: Path | None = None) -> Path:
    """Where `wind fit` puts the figure: STEM-fit.png next to the file or in out_dir."""
    return (out_dir or source.parent) / f"{source.stem}-fit.png"
