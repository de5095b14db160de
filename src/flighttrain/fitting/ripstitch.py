"""Fitting the ripstitch law to a measured force-elongation curve (paper Sec. III).

The paper correlated its zig-zag law with laboratory quasi-static tensile tests (Fig. 4b):
a slow pull records the force against the elongation dx. `read_pull_csv` reads such a
record and `fit_ripstitch` finds the parameters of `physics.ripstitch.envelope` by least
squares: f_min, f_max, dx_stitch and the elastic stiffness k_e, an offset dx_offset where
the elastic line starts (a test rig has slack), and the parallel damper c when the
elongation rate is recorded. The model is

    F(dx, rate) = with_damper(envelope(dx - dx_offset, f_min, f_max, dx_stitch, inf, k_e),
                              rate, c)

with the tearable length taken as unlimited: the record must stop before the webbing is
fully deployed (the strap region is not fitted). Method and the meaning of the reported
standard errors: docs/ripstitch-fit.md.
"""

import math
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray
from scipy.optimize import least_squares

from flighttrain import csvtable as ct
from flighttrain.errors import ScenarioError
from flighttrain.physics.ripstitch import envelope, with_damper

Array = NDArray[np.float64]

#: CSV column names (header row required); units are in the names
ELONGATION = "elongation_m"
FORCE = "force_N"
RATE = "elongation_rate_m_s"
#: fewest data rows accepted
MIN_ROWS = 20
#: fewest samples on the elastic rise (between 10 % and 85 % of the peak force)
MIN_RISE = 3
#: fewest samples past the start of tearing
MIN_TEAR = 16
#: a rate column must vary by at least this relative standard deviation while loaded
MIN_RATE_SPREAD = 0.01
#: the period scan: phases per period, relative period step (times the periods seen)
_SCAN_PHASES = 32
_SCAN_STEP = 1.0 / 8.0
_SCAN_POINTS = 4000

PARAMETERS = ("f_min", "f_max", "dx_stitch", "k_e", "dx_offset", "damping")
UNITS = {
    "f_min": "N",
    "f_max": "N",
    "dx_stitch": "m",
    "k_e": "N/m",
    "dx_offset": "m",
    "damping": "N s/m",
}


class FitError(ScenarioError):
    """A pull record that cannot be read or fitted. The message is one line naming the
    file and, where there is one, the line and column at fault."""


@dataclass(frozen=True, eq=False)
class PullData:
    """A measured pull: elongation [m] strictly increasing, force [N], and optionally
    the elongation rate [m/s], one entry per data row of `source`."""

    source: str
    elongation: Array
    force: Array
    rate: Array | None = None


@dataclass(frozen=True, eq=False)
class RipstitchFit:
    """The fitted law. `stderr` holds 1-sigma standard errors (same keys and units as the
    fields, `k_e` for the stiffness) from the Jacobian of the final least squares;
    `residuals` are measured minus fitted force [N], one per data row."""

    f_min: float  #: [N]
    f_max: float  #: [N]
    dx_stitch: float  #: [m]
    k_e: float  #: elastic stiffness [N/m]
    dx_offset: float  #: elongation where the elastic line starts [m]
    damping: float | None  #: c [N s/m]; None without a rate column
    rms: float  #: residual RMS [N]
    stderr: Mapping[str, float]
    n_periods: float  #: stitch periods between the start of tearing and the last sample
    residuals: Array
    source: str = ""

    @property
    def tear_start(self) -> float:
        """Elongation where tearing starts, dx_offset + f_max / k_e [m]."""
        return self.dx_offset + self.f_max / self.k_e

    @property
    def n_points(self) -> int:
        """Number of data rows fitted."""
        return int(self.residuals.size)

    def force(self, elongation: Array, rate: Array | None = None) -> Array:
        """The fitted law's force [N] at the given elongations (and rates)."""
        return _law_force(self._theta(), np.asarray(elongation, float), rate)

    def _theta(self) -> Array:
        base = [self.f_min, self.f_max, self.dx_stitch, self.k_e, self.dx_offset]
        return np.array(base + ([] if self.damping is None else [self.damping]))


# --- reading ---------------------------------------------------------------------------


def _read_text(path: Path) -> str:
    return ct.read_text(path, FitError, "CSV file")


