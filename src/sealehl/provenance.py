"""Where a result came from: the versions of sealehl and of the libraries that computed it.

Stored as global attributes of every results Dataset (``provenance_*``), so a ``results.nc``
says which code produced it. No time stamp and no host name: two runs of the same case on the
same installation give byte-identical files.
"""

from __future__ import annotations

import platform
import sys
from functools import cache
from importlib import metadata

from ._version import __version__

#: The distributions whose versions are recorded (the numerics, meshing and the NetCDF writer).
PACKAGES = ("jax", "jaxlib", "numpy", "scipy", "gmsh", "xarray", "h5netcdf", "h5py", "pint",
            "pydantic")


def _version(name: str) -> str:
    try:
        return metadata.version(name)
    except metadata.PackageNotFoundError:
        return "not installed"


@cache
def provenance() -> dict[str, str]:
    """``{"provenance_sealehl": "0.1.0", "provenance_python": "3.11.7", ...}``: the versions of
    sealehl, Python, the packages of :data:`PACKAGES` and the platform (OS and machine)."""
    info = {"sealehl": __version__, "python": platform.python_version(),
            **{name: _version(name) for name in PACKAGES},
            "platform": f"{platform.system()} {platform.release()} {platform.machine()}",
            "python_implementation": f"{platform.python_implementation()} ({sys.platform})"}
    return {f"provenance_{k}": v for k, v in info.items()}
