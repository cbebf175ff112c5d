r"""Flow factors of the average Reynolds equation: how roughness changes the film's flux.

Patir & Cheng (ASME J. Lubr. Technol. 100 (1978) 12) average the Reynolds equation over the
roughness of a film whose gap h is comparable with the combined rms roughness σ. The flux per
unit width then reads

.. math::

    F = -\phi_p(H)\,\frac{h^3}{12\eta}\frac{\partial p}{\partial x}
        + \theta\,h\,(\bar u_e - \bar w) + \theta\,\sigma\,\phi_s(H)\,\frac{u_{rod} - u_{seal}}{2},
    \qquad H = h/\sigma,

with the pressure flow factor φ_p (→ 1 for H ≫ 3: a smooth film) and the shear flow factor φ_s
(→ 0 for H ≫ 3), see ``docs/theory/film.md``. A flow-factor model is a :class:`FlowFactorModel`
with JAX-traceable φ_p(H) and φ_s(H) in :data:`FLOW_FACTORS`; ``"none"`` (no entry: ``None``)
keeps the smooth-surface flux, operation for operation. :func:`register` adds a model: a new
model is one entry here (or in a user's module) and nothing else — the case's
``film.flow_factors`` takes its names from this registry, and :func:`sealehl.film.reynolds.
face_fluxes` applies whichever model the film parameters carry.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

from ..errors import close_match_hint

__all__ = ["FLOW_FACTORS", "FlowFactorModel", "flow_factor_model", "flow_factor_names",
           "register"]


@dataclass(frozen=True)
class FlowFactorModel:
    """A flow-factor model: ``pressure(H)`` = φ_p and ``shear(H)`` = φ_s (or None: φ_s = 0) of
    the gap over the combined rms roughness, H = h/σ; both JAX-traceable and differentiable."""

    name: str
    pressure: Callable
    shear: Callable | None = None
    description: str = ""

    def fluxes(self, poiseuille, couette, h, theta, sliding, sigma: float):
        """The face fluxes of the smooth film (``poiseuille``, ``couette``) corrected for the
        roughness σ at face gaps ``h``: φ_p × Poiseuille, Couette + θ σ φ_s (u_rod − u_seal)/2
        (``sliding`` = u_rod − u_seal at the faces, ``theta`` the upwind fluid fraction)."""
        H = h / sigma
        poiseuille = self.pressure(H) * poiseuille
        if self.shear is not None:
            couette = couette + theta * sigma * self.shear(H) * 0.5 * sliding
        return poiseuille, couette


#: Flow-factor models by case name; ``"none"`` is the smooth-surface flux.
FLOW_FACTORS: dict[str, FlowFactorModel | None] = {"none": None}


def register(model: FlowFactorModel) -> FlowFactorModel:
    """Add a model to :data:`FLOW_FACTORS` under its name (an existing name is an error)."""
    if model.name in FLOW_FACTORS:
        raise ValueError(f"a flow-factor model named {model.name!r} is already registered")
    FLOW_FACTORS[model.name] = model
    return model


def flow_factor_names() -> list[str]:
    """The registered model names (the allowed values of ``film.flow_factors``)."""
    return list(FLOW_FACTORS)


def flow_factor_model(name: str) -> FlowFactorModel | None:
    """The model named ``name`` (None for ``"none"``); ValueError naming the allowed ones."""
    try:
        return FLOW_FACTORS[name]
    except KeyError:
        raise ValueError(f"unknown flow-factor model {name!r}; allowed: "
                         f"{', '.join(FLOW_FACTORS)}.{close_match_hint(name, FLOW_FACTORS)}"
                         ) from None
