"""Derived tables kept on disk between runs: a store of named arrays by the hash of their inputs.

The tables a case derives from its inputs (the sliding-speed Persson table, the effective-medium
flow factors, the Persson contact table at rest) take from milliseconds to seconds to build and
are the same in every process that runs the case: the run and its stationary child, every test.
:class:`TableStore` keeps their *numbers*: ``store.cached(tag, parts, build)`` returns the dict
of arrays that ``build()`` makes, from the file ``<tag>-<hash>.npz`` when an earlier process
wrote it. The hash covers the tag (the table's name and the version of the code that builds it,
bumped when its math changes), sealehl's version, the source files of the packages that compute
tables (so an edit there makes new keys) and ``parts``, every input the table depends on (arrays
by dtype, shape and bytes; floats exactly). The caller rebuilds its objects from the
arrays in both cases, so a table from disk equals a fresh one bit for bit.

Files are written to a temporary name and renamed (``os.replace``), so two processes racing
leave one valid file; a file that cannot be read (truncated, corrupt, another format) is ignored
and written again, and a folder that cannot be written only costs the rebuild: a cache never
stops a run.

The folder is ``$SEALEHL_TABLE_CACHE``, else ``$XDG_CACHE_HOME/sealehl/tables``
(``~/.cache/sealehl/tables``, beside the compile cache of :mod:`sealehl._jax`);
``SEALEHL_TABLE_CACHE=""`` switches it off (:func:`table_store` returns None). Nothing in the
physics packages imports this module: their table functions take a ``store`` (any object with
this ``cached`` method) from :mod:`sealehl.build`.
"""

from __future__ import annotations

import functools
import hashlib
import os
import re
import tempfile
from collections.abc import Callable
from pathlib import Path

import numpy as np

from ._version import __version__

__all__ = ["CODE_PACKAGES", "ENV_VAR", "TableStore", "code_fingerprint", "table_key",
           "table_store"]

#: The environment variable naming the folder ("" switches the cache off).
ENV_VAR = "SEALEHL_TABLE_CACHE"

_KEY_ENTRY = "__key__"  # each file carries its full key: a file of another key is not used


def _feed(h, part) -> None:
    """Hash one input, typed, so that (1, "1"), 1.0 and [1.0] give different keys."""
    if isinstance(part, np.ndarray):
        if part.dtype == object:
            raise TypeError("table_key: object arrays cannot be hashed; pass numbers or strings")
        a = np.ascontiguousarray(part)
        h.update(f"a{a.dtype.str}{a.shape}:".encode())
        h.update(a.tobytes())
    elif isinstance(part, bool | np.bool_):
        h.update(f"b{bool(part)};".encode())
    elif isinstance(part, int | np.integer):
        h.update(f"i{int(part)};".encode())
    elif isinstance(part, float | np.floating):
        h.update(f"f{float(part).hex()};".encode())
    elif isinstance(part, str):
        h.update(f"s{len(part)}:{part}".encode())
    elif part is None:
        h.update(b"n;")
    elif isinstance(part, tuple | list):
        h.update(f"t{len(part)}(".encode())
        for p in part:
            _feed(h, p)
        h.update(b")")
    else:
        raise TypeError(f"table_key: cannot hash an input of type {type(part).__name__}; "
                        "allowed: NumPy arrays, numbers, strings, None and tuples of them")


#: The packages whose source the tables are computed by: an edit of any of their files makes
#: new keys (so a table never outlives the code that made it, whatever the tags say).
CODE_PACKAGES = ("contact", "film", "materials")


