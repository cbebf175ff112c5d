"""A case as TOML text with every value in SI (stored in the results and checkpoints)."""

from __future__ import annotations

from pathlib import Path

import tomli_w

from .files import resolve_file_fields
from .model import Case

#: First line of a case written by :func:`case_to_toml`: its bare numbers are SI on purpose
#: (no :class:`~sealehl.errors.BareNumberWarning` when it is read back).
SI_HEADER = "# sealehl case: every value in SI units\n"


def case_to_toml(case: Case, files_from: Path | None = None) -> str:
    """The case as TOML text with every value in SI (stored in the results); with
    ``files_from``, relative input-file names made absolute from that folder."""
    data = case.model_dump(mode="json", exclude_none=True)
    if files_from is not None:
        resolve_file_fields(data, files_from)
    return SI_HEADER + tomli_w.dumps(data)
