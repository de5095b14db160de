"""The `flighttrain wind` commands: `wind generate` and `wind fit` (docs/wind.md).

`flighttrain.cli` registers them with `add_wind_commands(sub)`, `sub` being its
subparsers object; each handler takes the parsed `args`, returns an exit code (0) and
raises WindError, one line, for bad input (the CLI prints it and exits 2). The heavy
modules (scipy, matplotlib, xarray) are imported by the handlers, not here.
"""

import argparse
import math
from pathlib import Path
from typing import TYPE_CHECKING, Any

from flighttrain.checks import check_output_file, check_output_folder
from flighttrain.wind.series import SUFFIXES, WindError

#: default bootstrap replicates of `wind fit` (flighttrain.wind.fit.N_BOOT, not imported
#: here so that registering the commands does not import scipy)
N_BOOT = 199
#: most bootstrap replicates: the interval's quantiles settle long before (docs/wind.md);
#: each replicate refits the whole record
MAX_BOOT = 100_000

if TYPE_CHECKING:
    from flighttrain.wind.fit import GMFit
    from flighttrain.wind.series import WindSeries

__all__ = ["WindError", "add_wind_commands", "cmd_fit", "cmd_generate"]


# --- argument values (parsed here so that a bad value is a one-line WindError) --------------


def _floats(text: str, option: str) -> list[float]:
    """Comma-separated finite numbers, 1 to 3 of them."""
    cells = [c.strip() for c in text.split(",")]
    try:
        values = [float(c) for c in cells]
    except ValueError:
        raise WindError(
            f"{option} {text!r}: expected one number or one per axis, comma-separated"
        ) from None
    if not 1 <= len(values) <= 3 or not all(math.isfinite(v) for v in values):
        raise WindError(f"{option} {text!r}: expected 1 to 3 finite numbers")
    return values


def _float(text: str, option: str) -> float:
    try:
        value = float(text)
    except ValueError:
        raise WindError(f"{option} {text!r}: not a number") from None
    if not math.isfinite(value):
        raise WindError(f"{option} {text!r}: not a finite number")
    return value


def _int(text: str, option: str, minimum: int, maximum: int | None = None) -> int:
    try:
        value = int(text)
    except ValueError:
        raise WindError(f"{option} {text!r}: not an integer") from None
    if value < minimum:
        raise WindError(f"{option} {value}: must be at least {minimum}")
    if maximum is not None and value > maximum:
        raise WindError(f"{option} {value}: must be at most {maximum}")
    return value


def _refuse_existing(paths: list[Path], overwrite: bool) -> None:
    for p in paths:
        check_output_file(p, "output", WindError)
        if p.exists() and not overwrite:
            raise WindError(
                f"output: {str(p)!r} already exists; choose another -o or pass --overwrite"
            )


# --- figures ---------------------------------------------------------------------------------


def _pyplot() -> Any:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def plot_series(series: "WindSeries", path: Path) -> Path:
    """Figure: each component against time, with +-sigma of the generating model."""
    plt = _pyplot()
    sigmas = list(series.metadata.get("sigma_m_s", []))
    fig, axes = plt.subplots(
        series.n_axes, 1, figsize=(8, 1.2 + 1.8 * series.n_axes), sharex=True, squeeze=False
    )
    for j, ax in enumerate(axes[:, 0]):
        ax.plot(series.t, series.u[:, j], lw=0.6, color=f"C{j}")
        if j < len(sigmas):
            for level in (-sigmas[j], sigmas[j]):
                ax.axhline(level, color="0.4", lw=0.7, ls="--")
        ax.set_ylabel(f"u_{series.axes[j]} [m/s]")
        ax.grid(alpha=0.3)
    axes[-1, 0].set_xlabel("time [s]")
    meta = series.metadata
    if "correlation_time_s" in meta:
        axes[0, 0].set_title(
            f"{meta.get('model', '')} ({meta.get('method', '')}): sigma {sigmas} m/s, "
            f"T {meta['correlation_time_s']} s, dt {meta.get('dt_s')} s, seed "
            f"{meta.get('seed')} (dashed: +-sigma)",
            fontsize=8,
        )
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def plot_fit(fits: "tuple[GMFit, ...]", path: Path) -> Path:
    """Figure (paper Sec. IV): the autocorrelation f(k) of Eq. (6) against t_k, the points
    fitted, the fitted A exp(-t / T_V), T_V with its interval, the exp(-1) f(0) cut."""
    import numpy as np

    plt = _pyplot()
    fig, axes = plt.subplots(len(fits), 1, figsize=(8, 0.8 + 2.8 * len(fits)), squeeze=False)
    for fit, ax in zip(fits, axes[:, 0], strict=True):
        k = fit.lag_max
        ax.plot(fit.lags[: k + 1], fit.acf[: k + 1], "o", ms=3, color="C0", label="f(k), fitted")
        ax.plot(
            fit.lags[k + 1 :], fit.acf[k + 1 :], "o", ms=3, mfc="none", color="C0", label="f(k)"
        )
        tt = np.linspace(0.0, float(fit.lags[-1]), 400)
        ax.plot(
            tt,
            fit.model_acf(tt),
            color="C3",
            label=f"{fit.amplitude:.4g} exp(-t / {fit.t_corr:.4g} s)",
        )
        lo, hi = fit.t_corr_ci
        ax.axvspan(lo, min(hi, float(fit.lags[-1])), color="C3", alpha=0.12, lw=0)
        ax.axvline(fit.t_corr, color="C3", lw=0.8, ls=":")
        ax.axhline(math.exp(-1.0) * float(fit.acf[0]), color="0.5", lw=0.7, ls="--")
        ax.axhline(0.0, color="0.3", lw=0.6)
        ax.set_ylabel(f"f(k), axis {fit.axis} [m²/s²]")
        ax.set_title(
            f"axis {fit.axis}: sigma_V {fit.sigma:.4g} m/s, T_V {fit.t_corr:.4g} s "
            f"[{lo:.3g}, {hi:.3g}] ({100 * fit.confidence:g} %, shaded)",
            fontsize=9,
        )
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8, loc="upper right")
    axes[-1, 0].set_xlabel("lag t_k [s]")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