def _records(text: str, name: str) -> tuple[list[str], list[tuple[int, list[str]]]]:
    """The header and the non-blank data rows with their line numbers (1-based)."""
    return ct.records(text, name, FitError, f"{ELONGATION!r} and {FORCE!r}")


def _column_index(header: list[str], name: str) -> dict[str, int]:
    idx = ct.column_index(header, name, (ELONGATION, FORCE, RATE), FitError)
    for col in (ELONGATION, FORCE):
        if col not in idx:
            raise FitError(
                f"{name}: missing column {col!r} (header row: {ct.header_shown(header)}); a "
                f"header row naming {ELONGATION!r}, {FORCE!r} and optionally {RATE!r} is required"
            )
    return idx


def _number(cell: str, line: int, col: str, name: str) -> float:
    return ct.number(cell, line, col, name, FitError)


def _check_increasing(x: Array, lines: list[int], name: str) -> None:
    bad = np.flatnonzero(np.diff(x) <= 0.0)
    if bad.size:
        i = int(bad[0]) + 1
        raise FitError(
            f"{name}: line {lines[i]}, column {ELONGATION!r}: {float(x[i])!r} does not exceed "
            f"{float(x[i - 1])!r} on line {lines[i - 1]}; the elongation of a quasi-static "
            "pull must increase strictly"
        )


def read_pull_csv(path: str | Path) -> PullData:
    """Read a pull record: columns `elongation_m`, `force_N` and optionally
    `elongation_rate_m_s` named in a header row (others are ignored). Raises FitError
    (one line naming the file, line and column) on a missing column, an empty, text, NaN
    or infinite cell, a row of the wrong length, fewer than MIN_ROWS data rows, or an
    elongation that does not increase strictly."""
    p = Path(path)
    name = str(p)
    header, rows = _records(_read_text(p), name)
    idx = _column_index(header, name)
    values: dict[str, list[float]] = {col: [] for col in idx}
    lines: list[int] = []
    for line, row in rows:
        if len(row) != len(header):
            n = len(row)
            raise FitError(
                f"{name}: line {line}: {n} field{'s' * (n != 1)}, the header has {len(header)}"
            )
        for col, i in idx.items():
            values[col].append(_number(row[i], line, col, name))
        lines.append(line)
    if len(lines) < MIN_ROWS:
        raise FitError(f"{name}: {len(lines)} data rows; at least {MIN_ROWS} are needed")
    x = np.array(values[ELONGATION])
    _check_increasing(x, lines, name)
    rate = np.array(values[RATE]) if RATE in values else None
    return PullData(name, x, np.array(values[FORCE]), rate)


# --- the model ---------------------------------------------------------------------------


def _law_force(theta: Array, x: Array, rate: Array | None) -> Array:
    """Force of the law itself (physics.ripstitch) at every sample; theta = (f_min,
    f_max, dx_stitch, k_e, dx_offset[, c])."""
    f_min, f_max, p, k_e, off = (float(t) for t in theta[:5])
    c = float(theta[5]) if rate is not None else 0.0
    out = np.empty(x.size)
    for i in range(x.size):
        spring, slope = envelope(float(x[i]) - off, f_min, f_max, p, math.inf, k_e, 0.0)
        v = float(rate[i]) if rate is not None else 0.0
        out[i] = with_damper(spring, slope, v, c)[0]
    return out


def _model(theta: Array, x: Array, rate: Array | None) -> tuple[Array, Array]:
    """`_law_force` vectorised, and its Jacobian d(force)/d(theta) in closed form (the
    law is piecewise linear: exact except on the kinks, which have measure zero).

    The least squares runs on this transcription for speed; `_result` checks it against
    the law itself, and the reported residuals are the law's.
    """
    f_min, f_max, p, k_e, off = theta[:5]
    u = x - off
    x_e = f_max / k_e
    jac = np.zeros((x.size, theta.size))
    force = np.zeros(x.size)
    rise = (u > 0.0) & (u < x_e)
    force[rise] = k_e * u[rise]
    jac[rise, 3] = u[rise]
    jac[rise, 4] = -k_e
    tear = u >= x_e
    s = u[tear] - x_e
    frac = s / p - np.floor(s / p)
    down = frac < 0.5
    drop = f_max - f_min
    tri = np.where(down, 2.0 * frac, 2.0 * (1.0 - frac))
    g = np.where(down, -2.0 * drop, 2.0 * drop)  # dF/d(frac)
    force[tear] = f_max - drop * tri
    jac[tear, 0] = tri
    jac[tear, 1] = 1.0 - tri - g / (p * k_e)
    jac[tear, 2] = -g * s / p**2
    jac[tear, 3] = g * f_max / (k_e**2 * p)
    jac[tear, 4] = -g / p
    if rate is not None:
        force[u > 0.0] += theta[5] * rate[u > 0.0]
        jac[u > 0.0, 5] = rate[u > 0.0]
    off_law = (u <= 0.0) | (force <= 0.0)  # with_damper: slack, and a webbing never pushes
    force[off_law] = 0.0
    jac[off_law] = 0.0
    return force, jac


