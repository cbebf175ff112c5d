"""Numerical reference: the smooth isoviscous-elastic line contact on an elastic half-space.

The classical steady EHL line-contact problem (Venner & Lubrecht, "Multilevel Methods in
Lubrication", 2000, ch. 7, without piezoviscosity and compressibility), in Hertz units
X = x/b, P = p/p_h, H = h R/b^2 (b, p_h: Hertz half-width and peak pressure of the load w):

    d/dX (H^3 dP/dX) = lambda dH/dX,     lambda = 6 eta u_s R^2 / (b^3 p_h) = 3 pi^2 / (8 M^2),
    H(X) = H0 + X^2/2 - (1/pi) int ln|X - X'| P(X') dX',
    int P dX = pi/2,
    P >= 0 with the Reynolds outlet condition (P = dP/dX = 0 where the film ruptures).

The elastic term is the plane-strain half-space with the reduced modulus E' = 2 E* (a rubber on
a rigid rod); lambda follows from b^2 = 8 w R/(pi E'), p_h = E' b/(4 R) and Moes' M (see
:mod:`sealehl.film.ehl_formulas`); Moes' film is H_Moes = (8/pi) M H.

Discretisation: uniform grid on [x_in, x_out], conservative finite volumes (central face
means of H^3), piecewise-constant pressure cells with the exact log-kernel integral for the
deformation, the cavitation condition as a complementarity problem P >= 0, -r >= 0, P r = 0
(r the Reynolds residual) solved with a smoothed Fischer-Burmeister function, and H0 from the
load balance; Newton (:func:`sealehl.solver.newton.newton`, dense LU) with the exact (AD)
Jacobian, started from the Hertz pressure at M = 3 and continued in M.

This is sealehl's own, independent of the coupled finite-element seal model: it gives the
minimum film (which Moes' formula does not) and checks the central-film formula.
"""

from __future__ import annotations

from functools import lru_cache

import numpy as np

from .._jax import jax, jnp
from ..solver.linear import DenseLU
from ..solver.newton import LineSearch, ResidualNorm, newton
from .ehl_formulas import moes_central


def log_kernel(X: np.ndarray) -> np.ndarray:
    """K_ij = -(1/pi) int over cell j of ln|X_i - X'| dX' (uniform cells of width dX)."""
    dX = X[1] - X[0]
    d = X[:, None] - X[None, :]

    def F(t):
        a = np.abs(t)
        return np.where(a > 0, t * np.log(np.where(a > 0, a, 1.0)) - t, 0.0)

    return -(F(d + 0.5 * dX) - F(d - 0.5 * dX)) / np.pi


@lru_cache(maxsize=4)
def _discretisation(x_in: float, x_out: float, n: int):
    """Grid, kernel and the jitted residual and Jacobian (lambda an argument): built once."""
    X = np.linspace(x_in, x_out, n)
    dX = X[1] - X[0]
    Kn = log_kernel(X)
    K = jnp.asarray(Kn)
    Xj = jnp.asarray(X)
    eps_fb = 1e-8

    def film(P, H0):
        return H0 + 0.5 * Xj**2 + K @ P

    def residual(z, lam):
        P, H0 = z[:-1], z[-1]
        H = film(P, H0)
        Hf = 0.5 * (H[1:] + H[:-1])
        flux = Hf**3 * jnp.diff(P) / dX - lam * Hf  # (n-1,) faces
        r = jnp.concatenate([flux[:1] * 0, jnp.diff(flux), flux[:1] * 0]) / (dX * lam)
        # complementarity P >= 0, -r >= 0 (a cavitated cell has an excess of Couette outflow)
        comp = P + (-r) - jnp.sqrt(P * P + r * r + eps_fb**2)
        comp = comp.at[0].set(P[0]).at[-1].set(P[-1])  # ambient pressure at both ends
        load = jnp.sum(P) * dX - 0.5 * np.pi
        return jnp.concatenate([comp, load[None]])

    return X, Kn, film, jax.jit(residual), jax.jit(jax.jacfwd(residual))


def _newton(res, jac, z, lam, tolerance, max_iterations):
    """Newton on the dense system with JAX's LU: converged when ``|r| <= tolerance``; the line
    search halves the step down to 1/1024 and keeps the last trial. Returns (z, |r|, converged)."""
    result = newton(lambda w: (res(w, lam), jac(w, lam)), z,
                    test=ResidualNorm(rtol=0.0, atol=tolerance, floor=0.0), linear=DenseLU(),
                    line_search=LineSearch(max_halvings=10, keep="last"),
                    max_iterations=max_iterations)
    return jnp.asarray(result.z), result.residual_norm, result.converged


def solve_isoviscous_line(M: float, *, x_in: float = -3.0, x_out: float = 1.4, n: int = 441,
                          tolerance: float = 1e-9, max_iterations: int = 60,
                          M_start: float = 3.0, growth: float = 2.0) -> dict:
    """Solve the isoviscous-elastic line contact at Moes' load parameter ``M``.

    Continuation in M from ``M_start`` (nearly rigid, where the Hertz pressure with a thick
    film is a good start) by factors of ``growth`` (halved on failure). Returns a dict with the
    grid ``X``, pressure ``P``, film ``H`` (Hertz units) and Moes' dimensionless central
    (X = 0) and minimum films ``H_c``, ``H_min`` (h = H_Moes R (2U)^(1/2)).
    Raises RuntimeError when the continuation stalls.
    """
    X, Kn, film, res, jac = _discretisation(float(x_in), float(x_out), int(n))
    dX = X[1] - X[0]
    P0 = np.sqrt(np.clip(1.0 - X**2, 0.0, None))
    P0 *= 0.5 * np.pi / (P0.sum() * dX)
    H0 = float(-(Kn @ P0)[np.argmin(np.abs(X))])
    m = min(M_start, M)
    # start: Hertz pressure, central film from Moes' formula (H = pi/(8 M) H_Moes)
    z = jnp.asarray(np.concatenate([P0, [H0 + np.pi / (8.0 * m) * float(moes_central(m))]]))
    factor, m_prev = growth, None
    while True:
        lam = 3.0 * np.pi**2 / (8.0 * m * m)
        z_new, norm, converged = _newton(res, jac, z, lam, tolerance, max_iterations)
        if converged:
            z = z_new
            if m >= M:
                break
            m_prev, m = m, min(m * factor, M)
        else:
            if m_prev is None or factor < 1.01:
                raise RuntimeError(f"half-space EHL: continuation stalled at M = {m:.4g} "
                                   f"(target {M}, |r| = {norm:.3g})")
            factor = 1.0 + 0.5 * (factor - 1.0)
            m = m_prev * factor
    P, H0 = np.asarray(z[:-1]), float(z[-1])
    H = np.asarray(film(jnp.asarray(P), H0))
    to_moes = 8.0 * M / np.pi
    return {"X": X, "P": P, "H": H, "H_c": float(np.interp(0.0, X, H)) * to_moes,
            "H_min": float(H.min()) * to_moes, "lambda": 3.0 * np.pi**2 / (8.0 * M * M)}
