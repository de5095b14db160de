"""docs/tutorial.md works as written: its blocks run in order in an empty folder.

```toml blocks whose first line is `# FILE` are appended to FILE; ```console lines
`$ flighttrain ...` are run through the command line (exit code 0 expected);
```python blocks are executed in one namespace (their asserts are the checks)."""

import re
import shlex
from pathlib import Path

import pytest

from flighttrain.cli import main

TUTORIAL = Path(__file__).resolve().parents[1] / "docs" / "tutorial.md"
BLOCK = re.compile(r"^```(\w+)\n(.*?)^```", re.S | re.M)


def test_tutorial_runs_as_written(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    monkeypatch.chdir(tmp_path)
    namespace: dict[str, object] = {}
    kinds = []
    for kind, body in BLOCK.findall(TUTORIAL.read_text()):
        kinds.append(kind)
        if kind == "toml":
            first, _, rest = body.partition("\n")
            assert first.startswith("# "), "a toml block names its file on its first line"
            with (tmp_path / first[2:].strip()).open("a") as f:
                f.write(rest + "\n")
        elif kind == "console":
            for line in body.splitlines():
                argv = shlex.split(line.removeprefix("$ "))
                assert argv[0] == "flighttrain"
                assert main(argv[1:]) == 0, line
        elif kind == "python":
            exec(compile(body, str(TUTORIAL), "exec"), namespace)
    assert kinds.count("python") == 2 and kinds.count("console") == 2
    out = capsys.readouterr().out
    # the numbers the page quotes: max swing about 46.8 deg, residual 13.5 deg
    row = next(ln for ln in out.splitlines() if ln.strip().startswith("gondola"))
    max_deg, residual_deg = (float(v) for v in row.split()[1:3])
    assert round(max_deg, 1) == 46.8 and round(residual_deg, 1) == 13.5
    assert (tmp_path / "out" / "my-train" / "snapshots.png").is_file()
    assert (tmp_path / "out" / "my-train" / "csv" / "time.csv").is_file()
