"""The command line: thin; everything it does is a call into the package.

Exit codes: 0 success, 1 the run ended incomplete (results kept), 2 bad input.
"""

import argparse
import contextlib
import io
import json
import sys
import time
from collections.abc import Callable
from pathlib import Path

import xarray as xr
from rich.progress import BarColumn, Progress, TaskID, TextColumn, TimeRemainingColumn

from flighttrain import __version__
from flighttrain.api import check_ready, run_to_directory
from flighttrain.checks import check_times
from flighttrain.fitting.ripstitch import FitError
from flighttrain.results.io import (
    OutputExistsError,
    ResultsWriteError,
    check_output_dir,
    prepare_output_dir,
)
from flighttrain.results.summary import format_summary, summarize
from flighttrain.scenario.load import (
    ScenarioError,
    list_presets,
    load_scenario,
    preset_text,
)
from flighttrain.sweep.commands import add_sweep_commands
from flighttrain.wind.commands import add_wind_commands
from flighttrain.wind.series import WindError


class _Progress:
    """A progress bar that appears only once a run has taken more than `delay` seconds."""

    def __init__(self, t_end: float, enabled: bool, delay: float = 2.0) -> None:
        self.t_end = t_end
        self.enabled = enabled
        self.delay = delay
        self.start = time.perf_counter()
        self.bar: Progress | None = None
        self.task: TaskID | None = None

    def __call__(self, t: float) -> None:
        if not self.enabled:
            return
        if self.bar is None:
            if time.perf_counter() - self.start < self.delay:
                return
            self.bar = Progress(
                TextColumn("simulating"),
                BarColumn(),
                TextColumn("{task.completed:.1f}/{task.total:.0f} s"),
                TimeRemainingColumn(),
                transient=True,
            )
            self.bar.start()
            self.task = self.bar.add_task("run", total=self.t_end)
        if self.task is not None:
            self.bar.update(self.task, completed=t)

    def close(self) -> None:
        if self.bar is not None:
            self.bar.stop()


def _cmd_run(args: argparse.Namespace) -> int:
    scenario = load_scenario(args.scenario)
    if args.ripstitch is not None:
        from flighttrain.scenario.variants import insert_ripstitch

        try:
            scenario = insert_ripstitch(scenario, above=args.ripstitch)
        except ValueError as err:
            raise ScenarioError(str(err).splitlines()[0]) from None
    out = check_output_dir(Path(args.output or f"out/{scenario.name}"), args.overwrite)
    if args.snapshot_times is not None:
        check_times("--snapshot-times", args.snapshot_times, scenario.solver.t_end)
    progress = _Progress(scenario.solver.t_end, enabled=not args.quiet and sys.stderr.isatty())

    def figures(ds: xr.Dataset, out: Path) -> None:
        from flighttrain.plots import descent, pointing

        descent.time_histories(ds, out / "time_histories.png")
        descent.snapshots(ds, out / "snapshots.png", times=args.snapshot_times)
        if "pointing_error_arcsec" in ds:
            pointing.pointing_histories(ds, out / "pointing.png")
        if "phase" in ds.coords:
            from flighttrain.plots import deployment

            deployment.sequence(ds, out / "sequence.png")
            deployment.phase_snapshots(ds, out / "phase_snapshots.png")

    try:
        ds = run_to_directory(
            scenario, out, overwrite=args.overwrite, progress=progress,
            figures=None if args.no_plots else figures,
        )  # fmt: skip
    finally:
        progress.close()
    if not args.quiet:
        print(format_summary(summarize(ds)))
        print(f"results in {out}/")
    if ds.attrs["status"] != "complete":
        print(f"flighttrain: run incomplete: {ds.attrs['message']}", file=sys.stderr)
        return 1
    return 0


def _cmd_preset(args: argparse.Namespace) -> int:
    if args.action == "list":
        for name in list_presets():
            print(name)
        return 0
    if args.name is None:
        raise ScenarioError("preset show: needs a preset NAME")
    print(preset_text(args.name), end="")
    return 0


def _cmd_validate(args: argparse.Namespace) -> int:
    """Check the file and everything set up before integration: the compiled model, the
    initial (or float) state and the controller (a target above the camera, say)."""
    model = check_ready(load_scenario(args.scenario))
    print(f"{args.scenario}: valid scenario {model.scenario.name!r}")
    return 0


def _cmd_compare(args: argparse.Namespace) -> int:
    from flighttrain.plots import descent

    runs = {}
    for d in args.runs:
        path = Path(d) / "result.nc"
        if not path.is_file():
            raise ScenarioError(f"compare: {str(path)!r} does not exist")
        runs[Path(d).name] = xr.load_dataset(path)
    out = prepare_output_dir(Path(args.output), args.overwrite)
    descent.compare(runs, out / "compare.png")
    for name, ds in runs.items():
        s = summarize(ds)
        print(
            f"{name:<24} max swing {s.max_swing_deg:7.2f} deg, "
            f"residual {s.residual_swing_deg:7.2f} deg"
        )
    print(f"figure in {out}/compare.png")
    return 0


