"""The quantity types of case fields and the base of every section.

A quantity is a number in SI or a string with units, converted by :func:`sealehl.units.to_si`
(``Length``, ``Pressure``, ...); ``Text`` is a title or a file name. :class:`Section` is the
strict base model of every case section (no unknown keys, no NaN or inf, frozen).
"""

from __future__ import annotations

from typing import Annotated, Any

from pydantic import AfterValidator, BaseModel, BeforeValidator, ConfigDict

from ..errors import CaseError
from ..units import to_si


def _si(dimension: str):
    def convert(value: Any) -> float:
        try:
            return to_si(value, dimension, field="")
        except CaseError as exc:  # re-raised as a pydantic error; the field is added later
            raise ValueError(str(exc).removeprefix(": ")) from None

    convert.dimension = dimension  # read by sealehl.case.loading._bare_lengths
    return BeforeValidator(convert)


def _positive(value: float) -> float:
    if not value > 0.0:
        raise ValueError(f"must be positive, got {value!r}")
    return value


def _non_negative(value: float) -> float:
    if not value >= 0.0:
        raise ValueError(f"must be zero or positive, got {value!r}")
    return value


def _text(value: str) -> str:
    """A title or file name: no NUL byte (C libraries and NetCDF stop there), valid Unicode."""
    if "\x00" in value:
        raise ValueError("must not contain a NUL character (\\x00)")
    try:
        value.encode("utf-8")
    except UnicodeEncodeError as exc:
        raise ValueError(f"is not valid Unicode text ({exc.reason} at position {exc.start})"
                         ) from None
    return value


def dimension_of(annotation: Any) -> str | None:
    """The unit dimension of a case field's annotation (``"length"``), looking into unions."""
    for meta in getattr(annotation, "__metadata__", ()):
        dim = getattr(getattr(meta, "func", None), "dimension", None)
        if dim is not None:
            return dim
    for arg in getattr(annotation, "__args__", ()):
        dim = dimension_of(arg)
        if dim is not None:
            return dim
    return None


#: A title or an input file's name.
Text = Annotated[str, AfterValidator(_text)]

Length = Annotated[float, _si("length"), AfterValidator(_positive)]
Time = Annotated[float, _si("time"), AfterValidator(_non_negative)]
PositiveTime = Annotated[float, _si("time"), AfterValidator(_positive)]
Velocity = Annotated[float, _si("velocity")]
PositiveVelocity = Annotated[float, _si("velocity"), AfterValidator(_positive)]
Pressure = Annotated[float, _si("pressure")]
PositivePressure = Annotated[float, _si("pressure"), AfterValidator(_positive)]
DynamicViscosity = Annotated[float, _si("dynamic_viscosity"), AfterValidator(_positive)]
KinematicViscosity = Annotated[float, _si("kinematic_viscosity"), AfterValidator(_positive)]
Density = Annotated[float, _si("density"), AfterValidator(_positive)]
InversePressure = Annotated[float, _si("inverse_pressure"), AfterValidator(_positive)]
Force = Annotated[float, _si("force"), AfterValidator(_positive)]
Acceleration = Annotated[float, _si("acceleration"), AfterValidator(_positive)]
Frequency = Annotated[float, _si("frequency"), AfterValidator(_positive)]
Dimensionless = Annotated[float, _si("dimensionless")]
#: Angle: a bare number is radians, or a string such as "90 deg".
Angle = Annotated[float, _si("dimensionless"), AfterValidator(_positive)]
#: A coordinate (any sign), a bare number in m or a string such as "-2 mm".
Coordinate = Annotated[float, _si("length")]


def quantity(dimension: str, positive: bool = False):
    """The type of a quantity of any :data:`sealehl.units.RANGES` dimension (a registry law's
    parameter), positive or of any sign."""
    if positive:
        return Annotated[float, _si(dimension), AfterValidator(_positive)]
    return Annotated[float, _si(dimension)]


class Section(BaseModel):
    """Base of every case section: strict, no unknown keys."""

    model_config = ConfigDict(extra="forbid", frozen=True, validate_default=True,
                              allow_inf_nan=False)
