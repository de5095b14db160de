"""flighttrain: multibody dynamics of planetary parachute-balloon flight trains.

Exit codes: 0 success, 1 the run ended incomplete (results kept), 2 bad input (one line
naming the field and value).
"""

import argparse
import json
import sys
import time
from collections.abc import Callable
from pathlib import Path
from typing import NoReturn

import xarray as xr
from rich.progress import (
    BarColumn,
    Progress,
    SpinnerColumn,
    TaskID,
    TextColumn,
    TimeElapsedColumn,
    TimeRemainingColumn,
)

from flighttrain import __version__
from flighttrain.api import check_ready, run_to_directory
from flighttrain.checks import check_times
from flighttrain.fitting.ripstitch import FitError
from flighttrain.modal.commands import add_modes_commands
from flighttrain.report.commands import add_report_command
from flighttrain.results.io import (
    OutputExistsError,
    ResultsWriteError,
    check_output_dir,
    prepare_output_dir,
)
from flighttrain.results.summary import format_summary, summarize
from flighttrain.scenario.load import ScenarioError, load_scenario, preset_text
from flighttrain.sweep.commands import add_sweep_commands
from flighttrain.wind.commands import add_wind_commands
from flighttrain.wind.series import WindError


class _Parser(argparse.ArgumentParser):
    """argparse, with a usage error as one line (exit 2) instead of usage plus error."""

    def error(self, message: str) -> NoReturn:
        where = self.prog.removeprefix("flighttrain").strip()
        head = f"flighttrain: error: {where}: " if where else "flighttrain: error: "
        self.exit(2, f"{head}{message} (see {self.prog} --help)\n")


class _Progress:
    """What a run shows on a terminal: a spinner while the numeric core compiles (first
    run after an install), then a progress bar once the run has taken `delay` s."""

    def __init__(
        self, t_end: float, enabled: bool, delay: float = 2.0, method: str = "bdf"
    ) -> None:
        from flighttrain.warmup import compile_message, core_is_compiled

        self.t_end = t_end
        self.enabled = enabled
        self.delay = delay
        self.start = time.perf_counter()
        self.bar: Progress | None = None
        self.task: TaskID | None = None
        self.spinner: Progress | None = None
        if not core_is_compiled(method):
            if enabled:
                self.spinner = Progress(
                    SpinnerColumn(),
                    TextColumn(compile_message(method)),
                    TimeElapsedColumn(),
                    transient=True,
                )
                self.spinner.add_task("compile", total=None)
                self.spinner.start()
            else:
                print(f"flighttrain: {compile_message(method)}...", file=sys.stderr, flush=True)

    def __call__(self, t: float) -> None:
        if self.spinner is not None:
            self.spinner.stop()
            self.spinner = None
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
        for p in (self.spinner, self.bar):
            if p is not None:
                p.stop()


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
    progress = _Progress(
        scenario.solver.t_end,
        enabled=not args.quiet and sys.stderr.isatty(),
        method=scenario.solver.method,
    )

    def figures(ds: xr.Dataset, out: Path) -> None:
        from flighttrain.plots.run import run_figures

        run_figures(ds, out, snapshot_times=args.snapshot_times)

    try:
        ds = run_to_directory(
            scenario, out, overwrite=args.overwrite, progress=progress,
            figures=None if args.no_plots else figures,
        )  # fmt: skip
    finally:
        progress.close()
    if args.report:
        from flighttrain.report.commands import write_run_report

        report, took = write_run_report(ds, out / "report.html", out)
    if not args.quiet:
        print(format_summary(summarize(ds)))
        if args.report:
            print(f"report in {report} ({report.stat().st_size / 1e6:.1f} MB, {took:.1f} s)")
        print(f"results in {out}/")
    if ds.attrs["status"] != "complete":
        print(f"flighttrain: run incomplete: {ds.attrs['message']}", file=sys.stderr)
        return 1
    return 0


def _one_line(text: str) -> str:
    return " ".join(text.split())


def _cmd_preset_list(args: argparse.Namespace) -> int:
    import tomllib

    from flighttrain.scenario.load import list_presets
    from flighttrain.sweep.spec import list_sweep_presets, read_sweep_text

    print("scenario presets (flighttrain run NAME; flighttrain preset show NAME > my.toml):")
    for name in list_presets():
        print(f"  {name:<26} {_one_line(tomllib.loads(preset_text(name)).get('description', ''))}")
    print("sweep presets (flighttrain sweep NAME -o DIR):")
    for name in list_sweep_presets():
        text, _ = read_sweep_text(name)
        print(f"  {name:<26} {_one_line(tomllib.loads(text).get('description', ''))}")
    return 0


