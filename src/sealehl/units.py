"""Unit strings in case files, parsed with pint and converted to SI magnitudes.

Case files write quantities as strings with units (``"5 mm"``, ``"137 mm^2/s"``, ``"31.1 N"``);
bare numbers mean SI. Inside sealehl every quantity is a plain float in SI units.
"""

from __future__ import annotations

import math
import re
from functools import lru_cache

import pint

from .errors import CaseError


@lru_cache(maxsize=1)
def registry() -> pint.UnitRegistry:
    """The shared pint registry (created lazily: importing sealehl does no unit work)."""
    return pint.UnitRegistry(autoconvert_offset_to_baseunit=True)


#: Named dimensions used by the case schema, as pint dimensionality strings.
DIMENSIONS: dict[str, str] = {
    "length": "[length]",
    "time": "[time]",
    "velocity": "[length] / [time]",
    "acceleration": "[length] / [time] ** 2",
    "pressure": "[mass] / [length] / [time] ** 2",
    "force": "[mass] * [length] / [time] ** 2",
    "dynamic_viscosity": "[mass] / [length] / [time]",
    "kinematic_viscosity": "[length] ** 2 / [time]",
    "density": "[mass] / [length] ** 3",
    "inverse_pressure": "[length] * [time] ** 2 / [mass]",
    "frequency": "1 / [time]",
    "wavenumber": "1 / [length]",
    "psd_2d": "[length] ** 4",
    "pressure_per_length": "[mass] / [length] ** 2 / [time] ** 2",
    "temperature": "[temperature]",
    "dimensionless": "",
}

#: SI unit printed in messages for each named dimension.
SI_UNITS: dict[str, str] = {
    "length": "m", "time": "s", "velocity": "m/s", "acceleration": "m/s^2", "pressure": "Pa",
    "force": "N", "dynamic_viscosity": "Pa*s", "kinematic_viscosity": "m^2/s",
    "density": "kg/m^3", "inverse_pressure": "1/Pa", "frequency": "Hz", "wavenumber": "1/m",
    "psd_2d": "m^4", "pressure_per_length": "Pa/m", "temperature": "K", "dimensionless": "1",
}

EXAMPLES: dict[str, str] = {
    "length": '"5 mm"', "time": '"0.5 s"', "velocity": '"30 mm/s"', "pressure": '"1.62 MPa"',
    "force": '"31.1 N"', "dynamic_viscosity": '"0.12 Pa*s"',
    "kinematic_viscosity": '"137 mm^2/s"', "density": '"870 kg/m^3"',
    "inverse_pressure": '"0.0257 1/MPa"', "frequency": '"10 Hz"', "wavenumber": '"1e4 1/m"',
    "acceleration": '"30 mm/s^2"', "psd_2d": '"1e-30 m^4"', "temperature": '"293.15 K"',
    "pressure_per_length": '"1e13 Pa/m"', "dimensionless": "0.5",
}


#: Allowed magnitudes |x| (SI) of a nonzero value of each dimension: far beyond any seal, and
#: small enough that products and powers of them stay finite (1e300 overflows later).
RANGES: dict[str, tuple[float, float]] = {
    "length": (1e-12, 1e3), "time": (1e-15, 1e12), "velocity": (1e-12, 1e3),
    "acceleration": (1e-12, 1e9), "pressure": (1e-9, 1e12), "force": (1e-12, 1e9),
    "dynamic_viscosity": (1e-9, 1e9), "kinematic_viscosity": (1e-12, 1e6),
    "density": (1e-3, 1e5), "inverse_pressure": (1e-15, 1e6), "frequency": (1e-9, 1e9),
    "wavenumber": (1e-3, 1e12), "psd_2d": (1e-60, 1.0), "pressure_per_length": (1e-3, 1e20),
    "temperature": (1e-3, 1e5), "dimensionless": (0.0, 1e12),
}

#: Longest quantity string read, and the largest exponent written with ``**`` or ``^``
#: (pint computes ``10**10**10`` exactly, which never ends).
MAX_TEXT = 200
MAX_EXPONENT = 12
_POWER = re.compile(r"\*\*|\^")
_EXPONENT = re.compile(r"\s*[-+]?\s*(\d+(?:\.\d*)?|\.\d+)(?!\s*(?:\*\*|\^|[\d.eE(]))")


