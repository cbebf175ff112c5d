"""A parameter sweep: a base case, overrides and swept keys (:mod:`.sweep_spec`), each point a
run on a Dask worker (:mod:`.engine`), the results one Dataset (:mod:`.combine`) written to
``out/sweep.nc``. What ``sealehl sweep SWEEP.toml`` runs; ``docs/sweeps.md``.
"""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path

import xarray as xr

from ..errors import CaseError
from .combine import sweep_dataset
from .engine import Outcome, check_workers, run_points
from .sweep_spec import SweepSpec, read_sweep, sweep_from_dict

#: The combined Dataset of a sweep in its output folder.
SWEEP_FILE = "sweep.nc"


def load_sweep(spec_or_path: SweepSpec | dict | str | Path, compute: Callable | None = None
               ) -> SweepSpec:
    """A validated sweep from a sweep file's path, a dictionary of its schema (a relative case
    from the working directory) or a :class:`SweepSpec` (CaseError for bad input)."""
    if isinstance(spec_or_path, SweepSpec):
        return spec_or_path
    if isinstance(spec_or_path, dict):
        return sweep_from_dict(spec_or_path, compute=compute)
    if isinstance(spec_or_path, str | Path):
        if str(spec_or_path) == "":
            raise CaseError("sweep file '': give a sweep file, e.g. examples/sweeps/speed_viscosity.toml")
        return read_sweep(spec_or_path, compute=compute)
    raise CaseError(f"sweep = {spec_or_path!r}: expected a sweep file's path, a dictionary or "
                    "a SweepSpec")


def sweep(spec_or_path: SweepSpec | dict | str | Path, out: str | Path = "out", *,
          scheduler: str | None = None, workers: int | None = None,
          compute: Callable | None = None, progress: bool = False,
          outcomes: list[Outcome] | None = None) -> xr.Dataset:
    """Run a sweep and return its combined Dataset, also written to ``out/sweep.nc``.

    Parameters
    ----------
    spec_or_path
        A sweep file (``SWEEP.toml``), a dictionary of the same schema, or a validated
        :class:`~sealehl.studies.sweep_spec.SweepSpec`. Every point is validated before
        anything is written or any worker starts (:class:`~sealehl.errors.CaseError`).
    out
        The output folder: ``sweep.nc`` and ``points/<key>.nc`` (one per point). Points whose
        file is there from an earlier run of the same case are not run again.
    scheduler, workers
        The address of a running Dask scheduler, or the number of worker processes of the
        local cluster (default one per core, at most the points); not both.
    compute
        What a point runs: a module-level callable Case -> xarray.Dataset (default
        :func:`sealehl.simulate`).
    progress
        A progress bar over the points.
    outcomes
        A list that receives each point's :class:`~sealehl.studies.engine.Outcome`.

    A point that fails (or raises) is recorded in the Dataset's ``status`` and ``message``
    (``attrs["status"] == "failed"`` when any did) and does not stop the others.
    """
    from ..io.netcdf import check_output_folder, write_dataset
    from ..outdir import OutputLock

    check_workers(workers, scheduler)
    spec = load_sweep(spec_or_path, compute)
    out = check_output_folder(out, "-o/--out")
    with OutputLock(out):
        done = run_points(spec.points, out, compute=compute, scheduler=scheduler,
                          workers=workers, progress=progress)
        ds = sweep_dataset(spec, done)
        write_dataset(ds, Path(out) / SWEEP_FILE)
    if outcomes is not None:
        outcomes.extend(done)
    return ds
