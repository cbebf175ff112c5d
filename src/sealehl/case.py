"""The case file: schema, TOML loading, command-line overrides and clear errors.

A case is a TOML file with one table per section (``[geometry]``, ``[lubricant]``, ...). Every
quantity is a number in SI or a string with units (parsed by :mod:`sealehl.units`). The schema is
strict: unknown keys are errors with a close-match suggestion, and out-of-range values are
rejected by name. The full schema is documented in ``docs/case-file.md``.

Only this module (and the CLI) knows about files; the physics receives plain SI floats.
"""

from __future__ import annotations

import math
import re
import tomllib
import warnings
from importlib import resources
from itertools import pairwise
from pathlib import Path
from typing import Annotated, Any, Literal

import numpy as np
import tomli_w
from pydantic import (
    AfterValidator,
    BaseModel,
    BeforeValidator,
    ConfigDict,
    Discriminator,
    Field,
    Tag,
    ValidationError,
    model_validator,
)

from .errors import BareNumberWarning, CaseError, close_match_hint
from .units import to_si

# --------------------------------------------------------------------------------------------
# Quantity types
# --------------------------------------------------------------------------------------------


def _si(dimension: str):
    def convert(value: Any) -> float:
        try:
            return to_si(value, dimension, field="")
        except CaseError as exc:  # re-raised as a pydantic error; the field is added later
            raise ValueError(str(exc).removeprefix(": ")) from None

    convert.dimension = dimension  # read by _bare_lengths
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


#: A title or an input file's name.
Text = Annotated[str, AfterValidator(_text)]

Length = Annotated[float, _si("length"), AfterValidator(_positive)]
Time = Annotated[float, _si("time"), AfterValidator(_non_negative)]
PositiveTime = Annotated[float, _si("time"), AfterValidator(_positive)]
Velocity = Annotated[float, _si("velocity")]
Pressure = Annotated[float, _si("pressure")]
DynamicViscosity = Annotated[float, _si("dynamic_viscosity"), AfterValidator(_positive)]
KinematicViscosity = Annotated[float, _si("kinematic_viscosity"), AfterValidator(_positive)]
Density = Annotated[float, _si("density"), AfterValidator(_positive)]
InversePressure = Annotated[float, _si("inverse_pressure"), AfterValidator(_positive)]
Force = Annotated[float, _si("force"), AfterValidator(_positive)]
Acceleration = Annotated[float, _si("acceleration"), AfterValidator(_positive)]
Frequency = Annotated[float, _si("frequency"), AfterValidator(_positive)]


class Section(BaseModel):
    """Base of every case section: strict, no unknown keys."""

    model_config = ConfigDict(extra="forbid", frozen=True, validate_default=True,
                              allow_inf_nan=False)


# --------------------------------------------------------------------------------------------
# Sections
# --------------------------------------------------------------------------------------------


#: Largest ratio of the gaps of a rigid pad (h_inlet / h_outlet, h_pocket / h_land).
MAX_GAP_RATIO = 1e6
#: Largest gap of a rigid pad over its length: the Reynolds equation drops terms of order
#: (h / L)^2, 1 % at 0.1 (a 1 km gap over 5 mm ran for hours at ever smaller steps).
MAX_GAP_TO_LENGTH = 0.1


class SliderGeometry(Section):
    """A rigid pad over the moving rod: film only (no solid). Inlet edge at x = 0."""

    kind: Literal["slider"] = "slider"
    profile: Literal["taper", "pocket", "step"] = Field(
        "taper",
        description="taper: h_inlet -> h_outlet linearly; pocket: h_land with a deeper pocket; "
        "step: h_inlet up to step_position, then h_outlet",
    )
    length: Length = Field(5e-3, description="pad length along x")
    width: Length = Field(1.0, description="out-of-plane length (forces are per this width)")
    h_inlet: Length | None = Field(None, description="gap at x = 0 (taper, step)")
    h_outlet: Length | None = Field(None, description="gap at x = length (taper, step)")
    h_land: Length | None = Field(None, description="gap outside the pocket (pocket)")
    h_pocket: Length | None = Field(None, description="gap inside the pocket (pocket)")
    pocket_start: Length | None = None
    pocket_end: Length | None = None
    step_position: Length | None = None
    approach_velocity: Velocity = Field(
        0.0, description="speed at which the pad moves toward the rod (gap closes in time)"
    )
    nodes: int = Field(201, ge=5, le=100_000, description="number of film nodes")

    @model_validator(mode="after")
    def _check_profile(self) -> SliderGeometry:
        need = {
            "taper": ("h_inlet", "h_outlet"),
            "step": ("h_inlet", "h_outlet", "step_position"),
            "pocket": ("h_land", "h_pocket", "pocket_start", "pocket_end"),
        }[self.profile]
        missing = [k for k in need if getattr(self, k) is None]
        if missing:
            raise ValueError(
                f"profile = {self.profile!r} needs {', '.join(need)}; missing {', '.join(missing)}"
            )
        gaps = {k: getattr(self, k) for k in need if k.startswith("h_")}
        big, small = max(gaps, key=gaps.get), min(gaps, key=gaps.get)
        if gaps[big] > MAX_GAP_RATIO * gaps[small]:
            raise ValueError(
                f"{big} / {small} = {gaps[big]:g} m / {gaps[small]:g} m: the gaps of a pad must "
                f"lie within a factor {MAX_GAP_RATIO:g} of each other"
            )
        if gaps[big] > MAX_GAP_TO_LENGTH * self.length:
            raise ValueError(
                f"{big} = {gaps[big]:g} m is more than {MAX_GAP_TO_LENGTH:g} x the pad length "
                f"{self.length:g} m: the Reynolds equation is the thin-film limit (gap << "
                "length); check the units, e.g. h_inlet = \"50 um\""
            )
        if self.profile == "pocket" and not (
            0.0 < self.pocket_start < self.pocket_end < self.length
        ):
            raise ValueError(
                "pocket needs 0 < pocket_start < pocket_end < length, got "
                f"pocket_start = {self.pocket_start}, pocket_end = {self.pocket_end}, "
                f"length = {self.length} (m)"
            )
        if self.profile == "step" and not (0.0 < self.step_position < self.length):
            raise ValueError(
                f"step needs 0 < step_position < length, got step_position = "
                f"{self.step_position}, length = {self.length} (m)"
            )
        return self


