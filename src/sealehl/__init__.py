"""sealehl: transient elastohydrodynamic simulation of translational hydraulic seals.

The public API (everything the CLI does is a function here):

- :func:`load_case` — read and validate a TOML case file (``overrides`` like ``--set``)
- :func:`simulate` — run a case, return the results as an :class:`xarray.Dataset`
- :func:`run` — simulate and write ``results.nc``, ``timeseries.csv`` and plots to a folder;
  :func:`load_results` reads them back; :func:`stationary_variant` — the paper's stationary
  comparison model of a case; :func:`resume` — continue a killed or interrupted run from its
  checkpoint (``sealehl run --resume DIR``)
- :func:`validate` — run the verification cases against their references
- :func:`contact_table_for_case`, :func:`write_contact_files` — Persson contact curves of a case
  (what ``sealehl contact`` writes); :func:`contact_curves` for a spectrum and modulus
- :func:`mount_case`, :func:`write_mount_files` — a rod seal mounted in its ``[gland]`` by
  interference and sealing ``gland.pressure`` (static; what ``sealehl mount`` writes)
- :func:`sweep` — a parameter sweep of a case on a Dask cluster, one Dataset
  (``sealehl sweep SWEEP.toml``; :mod:`sealehl.studies`)

The physics lives in sub-packages (``sealehl.film``, ``sealehl.contact``, ``sealehl.materials``,
``sealehl.solid``, ``sealehl.geometry``); names above are imported lazily so that
``import sealehl`` stays cheap.
"""

from __future__ import annotations

from importlib import import_module

from ._version import __version__
from .case import Case, case_from_dict, load_case
from .errors import CaseError, ConvergenceError, SealehlError, SimulationError

_LAZY = {
    "simulate": "sealehl.simulation",
    "run": "sealehl.simulation",
    "resume": "sealehl.simulation",
    "build_model": "sealehl.build",
    "stationary_variant": "sealehl.stationary",
    "load_results": "sealehl.io.netcdf",
    "validate": "sealehl.validation",
    "contact_curves": "sealehl.contact",
    "contact_table_for_case": "sealehl.build.contact",
    "write_contact_files": "sealehl.cli.contact",
    "sweep": "sealehl.studies.sweep",
    "mount_case": "sealehl.build.gland",
    "write_mount_files": "sealehl.cli.mount",
}

__all__ = [
    "Case",
    "CaseError",
    "ConvergenceError",
    "SealehlError",
    "SimulationError",
    "__version__",
    "build_model",
    "case_from_dict",
    "contact_curves",
    "contact_table_for_case",
    "load_case",
    "load_results",
    "mount_case",
    "resume",
    "run",
    "simulate",
    "stationary_variant",
    "sweep",
    "validate",
    "write_contact_files",
    "write_mount_files",
]


def __getattr__(name: str):
    if name in _LAZY:
        module = import_module(_LAZY[name])
        return getattr(module, "run_all" if name == "validate" else name)
    raise AttributeError(f"module 'sealehl' has no attribute {name!r}")
