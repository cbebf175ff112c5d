"""``results.nc``: the results Dataset as NetCDF-4 (h5netcdf on h5py), written and read back.

:func:`write_results_nc` writes a run's Dataset and, as the group :data:`STATIONARY_GROUP`, its
stationary comparison run; :func:`load_results` reads both back; :func:`write_dataset` writes
one Dataset by a rename (complete or absent: the stationary child's result). The h5netcdf
probe of an output folder, :data:`PROBE` (the backend is importable and writes a small file
there), makes :func:`check_output_folder` refuse a folder before a run starts.
"""

from __future__ import annotations

import os
from pathlib import Path

import numpy as np
import xarray as xr

from .. import outdir

ENGINE = "h5netcdf"
#: The NetCDF group of ``results.nc`` that holds the stationary comparison run.
STATIONARY_GROUP = "stationary"


def write_results_nc(ds: xr.Dataset, path: Path, stationary: xr.Dataset | None = None) -> None:
    """Write ``ds`` into ``path`` and ``stationary`` (if any) as its group ``stationary``."""
    ds.to_netcdf(path, engine=ENGINE)
    if stationary is not None:
        stationary.to_netcdf(path, engine=ENGINE, mode="a", group=STATIONARY_GROUP)


def write_dataset(ds: xr.Dataset, path: Path) -> None:
    """``ds.to_netcdf`` into ``path`` by a rename: complete or absent."""
    tmp = path.with_name(f".{path.name}.{os.getpid()}.tmp")
    try:
        ds.to_netcdf(tmp, engine=ENGINE)
        os.replace(tmp, path)
    finally:
        tmp.unlink(missing_ok=True)


def read_dataset(path: str | Path) -> xr.Dataset:
    """One NetCDF file's (root) Dataset, loaded into memory."""
    return xr.load_dataset(path, engine=ENGINE)


def load_results(path: str | Path) -> tuple[xr.Dataset, xr.Dataset | None]:
    """Read a ``results.nc`` (or the folder holding it): the run's Dataset and the
    stationary comparison run's (None when the file has no ``stationary`` group)."""
    import h5netcdf

    path = Path(path)
    if path.is_dir():
        path = path / "results.nc"
    ds = xr.load_dataset(path, engine=ENGINE)
    with h5netcdf.File(path, "r") as f:
        has_stationary = STATIONARY_GROUP in f.groups
    stationary = (xr.load_dataset(path, engine=ENGINE, group=STATIONARY_GROUP)
                  if has_stationary else None)
    return ds, stationary


class _NetcdfProbe:
    """The probe of :func:`sealehl.outdir.check_output_folder` for ``results.nc``."""

    failure = "results.nc cannot be written by the NetCDF backend"

    @staticmethod
    def missing() -> str | None:
        """Why the backend cannot be used (None: it imports)."""
        try:
            import h5netcdf  # noqa: F401
            import h5py  # noqa: F401
        except ImportError as exc:
            return (f"results.nc cannot be written, the NetCDF backend is missing ({exc}); "
                    "install it with: pip install h5netcdf h5py")
        return None

    @staticmethod
    def write(path: str) -> None:
        """A small NetCDF file at ``path``."""
        xr.Dataset({"probe": ("x", np.zeros(1))}).to_netcdf(path, engine=ENGINE)


#: The h5netcdf probe of an output folder.
PROBE = _NetcdfProbe()


def check_output_folder(out_dir: str | Path, option: str | None = None) -> Path:
    """Make sure ``results.nc`` can be written into ``out_dir`` before a run starts: the
    folder check of every subcommand (:func:`sealehl.outdir.check_output_folder`) with the
    NetCDF backend's probe (missing folders are created for it and removed again). Raises
    :class:`~sealehl.errors.CaseError` naming the folder and why."""
    return outdir.check_output_folder(out_dir, option, probe=PROBE)