class Lubricant(Section):
    """The oil. Give dynamic_viscosity, or kinematic_viscosity with density."""

    dynamic_viscosity: DynamicViscosity | None = None
    kinematic_viscosity: KinematicViscosity | None = None
    density: Density = Field(870.0, description="oil density")

    @model_validator(mode="after")
    def _check_viscosity(self) -> Lubricant:
        if (self.dynamic_viscosity is None) == (self.kinematic_viscosity is None):
            raise ValueError(
                "give exactly one of dynamic_viscosity (e.g. \"0.12 Pa*s\") or "
                "kinematic_viscosity (e.g. \"137 mm^2/s\", with density)"
            )
        return self

    @property
    def eta(self) -> float:
        """Dynamic viscosity [Pa s]."""
        if self.dynamic_viscosity is not None:
            return self.dynamic_viscosity
        return self.kinematic_viscosity * self.density


class Film(Section):
    """The lubricant film (transient Reynolds equation) options."""

    enabled: bool = True
    transient: bool = Field(True, description="keep the squeeze/storage term d(theta h)/dt")
    cavitation: Literal["mass-conserving", "clamp"] = "mass-conserving"
    relative_velocity: Literal["contact-mean", "local", "rod"] = "contact-mean"
    inlet_pressure: Pressure = Field(0.0, description="gauge pressure at the x-min edge")
    outlet_pressure: Pressure = Field(0.0, description="gauge pressure at the x-max edge")
    cavitation_pressure: Pressure = Field(0.0, description="gauge cavitation pressure")

    @model_validator(mode="after")
    def _check_pressures(self) -> Film:
        low = min(self.inlet_pressure, self.outlet_pressure)
        if self.cavitation_pressure > low:
            raise ValueError(
                f"cavitation_pressure ({self.cavitation_pressure} Pa) must not exceed the edge "
                f"pressures (inlet {self.inlet_pressure} Pa, outlet {self.outlet_pressure} Pa)"
            )
        return self


def _check_points(points: list[tuple[float, float]]) -> list[tuple[float, float]]:
    if len(points) < 2:
        raise ValueError("needs at least two [time, velocity] points")
    times = [t for t, _ in points]
    if times[0] != 0.0:
        raise ValueError(f"the first point must be at time 0, got {times[0]} s")
    for a, b in pairwise(times):
        if not b > a:
            raise ValueError(f"times must increase strictly, got {a} s then {b} s")
    return points


#: The keys of each [motion] kind, and the defaults filled in when they are left out.
MOTION_KEYS: dict[str, dict[str, Any]] = {
    "points": {"points": [(0.0, 0.0), (1.0, 0.0)]},
    "sine": {"amplitude": None, "frequency": None, "duration": None, "cycles": None,
             "phase": 0.0, "mean_velocity": 0.0},
    "stroke": {"stroke": None, "speed": None, "return_speed": None, "ramp_time": None,
               "acceleration": None, "cycles": 1, "dwell_time": 0.0, "direction": "positive"},
    "csv": {"file": None},
}


