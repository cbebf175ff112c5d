"""``timeseries.csv``: every variable of the results Dataset over ``time``, one column each."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import xarray as xr


def column_name(ds: xr.Dataset, name: str) -> str:
    """The column of variable ``name``: ``name_unit`` (``m^3/s`` -> ``m3_per_s``)."""
    return f"{name}_{ds[name].attrs.get('units', '1').replace('^', '').replace('/', '_per_')}"


def write_timeseries_csv(ds: xr.Dataset, path: Path) -> None:
    """Write every variable over ``time`` as CSV columns named ``name_unit``."""
    cols = ["time"] + [v for v in ds.data_vars if ds[v].dims == ("time",)]
    header = ",".join(column_name(ds, c) for c in cols)
    table = np.column_stack([ds[c].values.astype(float) for c in cols])
    np.savetxt(path, table, delimiter=",", header=header, comments="", fmt="%.10g")
