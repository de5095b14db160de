"""The figures `flighttrain run` writes, chosen by what the run has (docs/results.md,
"Figures")."""

from pathlib import Path

import xarray as xr


def run_figures(ds: xr.Dataset, out: Path, snapshot_times: list[float] | None = None) -> list[Path]:
    """Write every figure that applies to the run into `out`; the files written."""
    from flighttrain.plots import deployment, descent, pointing, ripstitch

    files = [descent.time_histories(ds, out / "time_histories.png")]
    if "swing_deg" in ds or snapshot_times is not None:
        files.append(descent.snapshots(ds, out / "snapshots.png", times=snapshot_times))
    if "pointing_error_arcsec" in ds:
        files.append(pointing.pointing_histories(ds, out / "pointing.png"))
    if "phase" in ds.coords:
        files.append(deployment.sequence(ds, out / "sequence.png"))
        files.append(deployment.phase_snapshots(ds, out / "phase_snapshots.png"))
    if "ripstitch" in ds.coords:
        files.append(ripstitch.force_elongation(ds, out / "ripstitch.png"))
    return files