def _cmd_preset_show(args: argparse.Namespace) -> int:
    from flighttrain.scenario.load import list_presets
    from flighttrain.sweep.spec import list_sweep_presets, read_sweep_text

    if args.name not in list_presets() and args.name in list_sweep_presets():
        print(read_sweep_text(args.name)[0], end="")
        return 0
    print(preset_text(args.name), end="")
    return 0


def _cmd_validate(args: argparse.Namespace) -> int:
    """Check the file and everything set up before integration: the compiled model, the
    initial (or float) state and the controller (a target above the camera, say)."""
    model = check_ready(load_scenario(args.scenario))
    print(f"{args.scenario}: valid scenario {model.scenario.name!r}")
    return 0


def _read_run(d: str, command: str) -> xr.Dataset:
    from flighttrain.report.commands import read_result

    ds: xr.Dataset = read_result(d, command)[0]
    return ds


def _cmd_compare(args: argparse.Namespace) -> int:
    from flighttrain.plots.compare import compare

    runs = {Path(d).name: _read_run(d, "compare") for d in args.runs}
    out = prepare_output_dir(Path(args.output), args.overwrite)
    compare(runs, out / "compare.png")
    for name, ds in runs.items():
        s = summarize(ds)
        body = s.headline_body or "-"
        print(
            f"{name:<24} {body}: max swing {s.max_swing_deg:7.2f} deg, "
            f"residual {s.residual_swing_deg:7.2f} deg"
        )
    print(f"figure in {out}/compare.png")
    return 0


def _cmd_summary(args: argparse.Namespace) -> int:
    print(format_summary(summarize(_read_run(args.run, "summary"))))
    return 0


def _cmd_export(args: argparse.Namespace) -> int:
    from flighttrain.results.export import export_csv

    ds = _read_run(args.run, "export")
    run_dir = Path(args.run) if Path(args.run).is_dir() else Path(args.run).parent
    out = prepare_output_dir(Path(args.output or run_dir / args.format), args.overwrite)
    files = export_csv(ds, out)
    for f in files:
        print(f)
    return 0


def _cmd_warmup(args: argparse.Namespace) -> int:
    from flighttrain.warmup import TYPICAL_COMPILE_S, cache_dir, core_is_compiled, warm_up

    if core_is_compiled():
        print("numeric core already compiled; checking every kind of run loads it:")
    else:
        print(
            f"compiling the numeric core (once per install, about {TYPICAL_COMPILE_S} s "
            "on 2 cores); later runs start in about 2 s:",
            flush=True,
        )
    total = warm_up(lambda name, dt: print(f"  {name:<22} {dt:6.1f} s", flush=True))
    print(f"done in {total:.1f} s; compiled code in {cache_dir()}")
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


_OVERWRITE = "replace the files of an existing output directory"


def _add_run(sub: "argparse._SubParsersAction[_Parser]") -> None:
    r = sub.add_parser("run", help="run a scenario file or preset", description=_RUN_DOC)
    r.add_argument("scenario", metavar="FILE|PRESET", help="scenario TOML file or preset name")
    r.add_argument("-o", "--output", metavar="DIR", help="output directory (default out/NAME)")
    r.add_argument("--no-plots", action="store_true", help="write result.nc only, no figures")
    r.add_argument(
        "--report", action="store_true", help="also write DIR/report.html (docs/report.md)"
    )
    r.add_argument(
        "--ripstitch",
        metavar="BODY",
        help="insert a ripstitch and a ring above BODY (docs/ripstitch.md)",
    )
    r.add_argument(
        "--snapshot-times",
        type=_times,
        metavar="T1,T2,...",
        help="times [s] of the x-z snapshots (default: 9 evenly spaced)",
    )
    r.add_argument("--quiet", action="store_true", help="print nothing but errors")
    r.add_argument("--overwrite", action="store_true", help=_OVERWRITE)
    r.set_defaults(func=_cmd_run)


_RUN_DOC = """Run a scenario; write DIR/result.nc, DIR/scenario.toml and the figures, and
print the summary (events, peak tensions, swing per body, pointing error)."""