class Motion(Section):
    """The rod velocity history, chosen by ``kind`` (sealehl.protocol; docs/case-file.md).

    "points": linear through [time, velocity] points; "sine": v_mean + A sin(2 pi f t + phase)
    for a duration or a number of cycles; "stroke": out-and-back cycles over a stroke length with
    linear ramps and optional dwells at the reversals; "csv": a (time, velocity) table file.
    Keys of another kind are errors; the chosen kind's defaults are filled in.
    """

    kind: Literal["points", "sine", "stroke", "csv"] = "points"
    points: Annotated[
        list[tuple[Time, Velocity]], AfterValidator(_check_points)
    ] | None = Field(None, description="points: [[time, velocity], ...] from time 0")
    amplitude: Velocity | None = Field(None, description='sine: velocity amplitude, "30 mm/s"')
    frequency: Frequency | None = Field(None, description='sine: "2 Hz"')
    duration: PositiveTime | None = Field(None, description="sine: end time (or cycles)")
    phase: Annotated[float, _si("dimensionless")] | None = Field(
        None, description='sine: phase, radians or "90 deg" (default 0)')
    mean_velocity: Velocity | None = Field(None, description="sine: constant velocity added")
    cycles: float | None = Field(
        None, gt=0.0, le=100_000,
        description="sine: number of periods (or duration); stroke: cycles (1); at most 1e5 "
        "(each needs several time steps: solver.max_steps bounds a run)")
    stroke: Length | None = Field(None, description='stroke: travel of each stroke, "50 mm"')
    speed: Annotated[float, _si("velocity"), AfterValidator(_positive)] | None = Field(
        None, description='stroke: speed of the first stroke, "0.1 m/s"')
    return_speed: Annotated[float, _si("velocity"), AfterValidator(_positive)] | None = Field(
        None, description="stroke: speed of the return stroke (default speed)")
    ramp_time: PositiveTime | None = Field(None, description="stroke: ramp 0 <-> speed")
    acceleration: Acceleration | None = Field(None, description="stroke: or the ramp's slope")
    dwell_time: Time | None = Field(None, description="stroke: rest at each reversal (0)")
    direction: Literal["positive", "negative"] | None = Field(
        None, description="stroke: the first stroke moves the rod toward +x or -x")
    file: Text | None = Field(None, description="csv: path of a time, velocity table")

    @model_validator(mode="before")
    @classmethod
    def _kind_keys(cls, data: Any) -> Any:
        if not isinstance(data, dict) or not isinstance(data.get("kind", "points"), str) or (
                data.get("kind", "points") not in MOTION_KEYS):
            return data  # a wrong kind is reported by the Literal check
        kind = data.get("kind", "points")
        keys = MOTION_KEYS[kind]
        foreign = [k for k in data if k != "kind" and k in cls.model_fields and k not in keys]
        if foreign:
            raise ValueError(
                f"{foreign[0]} does not belong to kind = {kind!r} (it takes "
                f"{', '.join(keys)})"
            )
        filled = {k: v for k, v in keys.items() if v is not None and data.get(k) is None}
        return {**data, "kind": kind, **filled}

    @model_validator(mode="after")
    def _check_kind(self) -> Motion:
        need = {"sine": ("amplitude", "frequency"), "stroke": ("stroke", "speed"),
                "csv": ("file",)}.get(self.kind, ())
        missing = [k for k in need if getattr(self, k) is None]
        if missing:
            raise ValueError(f"kind = {self.kind!r} needs {', '.join(need)}; missing "
                             f"{', '.join(missing)}")
        one_of = {"sine": ("duration", "cycles"), "stroke": ("ramp_time", "acceleration")}
        if self.kind in one_of:
            a, b = one_of[self.kind]
            if (getattr(self, a) is None) == (getattr(self, b) is None):
                raise ValueError(f"kind = {self.kind!r} needs exactly one of {a} or {b}")
        if self.kind == "stroke" and self.cycles != int(self.cycles):
            raise ValueError(f"kind = 'stroke' needs a whole number of cycles, got {self.cycles}")
        if self.kind in ("sine", "stroke"):  # e.g. a stroke too short for its ramps
            from .motion_from_case import motion_for_case

            try:
                motion_for_case(self)
            except CaseError as exc:
                raise ValueError(str(exc)) from None
        return self


class Output(Section):
    """What is recorded."""

    snapshots: list[Time] = Field(
        default_factory=list, description="times at which profiles along x are stored"
    )
    plots: bool = True
    frames: int = Field(
        0, ge=0, le=200,
        description="profiles at this many equally spaced times over the run for contact.gif "
        "(0: no animation)",
    )
    compare_stationary: bool = Field(
        False, description="also run the paper's stationary variant (v_rel = v_rod, no dh/dt) "
        "and store it as the group 'stationary' of results.nc, dashed in the figures",
    )
    checkpoint_interval: Time = Field(
        30.0, description="wall-clock time between checkpoints of the run in the output "
        "folder's .checkpoint/ (for sealehl run --resume); 0: none but at an interrupt or a "
        "failed write",
    )


class Solver(Section):
    """Newton and time-step control."""

    dt_initial: PositiveTime = 1e-2
    dt_max: PositiveTime = 2e-2
    dt_min: PositiveTime = 1e-8
    tolerance: float = Field(1e-9, gt=0.0, lt=1e-2, description="relative Newton tolerance")
    max_iterations: int = Field(25, ge=2, le=500)
    max_steps: int = Field(
        200_000, ge=1, le=100_000_000,
        description="most accepted time steps of a run: a run that needs more ends failed; "
        "a case whose end time / dt_max alone exceeds it is refused before it starts")
    max_cells: int = Field(
        100_000, ge=1, le=100_000_000,
        description="most finite elements of a seal mesh (estimated before meshing)")

    @model_validator(mode="after")
    def _check_steps(self) -> Solver:
        if not self.dt_min <= self.dt_initial <= self.dt_max:
            raise ValueError(
                f"needs dt_min <= dt_initial <= dt_max, got {self.dt_min}, {self.dt_initial}, "
                f"{self.dt_max} (s)"
            )
        return self


#: Smallest bulk / shear modulus ratio K / G of [material] (K / G = 0.001: Poisson ratio -0.9985).
MIN_BULK_RATIO = 1e-3


