r"""What a flow-factor model is: the factors of the average Reynolds equation as functions of
H = h/σ, and the recipe (a factory) that builds a model from a case's roughness.

A :class:`FlowFactorModel` carries JAX-traceable functions of H (the film gap over the rod's rms
roughness σ):

- ``pressure(H)`` = φ_p, the pressure flow factor (Poiseuille flux × φ_p);
- ``shear(H)`` = φ_s, the shear flow factor (Couette flux + θ σ φ_s (u_rod − u_seal)/2);
- ``stress(H)`` = (φ_c, φ_fp), the shear-stress factors of the film on the (smooth) seal:
  τ = θ η (u_rod − u_seal)/h · φ_c − φ_fp (h/2) ∂p/∂x (Patir & Cheng, J. Lubr. Technol. 101
  (1979) 220, with φ_c = φ_f + φ_fs on the smooth surface when only the rod is rough).

A :class:`FlowFactorFactory` builds a model from :class:`FlowFactorInputs` (the rod's rms σ, the
surface-pattern parameter γ, the rod's spectrum and the asperity contact law), for models whose
factors depend on more than H. Nothing here imports JAX: the case package reads the registry.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Any, NamedTuple

__all__ = ["FlowFactorFactory", "FlowFactorInputs", "FlowFactorModel"]


@dataclass(frozen=True)
class FlowFactorModel:
    """A flow-factor model: ``pressure(H)`` = φ_p, ``shear(H)`` = φ_s (or None: φ_s = 0) and
    ``stress(H)`` = (φ_c, φ_fp) (or None: the smooth-film shear stress) of the gap over the
    rod's rms roughness, H = h/σ; all JAX-traceable and differentiable."""

    name: str
    pressure: Callable
    shear: Callable | None = None
    description: str = ""
    stress: Callable | None = None

    def fluxes(self, poiseuille, couette, h, theta, sliding, sigma: float):
        """The face fluxes of the smooth film (``poiseuille``, ``couette``) corrected for the
        roughness σ at face gaps ``h``: φ_p × Poiseuille, Couette + θ σ φ_s (u_rod − u_seal)/2
        (``sliding`` = u_rod − u_seal at the faces, ``theta`` the upwind fluid fraction)."""
        H = h / sigma
        poiseuille = self.pressure(H) * poiseuille
        if self.shear is not None:
            couette = couette + theta * sigma * self.shear(H) * 0.5 * sliding
        return poiseuille, couette

    def shear_stress(self, couette, poiseuille, h, sigma: float):
        """The seal's shear stress parts of the smooth film (``couette`` = θ η Δu/h,
        ``poiseuille`` = −(h/2) ∂p/∂x) times the stress factors φ_c(H) and φ_fp(H)."""
        if self.stress is None:
            return couette, poiseuille
        phi_c, phi_fp = self.stress(h / sigma)
        return phi_c * couette, phi_fp * poiseuille


class FlowFactorInputs(NamedTuple):
    """What a factory may read to build a model (SI): the rod's rms roughness σ [m], Peklenik's
    surface-pattern parameter γ [-], the rod's spectrum (``sealehl.contact.psd.PSD``), the
    asperity contact law (``area_at(h)`` = Persson's A/A0 at mean separation h) and where a
    factory may keep its tables between runs (``store.cached(tag, parts, build)``, see
    :mod:`sealehl.table_cache`; None: built in memory)."""

    sigma: float
    surface_pattern: float = 1.0
    psd: Any = None
    contact: Any = None
    store: Any = None


@dataclass(frozen=True)
class FlowFactorFactory:
    """A registry entry that builds its :class:`FlowFactorModel` from :class:`FlowFactorInputs`
    (``build(inputs)``); ``needs_contact``: it reads the asperity contact law."""

    name: str
    build: Callable[[FlowFactorInputs], FlowFactorModel]
    description: str = ""
    needs_contact: bool = False
