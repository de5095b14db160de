"""A sampled wind series: the record type, its CSV and NetCDF files, and the checks a
measured series must pass before it is fitted or replayed (docs/wind.md).

A series is uniform in space (docs/model.md): one velocity per axis of frame N
(x, y, z = n1, n2, n3; n3 up), 1 to 3 axes, always a prefix of (x, y, z), sampled at
uniform, strictly increasing times. SI inside: t [s], u [m/s].
"""

import io
import json
import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from types import MappingProxyType
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from flighttrain import checks
from flighttrain import csvtable as ct
from flighttrain.errors import ScenarioError

Array = NDArray[np.float64]

#: axis names, in the order of the columns of `WindSeries.u`
AXES = ("x", "y", "z")
#: CSV column names (header row required); units are in the names
TIME_COLUMN = "time_s"
AXIS_COLUMNS = ("u_x_m_s", "u_y_m_s", "u_z_m_s")
#: NetCDF names (units in the `units` attributes, CF style)
NC_TIME = "time"
NC_AXES = ("u_x", "u_y", "u_z")
NC_TIME_UNITS = "s"
NC_VELOCITY_UNITS = "m s-1"
_TIME_UNITS_OK = ("s", "second", "seconds")
_VELOCITY_UNITS_OK = ("m s-1", "m/s", "m s^-1", "meter second-1", "metre second-1")
#: relative tolerance on each time step against the median step
SAMPLING_RTOL = 1e-6
#: a step this close (relative) to an integer multiple m >= 2 of dt is reported as a gap
_GAP_RTOL = 1e-3
#: the comment line prefix that carries the metadata in a CSV file
_META_PREFIX = "# metadata: "


class WindError(ScenarioError):
    """A wind series or wind parameters that cannot be used. The message is one line
    naming the file (if any), the column and the offending row or value."""


@dataclass(frozen=True, eq=False)
class WindSeries:
    """A wind series: times t (n,) [s] and velocities u (n, n_axes) [m/s], columns in
    the order x, y, z of frame N. The arrays are copied and made read-only; `metadata`
    (how the series was made or where it was read from) is a read-only mapping."""

    t: Array
    u: Array
    metadata: Mapping[str, Any] = field(default_factory=dict)

    def __post_init__(self) -> None:
        t = np.array(self.t, dtype=np.float64)
        u = np.array(self.u, dtype=np.float64)
        if u.ndim == 1:
            u = u[:, None]
        if t.ndim != 1 or u.ndim != 2 or u.shape[0] != t.size:
            raise WindError(
                f"wind series: t has shape {t.shape} and u {u.shape}; expected (n,) and (n, n_axes)"
            )
        if not 1 <= u.shape[1] <= len(AXES):
            raise WindError(f"wind series: {u.shape[1]} axes; 1, 2 or 3 are allowed")
        t.flags.writeable = False
        u.flags.writeable = False
        object.__setattr__(self, "t", t)
        object.__setattr__(self, "u", u)
        object.__setattr__(self, "metadata", MappingProxyType(dict(self.metadata)))

    @property
    def n_samples(self) -> int:
        """Number of samples n."""
        return int(self.t.size)

    @property
    def n_axes(self) -> int:
        """Number of velocity components (1 to 3)."""
        return int(self.u.shape[1])

    @property
    def axes(self) -> tuple[str, ...]:
        """Names of the components, a prefix of ("x", "y", "z")."""
        return AXES[: self.n_axes]

    @property
    def dt(self) -> float:
        """Mean sampling interval (t[-1] - t[0]) / (n - 1) [s]; nan for one sample."""
        return (
            float(self.t[-1] - self.t[0]) / (self.n_samples - 1) if self.n_samples > 1 else math.nan
        )

    @property
    def duration(self) -> float:
        """t[-1] - t[0] [s]."""
        return float(self.t[-1] - self.t[0])

    def table(self) -> Array:
        """Rows (t_k, u_x, u_y, u_z) [s, m/s], missing axes zero: the layout of the wind
        tables of `flighttrain.model.lookup.wind`."""
        tab = np.zeros((self.n_samples, 4))
        tab[:, 0] = self.t
        tab[:, 1 : 1 + self.n_axes] = self.u
        return tab


# --- validation ---------------------------------------------------------------------------


def _r(x: float) -> str:
    """A number as Python prints a float (not numpy's 'np.float64(...)')."""
    return repr(float(x))


def _where(source: str, rows: Sequence[int] | None, i: int, label: str) -> str:
    """'FILE: line 12' (CSV line numbers) or 'FILE: sample 11' (0-based index)."""
    prefix = f"{source}: " if source else ""
    return f"{prefix}line {rows[i]}" if rows is not None else f"{prefix}{label} {i}"