class Material(Section):
    """The seal rubber: a hyperelastic law (ABAQUS convention) and an optional Prony series.

    The hyperelastic constants are the long-term (relaxed) response; ``prony`` adds isochoric
    relaxation: "nbr70" (bundled, assumed series), "none", or a table of [g, tau] pairs (g the
    ABAQUS-normalized modulus fractions, sum < 1). See docs/materials.md.
    """

    model: Literal["mooney-rivlin", "neo-hooke", "yeoh"] = "mooney-rivlin"
    C10: Pressure | None = Field(None, description="e.g. \"-0.0416 MPa\"")
    C01: Pressure | None = Field(None, description="Mooney-Rivlin only, e.g. \"1.62 MPa\"")
    C20: Pressure | None = Field(None, description="Yeoh only")
    C30: Pressure | None = Field(None, description="Yeoh only")
    D1: InversePressure | None = Field(None, description="D1 = 2/K, e.g. \"0.0257 1/MPa\"")
    density: Density = Field(1250.0, description="rubber density (NBR 70: ~1.25 g/cm^3)")
    prony: Literal["nbr70", "none"] | list[tuple[float, PositiveTime]] = Field(
        "none", description='"nbr70", "none" or [[g, tau], ...]'
    )

    @model_validator(mode="after")
    def _check_parameters(self) -> Material:
        need = {
            "mooney-rivlin": ("C10", "C01", "D1"),
            "neo-hooke": ("C10", "D1"),
            "yeoh": ("C10", "D1"),
        }[self.model]
        optional = {"yeoh": ("C20", "C30")}.get(self.model, ())
        missing = [k for k in need if getattr(self, k) is None]
        if missing:
            raise ValueError(
                f"model = {self.model!r} needs {', '.join(need)}; missing {', '.join(missing)}"
            )
        foreign = [
            k for k in ("C10", "C01", "C20", "C30")
            if k not in need + optional and getattr(self, k) is not None
        ]
        if foreign:
            raise ValueError(
                f"{foreign[0]} does not belong to model = {self.model!r} (it takes "
                f"{', '.join(need + optional)})"
            )
        shear = 2.0 * (self.C10 + (self.C01 or 0.0))
        if not shear > 0.0:
            raise ValueError(
                f"the small-strain shear modulus 2 (C10 + C01) = {shear} Pa must be positive"
            )
        bulk = 2.0 / self.D1
        if not bulk >= MIN_BULK_RATIO * shear:
            raise ValueError(
                f"D1 = {self.D1:g} 1/Pa gives a bulk modulus K = 2 / D1 = {bulk:.3g} Pa below "
                f"{MIN_BULK_RATIO:g} x the shear modulus 2 (C10 + C01) = {shear:.3g} Pa (Poisson "
                "ratio near -1); rubber has K >> G, e.g. D1 = \"0.0257 1/MPa\""
            )
        if isinstance(self.prony, list):
            g = [p[0] for p in self.prony]
            if not self.prony or any(not 0.0 <= x < 1.0 for x in g) or not sum(g) < 1.0:
                raise ValueError(
                    f"prony table {self.prony}: needs one or more [g, tau] pairs with "
                    "0 <= g < 1, sum of g < 1 and tau > 0, e.g. [[0.3, \"0.1 s\"], [0.2, \"10 s\"]]"
                )
        return self


#: Allowed q1 / q0 of a self-affine rod spectrum, and its largest rms height [m].
Q_RATIO = (1.1, 1e12)
MAX_RMS_HEIGHT = 1e-3


class Rod(Section):
    """The rod surface: its roughness power spectrum (docs/contact.md).

    ``roughness``: "ground-steel" (bundled, ASSUMED: Ra ~ 0.2 um, H = 0.8), "smooth" (no asperity
    contact), "self-affine" (hurst, q0, q1, optional q_roll_off, and rms_height or C0),
    "psd-file" (CSV q [rad/m], C [m^4]) or "profile-file" (a line scan x, z CSV in metres, or any
    topography file SurfaceTopography reads). Wavenumbers are angular: q = 2 pi / wavelength.
    Left out, it follows from psd_file / profile_file, else "ground-steel".
    """

    roughness: Literal["ground-steel", "smooth", "self-affine", "psd-file", "profile-file"] = (
        "ground-steel"
    )
    hurst: float | None = Field(None, gt=0.0, le=1.0, description="Hurst exponent H")
    rms_height: Length | None = Field(None, description='e.g. "0.25 um"')
    C0: Annotated[float, _si("psd_2d"), AfterValidator(_positive)] | None = Field(
        None, description="PSD plateau below q_roll_off [m^4], Persson convention"
    )
    q0: Annotated[float, _si("wavenumber"), AfterValidator(_positive)] | None = None
    q_roll_off: Annotated[float, _si("wavenumber"), AfterValidator(_positive)] | None = None
    q1: Annotated[float, _si("wavenumber"), AfterValidator(_positive)] | None = None
    psd_file: Text | None = Field(None, description="CSV with columns q, C (SI)")
    psd_convention: Literal["persson", "surface-topography"] = Field(
        "persson",
        description="convention of psd_file: surface-topography values are (2 pi)^2 x Persson's",
    )
    profile_file: Text | None = Field(None, description="line scan or topography file")

    @model_validator(mode="before")
    @classmethod
    def _infer_roughness(cls, data: Any) -> Any:
        if isinstance(data, dict) and "roughness" not in data:
            if data.get("psd_file") is not None:
                data = {**data, "roughness": "psd-file"}
            elif data.get("profile_file") is not None:
                data = {**data, "roughness": "profile-file"}
        return data

    @model_validator(mode="after")
    def _check_roughness(self) -> Rod:
        model_keys = ("hurst", "rms_height", "C0", "q0", "q_roll_off", "q1")
        given = [k for k in model_keys if getattr(self, k) is not None]
        kind = self.roughness
        if kind == "self-affine":
            missing = [k for k in ("hurst", "q0", "q1") if getattr(self, k) is None]
            if missing:
                raise ValueError(
                    f"roughness = 'self-affine' needs hurst, q0, q1 (and rms_height or C0); "
                    f"missing {', '.join(missing)}"
                )
            if (self.rms_height is None) == (self.C0 is None):
                raise ValueError("roughness = 'self-affine' needs exactly one of rms_height or C0")
            qr = self.q_roll_off if self.q_roll_off is not None else self.q0
            if not self.q0 <= qr < self.q1:
                raise ValueError(
                    f"needs q0 <= q_roll_off < q1, got q0 = {self.q0}, q_roll_off = {qr}, "
                    f"q1 = {self.q1} (1/m)"
                )
            lo, hi = Q_RATIO
            if not lo <= self.q1 / self.q0 <= hi:
                raise ValueError(
                    f"q1 / q0 = {self.q1:g} / {self.q0:g} = {self.q1 / self.q0:.3g}: must lie "
                    f"between {lo:g} and {hi:g} (the spectrum spans at most 12 decades)"
                )
            if self.rms_height is not None and self.rms_height > MAX_RMS_HEIGHT:
                raise ValueError(f"rms_height = {self.rms_height:g} m: a rod's rms roughness is "
                                 f"at most {MAX_RMS_HEIGHT:g} m (1 mm), e.g. \"0.25 um\"")
            from .contact import psd as _psd

            spectrum = _psd.self_affine(self.hurst, self.q0, qr, self.q1,
                                        rms_height=self.rms_height, C0=self.C0)
            if not np.all(np.isfinite(spectrum.C) & (spectrum.C > 0.0)):
                key = "C0" if self.C0 is not None else "rms_height"
                raise ValueError(
                    f"{key} = {getattr(self, key):g} with hurst = {self.hurst}, q0 = {self.q0:g}, "
                    f"q_roll_off = {qr:g}, q1 = {self.q1:g} (1/m) gives PSD values C that are "
                    "not finite and positive: change rms_height (or C0) or the wavenumbers"
                )
        elif given:
            raise ValueError(
                f"{', '.join(given)} only apply to roughness = 'self-affine' (got roughness = "
                f"{kind!r})"
            )
        if kind == "psd-file" and self.psd_file is None:
            raise ValueError("roughness = 'psd-file' needs psd_file = \"path/to/psd.csv\"")
        if kind == "profile-file" and self.profile_file is None:
            raise ValueError("roughness = 'profile-file' needs profile_file = \"path/to/scan\"")
        if self.psd_file is not None and kind != "psd-file":
            raise ValueError(f"psd_file needs roughness = 'psd-file', got {kind!r}")
        if self.profile_file is not None and kind != "profile-file":
            raise ValueError(f"profile_file needs roughness = 'profile-file', got {kind!r}")
        return self


