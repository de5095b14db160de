"""The corpus, measured tables: an environment table a scenario names, a wind series
(`wind fit`) and a ripstitch pull record (`ripstitch fit`), each broken as a file can be
(missing, a folder, binary, not UTF-8, empty) and as a table can be (a column missing or
repeated, a cell empty, text, NaN or infinite, a row too short, values out of order or
out of range). Each is refused with exit 2 and one line naming the file, the line and the
column, and nothing is written."""

from pathlib import Path

import numpy as np
import pytest

from bad_inputs.harness import Case, check_refused, edit
from flighttrain.scenario.load import preset_text

# --- environment tables ------------------------------------------------------------------

TABLE = """# name: test-table
# planet: earth
# source: made-up test rows
altitude_m,temperature_K,density_kg_m3
-100,288.8,1.237
0,288.15,1.225
2000,275.15,1.007
5000,255.65,0.736
"""
SCENARIO = edit(
    preset_text("descent-fast"),
    ("t_end = 200.0", "t_end = 0.5"),
    ('environment = "earth"', 'environment = "table.csv"'),
)
ROW = "2000,275.15,1.007"

#: name -> (table text or bytes, pieces of the line)
ENV_CASES: dict[str, tuple[str | bytes, tuple[str, ...]]] = {
    "no-planet": (
        edit(TABLE, ("# planet: earth\n", "")),
        ("table.csv: missing metadata", "planet"),
    ),
    "no-source": (edit(TABLE, ("# source: made-up test rows\n", "")), ("'# source: ...'",)),
    "nan-temperature": (
        edit(TABLE, (ROW, "2000,nan,1.007")),
        ("table.csv: line 7, column 'temperature_K'", "'nan' is not a finite number"),
    ),
    "inf-density": (
        edit(TABLE, (ROW, "2000,275.15,inf")),
        ("line 7, column 'density_kg_m3'", "'inf' is not a finite number"),
    ),
    "negative-density": (
        edit(TABLE, (ROW, "2000,275.15,-1.0")),
        ("line 7, column 'density_kg_m3'", "must be positive"),
    ),
    "zero-temperature": (
        edit(TABLE, (ROW, "2000,0,1.007")),
        ("line 7, column 'temperature_K'", "must be positive"),
    ),
    "temperature-a-million": (
        edit(TABLE, (ROW, "2000,1e6,1.007")),
        ("line 7, column 'temperature_K'", "largest accepted magnitude 10000"),
    ),
    "altitude-far-out": (
        edit(TABLE, ("5000,255.65,0.736", "5e9,255.65,0.736")),
        ("line 8, column 'altitude_m'", "largest accepted magnitude"),
    ),
    "altitudes-unordered": (
        edit(TABLE, (ROW, "-500,275.15,1.007")),
        ("line 7, column 'altitude_m'", "does not exceed"),
    ),
    "one-row": (
        "# planet: earth\n# source: x\naltitude_m,temperature_K,density_kg_m3\n0,288,1.2\n",
        ("table.csv: 1 data rows", "at least 2"),
    ),
    "unknown-metadata-key": (
        edit(TABLE, ("# planet: earth", "# planet: earth\n# gO_m_s2: 9.8")),
        ("line 3: unknown metadata key 'gO_m_s2'; did you mean 'g0_m_s2'?",),
    ),
    "gravity-absurd": (
        edit(TABLE, ("# planet: earth", "# planet: earth\n# g0_m_s2: 1e9")),
        ("metadata 'g0_m_s2'", "largest accepted magnitude 1000"),
    ),
    "gravity-text": (
        edit(TABLE, ("# planet: earth", "# planet: earth\n# g0_m_s2: strong")),
        ("metadata 'g0_m_s2'", "'strong' is not a number"),
    ),
    "radius-negative": (
        edit(TABLE, ("# planet: earth", "# planet: earth\n# radius_m: -6e6")),
        ("metadata 'radius_m'", "must be a positive number"),
    ),
    "repeated-metadata": (
        edit(TABLE, ("# planet: earth", "# planet: earth\n# planet: mars")),
        ("metadata key 'planet' repeats line 2",),
    ),
    "molar-mass-and-gas-constant": (
        edit(
            TABLE,
            (
                "# planet: earth",
                "# planet: earth\n# molar_mass_kg_kmol: 29\n# gas_constant_J_kg_K: 287",
            ),
        ),
        ("give molar_mass_kg_kmol or gas_constant_J_kg_K, not both",),
    ),
    "unknown-planet-no-constants": (
        edit(TABLE, ("# planet: earth", "# planet: vulcan")),
        ("planet 'vulcan' is not in planets.toml", "g0_m_s2"),
    ),
    "no-density-column": (
        edit(TABLE, ("altitude_m,temperature_K,density_kg_m3", "altitude_m,temperature_K,rho")),
        ("missing column 'density_kg_m3'",),
    ),
    "repeated-column": (
        edit(
            TABLE,
            (
                "altitude_m,temperature_K,density_kg_m3",
                "altitude_m,temperature_K,density_kg_m3,altitude_m",
            ),
            ("-100,288.8,1.237", "-100,288.8,1.237,1"),
            ("0,288.15,1.225", "0,288.15,1.225,1"),
            (ROW, ROW + ",1"),
            ("5000,255.65,0.736", "5000,255.65,0.736,1"),
        ),
        ("column 'altitude_m' appears 2 times",),
    ),
    "text-cell": (
        edit(TABLE, (ROW, "2000,warm,1.007")),
        ("line 7, column 'temperature_K'", "'warm' is not a number"),
    ),
    "empty-cell": (
        edit(TABLE, (ROW, "2000,,1.007")),
        ("line 7, column 'temperature_K'", "empty cell"),
    ),
    "short-row": (edit(TABLE, (ROW, "2000,275.15")), ("line 7: 2 fields, the header has 3",)),
    "validity-outside": (
        edit(TABLE, ("# planet: earth", "# planet: earth\n# h_max_m: 9000")),
        ("validity range [-100, 9000] m", "table's [-100, 5000] m"),
    ),
    "binary": (b"\x00\x01\x02PK\x03\x04" * 20, ("table.csv: is a binary file",)),
    "latin-1": (
        TABLE.replace("made-up", "fa\xe7on").encode("latin-1"),
        ("table.csv: is not UTF-8 text",),
    ),
    "empty": ("", ("table.csv: missing metadata",)),
    "start-outside-the-table": (
        edit(TABLE, (ROW, "500,275.15,1.007"), ("5000,255.65,0.736", "900,255.65,0.736")),
        ("initial.altitude = 1000 m", "outside the 'table.csv' atmosphere's range [-100, 900] m"),
    ),
}


