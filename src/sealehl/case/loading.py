"""Loading a case: files and bundled cases, ``--set`` overrides, validation, bare-number warnings.

:func:`load_case` reads a TOML case file (or a bundled case by name), applies ``--set``
overrides, validates it (:func:`case_from_dict`) and warns about bare numbers that are most
likely millimetres. ``needs`` names the command the case is for (:data:`sealehl.case.model.NEEDS`):
``needs="contact"`` also takes a file with only the sections ``sealehl contact`` reads.
"""

from __future__ import annotations

import copy
import tomllib
import warnings
from functools import cache
from importlib import resources
from pathlib import Path
from typing import Annotated, Any

from pydantic import BaseModel, ValidationError, create_model

from ..errors import BareNumberWarning, CaseError
from ..io.tables import read_text
from .dump import SI_HEADER
from .files import resolve_file_fields
from .geometry import GEOMETRY_KINDS
from .messages import format_errors, invalid_case, unknown_key, walk_model
from .model import NEEDS, Case
from .quantities import Section, dimension_of

DEFAULT_CASE = "test_rig.toml"  # `sealehl run` with no case: the paper's test rig


def default_case_path() -> Path:
    """Path of the bundled default case."""
    return Path(str(resources.files("sealehl") / "data" / DEFAULT_CASE))


def bundled_case_path(name: str) -> Path:
    """Path of a bundled case file in ``sealehl/data`` (e.g. ``"journal_wedge.toml"``)."""
    return Path(str(resources.files("sealehl") / "data" / name))


def parse_override(text: str) -> tuple[list[str], Any]:
    """Parse ``section.key=value`` into (["section", "key"], value).

    The value is read as a TOML value when it is one (``true``, ``3``, ``"5 mm"``,
    ``[[0, 0], [1, 0.1]]``) and otherwise taken as a plain string (``100 mm^2/s``).
    ``title="..."`` sets the case's title. ``section={...}`` (a TOML inline table) replaces the
    whole section, e.g.
    ``rod={roughness="smooth"}`` or ``motion={kind="sine", amplitude="5 mm/s", ...}``: the way to
    switch a section to another kind whose keys differ.
    """
    if "=" not in text:
        raise CaseError(f"--set {text!r}: expected section.key=value, e.g. lubricant.density=880")
    key, raw = text.split("=", 1)
    path = [p.strip() for p in key.strip().split(".")]
    raw = raw.strip()
    try:
        value = tomllib.loads(f"v = {raw}")["v"]
    except tomllib.TOMLDecodeError:
        value = raw
    if not all(path) or (len(path) < 2 and not isinstance(value, dict)
                         and path != ["title"]):
        raise CaseError(f"--set {text!r}: the key must be section.key, e.g. film.transient=false "
                        "(or section={...} to replace a whole section, or title=\"...\")")
    return path, value


def apply_overrides(data: dict, overrides: list[str] | None) -> dict:
    """Return a copy of the case dictionary with ``section.key=value`` overrides applied."""
    data = copy.deepcopy(data)
    for text in overrides or []:
        path, value = parse_override(text)
        node = data
        for part in path[:-1]:
            child = node.setdefault(part, {})
            if not isinstance(child, dict):
                raise CaseError(f"--set {text!r}: {part!r} is a value, not a section")
            node = child
        node[path[-1]] = value
    return data


def case_from_dict(data: dict, source: str = "<dict>") -> Case:
    """Validate a case dictionary (as read from TOML) and return the :class:`Case`.

    Then the analytic ``[motion]`` protocol is built once to check it (e.g. a stroke too short
    for its ramps: ``motion: ...``); a ``csv`` motion's table is read when the case is built."""
    try:
        case = Case.model_validate(data)
    except ValidationError as exc:
        raise CaseError(format_errors(exc, source, Case)) from None
    if case.motion.kind in ("sine", "stroke"):
        try:
            case.motion.protocol()
        except CaseError as exc:
            raise CaseError(invalid_case(source, [f"motion: {exc}"])) from None
    return case


def warn_bare_lengths(data: dict) -> None:
    """A :class:`~sealehl.errors.BareNumberWarning` for each bare number of 1 or more given
    for a length (metres: ``diameter = 5`` is 5 m, most likely meant in mm)."""
    for field, value in _bare_lengths(data):
        warnings.warn(BareNumberWarning(
            f"{field} = {value!r} is {value!r} m: a bare number is in SI units; write "
            f"\"{value!r} mm\" for millimetres"), stacklevel=3)


