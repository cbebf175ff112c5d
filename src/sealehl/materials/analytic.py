"""Closed-form principal stresses of the invariant-based laws (numpy, no AD).

An independent reference for the AD stresses (tests, verification cases) and a fast forward model
for fitting. For psi = W(I1bar, I2bar) + (J - 1)^2 / D1 with principal stretches lam_i,
lambar_i = J^(-1/3) lam_i, the principal Kirchhoff stresses tau_i = lam_i dpsi/dlam_i are

    tau_i = 2 W1 (lambar_i^2 - I1bar/3)
          + W2 [2 lambar_i^2 (I1bar - lambar_i^2) - 4 I2bar / 3]
          + 2 J (J - 1) / D1,

and the nominal (first Piola-Kirchhoff) stresses P_i = tau_i / lam_i. W1 = dW/dI1bar,
W2 = dW/dI2bar in closed form come from the law's registry entry (``psi_derivatives``), e.g.
Mooney-Rivlin (C10, C01), Yeoh (C10 + 2 C20 x + 3 C30 x^2, 0) with x = I1bar - 3.
"""

from __future__ import annotations

import numpy as np

from .drivers import check_mode
from .registry import law as registered_law


def w_derivatives(name: str, params: dict, I1b: np.ndarray, I2b: np.ndarray
                  ) -> tuple[np.ndarray, np.ndarray]:
    """(W1, W2) of law ``name`` at (I1bar, I2bar); an omitted optional constant is 0."""
    law = registered_law(name)
    return law.psi_derivatives(I1b, I2b, *law.iso_values(params))


def principal_kirchhoff(name: str, params: dict, l1, l2, l3) -> tuple[np.ndarray, ...]:
    """Principal Kirchhoff stresses (tau1, tau2, tau3) [Pa] (formula in the module doc)."""
    lam = np.stack(np.broadcast_arrays(*(np.asarray(v, dtype=float) for v in (l1, l2, l3))))
    J = np.prod(lam, axis=0)
    lb2 = (J ** (-1.0 / 3.0) * lam) ** 2
    I1b = lb2.sum(axis=0)
    I2b = lb2[0] * lb2[1] + lb2[1] * lb2[2] + lb2[0] * lb2[2]
    W1, W2 = w_derivatives(name, params, I1b, I2b)
    vol = 2.0 * J * (J - 1.0) / params["D1"]
    return tuple(
        2.0 * W1 * (lb2[i] - I1b / 3.0) + W2 * (2.0 * lb2[i] * (I1b - lb2[i]) - 4.0 * I2b / 3.0)
        + vol
        for i in range(3)
    )


def _stretches(mode: str, lam, t):
    if mode == "uniaxial":
        return lam, t, t
    if mode == "biaxial":
        return lam, lam, t
    return lam, np.ones_like(lam), t


def lateral_stretch(name: str, params: dict, mode: str, lam) -> np.ndarray:
    """Stretch of the free direction(s) with zero lateral stress (vectorized safeguarded Newton)."""
    check_mode(mode)
    lam = np.atleast_1d(np.asarray(lam, dtype=float))
    free = 1 if mode == "uniaxial" else 2
    t = lam**-0.5 if mode == "uniaxial" else (lam**-2.0 if mode == "biaxial" else 1.0 / lam)

    def g(tt):
        return principal_kirchhoff(name, params, *_stretches(mode, lam, tt))[free]

    for _ in range(60):
        h = 1e-7 * t
        d = (g(t + h) - g(t - h)) / (2.0 * h)
        step = g(t) / d
        t_new = np.clip(t - step, 0.5 * t, 2.0 * t)
        if np.all(np.abs(t_new - t) <= 1e-15 * t):
            t = t_new
            break
        t = t_new
    return t


def nominal_stress_compressible(name: str, params: dict, mode: str, lam) -> np.ndarray:
    """Closed-form nominal stress P11 [Pa] of the compressible law, lateral stress zero."""
    lam = np.atleast_1d(np.asarray(lam, dtype=float))
    t = lateral_stretch(name, params, mode, lam)
    return principal_kirchhoff(name, params, *_stretches(mode, lam, t))[0] / lam
