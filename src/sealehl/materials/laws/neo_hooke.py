"""The neo-Hooke law (ABAQUS convention).

.. math::

    \\psi = C_{10} (\\bar I_1 - 3) + \\frac{(J - 1)^2}{D_1},
    \\qquad G = 2 C_{10},\\quad K = 2 / D_1.
"""

from __future__ import annotations

import numpy as np

from ..registry import Law, register


def psi(I1b, I2b, C10):
    """Isochoric energy W = C10 (I1bar - 3) [Pa]."""
    return C10 * (I1b - 3.0)


def psi_derivatives(I1b, I2b, C10):
    """(W1, W2) = (C10, 0)."""
    x = I1b - 3.0
    return np.full_like(x, C10), np.zeros_like(x)


def fit_basis(I1, I2, a1, a2):
    """P = C10 a1."""
    return [a1]


def shear_modulus(C10):
    """G = 2 C10 [Pa]."""
    return 2.0 * C10


def neo_hooke(F, C10: float, D1: float):
    """Compressible neo-Hooke energy [Pa]: psi = C10 (I1bar - 3) + (J - 1)^2 / D1."""
    from ..invariants import invariants_F, volumetric  # JAX, kept off the registry's import

    I1b, I2b, J = invariants_F(F)
    return psi(I1b, I2b, C10) + volumetric(J, D1)


LAW = register(Law(
    name="neo-hooke",
    parameters={"C10": "pressure", "D1": "inverse_pressure"},
    psi=psi,
    psi_derivatives=psi_derivatives,
    fit_basis=fit_basis,
    shear_modulus=shear_modulus,
    shear_formula="2 C10",
    description="W = C10 (I1bar - 3)",
))