# --- the start: estimates from the data ----------------------------------------------------


@dataclass(frozen=True)
class _Rise:
    k_e: float
    dx_offset: float
    samples: NDArray[np.intp]  #: indices of the samples on the elastic rise
    tear: NDArray[np.bool_]  #: samples past the estimated start of tearing


def _line(x: Array, f: Array, name: str) -> tuple[float, float]:
    """(slope, x-intercept) of a straight line through the elastic rise."""
    k_e, b = np.polyfit(x, f, 1)
    if not k_e > 0.0:
        raise FitError(f"{name}: the force does not rise with the elongation before tearing")
    return float(k_e), float(-b / k_e)


def _elastic_rise(x: Array, f: Array, name: str) -> _Rise:
    """The samples of the elastic rise and a line through them, and the tearing region.

    The rise is where the force first climbs from 10 % to 70 % of its median over the
    second half of the record (the middle of the zig-zag): any level below f_max is
    first crossed on the rise.
    """
    f_ref = float(np.median(f[x.size // 2 :]))
    if not f_ref > 0.0:
        raise FitError(f"{name}: column {FORCE!r} does not rise above zero: no pull recorded")
    i_hi = int(np.argmax(f >= 0.7 * f_ref))
    low = np.flatnonzero(f[:i_hi] < 0.1 * f_ref)
    i_lo = int(low[-1]) + 1 if low.size else 0
    samples = np.arange(i_lo, i_hi)
    if samples.size < MIN_RISE:
        raise FitError(
            f"{name}: {samples.size} samples on the elastic rise before tearing starts near "
            f"{ELONGATION} = {x[i_hi]:.4g}; at least {MIN_RISE} are needed to fit the "
            "stiffness and offset (start the record before the load comes on)"
        )
    k_e, off = _line(x[samples], f[samples], name)
    f_top = float(np.percentile(f[i_hi:], 97.5))
    tear = x >= max(float(x[i_hi]), off + f_top / k_e)
    if np.count_nonzero(tear) < MIN_TEAR:
        raise FitError(
            f"{name}: {np.count_nonzero(tear)} samples after tearing starts near "
            f"{ELONGATION} = {x[i_hi]:.4g}; at least {MIN_TEAR} are needed (does the "
            "record show a ripstitch tearing?)"
        )
    return _Rise(k_e, off, samples, tear)


def _dominant_period(
    x: Array, f: Array, rate: Array | None, name: str
) -> tuple[float, float, float]:
    """(period, shortest, longest) [m]: the FFT peak of the force resampled on a uniform
    grid, among periods of at least 4 samples seen at least 1.5 times. A straight line in
    the elongation and the part proportional to the rate (the damper's, whose variations
    with the pull speed can outweigh the zig-zag) are removed first."""
    cols = [np.ones_like(x), x - x[0]] + ([] if rate is None else [rate])
    basis = np.stack(cols, axis=1)
    f = f - basis @ np.linalg.lstsq(basis, f, rcond=None)[0]
    h = float(np.median(np.diff(x)))
    span = float(x[-1] - x[0])
    p_min, p_max = 4.0 * h, span / 1.5
    if p_min >= p_max:
        raise FitError(
            f"{name}: tearing spans {span:.4g} m sampled every {h:.3g} m: too short or too "
            "coarse to see 1.5 stitch periods of 4 samples"
        )
    n = max(x.size, 64)
    xu = np.linspace(x[0], x[-1], n)
    fu = np.interp(xu, x, f)
    fu = (fu - np.mean(fu)) * np.hanning(n)
    nfft = 16 * 2 ** math.ceil(math.log2(n))
    spec = np.abs(np.fft.rfft(fu, nfft))
    freq = np.fft.rfftfreq(nfft, d=float(xu[1] - xu[0]))
    ok = np.flatnonzero((freq >= 1.0 / p_max) & (freq <= 1.0 / p_min))
    if ok.size == 0:
        raise FitError(f"{name}: no stitch period between {p_min:.3g} m and {p_max:.3g} m")
    return 1.0 / float(freq[ok[np.argmax(spec[ok])]]), p_min, p_max


@dataclass(frozen=True)
class _Candidate:
    sse: float
    period: float
    phase: float  #: an elongation where the zig-zag is at f_max [m]
    beta: Array  #: (f_max, f_min[, c]) of the linear least squares at this period/phase


def _scan_one(x: Array, f: Array, rate: Array | None, p: float) -> _Candidate:
    """Best phase at period p: for each trial phase the zig-zag is linear in (f_max,
    f_min, c), solved by its normal equations."""
    phases = np.arange(_SCAN_PHASES) / _SCAN_PHASES
    frac = np.mod(x[None, :] / p - phases[:, None], 1.0)
    tri = 2.0 * np.minimum(frac, 1.0 - frac)
    cols = [1.0 - tri, tri]
    if rate is not None:
        cols.append(np.broadcast_to(rate, tri.shape))
    a = np.stack(cols, axis=-1)
    gram = np.einsum("pmi,pmj->pij", a, a)
    rhs = np.einsum("pmi,m->pi", a, f)
    beta = np.linalg.solve(gram, rhs[..., None])[..., 0]
    sse = float(f @ f) - np.einsum("pi,pi->p", beta, rhs)
    sse[beta[:, 0] < beta[:, 1]] = np.inf  # f_max < f_min is the half-period mirror
    j = int(np.argmin(sse))
    return _Candidate(float(sse[j]), p, float(phases[j] * p), beta[j])


def _scan_periods(
    x: Array, f: Array, rate: Array | None, p0: float, p_min: float
) -> list[_Candidate]:
    """The best few local minima (in period) of a scan around the FFT estimate p0.

    With n periods seen, a period error dp shifts the last one by n dp, so the objective's
    main dip is about p0 / n wide: the grid steps by p0 / (8 n) over p0 (1 +- 4 / n)
    (at most a factor 1.5 either way).
    """
    span = float(x[-1] - x[0])
    n0 = span / p0
    r = 1.0 + min(0.5, 4.0 / n0)
    lo, hi = max(p0 / r, p_min), min(p0 * r, span)
    count = max(3, math.ceil(math.log(hi / lo) / math.log1p(_SCAN_STEP / n0)) + 1)
    if x.size > _SCAN_POINTS:
        keep = np.linspace(0, x.size - 1, _SCAN_POINTS).astype(int)
        x, f = x[keep], f[keep]
        rate = rate[keep] if rate is not None else None
    cands = [_scan_one(x, f, rate, float(p)) for p in np.geomspace(lo, hi, count)]
    sse = np.array([c.sse for c in cands])
    minima = [
        i
        for i in range(sse.size)
        if np.isfinite(sse[i])
        and (i == 0 or sse[i] <= sse[i - 1])
        and (i == sse.size - 1 or sse[i] <= sse[i + 1])
    ]
    minima.sort(key=lambda i: sse[i])
    return [cands[i] for i in minima[:3]]


# --- the fit --------------------------------------------------------------------------------


def _check_rate(data: PullData, rise: _Rise) -> None:
    if data.rate is None:
        return
    loaded = data.rate[data.elongation > rise.dx_offset]
    spread = float(np.std(loaded)) / max(float(np.mean(np.abs(loaded))), 1e-300)
    if spread < MIN_RATE_SPREAD:
        raise FitError(
            f"{data.source}: column {RATE!r} is nearly constant while loaded (spread "
            f"{100 * spread:.2g} %): the damping cannot be told apart from f_min and f_max; "
            "drop the column to fit without damping"
        )


def _start(cand: _Candidate, rise: _Rise, data: PullData) -> Array:
    """Parameter vector from a scan candidate: the rise line refitted without the damper
    force of the candidate, and the tear start at the candidate's phase nearest to where
    that line reaches f_max (the line keeps its slope)."""
    f_max, f_min = float(cand.beta[0]), float(cand.beta[1])
    x, f = data.elongation[rise.samples], data.force[rise.samples]
    if data.rate is not None:
        f = f - float(cand.beta[2]) * data.rate[rise.samples]
    k_e, off = _line(x, f, data.source)
    x_t0 = off + f_max / k_e
    x_t = cand.phase + round((x_t0 - cand.phase) / cand.period) * cand.period
    theta = [f_min, f_max, cand.period, k_e, x_t - f_max / k_e]
    return np.array(theta + ([float(cand.beta[2])] if data.rate is not None else []))


def _stderr(jac: Array, cost: float) -> Array:
    """1-sigma standard errors: sqrt(diag(s^2 (J^T J)^-1)), s^2 = SSR / (N - n)."""
    n_obs, n_par = jac.shape
    _, sv, vt = np.linalg.svd(jac, full_matrices=False)
    if sv[-1] <= np.finfo(float).eps * max(jac.shape) * sv[0]:
        return np.full(n_par, np.inf)
    cov = (vt.T / sv**2) @ vt * (2.0 * cost / max(n_obs - n_par, 1))
    return np.sqrt(np.diag(cov))


def fit_ripstitch(data: PullData) -> RipstitchFit:
    """Least-squares fit of the ripstitch envelope (+ damper) to a pull record.

    Start: a line through the elastic rise gives k_e and dx_offset; the FFT of the
    detrended tearing force gives the period; a scan over periods and phases around it,
    with f_max, f_min (and c) solved linearly at each, gives the best few starts. From
    each, `scipy.optimize.least_squares` adjusts all parameters on every sample with the
    closed-form Jacobian; the lowest cost wins. Raises FitError if the record does not
    show an elastic rise, 1.5 stitch periods, a zig-zag above the noise, or (with a rate
    column) enough variation of the rate to separate c from f_min and f_max.
    """
    x, f, rate = data.elongation, data.force, data.rate
    rise = _elastic_rise(x, f, data.source)
    _check_rate(data, rise)
    tear = rise.tear
    rate_t = rate[tear] if rate is not None else None
    p0, p_min, _ = _dominant_period(x[tear], f[tear], rate_t, data.source)
    cands = _scan_periods(x[tear], f[tear], rate_t, p0, p_min)
    if not cands:
        raise FitError(f"{data.source}: no zig-zag with f_max > f_min found")
    best: Any = None
    for cand in cands:
        theta0 = _start(cand, rise, data)
        lower = np.full(theta0.size, -np.inf)
        lower[2], lower[3] = 1e-6 * theta0[2], 1e-6 * theta0[3]
        res = least_squares(
            lambda th: _model(th, x, rate)[0] - f,
            theta0,
            jac=lambda th: _model(th, x, rate)[1],
            bounds=(lower, np.full(theta0.size, np.inf)),
            method="trf",
            x_scale="jac",
            ftol=1e-10,
            xtol=1e-10,
            gtol=1e-10,
            max_nfev=200,
        )
        if best is None or res.cost < best.cost:
            best = res
    return _result(data, best.x, float(best.cost))


def _result(data: PullData, theta: Array, cost: float) -> RipstitchFit:
    fitted, jac = _model(theta, data.elongation, data.rate)
    law = _law_force(theta, data.elongation, data.rate)
    if not np.allclose(law, fitted, rtol=1e-9, atol=1e-9 * float(np.max(np.abs(law)))):
        raise RuntimeError("fitting._model is out of step with physics.ripstitch")
    se = _stderr(jac, cost)
    f_min, f_max, p, k_e, off = (float(t) for t in theta[:5])
    drop_se = math.hypot(se[0], se[1])
    if not f_max - f_min > 3.0 * drop_se:
        raise FitError(
            f"{data.source}: no zig-zag above the noise: f_max - f_min = "
            f"{f_max - f_min:.3g} N +- {drop_se:.2g} N"
        )
    residuals = data.force - law
    keys = PARAMETERS if data.rate is not None else PARAMETERS[:5]
    return RipstitchFit(
        f_min=f_min,
        f_max=f_max,
        dx_stitch=p,
        k_e=k_e,
        dx_offset=off,
        damping=float(theta[5]) if data.rate is not None else None,
        rms=float(np.sqrt(np.mean(residuals**2))),
        stderr={k: float(s) for k, s in zip(keys, se, strict=True)},
        n_periods=float(data.elongation[-1] - (off + f_max / k_e)) / p,
        residuals=residuals,
        source=data.source,
    )


# --- output ----------------------------------------------------------------------------------


def _toml_float(v: float) -> str:
    """A TOML float literal with 6 significant digits (always with '.' or an exponent)."""
    return repr(float(f"{v:.6g}"))


def format_fit(fit: RipstitchFit) -> str:
    """The fitted parameters with standard errors, as printed by the CLI."""
    lines = [
        f"ripstitch fit of {fit.source}: {fit.n_points} samples, "
        f"{fit.n_periods:.1f} stitch periods, residual RMS {fit.rms:.4g} N"
    ]
    for key in PARAMETERS:
        value = getattr(fit, key)
        if value is None:
            lines.append(f"  {key:<10} not fitted (no {RATE!r} column)")
            continue
        lines.append(f"  {key:<10} {value:12.6g} +- {fit.stderr[key]:.2g} {UNITS[key]}")
    lines.append(f"  tearing starts at {ELONGATION} = {fit.tear_start:.6g}")
    return "\n".join(lines)


def toml_fragment(fit: RipstitchFit) -> str:
    """The keys a scenario's ripstitch link takes, with the fitted values."""
    rows = [
        f"# ripstitch link fitted to {fit.source} (residual RMS {fit.rms:.4g} N)",
        f"f_min = {_toml_float(fit.f_min)}  # [N]",
        f"f_max = {_toml_float(fit.f_max)}  # [N]",
        f"dx_stitch = {_toml_float(fit.dx_stitch)}  # [m]",
        f"elastic_stiffness = {_toml_float(fit.k_e)}  # [N/m]",
    ]
    if fit.damping is None:
        rows.append(f"# damping: not fitted (no {RATE} column)")
    else:
        rows.append(f"damping = {_toml_float(fit.damping)}  # [N s/m]")
    rows.append("# dx_max is not measured by a pull that stops before full deployment")
    return "\n".join(rows) + "\n"


def _finite(v: float) -> float | None:
    return v if math.isfinite(v) else None


def fit_to_dict(fit: RipstitchFit, data: PullData) -> dict[str, Any]:
    """A JSON-ready record of the fit (standard errors that are not finite become null)."""
    params: dict[str, Any] = {}
    for key in PARAMETERS:
        value = getattr(fit, key)
        params[key] = {
            "value": value,
            "stderr": None if value is None else _finite(fit.stderr[key]),
            "units": UNITS[key],
        }
    return {
        "source": fit.source,
        "model": "flighttrain.physics.ripstitch.envelope (dx_max unlimited) + with_damper",
        "parameters": params,
        "tear_start_m": fit.tear_start,
        "residual_rms_N": fit.rms,
        "n_points": fit.n_points,
        "n_periods": fit.n_periods,
        "toml": toml_fragment(fit),
        "elongation_m": data.elongation.tolist(),
        "residual_N": fit.residuals.tolist(),
    }


def plot_fit(data: PullData, fit: RipstitchFit, path: Path) -> Path:
    """Figure: measured force and the fitted law against elongation, and the residuals."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    x = data.elongation
    fig, (ax, axr) = plt.subplots(
        2, 1, figsize=(8, 6), sharex=True, gridspec_kw={"height_ratios": [3, 1]}
    )
    ax.plot(x, data.force, ".", ms=2, color="0.55", label="measured")
    ax.plot(x, data.force - fit.residuals, lw=1.0, color="C0", label="fitted law")
    for level in (fit.f_min, fit.f_max):
        ax.axhline(level, color="C1", lw=0.7, ls="--")
    ax.axvline(fit.tear_start, color="0.4", lw=0.7, ls=":")
    ax.set_ylabel("force [N]")
    ax.legend(loc="lower right", fontsize=8)
    ax.set_title(
        f"{Path(fit.source).name}: f_min {fit.f_min:.4g} N, f_max {fit.f_max:.4g} N, "
        f"dx_stitch {fit.dx_stitch:.4g} m",
        fontsize=9,
    )
    axr.plot(x, fit.residuals, ".", ms=2, color="C3")
    for level in (-fit.rms, 0.0, fit.rms):
        axr.axhline(level, color="0.4", lw=0.7, ls="-" if level == 0.0 else "--")
    axr.set_ylabel("residual [N]")
    axr.set_xlabel("elongation [m]")
    for a in (ax, axr):
        a.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)
    return path