def _add_results_commands(sub: "argparse._SubParsersAction[_Parser]") -> None:
    c = sub.add_parser(
        "compare",
        help="plot the variables several runs have in common",
        description="Plot the variables that every run has, on shared axes (compare.png).",
    )
    c.add_argument("runs", nargs="+", metavar="DIR", help="run directories (each with result.nc)")
    c.add_argument("-o", "--output", required=True, metavar="OUT", help="folder of compare.png")
    c.add_argument("--overwrite", action="store_true", help=_OVERWRITE)
    c.set_defaults(func=_cmd_compare)
    s = sub.add_parser(
        "summary",
        help="print the summary of a saved run",
        description="Print what `run` printed, from a saved result.nc.",
    )
    s.add_argument("run", metavar="DIR|FILE", help="run directory or its result.nc")
    s.set_defaults(func=_cmd_summary)
    e = sub.add_parser(
        "export",
        help="export a saved run as CSV, one file per variable group",
        description="One CSV per group of variables that share dimensions, units in the "
        "header: time.csv, time_node_axis.csv, time_link.csv, ... (docs/results.md).",
    )
    e.add_argument("run", metavar="DIR|FILE", help="run directory or its result.nc")
    e.add_argument("--format", choices=["csv"], default="csv", help="file format (csv)")
    e.add_argument("-o", "--output", metavar="OUT", help="output folder (default DIR/csv)")
    e.add_argument("--overwrite", action="store_true", help=_OVERWRITE)
    e.set_defaults(func=_cmd_export)


def _add_preset(sub: "argparse._SubParsersAction[_Parser]") -> None:
    pr = sub.add_parser("preset", help="list the presets or print one as TOML")
    pr_sub = pr.add_subparsers(dest="action", required=True, metavar="{list,show}")
    pl = pr_sub.add_parser("list", help="scenario and sweep presets, one line each")
    pl.set_defaults(func=_cmd_preset_list)
    ps = pr_sub.add_parser("show", help="print a preset's TOML (a file `run` accepts unchanged)")
    ps.add_argument("name", metavar="NAME", help="preset name (see `flighttrain preset list`)")
    ps.set_defaults(func=_cmd_preset_show)


def _parser() -> argparse.ArgumentParser:
    p = _Parser(prog="flighttrain", description=__doc__)
    p.add_argument("--version", action="version", version=f"flighttrain {__version__}")
    sub = p.add_subparsers(dest="command", required=True, metavar="COMMAND")
    _add_run(sub)
    _add_preset(sub)
    v = sub.add_parser(
        "validate",
        help="check a scenario file without running it",
        description="Check a scenario: the schema, the compiled model, the initial state, "
        "the controller. One line and exit 2 on the first problem.",
    )
    v.add_argument("scenario", metavar="FILE|PRESET", help="scenario TOML file or preset name")
    v.set_defaults(func=_cmd_validate)
    _add_results_commands(sub)
    w = sub.add_parser(
        "warmup",
        help="compile the numeric core now, with progress (make demo runs it)",
        description="Compile the numeric core once, visibly, so that the first run starts "
        "at once (the compile is cached on disk).",
    )
    w.set_defaults(func=_cmd_warmup)
    rs = sub.add_parser("ripstitch", help="ripstitch tools: fit the law to a measured pull")
    rs_sub = rs.add_subparsers(dest="action", required=True, metavar="{fit}")
    rf = rs_sub.add_parser("fit", help="fit f_min, f_max, dx_stitch (and damping) to a CSV")
    rf.add_argument("file", help="CSV with elongation_m, force_N [, elongation_rate_m_s]")
    rf.add_argument("-o", "--output", help="output directory (default out/STEM-fit)")
    rf.add_argument("--overwrite", action="store_true", help=_OVERWRITE)
    rf.set_defaults(func=_cmd_ripstitch)
    add_wind_commands(sub)
    add_sweep_commands(sub)
    add_modes_commands(sub)
    add_report_command(sub)
    return p


def main(argv: list[str] | None = None) -> int:
    """Entry point of the `flighttrain` command."""
    from flighttrain.sweep.commands import sweep_argv

    try:
        args = _parser().parse_args(sweep_argv(sys.argv[1:] if argv is None else argv))
    except SystemExit as stop:  # --help, --version, or a usage error (one line, 2)
        return int(stop.code or 0)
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
