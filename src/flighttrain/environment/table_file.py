"""Reading an atmosphere table from CSV (the format of docs/environments.md).

A file is a metadata header of '# key: value' lines, free comment lines starting with '#',
then a CSV table with a header row:

    # name: venus
    # planet: venus
    # source: Seiff et al. (1985), VIRA, Adv. Space Res. 5(11), 3-58
    altitude_m,temperature_K,density_kg_m3
    0,735.3,64.79
    ...

Columns (units in the names): `altitude_m` [m], `temperature_K` [K], `density_kg_m3`
[kg/m^3], and optionally `pressure_Pa` [Pa]; other columns are ignored. Metadata keys
(METADATA_KEYS): `planet` and `source` are required; `g0_m_s2`, `radius_m` and the gas
(`molar_mass_kg_kmol` or `gas_constant_J_kg_K`) default to the planet's entry in
data/planets.toml; `h_min_m`, `h_max_m` (the validity range) default to the table's ends;
`name` defaults to the file's stem. Every error is an `EnvironmentFileError`, one line naming
the file, the line, the field and the value.
"""

import re
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from numpy.typing import NDArray

from flighttrain import csvtable as ct
from flighttrain.constants import specific_gas_constant
from flighttrain.environment.planets import planet, planets
from flighttrain.errors import ScenarioError, did_you_mean

Array = NDArray[np.float64]


class EnvironmentFileError(ScenarioError):
    """An atmosphere table file that cannot be used (the message names file, line, value)."""


ALTITUDE = "altitude_m"
TEMPERATURE = "temperature_K"
DENSITY = "density_kg_m3"
PRESSURE = "pressure_Pa"
REQUIRED_COLUMNS = (ALTITUDE, TEMPERATURE, DENSITY)
COLUMNS = (*REQUIRED_COLUMNS, PRESSURE)

#: Metadata keys a header may carry, and what each holds.
METADATA_KEYS = {
    "name": "environment name (default: the file's stem)",
    "planet": "planet name, a table of data/planets.toml or any other (required)",
    "source": "citation of the data (required)",
    "g0_m_s2": "surface gravity [m/s^2]",
    "radius_m": "planet radius for inverse-square gravity [m]",
    "molar_mass_kg_kmol": "molar mass of the ambient gas [kg/kmol]",
    "gas_constant_J_kg_K": "specific gas constant of the ambient gas [J/(kg K)]",
    "h_min_m": "lowest valid altitude [m] (default: the first row)",
    "h_max_m": "highest valid altitude [m] (default: the last row)",
}
_NUMERIC_KEYS = ("g0_m_s2", "radius_m", "molar_mass_kg_kmol", "gas_constant_J_kg_K")
#: the largest value a header or a column may give, against a unit or exponent slip
#: (docs/environments.md): the Sun's surface gravity is 274 m/s^2, Jupiter's radius 7e7 m,
#: hydrogen's gas constant 4124 J/(kg K); Venus's surface is at 735 K, 65 kg/m^3, 9.2 MPa
LIMITS = {
    "g0_m_s2": 1e3,
    "radius_m": 1e9,
    "molar_mass_kg_kmol": 1e3,
    "gas_constant_J_kg_K": 1e5,
    "h_min_m": 1e7,
    "h_max_m": 1e7,
    ALTITUDE: 1e7,
    TEMPERATURE: 1e4,
    DENSITY: 1e4,
    PRESSURE: 1e9,
}
_META_LINE = re.compile(r"^([A-Za-z][A-Za-z0-9_]*)\s*:\s*(.*)$")


@dataclass(frozen=True)
class AtmosphereFile:
    """The contents of one table file, checked. SI units."""

    path: str
    name: str
    planet: str
    source: str
    g0: float  #: [m/s^2]
    radius: float  #: [m]
    gas_constant: float  #: [J/(kg K)]
    h_min: float  #: [m]
    h_max: float  #: [m]
    altitude: Array  #: [m], strictly increasing
    temperature: Array  #: [K]
    density: Array  #: [kg/m^3]
    pressure: Array | None  #: [Pa], or None when the file has no pressure column


def _metadata(comments: list[tuple[int, str]], name: str) -> dict[str, tuple[int, str]]:
    """'key: value' comment lines as {key: (line, value)}; other comments are free text."""
    meta: dict[str, tuple[int, str]] = {}
    for line, text in comments:
        m = _META_LINE.match(text)
        if m is None:
            continue
        key, value = m.group(1), m.group(2).strip()
        if key not in METADATA_KEYS:
            raise EnvironmentFileError(
                f"{name}: line {line}: unknown metadata key {key!r}"
                f"{did_you_mean(key, METADATA_KEYS)} (known: {', '.join(METADATA_KEYS)}); "
                "free text needs no 'key:' form"
            )
        if key in meta:
            raise EnvironmentFileError(
                f"{name}: line {line}: metadata key {key!r} repeats line {meta[key][0]}"
            )
        meta[key] = (line, value)
    return meta


def _meta_number(meta: dict[str, tuple[int, str]], key: str, name: str) -> float | None:
    if key not in meta:
        return None
    line, text = meta[key]
    where = f"{name}: line {line}, metadata {key!r}"
    try:
        value = float(text)
    except ValueError:
        raise EnvironmentFileError(f"{where}: {text[:40]!r} is not a number") from None
    if not np.isfinite(value) or (key in _NUMERIC_KEYS and value <= 0.0):
        raise EnvironmentFileError(f"{where}: {text[:40]!r} must be a positive number")
    _check_limit(value, key, where)
    return value


def _check_limit(value: float, key: str, where: str) -> None:
    if abs(value) > LIMITS[key]:
        raise EnvironmentFileError(
            f"{where}: {value:g} is beyond the largest accepted magnitude {LIMITS[key]:g}"
        )