def _check_text(value: str) -> str | None:
    """Why pint must not evaluate ``value`` (too long, a power that is not a small number), or
    None."""
    if len(value) > MAX_TEXT:
        return f"longer than {MAX_TEXT} characters"
    if "\x00" in value:
        return "contains a NUL character"
    for m in _POWER.finditer(value):
        e = _EXPONENT.match(value, m.end())
        if (e is None or float(e.group(1)) > MAX_EXPONENT
                or value[:m.start()].rstrip().endswith(")")):
            return (f"an exponent after {m.group()!r} must be a plain number of at most "
                    f"{MAX_EXPONENT} (e.g. \"mm^2/s\")")
    return None


def _where(field: str, value: object) -> str:
    shown = repr(value)
    shown = shown if len(shown) <= 60 else shown[:57] + "..."
    return f"{field} = {shown}: " if field else ""


def check_range(x: float, dimension: str, field: str = "", value: object = None) -> float:
    """``x`` (SI), or CaseError unless it is finite and 0 or within :data:`RANGES`."""
    what = "number" if dimension == "dimensionless" else dimension.replace("_", " ")
    shown = x if value is None else value
    if not math.isfinite(x):
        raise CaseError(f"{_where(field, shown)}must be a finite {what}, e.g. "
                        f"{EXAMPLES[dimension]}")
    lo, hi = RANGES[dimension]
    if x != 0.0 and not lo <= abs(x) <= hi:
        unit = SI_UNITS[dimension]
        raise CaseError(
            f"{_where(field, shown)}out of range ({x:g} {unit}): allowed are 0 and magnitudes "
            f"from {lo:g} to {hi:g} {unit} ({what}), e.g. {EXAMPLES[dimension]}"
        )
    return x


def to_si(value: object, dimension: str, field: str = "value") -> float:
    """Convert ``value`` (a number in SI, or a string with units) to an SI float.

    Parameters
    ----------
    value
        A number (taken as SI) or a string such as ``"5 mm"``.
    dimension
        A key of :data:`DIMENSIONS`, e.g. ``"length"``.
    field
        The field name used in error messages, e.g. ``"geometry.length"``.

    Raises
    ------
    CaseError
        If the string does not parse, has the wrong dimension, or the value is not finite or
        outside :data:`RANGES` of its dimension.
    """
    return check_range(_to_si(value, dimension, field), dimension, field, value)


def _to_si(value: object, dimension: str, field: str) -> float:
    if isinstance(value, bool):
        raise CaseError(f"{field}: expected a {dimension} such as {EXAMPLES[dimension]}, got {value!r}")
    if isinstance(value, (int, float)):
        try:
            return float(value)
        except OverflowError:
            return math.inf  # an int beyond the float range: reported as not finite
    if not isinstance(value, str):
        raise CaseError(
            f"{field}: expected a number (SI, {SI_UNITS[dimension]}) or a string with units such as "
            f"{EXAMPLES[dimension]}, got {value!r}"
        )
    why = _check_text(value)
    if why is not None:
        raise CaseError(f"{field}: cannot read {value[:60]!r} as a quantity ({why}); write e.g. "
                        f"{EXAMPLES[dimension]}")
    ureg = registry()
    try:
        q = ureg.Quantity(value.strip())
        if not isinstance(q, pint.Quantity):
            return float(q)
        target = DIMENSIONS[dimension]
        same = q.dimensionality == ureg.get_dimensionality(target)
        magnitude = float(q.to_base_units().magnitude) if same else None
    except OverflowError:
        return math.inf
    except Exception as exc:  # noqa: BLE001 - pint raises many types for unparsable strings
        raise CaseError(
            f"{field}: cannot read {value!r} as a quantity ({exc}); write e.g. {EXAMPLES[dimension]}"
        ) from None
    if not same:
        raise CaseError(
            f"{field}: {value!r} is not a {dimension.replace('_', ' ')} "
            f"(it has dimension {q.dimensionality}); write e.g. {EXAMPLES[dimension]}"
        )
    return magnitude