@pytest.mark.parametrize("name", list(ENV_CASES))
def test_environment_table_is_refused(
    name: str, tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    table, expected = ENV_CASES[name]
    case = Case(
        ["run", "s.toml", "-o", "out", "--quiet", "--no-plots"],
        expected,
        {"s.toml": SCENARIO, "table.csv": table},
    )
    check_refused(case, tmp_path, monkeypatch, capsys)


ENV_NAME_CASES: dict[str, tuple[str, dict[str, str], tuple[str, ...]]] = {
    "missing-table": ('"nowhere.csv"', {}, ("environment = 'nowhere.csv'", "does not exist")),
    "table-is-a-folder": ('"tables/t.csv"', {"tables/t.csv/": ""}, ("is a folder",)),
    "name-misspelt": ('"mras"', {}, ("unknown environment 'mras'", "did you mean 'mars'")),
    "name-empty": ('""', {}, ("unknown environment ''",)),
    "name-capitalised": ('"Venus"', {}, ("unknown environment 'Venus'", "did you mean 'venus'")),
}


@pytest.mark.parametrize("name", list(ENV_NAME_CASES))
def test_environment_name_is_refused(
    name: str, tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    value, files, expected = ENV_NAME_CASES[name]
    text = SCENARIO.replace('environment = "table.csv"', f"environment = {value}")
    case = Case(["validate", "s.toml"], expected, {"s.toml": text, **files})
    check_refused(case, tmp_path, monkeypatch, capsys)


# --- wind series ----------------------------------------------------------------------------

W_ROWS = [f"{0.1 * k:.1f},{np.sin(0.3 * k):.4f}\n" for k in range(400)]
WIND = "time_s,u_x_m_s\n" + "".join(W_ROWS)
W_ROW = "1.0,0.1411"
#: samples 11 and 12 left out
WIND_GAP = "time_s,u_x_m_s\n" + "".join(W_ROWS[:11] + W_ROWS[13:])

#: name -> (files, the wind file argument, extra options, pieces of the line)
WIND_CASES: dict[str, tuple[dict[str, str | bytes], str, list[str], tuple[str, ...]]] = {
    "missing": ({}, "w.csv", [], ("w.csv: does not exist",)),
    "folder": ({"w.csv/": ""}, "w.csv", [], ("w.csv: is a folder",)),
    "binary": ({"w.csv": b"\x00" * 64}, "w.csv", [], ("w.csv: is a binary file",)),
    "latin-1": (
        {"w.csv": "time_s,u_x_m_s\n0,caf\xe9\n".encode("latin-1")},
        "w.csv",
        [],
        ("not UTF-8",),
    ),
    "empty": ({"w.csv": ""}, "w.csv", [], ("w.csv: empty file",)),
    "no-velocity-column": (
        {"w.csv": WIND.replace("u_x_m_s", "speed")},
        "w.csv",
        [],
        ("missing column 'u_x_m_s'",),
    ),
    "nan": (
        {"w.csv": edit(WIND, (W_ROW, "1.0,nan"))},
        "w.csv",
        [],
        ("line 12, column 'u_x_m_s'", "'nan'"),
    ),
    "inf": (
        {"w.csv": edit(WIND, (W_ROW, "1.0,inf"))},
        "w.csv",
        [],
        ("line 12, column 'u_x_m_s'", "'inf'"),
    ),
    "time-inf": (
        {"w.csv": edit(WIND, (W_ROW, "inf,0.1411"))},
        "w.csv",
        [],
        ("line 12, column 'time_s'",),
    ),
    "text": (
        {"w.csv": edit(WIND, (W_ROW, "1.0,gusty"))},
        "w.csv",
        [],
        ("'gusty' is not a number",),
    ),
    "empty-cell": ({"w.csv": edit(WIND, (W_ROW, "1.0,"))}, "w.csv", [], ("line 12", "empty cell")),
    "time-backwards": (
        {"w.csv": edit(WIND, (W_ROW, "0.5,0.1411"))},
        "w.csv",
        [],
        ("line 12, column 'time_s'", "increase strictly"),
    ),
    "non-uniform": (
        {"w.csv": edit(WIND, (W_ROW, "1.03,0.1411"))},
        "w.csv",
        [],
        ("non-uniform sampling",),
    ),
    "gap": (
        {"w.csv": WIND_GAP},
        "w.csv",
        [],
        ("gap of 2 missing sample(s)",),
    ),
    "too-few-rows": (
        {"w.csv": "time_s,u_x_m_s\n0,1\n0.1,2\n"},
        "w.csv",
        [],
        ("data rows", "at least"),
    ),
    "short-row": (
        {"w.csv": "time_s,u_x_m_s,u_y_m_s\n" + "0.0,1.0\n" * 3},
        "w.csv",
        [],
        ("line 2: 2 fields, the header has 3",),
    ),
    "z-without-y": (
        {
            "w.csv": WIND.replace("time_s,u_x_m_s", "time_s,u_x_m_s,u_z_m_s").replace("\n", ",0\n")[
                :-2
            ]
            + "\n"
        },
        "w.csv",
        [],
        ("'u_z_m_s' without 'u_y_m_s'",),
    ),
    "unknown-suffix": ({"w.txt": WIND}, "w.txt", [], ("unknown file type '.txt'",)),
    "repeated-column": (
        {"w.csv": "time_s,u_x_m_s,u_x_m_s\n0,1,1\n"},
        "w.csv",
        [],
        ("column 'u_x_m_s' appears 2 times",),
    ),
    "netcdf-garbage": (
        {"w.nc": "this is not NetCDF\n"},
        "w.nc",
        [],
        ("w.nc: not a readable NetCDF file",),
    ),
    "bootstrap-zero": (
        {"w.csv": WIND},
        "w.csv",
        ["--bootstrap", "0"],
        ("--bootstrap 0: must be at least 1",),
    ),
    "bootstrap-huge": (
        {"w.csv": WIND},
        "w.csv",
        ["--bootstrap", "10000000"],
        ("--bootstrap 10000000: must be at most 100000",),
    ),
    "bootstrap-text": ({"w.csv": WIND}, "w.csv", ["--bootstrap", "many"], ("--bootstrap 'many'",)),
    "output-is-a-file": (
        {"w.csv": WIND, "figs": "x"},
        "w.csv",
        ["-o", "figs"],
        ("'figs' is a file",),
    ),
    "figure-exists": (
        {"w.csv": WIND, "w-fit.png": b"\x89PNG old"},
        "w.csv",
        [],
        ("w-fit.png' already exists",),
    ),
}


@pytest.mark.parametrize("name", list(WIND_CASES))
def test_wind_series_is_refused(
    name: str, tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    files, arg, options, expected = WIND_CASES[name]
    plot = [] if "-o" in options or name == "figure-exists" else ["--no-plot"]
    case = Case(["wind", "fit", arg, *plot, *options], expected, files)
    check_refused(case, tmp_path, monkeypatch, capsys)


# --- ripstitch pull records --------------------------------------------------------------

PULL = "elongation_m,force_N\n" + "".join(
    f"{0.001 * k:.3f},{min(5000.0 * k, 400.0 + 50.0 * (k % 7)):.1f}\n" for k in range(1, 201)
)
P_ROW = "0.010,550.0"

#: name -> (files, the CSV argument, extra options, pieces of the line)
PULL_CASES: dict[str, tuple[dict[str, str | bytes], str, list[str], tuple[str, ...]]] = {
    "missing": ({}, "p.csv", [], ("p.csv: does not exist",)),
    "folder": ({"p.csv/": ""}, "p.csv", [], ("p.csv: is a folder",)),
    "binary": ({"p.csv": bytes(range(256))}, "p.csv", [], ("p.csv: is a binary file",)),
    "latin-1": (
        {"p.csv": "elongation_m,force_N\n\xb5\n".encode("latin-1")},
        "p.csv",
        [],
        ("not UTF-8",),
    ),
    "empty": ({"p.csv": ""}, "p.csv", [], ("p.csv: empty file",)),
    "no-force-column": (
        {"p.csv": PULL.replace("force_N", "load_kN")},
        "p.csv",
        [],
        ("missing column 'force_N'",),
    ),
    "nan-force": (
        {"p.csv": edit(PULL, (P_ROW, "0.010,nan"))},
        "p.csv",
        [],
        ("line 11, column 'force_N'",),
    ),
    "inf-elongation": (
        {"p.csv": edit(PULL, (P_ROW, "inf,450.0"))},
        "p.csv",
        [],
        ("line 11, column 'elongation_m'", "not a finite number"),
    ),
    "text": (
        {"p.csv": edit(PULL, (P_ROW, "0.010,heavy"))},
        "p.csv",
        [],
        ("'heavy' is not a number",),
    ),
    "elongation-backwards": (
        {"p.csv": edit(PULL, (P_ROW, "0.001,450.0"))},
        "p.csv",
        [],
        ("line 11, column 'elongation_m'", "must increase strictly"),
    ),
    "too-few-rows": (
        {"p.csv": "elongation_m,force_N\n" + "".join(f"{k},1\n" for k in range(5))},
        "p.csv",
        [],
        ("5 data rows", "at least 20"),
    ),
    "short-row": (
        {"p.csv": edit(PULL, (P_ROW, "0.010"))},
        "p.csv",
        [],
        ("line 11: 1 field, the header has 2",),
    ),
    "repeated-column": (
        {"p.csv": "force_N,elongation_m,force_N\n1,2,3\n"},
        "p.csv",
        [],
        ("column 'force_N' appears 2 times",),
    ),
    "never-loaded": (
        {"p.csv": "elongation_m,force_N\n" + "".join(f"{0.01 * k},0.0\n" for k in range(1, 40))},
        "p.csv",
        [],
        ("does not rise above zero",),
    ),
    "output-is-a-file": ({"p.csv": PULL, "fit": "x"}, "p.csv", ["-o", "fit"], ("'fit' is a file",)),
    "output-parent-is-a-file": (
        {"p.csv": PULL, "notes": "x"},
        "p.csv",
        ["-o", "notes/fit"],
        ("output: 'notes/fit' cannot be created: 'notes' is a file",),
    ),
    "output-not-empty": (
        {"p.csv": PULL, "fit/mine.txt": "x"},
        "p.csv",
        ["-o", "fit"],
        ("already exists and is not empty",),
    ),
    "output-holds-a-partial-file": (
        {"p.csv": PULL, "fit/result.nc.part": b"half"},
        "p.csv",
        ["-o", "fit"],
        ("'result.nc.part'", "stopped while writing"),
    ),
}


@pytest.mark.parametrize("name", list(PULL_CASES))
def test_ripstitch_record_is_refused(
    name: str, tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    files, arg, options, expected = PULL_CASES[name]
    out = options or ["-o", "fit-out"]
    case = Case(["ripstitch", "fit", arg, *out], expected, files)
    check_refused(case, tmp_path, monkeypatch, capsys)
