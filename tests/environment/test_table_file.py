"""A user's table file: the round trip through get_environment, and each bad-file error."""

from pathlib import Path

import numpy as np
import pytest

from flighttrain.environment import EnvironmentFileError, TabulatedEnvironment, get_environment

# a made-up Mars-GRAM-like profile, in the documented format (docs/environments.md)
USER_ROWS = [
    # z [m], T [K], rho [kg/m^3], p [Pa]
    (-2000.0, 215.0, 0.0170, 690.0),
    (0.0, 213.5, 0.0150, 605.0),
    (4000.0, 207.0, 0.0117, 458.0),
    (10000.0, 198.0, 0.0076, 284.0),
]
HEADER = """# name: my-gram
# planet: mars
# source: Mars-GRAM 2010, Ls 90, 22N 48W, mean (test data)
# g0_m_s2: 3.727
# radius_m: 3396000
# molar_mass_kg_kmol: 43.34
# a comment: with a colon, free text
altitude_m,temperature_K,density_kg_m3,pressure_Pa,speed_of_sound_m_s
"""


def _write(tmp_path: Path, text: str, name: str = "profile.csv") -> Path:
    path = tmp_path / name
    path.write_text(text, encoding="utf-8")
    return path


def _user_text() -> str:
    return HEADER + "".join(f"{z:g},{t:g},{r:g},{p:g},230\n" for z, t, r, p in USER_ROWS)


def test_user_file_round_trip(tmp_path: Path) -> None:
    path = _write(tmp_path, _user_text())
    env = get_environment(str(path))
    assert isinstance(env, TabulatedEnvironment)
    assert (env.name, env.planet) == ("my-gram", "mars")
    assert env.source.startswith("Mars-GRAM 2010")
    # the header's constants, not planets.toml's
    assert (env.g0, env.radius) == (3.727, 3396000.0)
    assert env.gas_constant == pytest.approx(8314.46 / 43.34, rel=1e-15)
    assert (env.h_min, env.h_max) == (-2000.0, 10000.0)
    z = np.array([row[0] for row in USER_ROWS])
    st = env.state(z)
    # the rows come back: round-off only
    np.testing.assert_allclose(st.temperature, [row[1] for row in USER_ROWS], rtol=1e-14)
    np.testing.assert_allclose(st.density, [row[2] for row in USER_ROWS], rtol=1e-14)
    np.testing.assert_allclose(st.pressure, [row[3] for row in USER_ROWS], rtol=1e-14)
    # inverse-square gravity about the header's radius
    assert st.gravity[3] == pytest.approx(3.727 * (3396000.0 / 3406000.0) ** 2, rel=1e-14)


def test_planet_constants_default_to_planets_toml(tmp_path: Path) -> None:
    text = "# planet: titan\n# source: test\n" + COLUMNS + "0,94,5.4\n1000,93,5.1\n"
    env = get_environment(str(_write(tmp_path, text, "titan_test.csv")))
    # Titan in MODEL.md sec. 10: g = 1.352, N2 (R = 296.8); the name defaults to the stem
    assert (env.name, env.g0) == ("titan_test", 1.352)
    assert env.gas_constant == pytest.approx(296.8, abs=0.05)
    # no pressure column: p = rho R T (R0 / 28.013)
    assert env.state(0.0).pressure[0] == pytest.approx(5.4 * 8314.46 / 28.013 * 94, rel=1e-13)


