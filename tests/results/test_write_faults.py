"""Write faults, injected for real: a file-size limit (RLIMIT_FSIZE in a child process),
a full disk (a 256-kB tmpfs, where the machine lets us mount one), a writer killed while
writing (SIGKILL) and an output whose parent is a file. A failed write says what failed
in one line (exit 1), leaves no partial file and keeps the computed run where it can;
a refused run leaves an existing output folder exactly as it was."""

import os
import signal
import subprocess
import sys
from collections.abc import Iterator
from pathlib import Path

import pytest
import xarray as xr

from flighttrain.cli import main
from flighttrain.scenario.load import preset_text

#: 20 s of descent-fast at 50 Hz: 1001 samples, a result.nc of about 0.9 MB
SAMPLES = 1001
#: far below that file, far above the scenario text
LIMIT = 200_000


def _scenario(tmp_path: Path) -> Path:
    f = tmp_path / "s.toml"
    f.write_text(preset_text("descent-fast").replace("t_end = 200.0", "t_end = 20.0"))
    return f


def _tree(root: Path) -> dict[str, bytes]:
    return {str(p.relative_to(root)): p.read_bytes() for p in root.rglob("*") if p.is_file()}


#: the command with its file-size limit set first (in the child itself: preexec_fn is
#: not safe in a test process that runs threads)
LIMITED = f"""
import resource, sys
resource.setrlimit(resource.RLIMIT_FSIZE, ({LIMIT}, {LIMIT}))
from flighttrain.__main__ import main
sys.exit(main())
"""


def _failed_run(tmp_path: Path, out: Path, spare: Path, limited: bool = False) -> list[str]:
    """`flighttrain run` in a child process (under the file-size limit if `limited`) with
    TMPDIR = `spare`: it must exit 1 with one line and no traceback; its stderr lines."""
    spare.mkdir()
    argv = ["run", str(_scenario(tmp_path)), "-o", str(out), "--quiet", "--no-plots"]
    proc = subprocess.run(
        [sys.executable, *(["-c", LIMITED] if limited else ["-m", "flighttrain"]), *argv],
        capture_output=True,
        text=True,
        timeout=300,
        env={**os.environ, "TMPDIR": str(spare)},
    )
    assert proc.returncode == 1
    lines = proc.stderr.strip().splitlines()
    assert len(lines) == 1 and "Traceback" not in proc.stderr, proc.stderr
    return lines


def test_a_file_size_limit_is_one_line_exit_1_and_no_partial_file(tmp_path: Path) -> None:
    out, spare = tmp_path / "out", tmp_path / "tmp"
    lines = _failed_run(tmp_path, out, spare, limited=True)
    assert f"writing {str(out / 'result.nc')!r} failed" in lines[0]
    assert "it needs 9" in lines[0] and "the file size limit (ulimit -f) is 200 kB" in lines[0]
    assert "no partial file is left" in lines[0]
    # the same limit holds in TMPDIR: the message says the run could not be kept there
    assert f"could not be kept in {str(spare)!r} either" in lines[0]
    assert list(out.iterdir()) == [] and list(spare.iterdir()) == []


@pytest.fixture
def small_disk(tmp_path: Path) -> Iterator[Path]:
    """A 256-kB tmpfs (root and a kernel that allows it, else the test is skipped)."""
    disk = tmp_path / "disk"
    disk.mkdir()
    mounted = subprocess.run(
        ["mount", "-t", "tmpfs", "-o", "size=256k", "tmpfs", str(disk)], capture_output=True
    )
    if mounted.returncode != 0:
        pytest.skip(f"cannot mount a tmpfs here: {mounted.stderr.decode().strip()}")
    try:
        yield disk
    finally:
        subprocess.run(["umount", str(disk)], check=True)


def test_a_full_disk_keeps_the_run_in_tmpdir(small_disk: Path, tmp_path: Path) -> None:
    out, spare = small_disk / "out", tmp_path / "tmp"
    lines = _failed_run(tmp_path, out, spare)
    # 256 KiB: 262 kB in the message's powers of 1000
    assert "it needs 9" in lines[0] and "the disk holding it has 262 kB free" in lines[0]
    assert "the run is kept in" in lines[0]
    assert list(out.iterdir()) == []  # no result.nc.part on the full disk
    (kept,) = spare.glob("flighttrain-descent-fast-*.nc")
    assert str(kept) in lines[0]
    ds = xr.load_dataset(kept)
    assert ds.sizes["time"] == SAMPLES and ds.attrs["status"] == "complete"


