"""The Mooney-Rivlin law (ABAQUS convention; the paper's rubber).

.. math::

    \\psi = C_{10} (\\bar I_1 - 3) + C_{01} (\\bar I_2 - 3) + \\frac{(J - 1)^2}{D_1},
    \\qquad G = 2 (C_{10} + C_{01}),\\quad K = 2 / D_1.

Paper: C10 = -0.0416 MPa, C01 = 1.62 MPa, D1 = 0.0257 1/MPa (ABAQUS Analysis User's Manual,
"Hyperelastic behavior of rubberlike materials").
"""

from __future__ import annotations

import numpy as np

from ..registry import Law, register


def psi(I1b, I2b, C10, C01):
    """Isochoric energy W = C10 (I1bar - 3) + C01 (I2bar - 3) [Pa] (C10, C01 in Pa)."""
    return C10 * (I1b - 3.0) + C01 * (I2b - 3.0)


def psi_derivatives(I1b, I2b, C10, C01):
    """(W1, W2) = (C10, C01)."""
    x = I1b - 3.0
    return np.full_like(x, C10), np.full_like(x, C01)


def fit_basis(I1, I2, a1, a2):
    """P = C10 a1 + C01 a2."""
    return [a1, a2]


def shear_modulus(C10, C01):
    """G = 2 (C10 + C01) [Pa]."""
    return 2.0 * (C10 + C01)


def mooney_rivlin(F, C10: float, C01: float, D1: float):
    """Compressible Mooney-Rivlin energy [Pa] of a 3x3 deformation gradient F.

    psi = C10 (I1bar - 3) + C01 (I2bar - 3) + (J - 1)^2 / D1  (C10, C01 in Pa, D1 in 1/Pa).
    """
    from ..invariants import invariants_F, volumetric  # JAX, kept off the registry's import

    I1b, I2b, J = invariants_F(F)
    return psi(I1b, I2b, C10, C01) + volumetric(J, D1)


LAW = register(Law(
    name="mooney-rivlin",
    parameters={"C10": "pressure", "C01": "pressure", "D1": "inverse_pressure"},
    psi=psi,
    psi_derivatives=psi_derivatives,
    fit_basis=fit_basis,
    shear_modulus=shear_modulus,
    shear_formula="2 (C10 + C01)",
    description="W = C10 (I1bar - 3) + C01 (I2bar - 3)",
))
