"""All of a run's outputs into one folder, atomically: ``results.nc``, ``timeseries.csv``, the
figures and any extras (the VTU series).

Everything is written into a temporary folder beside the outputs first and moved into place
only when complete, so a failure or a kill never leaves half-written files behind.
"""

from __future__ import annotations

import os
import shutil
import tempfile
from pathlib import Path

import xarray as xr

from ..outdir import TEMP_PREFIX, remove_stale_temp
from ..plots import standard_plots
from .netcdf import write_results_nc
from .timeseries_csv import write_timeseries_csv


def write_results(ds: xr.Dataset, out_dir: str | Path, *, plots: bool = True,
                  extra=None, stationary: xr.Dataset | None = None) -> list[Path]:
    """Write ``results.nc``, ``timeseries.csv`` and (optionally) plots into ``out_dir``.

    ``stationary`` (optional) is the stationary comparison run, a Dataset of the same layout:
    it goes into the group ``stationary`` of ``results.nc`` (read both back with
    :func:`sealehl.io.netcdf.load_results`), into ``timeseries_stationary.csv``, and dashed
    into the plots. Files are written into a temporary folder in the same parent and moved
    into place only when all are complete (each by a rename), so a failure or a kill never
    leaves half-written files in ``out_dir``; the temporary folder of a writer that was killed
    (``.sealehl-<pid>-*``) is removed by the next write into the folder.
    ``extra(folder)`` may write more (e.g. the VTU series) into the temporary folder.
    Returns the paths written.
    """
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    remove_stale_temp(out_dir)  # of writers killed before they could remove theirs
    tmp = Path(tempfile.mkdtemp(prefix=f"{TEMP_PREFIX}{os.getpid()}-", dir=out_dir))
    try:
        write_results_nc(ds, tmp / "results.nc", stationary)
        write_timeseries_csv(ds, tmp / "timeseries.csv")
        if stationary is not None:
            write_timeseries_csv(stationary, tmp / "timeseries_stationary.csv")
        if plots:
            standard_plots(ds, tmp, stationary=stationary)
        if extra is not None:
            extra(tmp)
        written = []
        for f in sorted(tmp.iterdir()):
            target = out_dir / f.name
            if f.is_dir() and target.is_dir():
                shutil.rmtree(target)
            os.replace(f, target)
            written.append(target)
        return written
    finally:
        shutil.rmtree(tmp, ignore_errors=True)
