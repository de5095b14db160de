"""The corpus, scenario files: what cannot be read as a scenario at all (binary, not
UTF-8, a folder, a device, missing, not TOML) or names no preset; refused with exit 2
and one line, the folder left as it was."""

from pathlib import Path

import pytest

from bad_inputs.harness import KEEP, Case, check_refused

PNG = b"\x89PNG\r\n\x1a\n\x00\x00\x00\rIHDR" + bytes(range(256))

#: bad scenario files and names: name -> (files, scenario argument, pieces of the line)
FILE_CASES: dict[str, tuple[dict[str, str | bytes], str, tuple[str, ...]]] = {
    "binary": ({"s.toml": PNG}, "s.toml", ("'s.toml'", "binary file")),
    "latin-1": (
        {"s.toml": 'name = "caf\xe9"\n'.encode("latin-1")},
        "s.toml",
        ("'s.toml'", "not UTF-8 text (byte 11)"),
    ),
    "folder-named-toml": ({"s.toml/": ""}, "s.toml", ("'s.toml'", "is a folder")),
    "folder": ({"cases/": ""}, "cases", ("'cases'", "is a folder")),
    "missing": ({}, "missing.toml", ("'missing.toml'", "does not exist")),
    "parent-is-a-file": ({"notes.txt": "x"}, "notes.txt/s.toml", ("a parent is a file",)),
    "empty": ({"s.toml": ""}, "s.toml", ("name: missing required field",)),
    "toml-syntax": ({"s.toml": "name = [unclosed\n"}, "s.toml", ("'s.toml'", "not valid TOML")),
    "toml-duplicate-key": (
        {"s.toml": 'name = "a"\nname = "b"\n'},
        "s.toml",
        ("not valid TOML", "line 2"),
    ),
    "a-device": ({}, "/dev/zero", ("'/dev/zero'", "not a regular file")),
    "unknown-preset": (
        {},
        "descnet-fast",
        ("unknown preset 'descnet-fast'", "did you mean 'descent-fast'"),
    ),
    "json-not-toml": ({"s.toml": '{"name": "x"}\n'}, "s.toml", ("not valid TOML",)),
}


@pytest.mark.parametrize("name", list(FILE_CASES))
def test_scenario_file_is_refused(
    name: str, tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    files, arg, expected = FILE_CASES[name]
    case = Case(["run", arg, "-o", "out", "--quiet", "--no-plots"], expected, {**files, **KEEP})
    check_refused(case, tmp_path, monkeypatch, capsys)