def _modulus_source(value: Any) -> str | float:
    if isinstance(value, str) and value.strip() in ("relaxed", "instantaneous"):
        return value.strip()
    try:
        f = to_si(value, "frequency", field="")
    except CaseError:
        raise ValueError(
            f"expected \"relaxed\", \"instantaneous\" or a frequency such as \"10 Hz\", "
            f"got {value!r}"
        ) from None
    if not f > 0:
        raise ValueError(f"the frequency must be positive, got {value!r}")
    return f


class Contact(Section):
    """Asperity (solid) contact between seal and rod: Persson's theory (docs/contact.md).

    ``gamma`` (default 0.45, Yang & Persson 2008) is the elastic-energy correction; ``form``
    "corrected" puts gamma + 3 (1 - gamma) P^2 inside the separation integral (matches FFT-BEM),
    "paper" uses gamma as a constant prefactor (paper Eq. 12). The rubber's contact modulus
    E* = E / (1 - nu^2) comes from [material] at ``modulus_source`` ("relaxed", "instantaneous"
    or a frequency, e.g. "10 Hz", using |G*(2 pi f)|), unless ``modulus`` gives E* directly.
    """

    model: Literal["persson", "none"] = "persson"
    gamma: float = Field(0.45, gt=0.0, le=1.0, description="Persson's correction factor")
    form: Literal["corrected", "paper"] = "corrected"
    modulus: Annotated[float, _si("pressure"), AfterValidator(_positive)] | None = Field(
        None, description='explicit contact modulus E* = E/(1 - nu^2), e.g. "10 MPa"'
    )
    modulus_source: Annotated[str | float, BeforeValidator(_modulus_source)] = "relaxed"


# --------------------------------------------------------------------------------------------
# Seal geometry (a finite-element solid; see docs/geometry.md for the meshing)
# --------------------------------------------------------------------------------------------

#: Angle: a bare number is radians, or a string such as "90 deg".
Angle = Annotated[float, _si("dimensionless"), AfterValidator(_positive)]
#: A coordinate (any sign), a bare number in m or a string such as "-2 mm".
Coordinate = Annotated[float, _si("length")]


class _SealGeometry(Section):
    """Keys shared by every meshed seal cross-section (plane strain or axisymmetric)."""

    width: Length = Field(1.0, description="out-of-plane length (plane strain): forces are per it")
    plane: Literal["strain", "axisymmetric"] = Field(
        "strain", description="plane strain (y = 0 is the rod surface) or axisymmetric (y = r)"
    )
    rod_radius: Length | None = Field(
        None, description="rod radius, axisymmetric only: the seal's y is the radius r"
    )
    contact_element_size: Length = Field(14e-6, description="node spacing along the film zone")
    element_size: Length | None = Field(None, description="largest element size far away")
    growth: float = Field(0.08, gt=0.0, le=1.0, description="size increase per unit distance")

    @model_validator(mode="before")
    @classmethod
    def _known_keys(cls, data: Any) -> Any:
        if isinstance(data, dict):
            allowed = sorted(cls.model_fields)
            for key in data:
                if key not in cls.model_fields:
                    kind = cls.model_fields["kind"].default
                    raise ValueError(
                        f"unknown key {key!r} in [geometry] (kind = {kind!r})."
                        f"{close_match_hint(str(key), allowed)} Allowed: {', '.join(allowed)}"
                    )
        return data

    @model_validator(mode="after")
    def _check_plane(self) -> _SealGeometry:
        if self.plane == "axisymmetric" and self.rod_radius is None:
            raise ValueError('plane = "axisymmetric" needs rod_radius, e.g. rod_radius = "10 mm"')
        if self.plane == "strain" and self.rod_radius is not None:
            raise ValueError('rod_radius only applies to plane = "axisymmetric"')
        if self.element_size is not None and self.element_size < self.contact_element_size:
            raise ValueError(
                f"element_size ({self.element_size} m) must not be smaller than "
                f"contact_element_size ({self.contact_element_size} m)"
            )
        return self

    @property
    def y_offset(self) -> float:
        """y of the undeformed rod surface: 0 in plane strain, the rod radius if axisymmetric."""
        return self.rod_radius if self.plane == "axisymmetric" else 0.0


