"""The sweep on a real local Dask cluster of two worker processes: equal to the serial
run case by case; complete despite a worker killed mid-sweep; a killed sweep process
resumed to the same table; a case that raises recorded failed."""

import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from flighttrain.sweep.runner import load_sweep, run_sweep
from flighttrain.sweep.store import PARTS
from flighttrain.wind.series import WindSeries, write_csv
from sweep.sweep_helpers import N_CASES, write_sweep


def test_parallel_equals_serial_case_by_case(
    sweep_file: Path, serial_table: pd.DataFrame, cluster: str, tmp_path: Path
) -> None:
    outcome = run_sweep(load_sweep(sweep_file), tmp_path / "par", scheduler=cluster)
    assert outcome.ran == N_CASES and len(serial_table) == N_CASES
    assert (serial_table["status"] == "complete").all()
    # same scenario, same seed, same code: the same floats, wherever the case ran
    pd.testing.assert_frame_equal(outcome.table, serial_table, check_exact=True)
    # and the seeds really differ case to case (the turbulence is not one realisation)
    assert serial_table["seed"].nunique() == N_CASES


def test_worker_killed_mid_sweep_still_completes_every_case(
    sweep_file: Path, serial_table: pd.DataFrame, cluster: str, tmp_path: Path
) -> None:
    from distributed import Client

    with Client(cluster) as client:
        pids = list(client.run(os.getpid).values())
    killed: list[int] = []

    def kill_one(record: dict) -> None:
        if not killed:  # after the first case is stored, kill a worker mid-case
            os.kill(pids[0], signal.SIGKILL)
            killed.append(pids[0])

    outcome = run_sweep(
        load_sweep(sweep_file), tmp_path / "kill", scheduler=cluster, on_record=kill_one
    )
    assert killed
    assert outcome.ran == N_CASES
    pd.testing.assert_frame_equal(outcome.table, serial_table, check_exact=True)


def test_killed_sweep_process_resumes_to_the_same_table(
    sweep_file: Path, serial_table: pd.DataFrame, cluster: str, tmp_path: Path
) -> None:
    out = tmp_path / "resume"
    cmd = [sys.executable, "-m", "flighttrain.cli", "sweep", str(sweep_file), "-o", str(out)]
    proc = subprocess.Popen([*cmd, "--scheduler", cluster, "--quiet"], start_new_session=True)
    parts = out / PARTS
    deadline = time.monotonic() + 60.0
    while time.monotonic() < deadline and proc.poll() is None:
        if parts.is_dir() and len(list(parts.glob("*.parquet"))) >= 3:
            break
        time.sleep(0.005)
    os.killpg(proc.pid, signal.SIGKILL)  # the whole process group, as a power cut would
    proc.wait()
    assert proc.returncode == -signal.SIGKILL
    outcome = run_sweep(load_sweep(sweep_file), out, scheduler=cluster)
    assert 3 <= outcome.skipped < N_CASES  # finished cases kept, the rest run now
    assert outcome.skipped + outcome.ran == N_CASES
    pd.testing.assert_frame_equal(outcome.table, serial_table, check_exact=True)
    assert not list(parts.glob("*"))  # folded into cases.parquet
    on_disk = pd.read_parquet(out / "cases.parquet")
    pd.testing.assert_frame_equal(on_disk, serial_table, check_exact=True)


def test_case_that_raises_is_recorded_failed_and_the_others_run(
    cluster: str, tmp_path: Path
) -> None:
    good = tmp_path / "gust.csv"
    t = np.arange(0.0, 5.0, 0.1)
    write_csv(WindSeries(t, np.full(t.size, 2.0)), good)
    missing = tmp_path / "missing.csv"
    f = tmp_path / "raises.toml"
    f.write_text(
        'name = "raises"\nbase = "pointing-tether-length"\n'
        '[set]\n"solver.t_end" = 1.0\n'
        f'[[grid]]\npath = "wind.series"\nvalues = ["{good}", "{missing}", "{good}"]\n'
    )
    out = tmp_path / "out"
    outcome = run_sweep(load_sweep(f), out, scheduler=cluster)
    status = outcome.table.set_index("case")["status"].to_dict()
    assert status == {0: "complete", 1: "failed", 2: "complete"}
    row = outcome.table.iloc[1]
    assert row["message"].startswith("WindError: ") and str(missing) in row["message"]
    assert row["flag_integration_failure"] and np.isnan(row["max_swing_deg"])
    # rerun: finished cases are skipped, the failed one too unless asked
    assert run_sweep(load_sweep(f), out, scheduler=cluster).ran == 0
    again = run_sweep(load_sweep(f), out, scheduler=cluster, retry_failed=True)
    assert again.ran == 1 and again.count("failed") == 1
    pd.testing.assert_frame_equal(again.table, outcome.table, check_exact=True)


@pytest.mark.parametrize("workers", [2])
def test_cli_runs_its_own_local_cluster_and_reports(
    workers: int, serial_table: pd.DataFrame, tmp_path: Path
) -> None:
    from flighttrain.cli import main

    f = write_sweep(tmp_path)
    out = tmp_path / "cli"
    assert main(["sweep", str(f), "-o", str(out), "--workers", str(workers), "--quiet"]) == 0
    pd.testing.assert_frame_equal(
        pd.read_parquet(out / "cases.parquet"), serial_table, check_exact=True
    )
    assert main(["sweep", "report", str(out), "--quiet"]) == 0
    assert (out / "report" / "summary.txt").is_file()