def check_sampling(
    t: ArrayLike,
    source: str = "",
    rows: Sequence[int] | None = None,
    label: str = "sample",
    column: str = TIME_COLUMN,
) -> float:
    """Check that t [s] is finite, strictly increasing and uniform: every step within
    SAMPLING_RTOL (relative) of the median step. Returns the mean step [s].

    `rows` maps sample i to the line number reported (CSV); without it the message
    names `label` i (0-based). A step close to an integer multiple m >= 2 of the median
    step is reported as a gap of m - 1 missing samples. Raises WindError (one line).
    """
    tt = np.asarray(t, dtype=np.float64)
    if tt.size < 2:
        raise WindError(f"{source or 'wind series'}: {tt.size} sample(s); at least 2 are needed")
    bad = np.flatnonzero(~np.isfinite(tt))
    if bad.size:
        i = int(bad[0])
        raise WindError(
            f"{_where(source, rows, i, label)}, column {column!r}: {_r(tt[i])} is not finite"
        )
    step = np.diff(tt)
    back = np.flatnonzero(step <= 0.0)
    if back.size:
        i = int(back[0]) + 1
        raise WindError(
            f"{_where(source, rows, i, label)}, column {column!r}: {_r(tt[i])} does not exceed "
            f"{_r(tt[i - 1])} before it; time must increase strictly"
        )
    dt = float(np.median(step))
    off = np.flatnonzero(np.abs(step - dt) > SAMPLING_RTOL * dt)
    if off.size:
        i = int(off[0])
        ratio = float(step[i]) / dt
        m = round(ratio)
        here = f"{_where(source, rows, i + 1, label)}, column {column!r}: {_r(tt[i + 1])}"
        if m >= 2 and abs(ratio - m) <= _GAP_RTOL * m:
            raise WindError(
                f"{here}: gap of {m - 1} missing sample(s) after t = {_r(tt[i])} (step "
                f"{step[i]:.6g} s, sampling interval {dt:.6g} s); fill it or split the series"
            )
        raise WindError(
            f"{here}: non-uniform sampling, step {step[i]:.9g} s after t = {_r(tt[i])} differs "
            f"from the sampling interval {dt:.9g} s by {abs(ratio - 1.0):.2g} (relative "
            f"tolerance {SAMPLING_RTOL:g})"
        )
    return float(tt[-1] - tt[0]) / (tt.size - 1)


def check_values(
    u: ArrayLike, source: str = "", columns: Sequence[str] = AXIS_COLUMNS, label: str = "sample"
) -> None:
    """Check that every velocity in u (n, n_axes) [m/s] is finite (a NaN is a gap the
    fit and the replay cannot bridge). Raises WindError naming the sample and column."""
    uu = np.asarray(u, dtype=np.float64)
    uu = uu.reshape(uu.shape[0], -1)
    bad = np.argwhere(~np.isfinite(uu))
    if bad.size:
        i, j = (int(v) for v in bad[0])
        prefix = f"{source}: " if source else ""
        raise WindError(
            f"{prefix}{label} {i}, column {columns[j]!r}: {_r(uu[i, j])} is not a finite number"
        )


def validate(series: WindSeries, source: str = "", min_samples: int = 2) -> float:
    """A series fit for fitting or replay: at least `min_samples` samples, finite values,
    uniform strictly increasing times. Returns the mean step [s]; raises WindError."""
    name = source or str(series.metadata.get("source_file", "")) or "wind series"
    if series.n_samples < min_samples:
        raise WindError(f"{name}: {series.n_samples} samples; at least {min_samples} are needed")
    check_values(series.u, name)
    return check_sampling(series.t, name)


# --- CSV ------------------------------------------------------------------------------------


def _read_text(path: Path) -> str:
    return ct.read_text(path, WindError, "wind series file")


def _csv_rows(
    text: str, name: str
) -> tuple[list[str], list[tuple[int, list[str]]], dict[str, Any]]:
    """Header, non-blank data rows with their 1-based line numbers, and the metadata of a
    '# metadata: {json}' comment line (other lines starting with '#' are skipped)."""
    meta: dict[str, Any] = {}
    lines = text.split("\n")
    for k, line in enumerate(lines):
        if line.lstrip().startswith("#"):
            if line.startswith(_META_PREFIX):
                try:
                    meta = dict(json.loads(line[len(_META_PREFIX) :]))
                except (ValueError, TypeError):
                    meta = {}
            lines[k] = ""  # blank, so the reader's line numbers stay those of the file
    expected = f"{TIME_COLUMN!r} and {AXIS_COLUMNS[0]!r}"
    header, rows = ct.records("\n".join(lines), name, WindError, expected)
    return header, rows, meta


