"""The Yeoh law (ABAQUS convention, reduced polynomial of order 3).

.. math::

    \\psi = \\sum_{i=1}^{3} C_{i0} (\\bar I_1 - 3)^i + \\frac{(J - 1)^2}{D_1},
    \\qquad G = 2 C_{10},\\quad K = 2 / D_1.

C20 and C30 may be omitted (0).
"""

from __future__ import annotations

import numpy as np

from ..registry import Law, register


def psi(I1b, I2b, C10, C20, C30):
    """Isochoric energy W = C10 x + C20 x^2 + C30 x^3, x = I1bar - 3 [Pa]."""
    x = I1b - 3.0
    return C10 * x + C20 * x**2 + C30 * x**3


def psi_derivatives(I1b, I2b, C10, C20, C30):
    """(W1, W2) = (C10 + 2 C20 x + 3 C30 x^2, 0)."""
    x = I1b - 3.0
    return C10 + 2.0 * C20 * x + 3.0 * C30 * x**2, np.zeros_like(x)


def fit_basis(I1, I2, a1, a2):
    """P = a1 (C10 + 2 C20 x + 3 C30 x^2), x = I1 - 3."""
    x = I1 - 3.0
    return [a1, a1 * 2.0 * x, a1 * 3.0 * x**2]


def shear_modulus(C10, C20, C30):
    """G = 2 C10 [Pa]."""
    return 2.0 * C10


def yeoh(F, C10: float, C20: float, C30: float, D1: float):
    """Compressible Yeoh energy [Pa]: psi = sum_i Ci0 (I1bar - 3)^i + (J - 1)^2 / D1."""
    from ..invariants import invariants_F, volumetric  # JAX, kept off the registry's import

    I1b, I2b, J = invariants_F(F)
    return psi(I1b, I2b, C10, C20, C30) + volumetric(J, D1)


LAW = register(Law(
    name="yeoh",
    parameters={"C10": "pressure", "C20": "pressure", "C30": "pressure",
                "D1": "inverse_pressure"},
    optional=("C20", "C30"),
    psi=psi,
    psi_derivatives=psi_derivatives,
    fit_basis=fit_basis,
    shear_modulus=shear_modulus,
    shear_formula="2 C10",
    description="W = C10 (I1bar - 3) + C20 (I1bar - 3)^2 + C30 (I1bar - 3)^3",
))