def _required_text(meta: dict[str, tuple[int, str]], key: str, name: str) -> str:
    if key not in meta or not meta[key][1]:
        raise EnvironmentFileError(
            f"{name}: missing metadata line '# {key}: ...' ({METADATA_KEYS[key]})"
        )
    return meta[key][1]


def _planet_constants(
    meta: dict[str, tuple[int, str]], planet_name: str, name: str
) -> tuple[float, float, float]:
    """g0, radius and gas constant: the header's, else the planet's in planets.toml."""
    g0 = _meta_number(meta, "g0_m_s2", name)
    radius = _meta_number(meta, "radius_m", name)
    molar = _meta_number(meta, "molar_mass_kg_kmol", name)
    r_gas = _meta_number(meta, "gas_constant_J_kg_K", name)
    if molar is not None and r_gas is not None:
        raise EnvironmentFileError(
            f"{name}: line {meta['gas_constant_J_kg_K'][0]}: give molar_mass_kg_kmol or "
            "gas_constant_J_kg_K, not both"
        )
    if molar is not None:
        r_gas = specific_gas_constant(molar)
    if g0 is None or radius is None or r_gas is None:
        if planet_name not in planets():
            missing = [
                k
                for k, v in (("g0_m_s2", g0), ("radius_m", radius), ("molar_mass_kg_kmol", r_gas))
                if v is None
            ]
            raise EnvironmentFileError(
                f"{name}: planet {planet_name!r} is not in planets.toml "
                f"({', '.join(planets())}); the header must give {', '.join(missing)}"
            )
        known = planet(planet_name)
        g0 = known.g0 if g0 is None else g0
        radius = known.radius if radius is None else radius
        r_gas = known.gas_constant if r_gas is None else r_gas
    return g0, radius, r_gas


def _columns(
    header: list[str], rows: list[tuple[int, list[str]]], name: str
) -> tuple[list[int], dict[str, Array]]:
    """Line numbers and the numeric columns present, each value checked finite and > 0
    (altitude: any finite value)."""
    idx = ct.column_index(header, name, COLUMNS, EnvironmentFileError)
    for col in REQUIRED_COLUMNS:
        if col not in idx:
            raise EnvironmentFileError(
                f"{name}: missing column {col!r} (header row: {ct.header_shown(header)}); "
                f"the columns are {', '.join(REQUIRED_COLUMNS)} and optionally {PRESSURE}"
            )
    values = {col: np.empty(len(rows)) for col in idx}
    lines = []
    for r, (line, row) in enumerate(rows):
        if len(row) != len(header):
            raise EnvironmentFileError(
                f"{name}: line {line}: {len(row)} fields, the header has {len(header)}"
            )
        for col, i in idx.items():
            value = ct.number(row[i], line, col, name, EnvironmentFileError)
            if col != ALTITUDE and value <= 0.0:
                raise EnvironmentFileError(
                    f"{name}: line {line}, column {col!r}: {row[i].strip()!r} must be positive"
                )
            _check_limit(value, col, f"{name}: line {line}, column {col!r}")
            values[col][r] = value
        lines.append(line)
    return lines, values


def _check_altitudes(h: Array, lines: list[int], name: str) -> None:
    if len(h) < 2:
        raise EnvironmentFileError(f"{name}: {len(h)} data rows; at least 2 are needed")
    ct.check_increasing(
        [float(x) for x in h],
        lines,
        ALTITUDE,
        name,
        EnvironmentFileError,
        "; altitudes must increase",
    )


def _range(meta: dict[str, tuple[int, str]], h: Array, name: str) -> tuple[float, float]:
    """Validity range: the header's, inside the table (tables are never extrapolated)."""
    lo = _meta_number(meta, "h_min_m", name)
    hi = _meta_number(meta, "h_max_m", name)
    lo = float(h[0]) if lo is None else lo
    hi = float(h[-1]) if hi is None else hi
    if lo < h[0] or hi > h[-1] or lo >= hi:
        raise EnvironmentFileError(
            f"{name}: validity range [{lo:g}, {hi:g}] m must be a non-empty part of the "
            f"table's [{h[0]:g}, {h[-1]:g}] m"
        )
    return lo, hi


def read_atmosphere_csv(path: str | Path) -> AtmosphereFile:
    """Read and check an atmosphere table file (module docstring: the format).

    Raises EnvironmentFileError on a missing file, a missing or unknown metadata key, a
    metadata value that is not a positive number, a missing column, a row of the wrong
    length, an empty or non-numeric cell, a non-positive temperature, density or pressure,
    altitudes that do not strictly increase, or a validity range outside the table.
    """
    p = Path(path)
    name = str(p)
    text, comments = ct.blank_comments(ct.read_text(p, EnvironmentFileError, "table file"))
    meta = _metadata(comments, name)
    planet_name = _required_text(meta, "planet", name)
    source = _required_text(meta, "source", name)
    g0, radius, r_gas = _planet_constants(meta, planet_name, name)
    header, rows = ct.records(text, name, EnvironmentFileError, ", ".join(REQUIRED_COLUMNS))
    lines, values = _columns(header, rows, name)
    _check_altitudes(values[ALTITUDE], lines, name)
    h_min, h_max = _range(meta, values[ALTITUDE], name)
    return AtmosphereFile(
        path=name,
        name=meta["name"][1] if "name" in meta else p.stem,
        planet=planet_name,
        source=source,
        g0=g0,
        radius=radius,
        gas_constant=r_gas,
        h_min=h_min,
        h_max=h_max,
        altitude=values[ALTITUDE],
        temperature=values[TEMPERATURE],
        density=values[DENSITY],
        pressure=values.get(PRESSURE),
    )
