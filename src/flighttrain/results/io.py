"""Writing results: never over an existing directory unless asked, never a half-written
file left behind, and a run whose write failed kept where it can be found.

A result is written to `NAME.part` and renamed into place, so a file called `result.nc`
is always whole. A `.part` file in an output folder is what a process killed while
writing left: `check_output_dir` names it.
"""

import contextlib
import math
import os
import resource
import shutil
import tempfile
from pathlib import Path

import xarray as xr

from flighttrain.checks import check_output_folder, format_bytes
from flighttrain.errors import ScenarioError

RESULT = "result.nc"
PART = ".part"


class OutputExistsError(FileExistsError):
    """The output directory already holds results."""


class OutputPathError(ScenarioError):
    """An output path that cannot be used (a file, an unwritable or too long path)."""


class ResultsWriteError(RuntimeError):
    """Writing a result failed (a full disk, a file-size limit). The message is one line;
    `dataset` holds the run that was not written, so an API caller can write it
    elsewhere, and `kept` the file it was saved to instead, if any."""

    def __init__(self, message: str, dataset: xr.Dataset, kept: Path | None = None) -> None:
        super().__init__(message)
        self.dataset = dataset
        self.kept = kept


def _leftovers(path: Path) -> list[str]:
    return sorted(p.name for p in path.iterdir() if p.name.endswith(PART))


def check_output_dir(path: Path, overwrite: bool) -> Path:
    """Refuse (one-line error) a path that cannot become the output folder, a folder
    holding a partial file a killed run left, or a non-empty one unless `overwrite`;
    create nothing yet."""
    check_output_folder(path, "output", OutputPathError)
    if path.is_dir() and not overwrite:
        parts = _leftovers(path)
        if parts:
            raise OutputExistsError(
                f"output: {str(path)!r} holds {', '.join(map(repr, parts))}, the partial file of "
                "a run stopped while writing it (it cannot be read); remove it or pass --overwrite"
            )
        if any(path.iterdir()):
            raise OutputExistsError(
                f"output: {str(path)!r} already exists and is not empty; "
                "choose another -o or pass --overwrite"
            )
    return path


def prepare_output_dir(path: Path, overwrite: bool) -> Path:
    """`check_output_dir`, then create the directory (and, overwriting, remove the
    partial files a killed run left in it)."""
    check_output_dir(path, overwrite).mkdir(parents=True, exist_ok=True)
    if overwrite:
        for name in _leftovers(path):
            (path / name).unlink(missing_ok=True)
    return path


#: what a compressed NetCDF file may take beyond its variables' raw bytes (HDF5 metadata
#: and chunk headers: a few kB for the presets) [bytes], and as a share of them
_OVERHEAD_BYTES = 2**20
_OVERHEAD_SHARE = 0.05


def _room(folder: Path) -> tuple[float, str]:
    """How much one file in `folder` may take [bytes] and why: the file-size limit
    (ulimit -f) or the disk's free space, whichever is smaller."""
    limit = resource.getrlimit(resource.RLIMIT_FSIZE)[0]
    room, why = math.inf, ""
    if limit != resource.RLIM_INFINITY:
        room, why = float(limit), f"the file size limit (ulimit -f) is {format_bytes(limit)}"
    with contextlib.suppress(OSError):
        free = shutil.disk_usage(folder).free
        if free < room:
            room, why = float(free), f"the disk holding it has {format_bytes(free)} free"
    return room, why


def _check_room(ds: xr.Dataset, path: Path) -> None:
    """Refuse, before HDF5 touches the disk, a file that cannot fit: a write that fails
    inside HDF5 leaves its file open in the library (the space of the deleted partial
    file held until the process ends). Only when room is short is the file encoded in
    memory to learn its exact size."""
    room, why = _room(path.parent)
    if ds.nbytes * (1.0 + _OVERHEAD_SHARE) + _OVERHEAD_BYTES <= room:
        return
    size = len(ds.to_netcdf(engine="netcdf4", encoding=_encoding(ds)))
    if size > room:
        raise ResultsWriteError(
            f"writing {str(path)!r} failed: it needs {format_bytes(size)} and {why}", ds
        )


def _why(err: BaseException, folder: Path) -> str:
    """What made a write fail, in words (HDF5 says only 'NetCDF: HDF error'), with the
    size limit or the free space when they are short."""
    text = str(err).strip().splitlines()[0] if str(err).strip() else type(err).__name__
    room, why = _room(folder)
    return f"{text}; {why}" if why and room < 64 * 2**20 else text


def _encoding(ds: xr.Dataset) -> dict[str, dict[str, object]]:
    """Every float variable deflated at zlib's level 1, after HDF5's byte shuffle
    (xarray's default, kept explicit): level 4 writes a file only about 2 % smaller for
    1.2 times the CPU (bench/netcdf_write.py)."""
    return {
        str(name): {"zlib": True, "complevel": 1, "shuffle": True}
        for name, var in ds.data_vars.items()
        if var.dtype.kind == "f"
    }


def write_netcdf(ds: xr.Dataset, path: Path) -> Path:
    """Write the dataset as NetCDF4 (compressed), via a temporary file renamed into place.
    A write that cannot fit or fails removes the temporary file and raises
    ResultsWriteError (one line)."""
    _check_room(ds, path)
    tmp = path.with_name(path.name + PART)
    try:
        ds.to_netcdf(tmp, engine="netcdf4", encoding=_encoding(ds))
        tmp.replace(path)
    except (OSError, RuntimeError) as err:
        tmp.unlink(missing_ok=True)
        raise ResultsWriteError(
            f"writing {str(path)!r} failed: {_why(err, path.parent)}", ds
        ) from None
    except BaseException:  # a Ctrl-C outside a guarded run: leave no partial file
        tmp.unlink(missing_ok=True)
        raise
    return path


def keep_elsewhere(err: ResultsWriteError, name: str) -> ResultsWriteError:
    """After a failed write, try once to save the run in the temporary folder (TMPDIR);
    the returned error's message says where it is, or that this failed too."""
    folder = Path(tempfile.gettempdir())
    target: Path | None = None
    try:
        fd, spare = tempfile.mkstemp(prefix=f"flighttrain-{name}-", suffix=".nc", dir=folder)
        os.close(fd)
        target = Path(spare)
        write_netcdf(err.dataset, target)
    except (ResultsWriteError, OSError) as again:
        if target is not None:
            target.unlink(missing_ok=True)
        reason = str(again).split(" failed: ", 1)[-1]
        return ResultsWriteError(
            f"{err}; no partial file is left, and the run could not be kept in "
            f"{str(folder)!r} either ({reason})",
            err.dataset,
        )
    return ResultsWriteError(
        f"{err}; no partial file is left, and the run is kept in {str(target)!r}",
        err.dataset,
        target,
    )


def mark_incomplete(ds: xr.Dataset, message: str, path: Path | None = None) -> None:
    """Mark a complete run incomplete with `message` (a Ctrl-C after its last sample:
    every sample is there, but the user asked it to stop), in `ds` and in the file
    `path` written from it, in place."""
    if ds.attrs.get("status") != "complete":
        return
    ds.attrs["status"] = "incomplete"
    ds.attrs["message"] = message
    if path is not None:
        import netCDF4

        with netCDF4.Dataset(path, "a") as nc:
            nc.setncattr("status", "incomplete")
            nc.setncattr("message", message)
