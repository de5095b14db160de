"""Results: diagnostics computed from saved states, the xarray dataset, NetCDF I/O."""