class ORingGeometry(_SealGeometry):
    """An O-ring cord touching the rod at its lowest point (sealehl.geometry.oring_mesh)."""

    kind: Literal["oring"] = "oring"
    diameter: Length = Field(description='cord diameter, e.g. "5 mm"')
    contact_half_width: Length | None = Field(
        None, description="half-width in x of the fine film arc (default 0.25 diameter)"
    )
    held_angle: Angle = Field(
        1.5707963267948966, description='opening of the held top arc, e.g. "90 deg"'
    )
    contact_layers: int = Field(6, ge=0, le=1000, description="structured layers under the film")

    @model_validator(mode="after")
    def _check_oring(self) -> ORingGeometry:
        if self.contact_layers % 2:
            raise ValueError(f"contact_layers = {self.contact_layers} must be even")
        if not self.held_angle < math.pi:
            raise ValueError(f"held_angle = {self.held_angle!r} rad must be in (0, pi) (radians; "
                             "90 degrees = pi/2, or write \"90 deg\")")
        c = 0.25 * self.diameter if self.contact_half_width is None else self.contact_half_width
        if self.contact_half_width is None or c < self.diameter / 2:
            if self.contact_element_size > c:
                raise ValueError(
                    f"contact_element_size ({self.contact_element_size} m) must not exceed the "
                    f"film zone's half-width contact_half_width ({c} m; default diameter / 4)"
                )
            depth = self.contact_layers * self.contact_element_size
            if depth > 0.5 * min(c, self.diameter / 2):
                raise ValueError(
                    f"contact_layers x contact_element_size = {depth:.3g} m is too deep for the "
                    f"film zone: at most half of min(contact_half_width, diameter / 2) = "
                    f"{0.5 * min(c, self.diameter / 2):.3g} m"
                )
        if self.contact_half_width is not None and not self.contact_half_width < self.diameter / 2:
            raise ValueError(
                f"contact_half_width ({self.contact_half_width} m) must be smaller than the "
                f"radius ({self.diameter / 2} m)"
            )
        return self


class RectangleGeometry(_SealGeometry):
    """A block on the rod, bottom edge the film zone, top edge held (rectangle_mesh)."""

    kind: Literal["rectangle"] = "rectangle"
    length: Length = Field(description="extent along x (the sliding direction)")
    height: Length = Field(description="extent along y (away from the rod)")
    contact_element_size: Length = Field(description="node spacing along the bottom edge")

    @model_validator(mode="after")
    def _check_rectangle(self) -> RectangleGeometry:
        if self.contact_element_size > min(self.length, self.height):
            raise ValueError(
                f"contact_element_size ({self.contact_element_size} m) exceeds the block "
                f"(length {self.length} m, height {self.height} m)"
            )
        return self


class LipGeometry(_SealGeometry):
    """A profile from a closed polyline, optionally splines (lip_mesh); points in absolute y."""

    kind: Literal["lip"] = "lip"
    points: list[tuple[Coordinate, Coordinate]] = Field(
        description='polyline vertices [[x, y], ...], e.g. [["-2 mm", "0.6 mm"], ...]'
    )
    film_segment: tuple[int, int] = Field(description="(start, end) point indices of the film zone")
    held_segment: tuple[int, int] = Field(description="(start, end) point indices of the held part")
    spline: bool = Field(False, description="smooth each part by an interpolating spline")

    @model_validator(mode="after")
    def _check_points(self) -> LipGeometry:
        if len(self.points) < 3:
            raise ValueError(f"points needs at least 3 vertices, got {len(self.points)}")
        k = len(self.points)
        for name in ("film_segment", "held_segment"):
            i, j = getattr(self, name)
            if not (0 <= i < k and 0 <= j < k) or i == j:
                raise ValueError(f"{name} = {(i, j)!r}: needs two different point indices in "
                                 f"0..{k - 1}")
        return self


class MeshFileGeometry(_SealGeometry):
    """A user's gmsh .msh file (read_msh): quads, physical curve groups held/film/flank_*."""

    kind: Literal["mesh"] = "mesh"
    file: Text = Field(description='path of the .msh file, e.g. "my_seal.msh"')
    scale: float = Field(1.0, ge=1e-12, le=1e3,
                         description="factor from the file's units to m (1e-3: mm)")


GEOMETRY_KINDS = {
    "slider": SliderGeometry,
    "oring": ORingGeometry,
    "rectangle": RectangleGeometry,
    "lip": LipGeometry,
    "mesh": MeshFileGeometry,
}


def _geometry_tag(value: Any) -> str:
    kind = value.get("kind", "slider") if isinstance(value, dict) else getattr(value, "kind", None)
    return f"kind[{kind}]"  # the brackets keep the tag out of error locations


def _check_geometry_kind(value: Any) -> Any:
    if isinstance(value, dict):
        kind = value.get("kind", "slider")
        if not isinstance(kind, str) or kind not in GEOMETRY_KINDS:
            raise ValueError(
                f"kind = {kind!r}: not allowed; allowed: {', '.join(map(repr, GEOMETRY_KINDS))}."
                f"{close_match_hint(str(kind), GEOMETRY_KINDS)}"
            )
    return value


#: Arguments of the mesh functions (sealehl.geometry) named otherwise in ``[geometry]``.
_MESH_ARGUMENTS = {"rectangle_mesh": {"width": "length", "y0": "rod_radius"},
                   "oring_mesh": {"center_height": "diameter"}}


def geometry_error(exc: CaseError, kind: str) -> CaseError:
    """A CaseError of a mesh function (``"oring_mesh: diameter = ..."``) as one naming the case
    field (``"geometry.diameter = ..."``, or ``"geometry: ..."``); other errors unchanged."""
    text = str(exc)
    function = text.split(":", 1)[0]
    if function not in ("oring_mesh", "rectangle_mesh", "lip_mesh"):
        return exc
    rest = text[len(function) + 2:]
    word = re.match(r"\w+", rest)
    if word is not None:
        name = _MESH_ARGUMENTS.get(function, {}).get(word.group(), word.group())
        model = GEOMETRY_KINDS.get(kind)
        if model is not None and name in model.model_fields:
            return CaseError(f"geometry.{name}{rest[word.end():]}")
    return CaseError(f"geometry: {rest}")