# --- the commands --------------------------------------------------------------------------


def cmd_generate(args: argparse.Namespace) -> int:
    """`wind generate`: a seeded Gauss-Markov series to CSV or NetCDF, and its figure."""
    from flighttrain.wind.gauss_markov import generate
    from flighttrain.wind.series import write_series

    sigma = _floats(args.sigma, "--sigma")
    t_corr = _floats(args.correlation_time, "--correlation-time")
    dt = _float(args.dt, "--dt")
    duration = _float(args.duration, "--duration")
    seed = _int(args.seed, "--seed", 0)
    out = Path(args.output)
    if out.suffix.lower() not in SUFFIXES:
        raise WindError(
            f"-o {str(out)!r}: unknown file type {out.suffix or '(no suffix)'!r}; use .csv or .nc"
        )
    png = out.with_suffix(".png")
    _refuse_existing([out] if args.no_plot else [out, png], args.overwrite)
    series = generate(sigma, t_corr, dt, duration, seed, args.method)
    out.parent.mkdir(parents=True, exist_ok=True)
    write_series(series, out)
    if not args.no_plot:
        plot_series(series, png)
    meta = series.metadata
    print(
        f"{series.n_samples} samples every {dt:g} s ({series.duration:g} s), {args.method} "
        f"recursion, seed {seed}: sigma {meta['sigma_m_s']} m/s, correlation time "
        f"{meta['correlation_time_s']} s"
    )
    print(f"series in {out}" + ("" if args.no_plot else f", figure in {png}"))
    return 0


def cmd_fit(args: argparse.Namespace) -> int:
    """`wind fit FILE`: sigma_V, T_V and beta with intervals, the TOML table, the figure."""
    from flighttrain.wind.fit import MIN_SAMPLES, fit_plot_path, fit_series, format_fit
    from flighttrain.wind.fit import toml_fragment as fragment
    from flighttrain.wind.series import read_series

    src = Path(args.file)
    n_boot = _int(args.bootstrap, "--bootstrap", 1, MAX_BOOT)
    out_dir = Path(args.output) if args.output else None
    png = fit_plot_path(src, out_dir)
    if out_dir is not None:
        check_output_folder(out_dir, "-o", WindError)
    if not args.no_plot:
        _refuse_existing([png], args.overwrite)
    series = read_series(src, min_samples=MIN_SAMPLES)
    fits = fit_series(series, str(src), n_boot=n_boot)
    if not args.no_plot:
        png.parent.mkdir(parents=True, exist_ok=True)
        plot_fit(fits, png)
    print(format_fit(fits))
    print()
    print(fragment(fits), end="")
    if not args.no_plot:
        print(f"figure in {png}")
    return 0


def add_wind_commands(sub: Any) -> None:
    """Register `wind generate` and `wind fit` on `sub`, the object returned by
    `ArgumentParser.add_subparsers`; the handlers are set with `set_defaults(func=...)`."""
    w = sub.add_parser("wind", help="wind turbulence: generate a Gauss-Markov series, fit one")
    w_sub = w.add_subparsers(dest="action", required=True)
    g = w_sub.add_parser(
        "generate",
        help="a seeded Gauss-Markov series to CSV or NetCDF (and a PNG next to it)",
        description="First-order Gauss-Markov turbulence (paper Sec. IV; docs/wind.md).",
    )
    g.add_argument("--sigma", required=True, metavar="S[,S,S]", help="sigma_V per axis [m/s]")
    g.add_argument(
        "--correlation-time",
        required=True,
        metavar="T[,T,T]",
        help="T_V = 1/beta, one value or one per axis [s]",
    )
    g.add_argument("--dt", required=True, help="sampling step [s]")
    g.add_argument("--duration", required=True, help="length of the series [s]")
    g.add_argument("--seed", default="0", help="random seed, an integer >= 0 (default 0)")
    g.add_argument(
        "--method",
        choices=["exact", "euler"],
        default="exact",
        help="recursion: exact (default, variance sigma^2 at any dt) or euler",
    )
    g.add_argument("-o", "--output", required=True, metavar="FILE.csv|FILE.nc")
    g.add_argument("--no-plot", action="store_true", help="skip the PNG")
    g.add_argument("--overwrite", action="store_true", help="replace existing files")
    g.set_defaults(func=cmd_generate)
    f = w_sub.add_parser(
        "fit",
        help="fit sigma_V and T_V to a measured series (CSV or NetCDF)",
        description="Paper Sec. IV, Eqs. 5-6 (docs/wind.md).",
    )
    f.add_argument("file", help="CSV with time_s, u_x_m_s[, u_y_m_s, u_z_m_s], or NetCDF")
    f.add_argument("-o", "--output", metavar="DIR", help="directory of STEM-fit.png")
    f.add_argument(
        "--bootstrap",
        default=str(N_BOOT),
        help=f"bootstrap replicates for the T_V interval (default {N_BOOT}; at least 39)",
    )
    f.add_argument("--no-plot", action="store_true", help="skip the PNG")
    f.add_argument("--overwrite", action="store_true", help="replace an existing figure")
    f.set_defaults(func=cmd_fit)