#: Bare numbers for lengths from this size up [m] are flagged (a seal's lengths are mm).
BARE_LENGTH_WARNING = 1.0


def _bare_lengths(data: dict) -> list[tuple[str, float]]:
    """(field, value) of the bare numbers of ``BARE_LENGTH_WARNING`` m or more given for a
    length in the raw case data (top-level keys of each section)."""
    found = []
    for name, table in data.items():
        if not isinstance(table, dict):
            continue
        model = walk_model(Case, (name,))
        if name == "geometry":
            model = GEOMETRY_KINDS.get(str(table.get("kind", "slider")))
        if model is None:
            continue
        for key, value in table.items():
            info = model.model_fields.get(key) if isinstance(key, str) else None
            if (info is not None and isinstance(value, int | float)
                    and not isinstance(value, bool) and abs(value) >= BARE_LENGTH_WARNING
                    and "length" in (dimension_of(info.annotation),
                                     dimension_of(Annotated[Any, *info.metadata])
                                     if info.metadata else None)):
                found.append((f"{name}.{key}", value))
    return found


def load_case(
    path: str | Path | None = None, overrides: list[str] | None = None, needs: str = "run"
) -> Case:
    """Read, override and validate a case file.

    Parameters
    ----------
    path
        A TOML case file, the name of a bundled case (``"test_rig"``, ``"journal_wedge"``), or
        ``None`` for the bundled default case.
    overrides
        ``section.key=value`` strings, applied before validation.
    needs
        The command the case is for (:data:`sealehl.case.model.NEEDS`): "run" validates the
        whole case; "contact" also takes a file without [geometry] and [lubricant], of which
        only the sections ``sealehl contact`` reads are validated (:func:`load_sections`).
    """
    if needs not in NEEDS:
        raise CaseError(f"needs = {needs!r}: not allowed; allowed: {', '.join(NEEDS)}")
    if NEEDS[needs] is not None:
        return load_sections(path, overrides, needs)
    path = default_case_path() if path is None else Path(path)
    if not path.exists() and path.suffix == "" and bundled_case_path(f"{path}.toml").exists():
        path = bundled_case_path(f"{path}.toml")  # a bundled case by name, e.g. "test_rig"
    text = read_text(path, "case file")  # UTF-8 only; a NUL, binary or UTF-16: CaseError
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise CaseError(f"case file {str(path)!r}: not valid TOML ({exc})") from None
    resolve_file_fields(data, path.parent)
    data = apply_overrides(data, overrides)
    case = case_from_dict(data, source=str(path))
    if not text.startswith(SI_HEADER):  # a stored case (case_to_toml) is SI on purpose
        warn_bare_lengths(data)
    return case


@cache
def sections_model(needs: str) -> type[BaseModel]:
    """The model of the case fields the command ``needs`` reads (:data:`NEEDS`)."""
    fields = {k: (Case.model_fields[k].annotation, Case.model_fields[k].default)
              for k in NEEDS[needs]}
    return create_model(f"{needs.capitalize()}Case", __base__=Section, **fields)


def load_sections(path: str | Path, overrides: list[str] | None, needs: str):
    """The case of a command that reads only some sections (``needs="contact"``): a whole case
    (validated as for ``sealehl run``), or a file without [geometry] and [lubricant], of which
    only the sections in :data:`NEEDS` are read (other known sections are ignored, unknown ones
    are errors)."""
    try:
        return load_case(path, overrides)
    except CaseError:
        try:
            data = tomllib.loads(Path(path).read_text(encoding="utf-8"))
        except (OSError, ValueError):
            data = None
        if data is None or "geometry" in data or "lubricant" in data:
            raise
    resolve_file_fields(data, Path(path).parent)
    data = apply_overrides(data, overrides)
    for key in data:
        if key not in Case.model_fields:
            raise CaseError(f"{path}: {unknown_key(key, Case.model_fields, 'the case')}")
    wanted = NEEDS[needs]
    try:
        return sections_model(needs).model_validate(
            {k: v for k, v in data.items() if k in wanted})
    except ValidationError as exc:
        raise CaseError(format_errors(exc, str(path), Case)) from None
