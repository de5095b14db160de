"""CSV export of a results dataset (`flighttrain export DIR --format csv`).

One CSV per group of variables that share dimensions, in long ("tidy") form, as
`xarray.Dataset.to_dataframe` lays it out: one column per dimension (its labels: node
and link names, axis letters, time in s) and one per variable, each header
`name [units]`. Files are named by the dimensions, joined by `_`: `time.csv` holds the
scalar time series, `time_node_axis.csv` positions and velocities, `time_link.csv`
tensions, `event.csv` the events, and so on. `attributes.csv` lists the scalar
attributes (status, solver counters, deployment checks); the scenario is
scenario.toml beside result.nc.
"""

import csv
from pathlib import Path

import numpy as np
import xarray as xr


def _header(ds: xr.Dataset, name: str) -> str:
    if name not in ds.variables:
        return name  # a dimension without labels: the position along it
    var = ds.variables[name]
    units = str(var.attrs.get("units", ""))
    if name == "time":
        units = "s"  # seconds from the start of the run, whatever the file's CF epoch says
    return f"{name} [{units}]" if units else name


#: coordinates that repeat a dimension's own labels
_ALIASES = ("node_name", "link_name")


def groups(ds: xr.Dataset) -> dict[tuple[str, ...], list[str]]:
    """Data variables grouped by their dimensions, in dataset order."""
    out: dict[tuple[str, ...], list[str]] = {}
    for name, var in ds.data_vars.items():
        out.setdefault(tuple(str(d) for d in var.dims), []).append(str(name))
    return out


def export_csv(ds: xr.Dataset, out: Path) -> list[Path]:
    """Write the CSVs of `ds` into the folder `out` (module docstring); the files."""
    files = []
    for dims, names in groups(ds).items():
        stem = "_".join(dims) if dims else "scalars"
        sub = ds[names]
        # keep the labels along these dimensions (event names, node kinds); the name
        # coordinates repeat the node and link index, and others would broadcast
        drop = [
            str(c)
            for c in sub.coords
            if c not in sub.dims and (not set(sub[c].dims) <= set(dims) or c in _ALIASES)
        ]
        frame = sub.drop_vars(drop).to_dataframe()
        frame.index.names = [_header(ds, str(n)) for n in frame.index.names]
        frame.columns = [_header(ds, str(c)) for c in frame.columns]
        path = out / f"{stem}.csv"
        frame.to_csv(path, float_format="%.17g", index=bool(dims))
        files.append(path)
    path = out / "attributes.csv"
    with path.open("w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["attribute", "value"])
        for key, value in ds.attrs.items():
            if key != "scenario_toml" and np.ndim(value) == 0:
                w.writerow([key, value])
    files.append(path)
    return files
