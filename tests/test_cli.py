"""The command line: exit codes, one-line errors, results never overwritten silently."""

import argparse
from pathlib import Path

import pytest
import xarray as xr

from flighttrain.cli import main
from flighttrain.scenario.load import preset_text


def _short_scenario(tmp_path: Path, t_end: float = 0.5) -> Path:
    text = preset_text("descent-fast").replace("t_end = 200.0", f"t_end = {t_end}")
    f = tmp_path / "short.toml"
    f.write_text(text)
    return f


def test_bad_input_exits_2_with_one_line(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    f = tmp_path / "bad.toml"
    f.write_text(preset_text("descent-fast").replace("mass = 5.0", "mass = -1.0", 1))
    assert main(["validate", str(f)]) == 2
    err = capsys.readouterr().err.strip()
    assert err.count("\n") == 0
    assert "train[0].mass = -1.0" in err
    assert "Traceback" not in err


def test_missing_file_exits_2(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["run", "does/not/exist.toml"]) == 2
    assert "does not exist" in capsys.readouterr().err


def test_run_writes_results_and_refuses_to_overwrite(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    f = _short_scenario(tmp_path)
    out = tmp_path / "run"
    assert main(["run", str(f), "-o", str(out), "--quiet"]) == 0
    ds = xr.load_dataset(out / "result.nc")
    # the time axis is the fixed output grid 0, 0.02, ..., 0.5 (50 Hz)
    assert ds.sizes["time"] == 26
    for name in ("node_position", "link_tension", "balloon_radius", "swing_angle_deg"):
        assert "units" in ds[name].attrs and "long_name" in ds[name].attrs
    before = (out / "result.nc").stat().st_mtime_ns
    assert main(["run", str(f), "-o", str(out), "--quiet"]) == 2
    assert "already exists" in capsys.readouterr().err
    assert (out / "result.nc").stat().st_mtime_ns == before


def test_preset_list_and_show(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["preset", "list"]) == 0
    names = capsys.readouterr().out.split()
    assert {"descent-fast", "descent-slow"} <= set(names)
    assert main(["preset", "show", "descent-slow"]) == 0
    assert 'name = "descent-slow"' in capsys.readouterr().out


def test_incomplete_run_keeps_results_and_exits_1(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    # a step budget far below what 0.5 s needs (about 700 steps) stops the run part-way
    text = (
        _short_scenario(tmp_path).read_text().replace("rtol = 1e-6", "rtol = 1e-6\nmax_steps = 200")
    )
    f = tmp_path / "budget.toml"
    f.write_text(text)
    out = tmp_path / "run"
    assert main(["run", str(f), "-o", str(out), "--quiet", "--no-plots"]) == 1
    err = capsys.readouterr().err.strip()
    assert err.count("\n") == 0 and "max_steps = 200" in err
    ds = xr.load_dataset(out / "result.nc")
    assert ds.attrs["status"] == "incomplete"
    assert 1 <= ds.sizes["time"] < 26  # what was computed before the stop is kept


@pytest.mark.parametrize(
    ("old", "new", "expected"),
    [
        ('link = "riser"', 'link = "gondola"', "release.link = 'gondola': must name a tether"),
        ("values = [0.01, 12.0]", "values = [12.0, 12.0]", "initial.velocity = 'terminal'"),
    ],
    ids=["release-link-is-a-body", "terminal-but-lighter-than-air"],
)
def test_inconsistent_input_exits_2_and_leaves_no_directory(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], old: str, new: str, expected: str
) -> None:
    text = preset_text("descent-slow-paper").replace(old, new, 1)
    f = tmp_path / "bad.toml"
    f.write_text(text)
    out = tmp_path / "never"
    assert main(["run", str(f), "-o", str(out), "--quiet"]) == 2
    err = capsys.readouterr().err.strip()
    assert expected in err and err.count("\n") == 0 and "Traceback" not in err
    assert not out.exists()


def test_run_with_ripstitch_inserts_it_and_bad_body_is_one_line(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    from flighttrain.cli import main

    code = main(["run", "ripstitch-pull", "--ripstitch", "nothing", "-o", str(tmp_path / "x")])
    err = capsys.readouterr().err.strip()
    assert code == 2
    assert err.count("\n") == 0 and "no body named 'nothing'" in err
    assert not (tmp_path / "x").exists()


def test_preset_list_describes_scenario_and_sweep_presets(
    capsys: pytest.CaptureFixture[str],
) -> None:
    import tomllib

    from flighttrain.scenario.load import list_presets
    from flighttrain.sweep.spec import list_sweep_presets, read_sweep_text

    assert main(["preset", "list"]) == 0
    lines = capsys.readouterr().out.splitlines()
    rows = {ln.split()[0]: ln.split(None, 1)[1] for ln in lines if ln.startswith("  ")}
    for name in list_presets():  # each with its file's own one-line description
        assert rows[name] == tomllib.loads(preset_text(name))["description"]
    for name in list_sweep_presets():
        assert rows[name] == tomllib.loads(read_sweep_text(name)[0])["description"]


@pytest.mark.parametrize(
    "argv",
    [
        ["preset", "list", "extra"],
        ["preset", "show"],
        ["run"],
        ["sweep", "report"],
        ["validate", "a.toml", "b.toml"],
        ["export", "x", "--format", "xlsx"],
    ],
    ids=[
        "extra-argument",
        "show-without-name",
        "run-without-file",
        "report-without-dir",
        "two-files",
        "unknown-format",
    ],
)
def test_usage_errors_are_one_line_and_exit_2(
    argv: list[str], capsys: pytest.CaptureFixture[str]
) -> None:
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and err.startswith("flighttrain: error: ")
    assert "usage:" not in err


def _actions(parser: argparse.ArgumentParser, path: str = "flighttrain") -> list[tuple[str, str]]:
    """(command path, option or argument) of every action without a help text."""
    out = []
    for action in parser._actions:
        if isinstance(action, argparse._SubParsersAction):
            for name, sub in action.choices.items():
                out += _actions(sub, f"{path} {name}")
        elif not action.help and action.dest != "help":
            out.append((path, action.dest))
    return out


def test_every_argument_is_described_in_help() -> None:
    from flighttrain.cli import _parser

    # `wind` is registered by flighttrain.wind.commands, outside this module's reach
    missing = [(p, a) for p, a in _actions(_parser()) if not p.startswith("flighttrain wind")]
    assert missing == []


def test_sweep_report_has_its_own_help(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["sweep", "report", "--help"]) == 0
    out = capsys.readouterr().out
    assert out.startswith("usage: flighttrain sweep report")
    assert "report folder" in out and "--workers" not in out


def test_summary_and_export_of_a_saved_run(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    import csv

    from flighttrain.results.dataset import load_result

    out = tmp_path / "run"
    assert main(["run", str(_short_scenario(tmp_path)), "-o", str(out), "--no-plots"]) == 0
    printed = capsys.readouterr().out
    assert main(["summary", str(out)]) == 0
    again = capsys.readouterr().out
    # the same summary from the file as from the run (but the last line, `results in`)
    assert again.strip() == printed.strip().rsplit("\n", 1)[0]
    assert main(["export", str(out)]) == 0
    ds = load_result(out / "result.nc")
    with (out / "csv" / "time_link.csv").open() as f:
        rows = list(csv.reader(f))
    assert rows[0] == ["time [s]", "link", "link_tension [N]", "link_active [1]"]
    # row order: time-major, links in train order; values written to full precision
    n_links = ds.sizes["link"]
    k, j = 7, 3
    row = rows[1 + k * n_links + j]
    assert float(row[0]) == ds.time.values[k] and row[1] == str(ds.link.values[j])
    assert float(row[2]) == ds.link_tension.values[k, j]
    assert main(["export", str(out)]) == 2  # the csv folder exists now


def test_a_run_that_must_compile_the_core_says_so(
    monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    from flighttrain import cli, warmup

    monkeypatch.setattr(warmup, "core_is_compiled", lambda method="bdf": False)
    progress = cli._Progress(1.0, enabled=False)  # not a terminal: one plain line
    progress(0.5)
    progress.close()
    err = capsys.readouterr().err
    assert err == f"flighttrain: {warmup.compile_message()}...\n"
    monkeypatch.setattr(warmup, "core_is_compiled", lambda method="bdf": True)
    cli._Progress(1.0, enabled=False).close()
    assert capsys.readouterr().err == ""
