"""Running a sweep: on a local Dask cluster (processes, one per core), on an existing
cluster given by its scheduler address, or serially in this process.

Every record is written to the store as it arrives, so a kill loses at most the cases
that were running. Rerunning on the same directory skips finished cases (status
complete or incomplete) and retries failed ones only when asked.

A sweep that is refused leaves nothing behind: the file, every case's scenario and run
size, the user metrics and the cluster (its scheduler reached) are all checked before
the sweep directory is created.
"""

import contextlib
import logging
import os
from collections.abc import Callable, Iterator
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any

import pandas as pd

from flighttrain.errors import ScenarioError
from flighttrain.scenario.load import parse_scenario
from flighttrain.scenario.preflight import check_scenario, environment_range
from flighttrain.sweep.cases import Case, expand, resolve_base
from flighttrain.sweep.metrics import MetricError, extra_metric
from flighttrain.sweep.spec import SweepError, SweepSpec, load_sweep_text, read_sweep_text
from flighttrain.sweep.store import CaseStore, fingerprint
from flighttrain.sweep.worker import Task, failed_record, run_case

if TYPE_CHECKING:
    from distributed import Client

#: fold the per-case parts into the table after this many new records (bounds the
#: number of small files while keeping each finished case on disk at once)
CONSOLIDATE_EVERY = 256
#: how long to wait for a --scheduler to answer [s]
SCHEDULER_TIMEOUT = 5.0
#: most local worker processes per core: beyond, they only compete for memory
MAX_WORKERS_PER_CORE = 4

Record = dict[str, Any]


@dataclass(frozen=True)
class Sweep:
    """A loaded sweep: the file, its resolved base scenario and every validated case."""

    spec: SweepSpec
    text: str
    base: dict[str, Any]
    cases: list[Case]

    def manifest(self) -> dict[str, Any]:
        """What the sweep directory records about the sweep; its fingerprint changes
        with any case's scenario, seed or parameters, or with the metric options."""
        cases = [(c.index, c.seed, c.params, c.scenario) for c in self.cases]
        return {
            "name": self.spec.name,
            "n_cases": len(self.cases),
            "seed": self.spec.seed,
            "samples": self.spec.samples,
            "grid": [g.path for g in self.spec.grid],
            "dispersion": [d.path for d in self.spec.dispersion],
            "extra_metrics": [m.name for m in self.spec.metrics.extra],
            "fingerprint": fingerprint([cases, self.spec.metrics.model_dump(mode="json")]),
        }


@dataclass(frozen=True)
class Outcome:
    """How a sweep command went."""

    total: int
    skipped: int
    ran: int
    table: pd.DataFrame

    def count(self, status: str) -> int:
        """Cases of the table with this status."""
        return 0 if self.table.empty else int((self.table["status"] == status).sum())


def _check_strength(spec: SweepSpec, base: dict[str, Any]) -> None:
    links = [it["name"] for it in base["train"] if it["type"] in ("tether", "ripstitch")]
    for name in spec.metrics.strength:
        if name not in links:
            raise SweepError(f"metrics.strength: {name!r} names no link of the train ({links})")


def _check_cases(cases: list[Case]) -> None:
    """Each case's run size and altitude range (scenario.preflight), as a single run of
    it would be checked; the message names the case and its parameters. A file a case
    names (a wind series) is read when the case runs: one that is missing makes that
    case fail, recorded, and the others run."""
    ranges: dict[str, tuple[float, float]] = {}

    def env_range(name: str) -> tuple[float, float]:
        if name not in ranges:
            ranges[name] = environment_range(name)
        return ranges[name]

    for c in cases:
        try:
            check_scenario(parse_scenario(c.scenario), env_range, files=False)
        except ScenarioError as err:
            where = ", ".join(f"{p} = {v!r}" for p, v in c.params.items())
            head = f"case {c.index}" + (f" ({where})" if where else "")
            raise SweepError(f"{head}: {err}") from None


def load_sweep(path_or_preset: str | Path) -> Sweep:
    """Read, validate and expand a sweep file or preset; SweepError (one line) on any
    bad path, value, dispersion or grid, before anything runs."""
    text, folder = read_sweep_text(path_or_preset)
    spec = load_sweep_text(text, source=f"sweep file {str(path_or_preset)!r}")
    base = resolve_base(spec, folder)
    _check_strength(spec, base)
    cases = expand(spec, base)
    _check_cases(cases)
    return Sweep(spec, text, base, cases)


def check_extra_metrics(sweep: Sweep) -> None:
    """Compute the user metrics on a two-sample run of the first case, so that a wrong
    variable, dimension or label is bad input, not a failure of every case."""
    if not sweep.spec.metrics.extra or not sweep.cases:
        return
    from flighttrain.api import simulate
    from flighttrain.scenario.load import parse_scenario
    from flighttrain.sweep.paths import set_path

    first = sweep.cases[0].scenario
    short = set_path(first, "solver.t_end", 2.0 / float(first["solver"]["output_rate"]))
    try:
        ds = simulate(parse_scenario(short))
    except Exception:  # the case itself will report what is wrong with it
        return
    for m in sweep.spec.metrics.extra:
        try:
            extra_metric(ds, m)
        except MetricError as err:
            raise SweepError(f"metrics.extra: {err}") from None


