"""Writing results: never over an existing directory unless asked."""

from pathlib import Path

import xarray as xr


class OutputExistsError(FileExistsError):
    """The output directory already holds results."""


def check_output_dir(path: Path, overwrite: bool) -> Path:
    """Refuse (one-line error) a non-empty `path` unless `overwrite`; create nothing yet."""
    if path.exists() and not path.is_dir():
        raise OutputExistsError(f"output: {str(path)!r} exists and is not a directory")
    if path.exists() and any(path.iterdir()) and not overwrite:
        raise OutputExistsError(
            f"output: {str(path)!r} already exists and is not empty; "
            "choose another -o or pass --overwrite"
        )
    return path


def prepare_output_dir(path: Path, overwrite: bool) -> Path:
    """`check_output_dir`, then create the directory."""
    check_output_dir(path, overwrite).mkdir(parents=True, exist_ok=True)
    return path


def write_netcdf(ds: xr.Dataset, path: Path) -> Path:
    """Write the dataset as NetCDF4 (compressed), via a temporary file renamed into place."""
    tmp = path.with_suffix(".nc.part")
    enc = {
        name: {"zlib": True, "complevel": 4}
        for name, var in ds.data_vars.items()
        if var.dtype.kind == "f"
    }
    ds.to_netcdf(tmp, engine="netcdf4", encoding=enc)
    tmp.replace(path)
    return path
