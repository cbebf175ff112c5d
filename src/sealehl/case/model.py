"""The :class:`Case` (one field per section) and the sections each command needs.

:data:`NEEDS` names the sections a command reads: ``sealehl contact`` reads only ``title``,
``[material]``, ``[rod]`` and ``[contact]`` (a file may hold just these;
:func:`sealehl.case.loading.load_case` with ``needs="contact"``); a simulation needs the whole
case, and a meshed seal also ``[material]`` and ``[load]`` (:func:`require_sections`).
"""

from __future__ import annotations

from typing import Annotated

from pydantic import Field, model_validator

from ..errors import CaseError
from .film import Film, Lubricant
from .geometry import Geometry
from .gland import Gland, check_gland_case
from .material import Material
from .motion import Motion
from .quantities import Section, Text
from .rod import Contact, Rod
from .run import Dynamics, Friction, Load, Output, Solver


class Case(Section):
    """A whole sealehl case."""

    title: Annotated[Text, Field(max_length=1000)] = "sealehl case"
    geometry: Geometry
    lubricant: Lubricant
    film: Film = Film()
    motion: Motion = Motion()
    output: Output = Output()
    solver: Solver = Solver()
    material: Material | None = None
    rod: Rod | None = None
    contact: Contact | None = None
    load: Load | None = None
    friction: Friction = Friction()
    dynamics: Dynamics = Dynamics()
    gland: Gland | None = None

    @model_validator(mode="after")
    def _check_gland(self) -> Case:
        check_gland_case(self)
        return self


#: The case fields each command reads (None: the whole :class:`Case`).
NEEDS: dict[str, tuple[str, ...] | None] = {
    "run": None,
    "contact": ("title", "material", "rod", "contact"),
}
#: The sections a meshed seal (any geometry kind but "slider") needs to be simulated.
SEAL_SECTIONS = ("material", "load")


def require_sections(case: Case, needs: str = "run") -> None:
    """Raise CaseError unless ``case`` has what the command ``needs`` reads: for "run", a
    meshed seal's :data:`SEAL_SECTIONS` (other commands, e.g. ``sealehl contact``, use meshed
    cases without a load)."""
    if needs == "run" and case.geometry.kind != "slider":
        missing = [k for k in SEAL_SECTIONS if getattr(case, k) is None
                   and not (k == "load" and case.gland is not None)]  # (a gland: optional)
        if missing:
            raise CaseError(
                f"geometry.kind = {case.geometry.kind!r} (a meshed seal) needs the "
                f"section(s) {', '.join('[' + k + ']' for k in missing)} to be simulated"
            )
