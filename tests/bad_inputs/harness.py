"""Running one bad input the way a user would, and checking the three promises made for
it (docs/scenario.md, "Refused before the run"): exit code 2, one line on stderr naming
the field and the value, no traceback; and not a file of the folder it ran in created,
changed or removed (hashed before and after).

A case is the files it needs (relative path -> text or bytes; a path ending in "/" is a
folder) and the command line, run in-process in a fresh folder; `expected` are pieces of
the one line, written here, not taken from the package.
"""

import hashlib
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from pathlib import Path

import pytest

from flighttrain.cli import main

#: a folder a previous run left, which a refused run with --overwrite must not touch
KEEP = {"keep/result.nc": b"\x89HDF\r\n\x1a\n earlier results", "keep/notes.txt": "mine\n"}


@dataclass(frozen=True)
class Case:
    """One bad input: the files it needs, the command line, what the line must say."""

    argv: list[str]
    expected: tuple[str, ...]
    files: Mapping[str, str | bytes] = field(default_factory=dict)


def tree(root: Path) -> dict[str, str]:
    """Every file (its SHA-256) and folder below `root`."""
    out = {}
    for p in sorted(root.rglob("*")):
        key = str(p.relative_to(root))
        out[key] = hashlib.sha256(p.read_bytes()).hexdigest() if p.is_file() else "folder"
    return out


def lay_out(root: Path, files: Mapping[str, str | bytes]) -> None:
    """Create `files` below `root`."""
    for rel, content in files.items():
        p = root / rel
        if rel.endswith("/"):
            p.mkdir(parents=True, exist_ok=True)
            continue
        p.parent.mkdir(parents=True, exist_ok=True)
        if isinstance(content, bytes):
            p.write_bytes(content)
        else:
            p.write_text(content, encoding="utf-8")


def check_refused(
    case: Case,
    tmp_path: Path,
    monkeypatch: pytest.MonkeyPatch,
    capsys: pytest.CaptureFixture[str],
    run: Callable[[list[str]], int] = main,
) -> str:
    """Run `case` in `tmp_path`; assert the promises; return the line."""
    monkeypatch.chdir(tmp_path)
    lay_out(tmp_path, case.files)
    before = tree(tmp_path)
    code = run(case.argv)
    _, err = capsys.readouterr()
    lines = err.strip().splitlines()
    assert code == 2, f"exit {code}, stderr {err!r}"
    assert len(lines) == 1, err
    assert "Traceback" not in err
    line = lines[0]
    assert line.startswith("flighttrain"), line
    for piece in case.expected:
        assert piece in line, f"{piece!r} not in {line!r}"
    assert tree(tmp_path) == before, "a refused input changed the folder"
    return line


def edit(text: str, *changes: tuple[str, str]) -> str:
    """`text` with each (old, new) replaced once; old must be there (so that a preset
    that changes under the corpus makes the case fail, not pass vacuously)."""
    for old, new in changes:
        assert old in text, old
        text = text.replace(old, new, 1)
    return text
