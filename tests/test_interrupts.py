"""Ctrl-C at chosen moments of `flighttrain run`, each a real SIGINT to a real process
(flighttrain.interrupts): at start-up one line and exit 130, nothing written; once the
integration has begun the samples so far written, marked incomplete, exit 1.

The moments are chosen by wrapping one function of the package in the child process so
that it signals its own process as it starts (`os.kill(os.getpid(), SIGINT)`, delivered
before the function's first line runs), or, mid-integration, by the parent once the
child says it has begun integrating.
"""

import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest
import xarray as xr

from flighttrain.scenario.load import preset_text

#: wraps module.function so that calling it first sends SIGINT to this process
CHILD = """
import os, signal, sys
import importlib, importlib.util
from flighttrain.cli import main

parts = sys.argv[1].split(".")
k = max(i for i in range(1, len(parts)) if importlib.util.find_spec(".".join(parts[:i])))
owner = importlib.import_module(".".join(parts[:k]))
for part in parts[k:-1]:
    owner = getattr(owner, part)
name = parts[-1]
real = getattr(owner, name)

def signalled(*args, **kwargs):
    os.kill(os.getpid(), signal.SIGINT)
    return real(*args, **kwargs)

setattr(owner, name, signalled)
sys.exit(main(sys.argv[2:]))
"""
#: 0.5 s at 50 Hz: the output grid 0, 0.02, ..., 0.5
SAMPLES = 26


def _scenario(tmp_path: Path) -> Path:
    f = tmp_path / "short.toml"
    f.write_text(preset_text("descent-fast").replace("t_end = 200.0", "t_end = 0.5"))
    return f


def _run_signalled(target: str, tmp_path: Path, out: Path) -> subprocess.CompletedProcess[str]:
    argv = ["run", str(_scenario(tmp_path)), "-o", str(out), "--quiet", "--no-plots"]
    return subprocess.run(
        [sys.executable, "-c", CHILD, target, *argv],
        capture_output=True,
        text=True,
        timeout=300,
    )


@pytest.mark.parametrize(
    ("target", "stage"),
    [
        ("flighttrain.api.build_dataset", "built"),
        ("xarray.Dataset.to_netcdf", "written"),
    ],
    ids=["while-the-dataset-is-built", "while-the-file-is-written"],
)
def test_ctrl_c_after_integration_keeps_every_sample_marked_incomplete(
    target: str, stage: str, tmp_path: Path
) -> None:
    out = tmp_path / "out"
    proc = _run_signalled(target, tmp_path, out)
    assert proc.returncode == 1, proc.stderr
    lines = proc.stderr.strip().splitlines()
    assert len(lines) == 1 and "Traceback" not in proc.stderr
    assert lines[0].startswith("flighttrain: run incomplete: interrupted by the user")
    ds = xr.load_dataset(out / "result.nc")
    assert ds.sizes["time"] == SAMPLES
    assert ds.attrs["status"] == "incomplete"
    assert f"while the results were {stage}" in ds.attrs["message"]
    assert (out / "scenario.toml").is_file()
    assert not list(out.glob("*.part"))


def test_ctrl_c_while_the_model_is_built_is_one_line_exit_130(tmp_path: Path) -> None:
    out = tmp_path / "out"
    proc = _run_signalled("flighttrain.api.build_model", tmp_path, out)
    assert proc.returncode == 130
    assert proc.stderr.strip() == "flighttrain: interrupted"
    assert not out.exists()


def test_ctrl_c_while_the_libraries_load_is_one_line_exit_130(tmp_path: Path) -> None:
    """The parent's SIGINT 0.3 s after the start: the command is still importing numpy,
    xarray and numba (a fresh `import flighttrain.cli` takes over a second here)."""
    out = tmp_path / "out"
    argv = [sys.executable, "-m", "flighttrain", "run", "descent-fast", "-o", str(out), "--quiet"]
    proc = subprocess.Popen(argv, stderr=subprocess.PIPE, text=True)
    time.sleep(0.3)
    proc.send_signal(signal.SIGINT)
    _, err = proc.communicate(timeout=120)
    assert proc.returncode == 130, err
    assert err.strip() == "flighttrain: interrupted"
    assert not out.exists()


@pytest.mark.slow
def test_ctrl_c_mid_integration_writes_the_samples_so_far(tmp_path: Path) -> None:
    """The parent's SIGINT 1 s after the child reports that integration has begun (a
    300-s Mars deployment takes far longer): the run stops at the next output time and
    its samples are written."""
    out = tmp_path / "out"
    # announced from the first segment, where the driver's Ctrl-C handler is in place
    # (announced before the call, a loaded machine can deliver the signal before it)
    child = """
import sys
from flighttrain.cli import main
from flighttrain.sim import driver
real = driver._Integration.segment
def announced(self):
    if not getattr(announced, "done", False):
        announced.done = True
        print("integrating", flush=True)
    return real(self)
driver._Integration.segment = announced
sys.exit(main(sys.argv[1:]))
"""
    text = preset_text("mars-deployment").replace("t_end = 1500.0", "t_end = 300.0")
    (tmp_path / "m.toml").write_text(text)
    argv = ["run", str(tmp_path / "m.toml"), "-o", str(out), "--quiet", "--no-plots"]
    proc = subprocess.Popen(
        [sys.executable, "-c", child, *argv],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
    )
    assert proc.stdout is not None
    assert proc.stdout.readline().strip() == "integrating"
    time.sleep(1.0)
    proc.send_signal(signal.SIGINT)
    _, err = proc.communicate(timeout=300)
    assert proc.returncode == 1, err
    assert err.strip().startswith("flighttrain: run incomplete: interrupted by the user at t = ")
    ds = xr.load_dataset(out / "result.nc")
    assert ds.attrs["status"] == "incomplete"
    t_stop = float(ds.attrs["message"].split("t = ")[1].split(" s")[0])
    # 20 Hz output: every sample up to the stop, none after it
    assert 0.0 < t_stop < 300.0
    assert ds.sizes["time"] == int(t_stop * 20.0 + 1e-9) + 1


def test_the_api_marks_a_run_interrupted_while_its_dataset_is_built(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    """In this process: SIGINT raised on entering build_dataset is recorded, not raised,
    and the returned run is complete in its samples but marked incomplete."""
    import flighttrain
    import flighttrain.api as api

    real = api.build_dataset

    def signalled(*args: object, **kwargs: object) -> xr.Dataset:
        os.kill(os.getpid(), signal.SIGINT)
        return real(*args, **kwargs)  # type: ignore[arg-type]

    monkeypatch.setattr(api, "build_dataset", signalled)
    sc = flighttrain.load_scenario("descent-fast")
    sc = sc.model_copy(update={"solver": sc.solver.model_copy(update={"t_end": 0.5})})
    ds = api.simulate(sc)
    assert ds.sizes["time"] == SAMPLES
    assert ds.attrs["status"] == "incomplete"
    assert "interrupted by the user after the integration" in ds.attrs["message"]
    assert signal.getsignal(signal.SIGINT) is signal.default_int_handler
