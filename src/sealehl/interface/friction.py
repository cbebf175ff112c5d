r"""Solid (asperity) friction laws on the film nodes, and their registry.

Stick/slip per node by an elastic-slip return mapping (tangent = +x, the rod's sliding
direction), with the plastic slip ``g_p`` as state: relative displacement ``g = u_x,i - s_rod``
(``s_rod`` the rod surface's displacement), trial traction ``tau_tr = k_t (g - g_p_old)``, cone
radius ``tau_max`` from the law, and

    stick (|tau_tr| <= tau_max):  tau = tau_tr,                  g_p = g_p_old
    slip  (|tau_tr| >  tau_max):  tau = tau_max sign(tau_tr),    g_p = g - tau / k_t

No smoothing of |.| is needed: sign(tau_tr) is only taken in the slip branch, where
|tau_tr| > tau_max >= 0. An even ``smoothing`` = n > 0 replaces the projection by the smooth
saturation ``tau = tau_tr / (1 + |tau_tr / tau_max|^n)^(1/n)`` (elastic at small trial traction,
the cone for large): the consistent tangent is then continuous, so Newton does not chatter on
nodes sitting at the stick/slip transition (the coupled seal model uses n = 8, where tau
reaches 92 % of tau_max at tau_tr = tau_max and 99.8 % at twice it). The friction force on the
seal node is ``-tau A_i`` in x (it opposes the slip); its tangent is by AD in
:class:`~sealehl.interface.asperity.RigidContact`.

**Contract of a friction law** (what :class:`~sealehl.interface.asperity.RigidContact` calls,
all inside JAX tracing, so pure ``jnp`` arithmetic):

- ``limit(p, area_ratio) -> tau_max`` [Pa]: the cone radius at a node with asperity pressure
  ``p`` [Pa] and real contact area ratio ``area_ratio`` = A/A0 (None when the contact has no
  area law); differentiable in both;
- ``stiffness(limit) -> k_t`` [Pa/m]: the tangential penalty stiffness;
- ``smoothing`` (int): 0 for the exact return mapping, an even n for the smooth saturation;
- ``needs_area`` (bool): True if ``limit`` uses A/A0 (the contact then demands an area law).

:class:`ElasticSlip` supplies the last three (a constant ``k_t``, or ``tau_max /
elastic_slip``); a new law is a frozen dataclass deriving from it with its own ``limit``,
registered by name with :func:`register` (see tests/unit/interface/test_new_friction_law.py).
Its ``case_parameters`` (law keyword -> ``[friction]`` field) tell :mod:`sealehl.build` what to
pass, so a law reachable from a case file touches this module and the ``[friction]`` section
(its name in ``model`` and any new fields) only.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import ClassVar

from .._jax import jnp

#: Friction laws by the name a case file gives (``friction.model``).
FRICTION_LAWS: dict[str, type] = {}


def register(name: str) -> Callable[[type], type]:
    """Class decorator: make the friction law known as ``name`` in :data:`FRICTION_LAWS`."""

    def add(cls: type) -> type:
        if name in FRICTION_LAWS and FRICTION_LAWS[name] is not cls:
            raise ValueError(f"friction law {name!r} is already registered "
                             f"({FRICTION_LAWS[name].__name__})")
        FRICTION_LAWS[name] = cls
        return cls

    return add


@dataclass(frozen=True, kw_only=True)
class ElasticSlip:
    """Tangential penalty of a friction law: stiffness ``k_t`` [Pa/m], or instead the allowed
    ``elastic_slip`` [m] (the stiffness is then ``tau_max / elastic_slip``, ABAQUS's default
    penalty friction with elastic slip = 0.005 x the contact element size); ``smoothing`` as in
    the module doc."""

    k_t: float | None = None
    smoothing: int = 0
    elastic_slip: float | None = None

    #: the cone radius uses the real contact area ratio A/A0
    needs_area = False
    #: the law's own parameters: keyword -> ``[friction]`` field (read by sealehl.build)
    case_parameters: ClassVar[dict[str, str]] = {}

    def __post_init__(self):
        if (self.k_t is None) == (self.elastic_slip is None):
            raise ValueError("give exactly one of k_t or elastic_slip")

    def limit(self, p, area_ratio):
        """Radius of the friction cone [Pa] (each law defines it)."""
        raise NotImplementedError(f"{type(self).__name__} defines no limit(p, area_ratio)")

    def stiffness(self, limit):
        """Tangential penalty stiffness [Pa/m]: ``k_t``, or ``limit / elastic_slip`` (the cone
        is then reached after the same elastic slip on every node, whatever its pressure; a
        1 Pa/m floor keeps the slip update finite off contact)."""
        if self.elastic_slip is None:
            return self.k_t
        return limit / self.elastic_slip + 1.0


@register("coulomb")
@dataclass(frozen=True)
class Coulomb(ElasticSlip):
    """Coulomb friction: the cone ``tau_max = mu p`` (``mu`` the coefficient, p the asperity
    pressure)."""

    mu: float
    case_parameters: ClassVar[dict[str, str]] = {"mu": "coefficient"}

    def limit(self, p, area_ratio):
        """``mu p`` [Pa]."""
        return self.mu * p


@register("contact-area")
@dataclass(frozen=True)
class ContactAreaFriction(ElasticSlip):
    """Shear on the real contact area (paper Eq. 14): ``tau_max = shear_strength x A/A0``, with
    A/A0 from Persson's theory at the node's gap."""

    shear_strength: float
    needs_area = True
    case_parameters: ClassVar[dict[str, str]] = {"shear_strength": "shear_strength"}

    def limit(self, p, area_ratio):
        """``shear_strength x A/A0`` [Pa]."""
        return self.shear_strength * area_ratio


def return_map(law, g, slip_old, p, area_ratio):
    """(tau [Pa], new plastic slip g_p [m]) at a node with relative displacement ``g`` [m], old
    plastic slip ``slip_old`` [m], asperity pressure ``p`` [Pa] and A/A0 ``area_ratio`` (module
    doc; pure JAX)."""
    limit = law.limit(p, area_ratio)
    kt = law.stiffness(limit)
    tau_tr = kt * (g - slip_old)
    if law.smoothing:
        nexp = law.smoothing
        ratio = jnp.abs(tau_tr) / (limit + 1e-12)  # 1e-12 Pa: no 0/0 off contact
        big = jnp.maximum(ratio, 1.0)  # (1 + r^n)^(1/n) = big (1 + (small/big)^n)^(1/n)
        small = jnp.minimum(ratio, 1.0)
        tau = tau_tr / (big * (1.0 + (small / big) ** nexp) ** (1.0 / nexp))
        return tau, g - tau / kt
    slipping = jnp.abs(tau_tr) > limit
    tau = jnp.where(slipping, limit * jnp.sign(tau_tr), tau_tr)
    return tau, jnp.where(slipping, g - tau / kt, slip_old)