#: ``[geometry]``: chosen by ``kind`` (default "slider").
Geometry = Annotated[
    Annotated[SliderGeometry, Tag("kind[slider]")]
    | Annotated[ORingGeometry, Tag("kind[oring]")]
    | Annotated[RectangleGeometry, Tag("kind[rectangle]")]
    | Annotated[LipGeometry, Tag("kind[lip]")]
    | Annotated[MeshFileGeometry, Tag("kind[mesh]")],
    Discriminator(_geometry_tag),
    BeforeValidator(_check_geometry_kind),
]


class Load(Section):
    """How the seal is pressed onto the rod (meshed seals)."""

    normal_force: Force | None = Field(
        None, description='holder force pressing the seal on the rod, e.g. "31.1 N"'
    )
    squeeze: Length | None = Field(
        None, description='or: holder moved this far toward the rod, e.g. "0.5 mm"'
    )
    mount_time: PositiveTime = Field(
        0.1, description="duration of the (quasi-static) mounting ramp, for viscoelastic rubber"
    )
    mount_steps: int = Field(12, ge=2, le=1000, description="geometric load steps of the mount")
    mount_film: bool = Field(
        True, description="solve the film while mounting (the oil is squeezed out)"
    )
    dwell_time: Time = Field(
        0.0, description="hold the load at rest before the motion (the squeeze film drains)"
    )

    @model_validator(mode="after")
    def _one_load(self) -> Load:
        if (self.normal_force is None) == (self.squeeze is None):
            raise ValueError('give exactly one of normal_force (e.g. "31.1 N") or squeeze '
                             '(e.g. "0.5 mm")')
        return self


class Friction(Section):
    """Solid (asperity) friction with stick/slip by elastic-slip return mapping: the cone is
    ``coefficient x p_solid`` ("coulomb") or ``shear_strength x A/A0`` ("contact-area", paper
    Eq. 14: a shear stress acting on the real contact area of Persson's theory)."""

    model: Literal["coulomb", "contact-area", "none"] = "coulomb"
    coefficient: float = Field(0.8, ge=0.0, le=10.0, description="mu (paper: 0.8)")
    shear_strength: Annotated[float, _si("pressure"), AfterValidator(_positive)] | None = Field(
        None, description="tau_contact of paper Eq. 14 [Pa] (model = 'contact-area')"
    )
    tangential_stiffness: Annotated[float, _si("pressure_per_length"),
                                    AfterValidator(_positive)] | None = Field(
        None, description="constant elastic-slip penalty k_t [Pa/m] (instead of elastic_slip)"
    )
    elastic_slip: Length | None = Field(
        None, description="slip before the cone is reached (k_t = mu p / elastic_slip); "
        "default 0.005 x the contact element size"
    )

    @model_validator(mode="after")
    def _one_stiffness(self) -> Friction:
        if self.tangential_stiffness is not None and self.elastic_slip is not None:
            raise ValueError("give friction.tangential_stiffness or friction.elastic_slip, "
                             "not both")
        if (self.model == "contact-area") != (self.shear_strength is not None):
            raise ValueError("friction.shear_strength is required by model = 'contact-area' "
                             f"and only used by it (model = {self.model!r})")
        return self


class Dynamics(Section):
    """Time integration of the seal solid."""

    inertia: bool = Field(True, description="dynamic (WBZ-alpha) or quasi-static")
    rho_inf: float = Field(0.8, ge=0.0, le=1.0, description="spectral radius: 1 = no dissipation")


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

    def require_seal_sections(self) -> None:
        """Raise CaseError unless a meshed-seal case has what simulating it needs (other
        commands, e.g. ``sealehl contact``, use meshed cases without a load)."""
        if self.geometry.kind != "slider":
            missing = [k for k in ("material", "load") if getattr(self, k) is None]
            if missing:
                raise CaseError(
                    f"geometry.kind = {self.geometry.kind!r} (a meshed seal) needs the "
                    f"section(s) {', '.join('[' + k + ']' for k in missing)} to be simulated"
                )

    @property
    def end_time(self) -> float:
        """End of the motion protocol [s] (a csv motion reads its file, relative to the cwd)."""
        from .motion_from_case import motion_for_case

        return motion_for_case(self.motion).end_time


# --------------------------------------------------------------------------------------------
# Loading
# --------------------------------------------------------------------------------------------

DEFAULT_CASE = "test_rig.toml"  # `sealehl run` with no case: the paper's test rig


def default_case_path() -> Path:
    """Path of the bundled default case."""
    return Path(str(resources.files("sealehl") / "data" / DEFAULT_CASE))


def resolve_input_file(name: str, base_dir: str | Path | None, field: str) -> Path:
    """The file a case names in ``field`` (relative names from ``base_dir``, else the working
    directory), or a CaseError naming the field when there is no such file."""
    from .tables import check_file_name

    check_file_name(name, field)
    p = Path(name)
    if not p.is_absolute() and base_dir is not None:
        p = Path(base_dir) / p
    if not p.is_file():
        what = "not a regular file" if p.exists() else "no such file"  # a folder, FIFO, device
        raise CaseError(f"{field} = {name!r}: {what} ({p})")
    return p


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
    import copy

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


def _walk_model(model: type[BaseModel] | None, loc: tuple) -> type[BaseModel] | None:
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


