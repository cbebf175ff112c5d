"""The ``[lubricant]`` and ``[film]`` sections: the oil and the Reynolds-film options."""

from __future__ import annotations

from typing import Literal

from pydantic import Field, field_validator, model_validator

from ..film.flow_factors import FLOW_FACTORS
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
        "sealehl.film.flow_factors, scaled with the rod's rms roughness); none: a smooth film")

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