COLUMNS = "altitude_m,temperature_K,density_kg_m3\n"
GOOD = "# planet: mars\n# source: test\n" + COLUMNS
BAD_FILES = {
    "missing-column": (
        "# planet: mars\n# source: test\naltitude_m,temperature_K\n0,210\n1000,208\n",
        r"missing column 'density_kg_m3'",
    ),
    "negative-density": (
        GOOD + "0,210,0.015\n1000,208,-0.013\n",
        r"line 5, column 'density_kg_m3': '-0.013' must be positive",
    ),
    "zero-temperature": (
        GOOD + "0,0,0.015\n1000,208,0.013\n",
        r"line 4, column 'temperature_K': '0' must be positive",
    ),
    "non-monotonic-altitude": (
        GOOD + "0,210,0.015\n1000,208,0.013\n900,207,0.012\n",
        r"line 6, column 'altitude_m': 900 does not exceed the previous value 1000 \(line 5\)",
    ),
    "repeated-altitude": (
        GOOD + "0,210,0.015\n0,208,0.013\n",
        r"line 5, column 'altitude_m': 0 does not exceed",
    ),
    "text-cell": (
        GOOD + "0,210,0.015\n1000,warm,0.013\n",
        r"line 5, column 'temperature_K': 'warm' is not a number",
    ),
    "empty-cell": (
        GOOD + "0,210,0.015\n1000,,0.013\n",
        r"line 5, column 'temperature_K': empty cell",
    ),
    "nan-cell": (
        GOOD + "0,210,0.015\n1000,208,nan\n",
        r"line 5, column 'density_kg_m3': 'nan' is not a finite number",
    ),
    "short-row": (GOOD + "0,210,0.015\n1000,208\n", r"line 5: 2 fields, the header has 3"),
    "one-row": (GOOD + "0,210,0.015\n", r"1 data rows; at least 2 are needed"),
    "no-planet": (
        "# source: test\naltitude_m,temperature_K,density_kg_m3\n0,210,0.015\n",
        r"missing metadata line '# planet: \.\.\.'",
    ),
    "no-source": (
        "# planet: mars\naltitude_m,temperature_K,density_kg_m3\n0,210,0.015\n",
        r"missing metadata line '# source: \.\.\.'",
    ),
    "unknown-key": (
        "# planet: mars\n# source: x\n# gravity: 3.7\n" + COLUMNS + "0,1,1\n1,1,1\n",
        r"line 3: unknown metadata key 'gravity'",
    ),
    "bad-g0": (
        "# planet: mars\n# source: x\n# g0_m_s2: -3.7\n" + COLUMNS + "0,1,1\n1,1,1\n",
        r"line 3, metadata 'g0_m_s2': '-3.7' must be a positive number",
    ),
    "text-radius": (
        "# planet: mars\n# source: x\n# radius_m: big\n" + COLUMNS + "0,1,1\n1,1,1\n",
        r"line 3, metadata 'radius_m': 'big' is not a number",
    ),
    "two-gases": (
        "# planet: mars\n# source: x\n# molar_mass_kg_kmol: 44\n# gas_constant_J_kg_K: 189\n"
        + COLUMNS
        + "0,1,1\n1,1,1\n",
        r"give molar_mass_kg_kmol or gas_constant_J_kg_K, not both",
    ),
    "unknown-planet": (
        "# planet: pluto\n# source: x\n# g0_m_s2: 0.62\n" + COLUMNS + "0,1,1\n1,1,1\n",
        r"planet 'pluto' is not in planets.toml .*the header must give radius_m, molar_mass",
    ),
    "range-outside-table": (
        "# planet: mars\n# source: x\n# h_max_m: 5000\n" + COLUMNS + "0,1,1\n1000,1,1\n",
        r"validity range \[0, 5000\] m must be a non-empty part of the table's \[0, 1000\] m",
    ),
    "empty-file": (
        "# planet: mars\n# source: x\n",
        r"empty file; expected a header row naming altitude_m",
    ),
}


@pytest.mark.parametrize("case", sorted(BAD_FILES))
def test_bad_file_error_is_one_line_naming_the_value(tmp_path: Path, case: str) -> None:
    text, pattern = BAD_FILES[case]
    path = _write(tmp_path, text, f"{case}.csv")
    with pytest.raises(EnvironmentFileError, match=pattern) as info:
        get_environment(str(path))
    message = str(info.value)
    assert "\n" not in message
    assert message.startswith(str(path))


def test_missing_file(tmp_path: Path) -> None:
    path = tmp_path / "nowhere.csv"
    with pytest.raises(EnvironmentFileError, match=r"nowhere.csv: does not exist"):
        get_environment(str(path))


def test_file_error_is_a_value_error() -> None:
    # callers that catch ValueError (the scenario loader) catch it too
    assert issubclass(EnvironmentFileError, ValueError)
