"""The case file: its sections, loading with ``--set`` overrides, clear errors, TOML dumping.

A case is a TOML file with one table per section (``[geometry]``, ``[lubricant]``, ...). Every
quantity is a number in SI or a string with units (parsed by :mod:`sealehl.units`). The schema is
strict: unknown keys are errors with a close-match suggestion, and out-of-range values are
rejected by name. The full schema is documented in ``docs/case-file.md``.

Validating a case reads no file and builds nothing; the input files it names are read when it
is built (:mod:`sealehl.build`). Modules:

- :mod:`.quantities` — the quantity types (``Length``, ``Pressure``, ``Text``, ...), ``Section``
- :mod:`.geometry` (``[geometry]`` kinds, each with its mesher), :mod:`.film` (``[lubricant]``,
  ``[film]``), :mod:`.motion`, :mod:`.material`, :mod:`.rod` (``[rod]``, ``[contact]``),
  :mod:`.run` (``[load]``, ``[friction]``, ``[dynamics]``, ``[solver]``, ``[output]``)
- :mod:`.model` — :class:`Case` and the sections each command needs
- :mod:`.files` — the input files a case names; :mod:`.loading` — :func:`load_case`, ``--set``;
  :mod:`.messages` — the error formatter; :mod:`.dump` — :func:`case_to_toml`
"""

from __future__ import annotations

from .dump import SI_HEADER, case_to_toml
from .files import FILE_FIELDS, resolve_file_fields, resolve_input_file
from .film import Film, Lubricant
from .geometry import (
    GEOMETRY_KINDS,
    Geometry,
    LipGeometry,
    MeshFileGeometry,
    ORingGeometry,
    RectangleGeometry,
    SliderGeometry,
    geometry_error,
)
from .loading import (
    apply_overrides,
    bundled_case_path,
    case_from_dict,
    default_case_path,
    load_case,
    parse_override,
    warn_bare_lengths,
)
from .material import Material
from .model import NEEDS, Case, require_sections
from .motion import MOTION_KEYS, Motion
from .quantities import Section
from .rod import Contact, Rod
from .run import Dynamics, Friction, Load, Output, Solver

__all__ = [
    "FILE_FIELDS",
    "GEOMETRY_KINDS",
    "MOTION_KEYS",
    "NEEDS",
    "SI_HEADER",
    "Case",
    "Contact",
    "Dynamics",
    "Film",
    "Friction",
    "Geometry",
    "LipGeometry",
    "Load",
    "Lubricant",
    "Material",
    "MeshFileGeometry",
    "Motion",
    "ORingGeometry",
    "Output",
    "RectangleGeometry",
    "Rod",
    "Section",
    "SliderGeometry",
    "Solver",
    "apply_overrides",
    "bundled_case_path",
    "case_from_dict",
    "case_to_toml",
    "default_case_path",
    "geometry_error",
    "load_case",
    "parse_override",
    "require_sections",
    "resolve_file_fields",
    "resolve_input_file",
    "warn_bare_lengths",
]
