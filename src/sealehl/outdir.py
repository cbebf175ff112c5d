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
import shutil
import tempfile
from pathlib import Path
from typing import Protocol

from .errors import CaseError

#: The lock file of a run inside its output folder (not an output).
LOCK_FILE = ".sealehl.lock"

#: Prefix of the temporary folders (and probe files) in an output folder: ``.sealehl-<pid>-``.
TEMP_PREFIX = ".sealehl-"


def _pid_alive(pid: int) -> bool:
    if os.name != "posix":  # (os.kill(pid, 0) would signal it there): keep its folder
        return True
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except (PermissionError, OSError):  # someone else's live process (or no way to tell)
        return True
    return True


def remove_stale_temp(out_dir: str | Path) -> list[Path]:
    """Remove the temporary folders of dead writers from ``out_dir``: ``.sealehl-<pid>-*``
    whose process is gone (a run killed while writing), and those without a process id (from
    sealehl versions before it was added). Returns what was removed."""
    removed = []
    try:
        entries = list(Path(out_dir).glob(TEMP_PREFIX + "*"))
    except OSError:
        return removed
    for path in entries:
        pid = path.name[len(TEMP_PREFIX):].split("-", 1)[0]
        if pid.isdigit() and _pid_alive(int(pid)):
            continue
        if path.is_dir() and not path.is_symlink():
            shutil.rmtree(path, ignore_errors=True)
        else:
            path.unlink(missing_ok=True)
        removed.append(path)
    return removed


def os_reason(exc: BaseException) -> str:
    """The short reason of an error from writing a file ("No space left on device"), also for
    h5py's long messages that carry only an ``errno = 28`` inside."""
    import re

    if isinstance(exc, OSError) and exc.strerror:
        return exc.strerror
    code = getattr(exc, "errno", None)
    if not code:
        found = re.search(r"errno = (\d+)", str(exc))
        code = int(found.group(1)) if found else None
    if code:
        return os.strerror(code)
    text = str(exc).strip().splitlines()
    return f"{type(exc).__name__}: {text[0] if text else ''}".strip()


class FileProbe(Protocol):
    """A writer's probe of a folder (e.g. :data:`sealehl.io.netcdf.PROBE`)."""

    #: what cannot be done when :meth:`write` raises (not an OSError)
    failure: str

    def missing(self) -> str | None:
        """Why the writer cannot be used at all (None: it can)."""

    def write(self, path: str) -> None:
        """Write a small file of the writer's kind at ``path``."""


def check_output_folder(path: str | Path, option: str | None = None, *,
                        probe: FileProbe | None = None) -> Path:
    """Raise :class:`CaseError` unless ``path`` is (or can be created as) a folder files can be
    written in; return it as a Path.

    ``option`` names it in messages (``"-o/--out"``; default ``output folder``). Probes by
    creating the missing folders and a temporary file, then removes both again. With a
    ``probe`` (a writer: :func:`sealehl.io.netcdf.check_output_folder`), the writer must be
    usable and the temporary file is written by it."""
    name = os.fspath(path) if isinstance(path, os.PathLike) else path
    label = f"{option or 'output folder'} {str(name)!r}"
    if not isinstance(name, str) or name == "":
        raise CaseError(f"{label}: an empty folder name; give a folder, e.g. out")
    if "\x00" in name:
        raise CaseError(f"{label}: a folder name cannot contain a NUL byte")
    p = Path(name)
    if p.exists() and not p.is_dir():
        raise CaseError(f"{label}: exists and is not a folder")
    missing = probe.missing() if probe is not None else None
    if missing:
        raise CaseError(f"{label}: {missing}")
    created: list[Path] = []
    scratch = None
    try:
        for folder in reversed(_missing_folders(p)):
            folder.mkdir()
            created.insert(0, folder)
        fd, scratch = tempfile.mkstemp(prefix=f"{TEMP_PREFIX}{os.getpid()}-probe-", suffix=".nc",
                                     dir=p)
        os.close(fd)
        if probe is not None:
            probe.write(scratch)
    except OSError as exc:
        raise CaseError(f"{label}: cannot write there ({os_reason(exc)})") from None
    except Exception as exc:  # noqa: BLE001  (a broken backend: h5py without its library, ...)
        what = probe.failure if probe is not None else "cannot write there"
        raise CaseError(f"{label}: {what} ({type(exc).__name__}: {exc})") from None
    finally:
        if scratch is not None:
            try:
                os.unlink(scratch)
            except OSError:
                pass
        _remove_empty(created)
    return p


def _missing_folders(folder: Path) -> list[Path]:
    """``folder`` and those of its parents that do not exist, deepest first."""
    return [q for q in (folder.absolute(), *folder.absolute().parents) if not q.exists()]


def _remove_empty(folders: list[Path]) -> None:
    """Remove ``folders`` (deepest first) while they are empty."""
    for folder in folders:
        try:
            folder.rmdir()
        except OSError:
            break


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
            self._created = _missing_folders(self.folder)  # (removed when still empty)
            self.folder.mkdir(parents=True, exist_ok=True)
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
        _remove_empty(self._created)
        self._created = []
