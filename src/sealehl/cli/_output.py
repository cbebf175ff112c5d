"""Output-folder check of the subcommands: a folder that cannot be written is found before any
work is done, as a CaseError naming the option (exit 2), not as a traceback at the end."""

from __future__ import annotations

import os
import tempfile
from pathlib import Path

from ..errors import CaseError


def check_output_folder(path: str | Path, option: str = "-o/--out") -> Path:
    """Raise CaseError unless ``path`` is (or can be created as) a folder files can be written
    in. Probes by creating the missing folders and a temporary file, then removes both again."""
    name = str(path)
    label = f"{option} {name!r}"
    if "\x00" in name:
        raise CaseError(f"{label}: a folder name cannot contain a NUL byte")
    p = Path(path)
    if p.exists() and not p.is_dir():
        raise CaseError(f"{label}: exists and is not a folder")
    created: list[Path] = []
    try:
        missing = []
        q = p.absolute()
        while not q.exists():
            missing.append(q)
            q = q.parent
        for folder in reversed(missing):
            folder.mkdir()
            created.append(folder)
        fd, probe = tempfile.mkstemp(prefix=".sealehl-probe-", dir=p)
        os.close(fd)
        os.unlink(probe)
    except OSError as exc:
        raise CaseError(f"{label}: cannot write there ({exc.strerror or exc})") from None
    finally:
        for folder in reversed(created):
            try:
                folder.rmdir()
            except OSError:
                pass
    return p