def _csv_columns(header: list[str], name: str) -> list[tuple[str, int]]:
    """(column, index) of time and the velocity components present, a prefix of x, y, z."""
    idx = ct.column_index(header, name, (TIME_COLUMN, *AXIS_COLUMNS), WindError)
    found = [(c, idx[c]) for c in (TIME_COLUMN, *AXIS_COLUMNS) if c in idx]
    present = [c for c, _ in found]
    for col in (TIME_COLUMN, AXIS_COLUMNS[0]):
        if col not in present:
            shown = ct.header_shown(header)
            raise WindError(
                f"{name}: missing column {col!r} (header row: {shown}); a header row naming "
                f"{TIME_COLUMN!r}, {AXIS_COLUMNS[0]!r} and optionally {AXIS_COLUMNS[1]!r}, "
                f"{AXIS_COLUMNS[2]!r} is required"
            )
    if AXIS_COLUMNS[2] in present and AXIS_COLUMNS[1] not in present:
        raise WindError(
            f"{name}: column {AXIS_COLUMNS[2]!r} without {AXIS_COLUMNS[1]!r}; the components "
            "are x, x-y or x-y-z"
        )
    return found


def _cell(text: str, line: int, col: str, name: str) -> float:
    gap = " (a gap in the record)"
    if not text.strip():
        gap = " (a gap in the record); fill it or split the series"
    return ct.number(text, line, col, name, WindError, gap)


def read_csv(path: str | Path, min_samples: int = 2) -> WindSeries:
    """Read a series from CSV: header row naming `time_s` [s] and `u_x_m_s` [m/s], and
    optionally `u_y_m_s`, `u_z_m_s` (other columns are ignored; lines starting with '#'
    are comments). Raises WindError (one line naming the file, line and column) on a
    missing column, an empty, text, NaN or infinite cell, a row of the wrong length, fewer
    than `min_samples` data rows, or times that are not strictly increasing and uniform."""
    p = Path(path)
    name = str(p)
    header, rows, meta = _csv_rows(_read_text(p), name)
    cols = _csv_columns(header, name)
    values = np.empty((len(rows), len(cols)))
    lines: list[int] = []
    for r, (line, row) in enumerate(rows):
        if len(row) != len(header):
            n = len(row)
            raise WindError(
                f"{name}: line {line}: {n} field{'s' * (n != 1)}, the header has {len(header)}"
            )
        for c, (col, i) in enumerate(cols):
            values[r, c] = _cell(row[i], line, col, name)
        lines.append(line)
    if len(lines) < max(min_samples, 2):
        raise WindError(
            f"{name}: {len(lines)} data rows; at least {max(min_samples, 2)} are needed"
        )
    check_sampling(values[:, 0], name, rows=lines)
    meta = {**meta, "source_file": name}
    return WindSeries(values[:, 0], values[:, 1:], meta)


def write_csv(series: WindSeries, path: str | Path) -> Path:
    """Write `series` as CSV: a '# metadata: {json}' comment line, the header
    `time_s,u_x_m_s[,u_y_m_s,u_z_m_s]`, then one row per sample at full precision
    (%.17g, so a read gives back the same floats)."""
    p = Path(path)
    header = ",".join((TIME_COLUMN, *AXIS_COLUMNS[: series.n_axes]))
    data = np.column_stack([series.t, series.u])
    buf = io.StringIO()
    buf.write(_META_PREFIX + json.dumps(_json_safe(series.metadata)) + "\n")
    buf.write(header + "\n")
    np.savetxt(buf, data, fmt="%.17g", delimiter=",")
    tmp = p.with_name(p.name + ".part")  # renamed into place: a failed write leaves nothing
    try:
        tmp.write_text(buf.getvalue(), encoding="utf-8")
        tmp.replace(p)
    finally:
        tmp.unlink(missing_ok=True)
    return p


def _json_safe(meta: Mapping[str, Any]) -> dict[str, Any]:
    return json.loads(json.dumps(dict(meta), default=str))


# --- NetCDF ---------------------------------------------------------------------------------


def write_netcdf(series: WindSeries, path: str | Path) -> Path:
    """Write `series` as NetCDF4: coordinate `time` [s] and variables `u_x`[, `u_y`,
    `u_z`] [m s-1] with `units` and `long_name` attributes; the metadata as global
    attributes (lists and dicts as JSON text)."""
    import xarray as xr

    p = Path(path)
    data_vars = {
        NC_AXES[j]: (
            (NC_TIME,),
            series.u[:, j],
            {
                "units": NC_VELOCITY_UNITS,
                "long_name": f"wind velocity, {AXES[j]} component in frame N (n3 up)",
            },
        )
        for j in range(series.n_axes)
    }
    attrs = {
        k: (v if isinstance(v, (str, int, float)) and not isinstance(v, bool) else json.dumps(v))
        for k, v in _json_safe(series.metadata).items()
        if k != "source_file"
    }
    ds = xr.Dataset(
        data_vars,
        coords={NC_TIME: ((NC_TIME,), series.t, {"units": NC_TIME_UNITS, "long_name": "time"})},
        attrs=attrs,
    )
    tmp = p.with_name(p.name + ".part")
    try:
        ds.to_netcdf(tmp, engine="netcdf4")
        tmp.replace(p)
    finally:
        tmp.unlink(missing_ok=True)
    return p