@functools.lru_cache(maxsize=4)
def code_fingerprint(packages: tuple[str, ...] | None = CODE_PACKAGES) -> str:
    """The SHA-256 of the source files of ``packages`` (sub-packages of sealehl; None: every
    module of sealehl, what a whole simulation runs), read once a process."""
    root = Path(__file__).resolve().parent
    h = hashlib.sha256()
    try:
        paths = (sorted(root.rglob("*.py")) if packages is None else
                 [path for package in packages for path in sorted((root / package).rglob("*.py"))])
        for path in paths:
            h.update(path.relative_to(root).as_posix().encode() + b"\0")
            h.update(path.read_bytes())
    except OSError:
        return "source unreadable"
    return h.hexdigest()


def table_key(tag: str, parts) -> str:
    """The hex SHA-256 of ``tag``, sealehl's version, the source of the packages that compute
    tables (:func:`code_fingerprint`) and ``parts`` (typed: arrays by dtype, shape and bytes,
    floats exactly)."""
    h = hashlib.sha256()
    _feed(h, ("sealehl-table", __version__, code_fingerprint(), tag, parts))
    return h.hexdigest()


class TableStore:
    """Named arrays kept in ``folder`` as ``.npz`` files, one per key (module doc)."""

    def __init__(self, folder: str | os.PathLike) -> None:
        self.folder = Path(folder)

    def __repr__(self) -> str:
        return f"TableStore({str(self.folder)!r})"

    def path(self, tag: str, key: str) -> Path:
        """The file of ``key``: the tag (made file-safe) and 32 hex digits of the key."""
        return self.folder / f"{re.sub(r'[^A-Za-z0-9_.-]+', '_', tag)}-{key[:32]}.npz"

    def get(self, tag: str, key: str) -> dict[str, np.ndarray] | None:
        """The arrays stored under ``key``, or None when there is no readable file for it."""
        try:  # (the file opened here: np.load leaves its own open when the zip is bad)
            with open(self.path(tag, key), "rb") as f, np.load(f, allow_pickle=False) as data:
                arrays = {name: data[name] for name in data.files}  # read all: lazy otherwise
        except Exception:  # noqa: BLE001  (missing, truncated, not an npz: rebuild)
            return None
        if str(arrays.pop(_KEY_ENTRY, "")) != key:
            return None
        return arrays

    def put(self, tag: str, key: str, arrays: dict[str, np.ndarray]) -> None:
        """Write ``arrays`` under ``key`` atomically; an unwritable folder is left alone."""
        target = self.path(tag, key)
        tmp = None
        try:
            target.parent.mkdir(parents=True, exist_ok=True)
            fd, tmp = tempfile.mkstemp(dir=target.parent, prefix=".tmp-", suffix=".npz")
            with os.fdopen(fd, "wb") as f:
                np.savez(f, **{_KEY_ENTRY: np.array(key)}, **arrays)
            os.replace(tmp, target)
            tmp = None
        except OSError:
            pass
        finally:
            if tmp is not None:
                try:
                    os.unlink(tmp)
                except OSError:
                    pass

    def cached(self, tag: str, parts, build: Callable[[], dict]) -> dict[str, np.ndarray]:
        """The arrays of ``build()`` for these inputs: read from disk when stored, else built
        and stored. ``build`` returns a dict of names to arrays (or numbers and strings)."""
        key = table_key(tag, parts)
        arrays = self.get(tag, key)
        if arrays is None:
            arrays = {name: np.asarray(value) for name, value in build().items()}
            self.put(tag, key, arrays)
        return arrays


def default_folder() -> Path | None:
    """``$SEALEHL_TABLE_CACHE`` (None when it is empty), else ``$XDG_CACHE_HOME/sealehl/tables``
    (``~/.cache/sealehl/tables``)."""
    explicit = os.environ.get(ENV_VAR)
    if explicit is not None:
        return Path(explicit) if explicit else None
    base = os.environ.get("XDG_CACHE_HOME") or str(Path.home() / ".cache")
    return Path(base) / "sealehl" / "tables"


def table_store() -> TableStore | None:
    """The store of this process's environment (read at each call), None when switched off."""
    folder = default_folder()
    return None if folder is None else TableStore(folder)
