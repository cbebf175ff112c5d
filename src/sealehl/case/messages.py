"""The messages of an invalid case: one formatter of validation errors, one of unknown keys.

:func:`format_errors` turns a pydantic :class:`~pydantic.ValidationError` into the text of the
:class:`~sealehl.errors.CaseError` (``invalid case (file):`` and a line per field);
:func:`unknown_key` is the one wording of an unknown key, with a close-match suggestion and the
allowed keys (used here, by ``[geometry]`` kinds and by the sections a command reads).
"""

from __future__ import annotations

import re
from collections.abc import Iterable

from pydantic import BaseModel, ValidationError

from ..errors import close_match_hint

#: A message that starts with the field it is about (``load.squeeze = ...: ``, ``gland: ``).
_NAMES_FIELD = re.compile(r"^[a-z_]+(\.[a-z_0-9]+)*( = [^:]*)?: ")


def unknown_key(key: object, allowed: Iterable[str], where: str) -> str:
    """``unknown key 'x' in [where]. Did you mean ...? Allowed: a, b`` (``allowed`` sorted)."""
    allowed = sorted(allowed)
    return (f"unknown key {key!r} in {where}.{close_match_hint(str(key), allowed)}"
            f" Allowed: {', '.join(allowed)}")


def walk_model(model: type[BaseModel] | None, loc: tuple) -> type[BaseModel] | None:
    """The section model at ``loc`` (field names) under ``model``, or None."""
    for part in loc:
        if model is None or not isinstance(part, str) or part not in model.model_fields:
            return None
        ann = model.model_fields[part].annotation
        candidates = [ann, *getattr(ann, "__args__", ())]
        # union members tagged with Annotated[Model, Tag(...)]: look at the model inside
        candidates = [getattr(c, "__origin__", c) if hasattr(c, "__metadata__") else c
                      for c in candidates]
        model = next(
            (c for c in candidates if isinstance(c, type) and issubclass(c, BaseModel)), None
        )
    return model


def not_allowed(value: str, allowed) -> str:
    """``not allowed; allowed: 'a', 'b' or 'c'.`` and a close match: the message of a choice
    read from a registry (worded as pydantic's for a fixed list of choices)."""
    names = [repr(a) for a in allowed]
    listed = ", ".join(names[:-1]) + f" or {names[-1]}" if len(names) > 1 else "".join(names)
    return f"not allowed; allowed: {listed}.{close_match_hint(str(value), allowed)}"


def error_lines(exc: ValidationError, root: type[BaseModel]) -> list[str]:
    """One line per error of ``exc`` raised validating ``root``: ``field = value: problem``."""
    lines = []
    for err in exc.errors():
        loc = tuple(p for p in err["loc"] if not (isinstance(p, str) and "[" in p))
        path = ".".join(str(p) for p in loc)
        kind = err["type"]
        if kind == "extra_forbidden":
            parent = walk_model(root, loc[:-1]) if len(loc) > 1 else root
            allowed = sorted(parent.model_fields) if parent else []
            where = f"[{'.'.join(str(p) for p in loc[:-1])}]" if len(loc) > 1 else "the case"
            lines.append(f"{path}: {unknown_key(loc[-1], allowed, where)}")
        elif kind == "missing":
            lines.append(f"{path}: required but missing")
        elif kind == "literal_error":
            allowed = err.get("ctx", {}).get("expected", "")
            value = err.get("input")
            options = [o.strip().strip("'") for o in str(allowed).replace(" or ", ",").split(",")]
            lines.append(f"{path} = {value!r}: {not_allowed(str(value), options)}")
        else:
            msg = err["msg"].removeprefix("Value error, ")
            value = err.get("input")
            shown = "" if isinstance(value, dict) else f" = {value!r}"
            shown = shown if len(shown) <= 63 else shown[:60] + "..."
            if not path and _NAMES_FIELD.match(msg):  # a whole-case check names its field
                lines.append(msg)
            else:
                lines.append(f"{path or 'case'}{shown}: {msg}")
    return lines


def invalid_case(source: str, lines: list[str]) -> str:
    """The text of an invalid case's CaseError: ``invalid case (source):`` and the lines."""
    return f"invalid case ({source}):\n  " + "\n  ".join(lines)


def format_errors(exc: ValidationError, source: str, root: type[BaseModel]) -> str:
    """The CaseError text of a validation error of ``root`` read from ``source``."""
    return invalid_case(source, error_lines(exc, root))
