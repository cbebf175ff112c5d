"""Output folders: the one check that a folder can be written (``sealehl run`` and the other
subcommands), and the lock that keeps two runs out of one folder.

:func:`check_output_folder` finds a folder that cannot be written before any work is done, as
a :class:`~sealehl.errors.CaseError` naming it (exit code 2), and leaves nothing behind: the
folders it had to create for its probe are removed again (a folder is created when something is
written into it). :class:`OutputLock` holds ``out/.sealehl.lock`` (``fcntl.flock``) for the whole
of a run; a lock of a process that died is free again (flock semantics), and the file is removed
when the run ends.
"""

from __future__ import annotations

import os
import tempfile
from pathlib import Path

from .errors import CaseError

#: The lock file of a run inside its output folder (not an output).
LOCK_FILE = ".sealehl.lock"


def check_output_folder(path: str | Path, option: str | None = None, *,
                        netcdf: bool = False) -> Path:
    """Raise :class:`CaseError` unless ``path`` is (or can be created as) a folder files can be
    written in; return it as a Path.

    ``option`` names it in messages (``"-o/--out"``; default ``output folder``). Probes by
    creating the missing folders and a temporary file, then removes both again. With
    ``netcdf``, the NetCDF backend (h5netcdf on h5py) must be importable and the probe is a
    small NetCDF file written by it."""
    name = os.fspath(path) if isinstance(path, os.PathLike) else path
    label = f"{option or 'output folder'} {str(name)!r}"
    if not isinstance(name, str) or name == "":
        raise CaseError(f"{label}: an empty folder name; give a folder, e.g. out")
    if "\x00" in name:
        raise CaseError(f"{label}: a folder name cannot contain a NUL byte")
    p = Path(name)
    if p.exists() and not p.is_dir():
        raise CaseError(f"{label}: exists and is not a folder")
    if netcdf:
        try:
            import h5netcdf  # noqa: F401
            import h5py  # noqa: F401
        except ImportError as exc:
            raise CaseError(f"{label}: results.nc cannot be written, the NetCDF backend is "
                            f"missing ({exc}); install it with: pip install h5netcdf h5py") from None
    created: list[Path] = []
    probe = None
    try:
        missing = []
        q = p.absolute()
        while not q.exists() and q != q.parent:
            missing.append(q)
            q = q.parent
        for folder in reversed(missing):
            folder.mkdir()
            created.append(folder)
        fd, probe = tempfile.mkstemp(prefix=f".sealehl-{os.getpid()}-probe-", suffix=".nc",
                                     dir=p)
        os.close(fd)
        if netcdf:
            import numpy as np
            import xarray as xr

            xr.Dataset({"probe": ("x", np.zeros(1))}).to_netcdf(probe, engine="h5netcdf")
    except OSError as exc:
        raise CaseError(f"{label}: cannot write there ({_reason(exc)})") from None
    except Exception as exc:  # noqa: BLE001  (a broken backend: h5py without its library, ...)
        raise CaseError(f"{label}: results.nc cannot be written by the NetCDF backend "
                        f"({type(exc).__name__}: {exc})") from None
    finally:
        if probe is not None:
            try:
                os.unlink(probe)
            except OSError:
                pass
        for folder in reversed(created):
            try:
                folder.rmdir()
            except OSError:
                pass
    return p


def _reason(exc: BaseException) -> str:
    from .results import os_reason

    return os_reason(exc)


class OutputLock:
    """An exclusive lock on an output folder for one run (a context manager): the file
    ``folder/.sealehl.lock`` locked with ``fcntl.flock`` and holding the run's process id.

    Entering creates the folder if needed; a folder locked by another process raises
    :class:`CaseError` ("in use by another sealehl run (pid N)"). Leaving removes the lock file
    (and the folder, if the lock created it and it is still empty). Where ``fcntl`` is missing
    nothing is locked."""

    def __init__(self, folder: str | Path) -> None:
        self.folder = Path(folder)
        self.path = self.folder / LOCK_FILE
        self._fd: int | None = None
        self._created: list[Path] = []

    def __enter__(self):
        try:
            import fcntl
        except ImportError:  # (not on every platform: no lock)
            return self
        if not self.folder.is_dir():
            missing = [self.folder, *(p for p in self.folder.parents if not p.exists())]
            self.folder.mkdir(parents=True, exist_ok=True)
            self._created = missing  # (deepest first: removed in this order when still empty)
        while True:
            fd = os.open(self.path, os.O_RDWR | os.O_CREAT, 0o644)
            try:
                fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
            except OSError:
                try:
                    pid = os.read(fd, 64).decode(errors="replace").strip() or "unknown"
                finally:
                    os.close(fd)
                self._remove_created()
                raise CaseError(f"{self.folder}/ is in use by another sealehl run (pid {pid}); "
                                "wait for it to end, or choose another output folder") from None
            try:  # the file may have been removed (and made anew) by its last holder meanwhile
                same = os.path.samestat(os.fstat(fd), os.stat(self.path))
            except OSError:
                same = False
            if same:
                break
            os.close(fd)
        os.ftruncate(fd, 0)
        os.write(fd, f"{os.getpid()}\n".encode())
        self._fd = fd
        return self

    def __exit__(self, *exc) -> None:
        if self._fd is None:
            return
        try:  # removed while still held: a process waiting on it sees another file and retries
            self.path.unlink(missing_ok=True)
        except OSError:
            pass
        os.close(self._fd)
        self._fd = None
        self._remove_created()

    def _remove_created(self) -> None:
        for folder in self._created or ():
            try:
                folder.rmdir()  # (only if empty)
            except OSError:
                break
        self._created = []