def _cmd_ripstitch(args: argparse.Namespace) -> int:
    """`ripstitch fit`: the ripstitch law fitted to a measured pull (docs/ripstitch-fit.md)."""
    from flighttrain.fitting import ripstitch as rf

    src = Path(args.file)
    out = check_output_dir(Path(args.output or f"out/{src.stem}-fit"), args.overwrite)
    data = rf.read_pull_csv(src)
    fit = rf.fit_ripstitch(data)
    prepare_output_dir(out, args.overwrite)
    rf.plot_fit(data, fit, out / "fit.png")
    (out / "fit.json").write_text(json.dumps(rf.fit_to_dict(fit, data), indent=1) + "\n")
    print(rf.format_fit(fit))
    print()
    print(rf.toml_fragment(fit), end="")
    print(f"results in {out}/")
    return 0


def _times(text: str) -> list[float]:
    try:
        return [float(v) for v in text.split(",")]
    except ValueError:
        raise argparse.ArgumentTypeError(
            f"expected comma-separated times in s, got {text!r}"
        ) from None


def _parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(prog="flighttrain", description=__doc__)
    p.add_argument("--version", action="version", version=f"flighttrain {__version__}")
    sub = p.add_subparsers(dest="command", required=True)
    r = sub.add_parser("run", help="run a scenario file or preset")
    r.add_argument("scenario", help="scenario TOML file or preset name")
    r.add_argument("-o", "--output", help="output directory (default out/NAME)")
    r.add_argument("--no-plots", action="store_true", help="skip the figures")
    r.add_argument(
        "--ripstitch",
        metavar="BODY",
        help="insert a ripstitch and a ring above BODY (scenario.variants, docs/ripstitch.md)",
    )
    r.add_argument(
        "--snapshot-times",
        type=_times,
        metavar="T1,T2,...",
        help="times [s] of the x-z snapshots (default: 9 evenly spaced)",
    )
    r.add_argument("--quiet", action="store_true", help="print nothing but errors")
    r.add_argument(
        "--overwrite", action="store_true", help="replace an existing output directory's files"
    )
    r.set_defaults(func=_cmd_run)
    pr = sub.add_parser("preset", help="list presets or print one as TOML")
    pr.add_argument("action", choices=["list", "show"])
    pr.add_argument("name", nargs="?")
    pr.set_defaults(func=_cmd_preset)
    v = sub.add_parser("validate", help="check a scenario file")
    v.add_argument("scenario")
    v.set_defaults(func=_cmd_validate)
    c = sub.add_parser("compare", help="plot several run directories together")
    c.add_argument("runs", nargs="+")
    c.add_argument("-o", "--output", required=True)
    c.add_argument("--overwrite", action="store_true")
    c.set_defaults(func=_cmd_compare)
    rs = sub.add_parser("ripstitch", help="ripstitch tools: fit the law to a measured pull")
    rs_sub = rs.add_subparsers(dest="action", required=True)
    rf = rs_sub.add_parser("fit", help="fit f_min, f_max, dx_stitch (and damping) to a CSV")
    rf.add_argument("file", help="CSV with elongation_m, force_N [, elongation_rate_m_s]")
    rf.add_argument("-o", "--output", help="output directory (default out/STEM-fit)")
    rf.add_argument(
        "--overwrite", action="store_true", help="replace an existing output directory's files"
    )
    rf.set_defaults(func=_cmd_ripstitch)
    add_wind_commands(sub)
    add_sweep_commands(sub)
    return p


def main(argv: list[str] | None = None) -> int:
    """Entry point of the `flighttrain` command."""
    usage = io.StringIO()
    try:
        with contextlib.redirect_stderr(usage):  # argparse's usage text: only its last line
            args = _parser().parse_args(argv)
    except SystemExit as done:
        lines = usage.getvalue().strip().splitlines()
        if lines:
            print(lines[-1] + (" (--help shows the usage)" if done.code == 2 else ""),
                  file=sys.stderr)  # fmt: skip
        return int(done.code or 0)
    func: Callable[[argparse.Namespace], int] = args.func
    try:
        return func(args)
    except (ScenarioError, OutputExistsError, FitError, WindError) as err:
        print(f"flighttrain: error: {err}", file=sys.stderr)
        return 2
    except ResultsWriteError as err:
        print(f"flighttrain: error: {err}", file=sys.stderr)
        return 1
    except OSError as err:  # a file system fault while writing (figures, tables)
        where = f" {err.filename!r}" if err.filename else ""
        print(f"flighttrain: error: cannot write{where}: {err.strerror or err}", file=sys.stderr)
        return 1
    except KeyboardInterrupt:
        print("flighttrain: interrupted", file=sys.stderr)
        return 130


if __name__ == "__main__":
    sys.exit(main())
