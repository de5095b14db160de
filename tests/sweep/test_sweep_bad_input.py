"""Bad sweep input is caught before any case runs, with one line naming the parameter,
and the CLI exits 2 without a traceback (docs/sweep.md, "The sweep file")."""

from pathlib import Path

import pytest

from flighttrain.cli import main

BASE = """
name = "bad"
base = "pointing-tether-length"
[set]
"solver.t_end" = 1.0
"""

CASES = {
    "path that does not exist": (
        '[[grid]]\npath = "train.tether.lenght"\nvalues = [5.0]\n',
        ["train.tether.lenght", "no field 'lenght'"],
    ),
    "negative sigma": (
        '[[dispersion]]\npath = "train.gondola.mass"\ndistribution = "normal"\nsigma = -0.1\n',
        ["train.gondola.mass", "sigma = -0.1"],
    ),
    "grid with no values": (
        '[[grid]]\npath = "train.tether.length"\nvalues = []\n',
        ["train.tether.length", "at least one value"],
    ),
    "range with no values": (
        '[[grid]]\npath = "train.tether.length"\nrange = [5.0, 10.0, 0]\n',
        ["train.tether.length", "num >= 1"],
    ),
    "value failing the scenario's validation": (
        '[[grid]]\npath = "train.tether.length"\nvalues = [5.0, -5.0]\n',
        ["train.tether.length", "-5.0", "greater than 0"],
    ),
    "drawn value failing the scenario's validation": (
        # sigma 100 kg about 8.5 kg: some of 50 draws are negative masses
        'samples = 50\n[[dispersion]]\npath = "train.gondola.mass"\n'
        'distribution = "normal"\nsigma = 100.0\n',
        ["train.gondola.mass", "case ", "greater than 0"],
    ),
    "dispersion of a path that does not exist": (
        '[[dispersion]]\npath = "train.gondola.mas"\ndistribution = "uniform"\n'
        "low = 1.0\nhigh = 2.0\n",
        ["train.gondola.mas", "no field 'mas'"],
    ),
    "strength of a link that does not exist": (
        "[metrics]\nstrength = { rope = 10.0 }\n",
        ["metrics.strength", "'rope'"],
    ),
}


@pytest.mark.parametrize("name", list(CASES))
def test_bad_input_exits_2_before_running(
    name: str, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    text, expected = CASES[name]
    # top-level keys (samples) must precede the tables
    head, _, tables = text.partition("[")
    f = tmp_path / "bad.toml"
    f.write_text(BASE.replace("[set]", head + "[set]") + "[" + tables if tables else BASE + text)
    out = tmp_path / "out"
    assert main(["sweep", str(f), "-o", str(out), "--serial"]) == 2
    err = capsys.readouterr().err.strip()
    assert err.count("\n") == 0, err
    assert "Traceback" not in err
    for word in expected:
        assert word in err, err
    assert not out.exists()  # nothing ran, nothing was written