def test_the_api_hands_back_the_run_a_full_disk_refused(
    small_disk: Path, tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    import tempfile

    from flighttrain.api import run_to_directory
    from flighttrain.results.io import ResultsWriteError

    spare = tmp_path / "spare"
    spare.mkdir()
    monkeypatch.setattr(tempfile, "tempdir", str(spare))  # where the run is kept
    with pytest.raises(ResultsWriteError) as info:
        run_to_directory(_scenario(tmp_path), small_disk / "out")
    # nothing left on the full disk, and no file held open there (the umount of the
    # fixture fails on a busy file system)
    assert sorted(p.name for p in small_disk.rglob("*")) == ["out"]
    assert not [
        fd for fd in os.listdir("/proc/self/fd") if str(small_disk) in _link(f"/proc/self/fd/{fd}")
    ]
    # the run is in memory, whole, and kept in the spare folder
    assert info.value.dataset.sizes["time"] == SAMPLES
    assert info.value.kept is not None and info.value.kept.parent == spare
    assert xr.load_dataset(info.value.kept).sizes["time"] == SAMPLES


def _link(path: str) -> str:
    try:
        return os.readlink(path)
    except OSError:
        return ""


def test_a_writer_killed_mid_write_leaves_a_part_file_the_next_run_names(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """The child writes result.nc.part and is killed (SIGKILL, nothing can clean up)
    as it renames it into place; the next run names the leftover and refuses the folder until
    --overwrite, which removes it."""
    child = """
import os, pathlib, signal, sys
from flighttrain.cli import main
def killed(self, target):
    os.kill(os.getpid(), signal.SIGKILL)
pathlib.Path.replace = killed
sys.exit(main(sys.argv[1:]))
"""
    out = tmp_path / "out"
    f = _scenario(tmp_path)
    argv = ["run", str(f), "-o", str(out), "--quiet", "--no-plots"]
    proc = subprocess.run([sys.executable, "-c", child, *argv], capture_output=True, timeout=300)
    assert proc.returncode == -signal.SIGKILL
    assert [p.name for p in out.iterdir()] == ["result.nc.part"]
    assert main(argv) == 2
    err = capsys.readouterr().err.strip()
    assert "holds 'result.nc.part'" in err and "stopped while writing" in err
    assert main([*argv, "--overwrite"]) == 0
    assert sorted(p.name for p in out.iterdir()) == ["result.nc", "scenario.toml"]


def test_a_refused_run_leaves_an_earlier_run_exactly_as_it_was(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], monkeypatch: pytest.MonkeyPatch
) -> None:
    out = tmp_path / "out"
    f = _scenario(tmp_path)
    short = f.read_text().replace("t_end = 20.0", "t_end = 0.5")
    f.write_text(short)
    assert main(["run", str(f), "-o", str(out), "--quiet"]) == 0
    before = _tree(out)
    assert {"result.nc", "scenario.toml", "time_histories.png"} <= set(before)
    import flighttrain.api as api

    def never(*args: object, **kwargs: object) -> None:
        raise AssertionError("a refused run must not integrate")

    monkeypatch.setattr(api, "integrate", never)
    for bad in ("mass = 5.0", "segments = 20", "t_end = 0.5"):
        value = {"mass = 5.0": "mass = nan", "segments = 20": 'segments = "20"'}.get(
            bad, "t_end = 1e7"
        )
        f.write_text(short.replace(bad, value, 1))
        assert main(["run", str(f), "-o", str(out), "--overwrite", "--quiet"]) == 2
        assert _tree(out) == before
    capsys.readouterr()


def test_an_output_whose_parent_is_a_file_is_refused_before_the_run(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], monkeypatch: pytest.MonkeyPatch
) -> None:
    import flighttrain.api as api

    def never(*args: object, **kwargs: object) -> None:
        raise AssertionError("the output was found unusable only after the run")

    monkeypatch.setattr(api, "integrate", never)
    (tmp_path / "notes.txt").write_text("mine\n")
    code = main(["run", "descent-fast", "-o", str(tmp_path / "notes.txt" / "out")])
    assert code == 2
    assert f"{str(tmp_path / 'notes.txt')!r} is a file" in capsys.readouterr().err
    assert (tmp_path / "notes.txt").read_text() == "mine\n"
