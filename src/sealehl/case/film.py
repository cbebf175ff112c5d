"""The ``[lubricant]`` and ``[film]`` sections: the oil and the Reynolds-film options."""

from __future__ import annotations

from typing import Literal

from pydantic import Field, field_validator, model_validator

from ..film.flow_factors import FLOW_FACTORS
from ..film.patir_cheng_tables import gamma_choices, tabulated_gamma
from .messages import not_allowed
from .quantities import Density, DynamicViscosity, KinematicViscosity, Pressure, Section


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
    flow_factors: str = Field(
        "none", description="the average Reynolds equation's flow factors (a model of "
        "sealehl.film.flow_factors, scaled with the rod's rms roughness): 'patir-cheng', "
        "'persson' (effective medium on Persson's contact area); none: a smooth film")
    couette_gap: Literal["muscl", "central"] = Field(
        "muscl", description="the gap that carries the Couette flux at a face: 'muscl', a "
        "limited second-order upwind-biased reconstruction that sees a node-to-node zigzag of "
        "the gap; 'central', the face mean (the scheme before issue 14, blind to the zigzag: "
        "on an 80 um contact mesh of the test rig it made friction 10x the converged value)")
    conductance: Literal["series", "face-mean"] = Field(
        "series", description="the Poiseuille conductance of a face: 'series', h^3 exact on "
        "the linear gap between the nodes with the two nodes' flow factors in series (a sealed "
        "node blocks the flow past it); 'face-mean', the conductance of the face-mean gap (the scheme before issue 14: "
        "oil leaks past a sealed node whose neighbour is open, by an amount set by the mesh)")
    outlet_supply: Literal["flooded", "rod"] = Field(
        "flooded", description="the oil at the x-max edge: 'flooded', always there to be drawn "
        "in (an oil bath, the test rig); 'rod', the air side of a rod seal: oil that leaves "
        "there stays on the rod (or in a meniscus at the edge) and is all that an instroke can "
        "bring back (docs/output.md, 'Strokes and cycles')")
    surface_pattern: float = Field(
        1.0, description="Peklenik's surface-pattern parameter gamma of the rod (correlation "
        "length along x over across; 1: isotropic) for flow_factors = 'patir-cheng': one of "
        "Patir and Cheng's tabulated 1/9, 1/6, 1/3, 1, 3, 6, 9")

    @field_validator("surface_pattern", mode="before")
    @classmethod
    def _tabulated_pattern(cls, value):
        number = value
        if isinstance(value, str) and "/" in value:  # "1/9"
            num, _, den = value.partition("/")
            try:
                number = float(num) / float(den)
            except (ValueError, ZeroDivisionError):
                number = None
        try:
            number = float(number)
        except (TypeError, ValueError):
            raise ValueError(f"expected a number such as 1 or \"1/3\", got {value!r}") from None
        gamma = tabulated_gamma(number)
        if gamma is None:
            raise ValueError(f"not tabulated: Patir and Cheng give the flow factors "
                             f"at gamma = {gamma_choices()} only (no interpolation between them)")
        return gamma

    @field_validator("flow_factors")
    @classmethod
    def _known_flow_factors(cls, value: str) -> str:
        # read at validation time: a model registered after import is a valid choice
        if value not in FLOW_FACTORS:
            raise ValueError(not_allowed(value, FLOW_FACTORS))
        return value

    @model_validator(mode="after")
    def _check_pressures(self) -> Film:
        low = min(self.inlet_pressure, self.outlet_pressure)
        if self.cavitation_pressure > low:
            raise ValueError(
                f"cavitation_pressure ({self.cavitation_pressure} Pa) must not exceed the edge "
                f"pressures (inlet {self.inlet_pressure} Pa, outlet {self.outlet_pressure} Pa)"
            )
        return self