def _units_ok(units: object, accepted: tuple[str, ...], time: bool) -> bool:
    text = str(units).strip()
    if text in accepted:
        return True
    return time and text.split(" since ")[0].strip() in accepted


def _nc_variable(ds: Any, var: str, name: str, accepted: tuple[str, ...], time: bool) -> Array:
    units = ds[var].attrs.get("units")
    if units is None:
        raise WindError(
            f"{name}: variable {var!r} has no 'units' attribute; expected {accepted[0]!r}"
        )
    if not _units_ok(units, accepted, time):
        raise WindError(
            f"{name}: variable {var!r} has units {str(units)!r}; expected {accepted[0]!r}"
        )
    values = np.asarray(ds[var].values, dtype=np.float64)
    if values.ndim != 1:
        raise WindError(f"{name}: variable {var!r} has dimensions {ds[var].dims}; expected (time,)")
    return values


def read_netcdf(path: str | Path, min_samples: int = 2) -> WindSeries:
    """Read a series written by `write_netcdf` (or any NetCDF file with a `time` [s]
    coordinate and `u_x`[, `u_y`, `u_z`] [m s-1] variables along it). Raises WindError
    (one line naming the file, the variable and the sample index) as `read_csv` does."""
    import xarray as xr

    p = Path(path)
    name = str(p)
    checks.check_input_file(p, "wind series file", WindError, head=name)
    try:
        ds = xr.load_dataset(p, decode_times=False, decode_timedelta=False)
    except (OSError, ValueError, RuntimeError) as err:
        raise WindError(f"{name}: not a readable NetCDF file ({type(err).__name__})") from None
    names = [v for v in (NC_TIME, NC_AXES[0]) if v not in ds.variables]
    if names:
        raise WindError(
            f"{name}: missing variable {names[0]!r}; expected {NC_TIME!r} [s] and "
            f"{NC_AXES[0]!r}[, {NC_AXES[1]!r}, {NC_AXES[2]!r}] [m s-1]"
        )
    if NC_AXES[2] in ds.variables and NC_AXES[1] not in ds.variables:
        raise WindError(f"{name}: variable {NC_AXES[2]!r} without {NC_AXES[1]!r}")
    t = _nc_variable(ds, NC_TIME, name, _TIME_UNITS_OK, time=True)
    comps = [v for v in NC_AXES if v in ds.variables]
    u = np.column_stack([_nc_variable(ds, v, name, _VELOCITY_UNITS_OK, time=False) for v in comps])
    if u.shape[0] != t.size:
        raise WindError(f"{name}: {u.shape[0]} velocities for {t.size} times")
    if t.size < max(min_samples, 2):
        raise WindError(f"{name}: {t.size} samples; at least {max(min_samples, 2)} are needed")
    check_values(u, name, columns=comps)
    check_sampling(t, name, column=NC_TIME)
    meta: dict[str, Any] = {}
    for k, v in ds.attrs.items():
        try:
            meta[k] = json.loads(v) if isinstance(v, str) and v[:1] in "[{" else v
        except ValueError:
            meta[k] = v
    meta["source_file"] = name
    return WindSeries(t, u, meta)


# --- by suffix ------------------------------------------------------------------------------

#: file suffixes understood by `read_series` and `write_series`
SUFFIXES = (".csv", ".nc")


def _suffix(path: Path) -> str:
    suffix = path.suffix.lower()
    if suffix not in SUFFIXES:
        raise WindError(
            f"{path}: unknown file type {path.suffix or '(no suffix)'!r}; use .csv or .nc"
        )
    return suffix


def read_series(path: str | Path, min_samples: int = 2) -> WindSeries:
    """`read_csv` or `read_netcdf` by the file's suffix (.csv, .nc)."""
    p = Path(path)
    if _suffix(p) == ".csv":
        return read_csv(p, min_samples)
    return read_netcdf(p, min_samples)


def write_series(series: WindSeries, path: str | Path) -> Path:
    """`write_csv` or `write_netcdf` by the file's suffix (.csv, .nc)."""
    p = Path(path)
    if _suffix(p) == ".csv":
        return write_csv(series, p)
    return write_netcdf(series, p)