def _format_errors(exc: ValidationError, source: str) -> str:
    lines = []
    for err in exc.errors():
        loc = tuple(p for p in err["loc"] if not (isinstance(p, str) and "[" in p))
        path = ".".join(str(p) for p in loc)
        kind = err["type"]
        if kind == "extra_forbidden":
            parent = _walk_model(Case, loc[:-1]) if len(loc) > 1 else Case
            allowed = sorted(parent.model_fields) if parent else []
            where = f"[{'.'.join(str(p) for p in loc[:-1])}]" if len(loc) > 1 else "the case"
            lines.append(
                f"{path}: unknown key {loc[-1]!r} in {where}.{close_match_hint(str(loc[-1]), allowed)}"
                f" Allowed: {', '.join(allowed)}"
            )
        elif kind == "missing":
            lines.append(f"{path}: required but missing")
        elif kind == "literal_error":
            allowed = err.get("ctx", {}).get("expected", "")
            value = err.get("input")
            options = [o.strip().strip("'") for o in str(allowed).replace(" or ", ",").split(",")]
            lines.append(
                f"{path} = {value!r}: not allowed; allowed: {allowed}."
                f"{close_match_hint(str(value), options)}"
            )
        else:
            msg = err["msg"].removeprefix("Value error, ")
            value = err.get("input")
            shown = "" if isinstance(value, dict) else f" = {value!r}"
            shown = shown if len(shown) <= 63 else shown[:60] + "..."
            lines.append(f"{path or 'case'}{shown}: {msg}")
    return f"invalid case ({source}):\n  " + "\n  ".join(lines)


def case_from_dict(data: dict, source: str = "<dict>") -> Case:
    """Validate a case dictionary (as read from TOML) and return the :class:`Case`."""
    try:
        return Case.model_validate(data)
    except ValidationError as exc:
        raise CaseError(_format_errors(exc, source)) from None


def warn_bare_lengths(data: dict) -> None:
    """A :class:`~sealehl.errors.BareNumberWarning` for each bare number of 1 or more given
    for a length (metres: ``diameter = 5`` is 5 m, most likely meant in mm)."""
    for field, value in _bare_lengths(data):
        warnings.warn(BareNumberWarning(
            f"{field} = {value!r} is {value!r} m: a bare number is in SI units; write "
            f"\"{value!r} mm\" for millimetres"), stacklevel=3)


#: Bare numbers for lengths from this size up [m] are flagged (a seal's lengths are mm).
BARE_LENGTH_WARNING = 1.0


def _dimension(annotation: Any) -> str | None:
    """The unit dimension of a case field's annotation (``"length"``), looking into unions."""
    for meta in getattr(annotation, "__metadata__", ()):
        dim = getattr(getattr(meta, "func", None), "dimension", None)
        if dim is not None:
            return dim
    for arg in getattr(annotation, "__args__", ()):
        dim = _dimension(arg)
        if dim is not None:
            return dim
    return None


def _bare_lengths(data: dict) -> list[tuple[str, float]]:
    """(field, value) of the bare numbers of ``BARE_LENGTH_WARNING`` m or more given for a
    length in the raw case data (top-level keys of each section)."""
    found = []
    for name, table in data.items():
        if not isinstance(table, dict):
            continue
        model = _walk_model(Case, (name,))
        if name == "geometry":
            model = GEOMETRY_KINDS.get(str(table.get("kind", "slider")))
        if model is None:
            continue
        for key, value in table.items():
            info = model.model_fields.get(key) if isinstance(key, str) else None
            if (info is not None and isinstance(value, int | float)
                    and not isinstance(value, bool) and abs(value) >= BARE_LENGTH_WARNING
                    and "length" in (_dimension(info.annotation),
                                     _dimension(Annotated[Any, *info.metadata])
                                     if info.metadata else None)):
                found.append((f"{name}.{key}", value))
    return found


def load_case(
    path: str | Path | None = None, overrides: list[str] | None = None
) -> Case:
    """Read, override and validate a case file.

    Parameters
    ----------
    path
        A TOML case file, the name of a bundled case (``"test_rig"``, ``"journal_wedge"``), or
        ``None`` for the bundled default case.
    overrides
        ``section.key=value`` strings, applied before validation.
    """
    path = default_case_path() if path is None else Path(path)
    if not path.exists() and path.suffix == "" and bundled_case_path(f"{path}.toml").exists():
        path = bundled_case_path(f"{path}.toml")  # a bundled case by name, e.g. "test_rig"
    from .tables import read_text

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


#: Case fields that name input files: a relative name in a case file is taken from the case
#: file's folder (a name given with ``--set`` from the working directory).
FILE_FIELDS = (("geometry", "file"), ("motion", "file"), ("rod", "psd_file"),
               ("rod", "profile_file"))


def resolve_file_fields(data: dict, folder: Path) -> None:
    """Make the relative file names of a case file's data absolute, from its ``folder``."""
    for section, key in FILE_FIELDS:
        table = data.get(section)
        if isinstance(table, dict) and isinstance(table.get(key), str):
            name = Path(table[key])
            if not name.is_absolute() and "\x00" not in table[key]:  # NUL: refused on reading
                table[key] = str((folder / name).resolve())


def case_to_toml(case: Case, files_from: Path | None = None) -> str:
    """The case as TOML text with every value in SI (stored in the results); with
    ``files_from``, relative input-file names made absolute from that folder."""
    data = case.model_dump(mode="json", exclude_none=True)
    if files_from is not None:
        resolve_file_fields(data, files_from)
    return SI_HEADER + tomli_w.dumps(data)


#: First line of a case written by :func:`case_to_toml`: its bare numbers are SI on purpose
#: (no :class:`~sealehl.errors.BareNumberWarning` when it is read back).
SI_HEADER = "# sealehl case: every value in SI units\n"