def _todo(sweep: Sweep, store: CaseStore, retry_failed: bool) -> list[Case]:
    done = store.records()
    if done.empty:
        return list(sweep.cases)
    status = dict(zip(done["case"].astype(int), done["status"], strict=True))
    keep = {"complete", "incomplete"} if retry_failed else {"complete", "incomplete", "failed"}
    return [c for c in sweep.cases if status.get(c.index) not in keep]


def run_serial(tasks: list[Task], on_record: Callable[[Record], None]) -> None:
    """Run the tasks one after the other in this process."""
    for t in tasks:
        on_record(run_case(t))


def run_dask(tasks: list[Task], on_record: Callable[[Record], None], client: "Client") -> None:
    """Run the tasks on a Dask cluster, handing each record over as it finishes. A task
    whose worker died more often than the scheduler allows is recorded failed."""
    from distributed import as_completed

    futures = client.map(run_case, tasks, pure=False)
    by_key = {f.key: t for f, t in zip(futures, tasks, strict=True)}
    for fut in as_completed(futures):
        task = by_key.pop(fut.key)
        try:
            record = fut.result()
        except Exception as err:  # KilledWorker and the like: the case failed
            record = failed_record(task.case, err)
        fut.release()
        on_record(record)


@contextlib.contextmanager
def dask_client(scheduler: str | None, workers: int | None) -> Iterator["Client"]:
    """A client of the cluster at `scheduler`, or of a new local cluster of `workers`
    single-threaded worker processes (default: one per core)."""
    from distributed import Client, LocalCluster

    if scheduler is not None:
        try:
            client = Client(scheduler, timeout=SCHEDULER_TIMEOUT)
        except (OSError, ValueError, TypeError) as err:
            why = (str(err).strip().splitlines() or [type(err).__name__])[0]
            raise SweepError(
                f"--scheduler {scheduler!r}: no Dask scheduler answered within "
                f"{SCHEDULER_TIMEOUT:g} s ({why})"
            ) from None
        with client:
            yield client
        return
    n = workers or os.cpu_count() or 1
    with (
        LocalCluster(
            n_workers=n,
            threads_per_worker=1,
            processes=True,
            dashboard_address=":0",  # the metrics server on a free port; no bokeh needed
            silence_logs=logging.ERROR,
        ) as cluster,
        Client(cluster) as client,
    ):
        yield client


def run_sweep(
    sweep: Sweep,
    out: Path,
    *,
    serial: bool = False,
    scheduler: str | None = None,
    workers: int | None = None,
    retry_failed: bool = False,
    netcdf: bool = False,
    on_start: Callable[[int, int], None] | None = None,
    on_record: Callable[[Record], None] | None = None,
) -> Outcome:
    """Run (or resume) `sweep` into directory `out`.

    `on_start(total, to_run)` is called once the directory is open and `on_record`
    with each record as it is stored (a progress bar hooks in there). Bad input, a
    directory that holds something else and an unreachable scheduler raise SweepError
    before `out` is created or changed.
    """
    _check_workers(workers)
    manifest = sweep.manifest()
    store = CaseStore(out).check(manifest)
    todo = _todo(sweep, store, retry_failed)
    if todo:
        check_extra_metrics(sweep)
    with contextlib.ExitStack() as stack:
        client = None
        if todo and not serial:  # connected (or started) before anything is written
            client = stack.enter_context(dask_client(scheduler, workers))
        store.open(manifest, sweep.text)
        if on_start is not None:
            on_start(len(sweep.cases), len(todo))
        table = _run(sweep, store, todo, client, netcdf, on_record)
    return Outcome(len(sweep.cases), len(sweep.cases) - len(todo), len(todo), table)


def _check_workers(workers: int | None) -> None:
    cores = os.cpu_count() or 1
    if workers is not None and not 1 <= workers <= MAX_WORKERS_PER_CORE * cores:
        raise SweepError(
            f"--workers {workers}: expected 1 to {MAX_WORKERS_PER_CORE * cores} "
            f"({MAX_WORKERS_PER_CORE} per core on this machine's {cores})"
        )


def _run(
    sweep: Sweep,
    store: CaseStore,
    todo: list[Case],
    client: "Client | None",
    netcdf: bool,
    on_record: Callable[[Record], None] | None,
) -> pd.DataFrame:
    """Run the cases `todo` into the open `store` (serially without a client); return
    the consolidated table."""
    out = store.root
    parameters = sweep.spec.parameters
    nc_dir = None
    if netcdf:
        nc_dir = out / "netcdf"
        nc_dir.mkdir(exist_ok=True)
    tasks = [Task(c, sweep.spec.metrics, None if nc_dir is None else str(nc_dir)) for c in todo]
    pending = 0

    def store_record(record: Record) -> None:
        nonlocal pending
        store.append(record)
        pending += 1
        if pending >= CONSOLIDATE_EVERY:
            store.consolidate(parameters)
            pending = 0
        if on_record is not None:
            on_record(record)

    try:
        if client is None:
            run_serial(tasks, store_record)
        else:
            run_dask(tasks, store_record, client)
    finally:
        table = store.consolidate(parameters)
    return table
