"""Scales of the coupled seal model: the rubber's small-strain modulus (the scales of its
unknowns and rows) and the rod's starting offset from the seal (where the asperity law starts
to push)."""

from __future__ import annotations

from .._jax import jnp
from ..contact.laws import separation_where
from ..materials import small_strain_moduli


def small_strain_E(material) -> float:
    """Young's modulus at small strain of the rubber law (for the scales of the unknowns)."""
    return float(small_strain_moduli(material)[2])


def offset_for_pressure(law, p_target: float) -> float:
    """Separation h where the (decreasing) law p(h) equals p_target (negative: a penetration,
    for walls that push only when penetrated)."""
    if float(law(jnp.asarray(1e-12))) > p_target:
        return separation_where(lambda h: float(law(jnp.asarray(h))) > p_target, 1e-12, 1e-2)
    # a wall with no force across an open gap (smooth rod): start with a small penetration
    lo, hi = -1e-3, 0.0
    for _ in range(100):
        mid = 0.5 * (lo + hi)
        lo, hi = (lo, mid) if float(law(jnp.asarray(mid))) > p_target else (mid, hi)
    return lo
