"""Newton's method with sparse direct solves, and banded Jacobians from colored JVPs.

The residual functions of sealehl are JAX functions; their Jacobians come from automatic
differentiation. For banded couplings (the film: each node talks to its neighbours) the
Jacobian is recovered from ``lower + upper + 1`` Jacobian–vector products with "colored"
seed vectors (columns that never share a row are probed together) and assembled sparse.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla

from .._jax import jax, jnp
from ..errors import ConvergenceError


def color_seeds(n: int, lower: int, upper: int) -> np.ndarray:
    """Seed vectors (ncolors, n) for a banded Jacobian: column j belongs to color j mod ncolors."""
    ncolors = lower + upper + 1
    return (np.arange(n)[None, :] % ncolors == np.arange(ncolors)[:, None]).astype(float)


def banded_entries(n: int, lower: int, upper: int) -> tuple[np.ndarray, np.ndarray]:
    """(rows, cols) of the entries that the products ``J @ seeds[c]`` hold, flattened in the
    order of ``jvps.ravel()`` (shape (ncolors, n)); -1 where a product row has no entry.

    Row i depends only on columns ``i - lower .. i + upper``; in that window exactly one
    column has each color, so ``jvps[c, i]`` is that single entry.
    """
    ncolors = lower + upper + 1
    i = np.arange(n)
    c = np.arange(ncolors)[:, None]
    j = i - lower + ((c - (i - lower)) % ncolors)
    ok = (j >= 0) & (j < n) & (j <= i + upper)
    rows = np.where(ok, i, -1)
    return rows.ravel(), np.where(ok, j, -1).ravel()


def decompress_banded(jvps: np.ndarray, lower: int, upper: int) -> sp.csr_matrix:
    """Assemble the sparse Jacobian from the products ``jvps[c] = J @ seeds[c]``
    (see :func:`banded_entries`)."""
    jvps = np.asarray(jvps)
    n = jvps.shape[1]
    rows, cols = banded_entries(n, lower, upper)
    ok = rows >= 0
    return sp.csr_matrix((jvps.ravel()[ok], (rows[ok], cols[ok])), shape=(n, n))


def equilibrated(jac, row_scale: np.ndarray, col_scale: np.ndarray) -> sp.csc_matrix:
    """``diag(1 / row_scale) @ jac @ diag(col_scale)`` in CSC form, scaling the stored entries
    in place of two sparse products."""
    A = sp.csr_matrix(jac)
    rows = np.repeat(np.arange(A.shape[0]), np.diff(A.indptr))
    data = A.data * (1.0 / row_scale)[rows] * col_scale[A.indices]
    return sp.csr_matrix((data, A.indices, A.indptr), shape=A.shape).tocsc()


def residual_and_jvps(fun: Callable, z, seeds):
    """``fun(z)`` and the Jacobian–vector products with each seed (JAX-traceable: jit it)."""
    r = fun(z)
    jvps = jax.vmap(lambda s: jax.jvp(fun, (z,), (s,))[1])(seeds)
    return r, jvps


def banded_jacobian(fun: Callable, z, lower: int, upper: int) -> sp.csr_matrix:
    """Sparse Jacobian of ``fun`` at ``z`` for a square map whose row i depends only on
    ``z[i - lower : i + upper + 1]``, from ``lower + upper + 1`` forward-mode products."""
    z = jnp.asarray(z)
    _, jvps = residual_and_jvps(fun, z, jnp.asarray(color_seeds(z.shape[0], lower, upper)))
    return decompress_banded(jvps, lower, upper)


@dataclass
class NewtonResult:
    """Outcome of :func:`newton` (``aux``: what the function returned beside r and J)."""

    z: np.ndarray
    iterations: int
    residual_norm: float
    converged: bool
    aux: object = None


def newton(
    fun: Callable[[np.ndarray], tuple],
    z0: np.ndarray,
    *,
    increment_scale: np.ndarray | float = 1.0,
    residual_scale: np.ndarray | float | None = None,
    tolerance: float = 1e-9,
    max_iterations: int = 25,
    line_search: bool = True,
    raise_on_failure: bool = True,
    verbose: bool = False,
) -> NewtonResult:
    """Solve ``R(z) = 0`` by Newton's method with an equilibrated sparse LU and a line search.

    ``fun(z)`` returns ``(r, J)`` or ``(r, J, aux)`` (J sparse). Unknowns are measured in units
    of ``increment_scale`` and residual rows in units of ``residual_scale``; the linear system
    is solved in those units (equilibrated). Converged when the scaled increment
    ``max |dz / increment_scale|`` is below ``tolerance`` (that increment is applied) or, if
    ``residual_scale`` is given, when every scaled residual row is. The line search halves the
    step (down to 1/128) while the residual 2-norm does not decrease and keeps the best trial.
    """

    def call(z):
        out = fun(z)
        return out if len(out) == 3 else (*out, None)

    z = np.array(z0, dtype=float)
    r, jac, aux = call(z)
    rnorm = float(np.linalg.norm(r))
    scale = np.broadcast_to(np.asarray(increment_scale, dtype=float), z.shape)
    rscale = (None if residual_scale is None
              else np.broadcast_to(np.asarray(residual_scale, dtype=float), z.shape))
    for it in range(1, max_iterations + 1):
        if not np.all(np.isfinite(r)):
            break
        try:
            rs = np.ones_like(z) if rscale is None else rscale
            dz = -scale * spla.spsolve(equilibrated(jac, rs, scale), r / rs)
        except RuntimeError:
            break
        if not np.all(np.isfinite(dz)):
            break
        small = float(np.max(np.abs(dz / scale))) <= tolerance
        step, best = 1.0, None
        while True:
            trial = z + step * dz
            rt, jt, at = call(trial)
            rtn = float(np.linalg.norm(rt))
            if best is None or (np.isfinite(rtn) and rtn < best[3]):
                best = (trial, rt, jt, rtn, at)
            if (small or not line_search or step < 1e-2
                    or (np.isfinite(rtn) and rtn <= (1.0 - 1e-4 * step) * rnorm)):
                break
            step *= 0.5
        z, r, jac, rnorm, aux = best
        if rscale is not None and float(np.max(np.abs(r) / rscale)) <= tolerance:
            small = True
        if verbose:
            print(f"  newton {it}: |r| = {rnorm:.3e}, step {step:.3g}, "
                  f"max |dz|/scale = {np.max(np.abs(dz) / scale):.3e} "
                  f"at {int(np.argmax(np.abs(dz) / scale))}")
        if small:
            return NewtonResult(z, it, rnorm, True, aux)
    result = NewtonResult(z, max_iterations, rnorm, False, aux)
    if raise_on_failure:
        raise ConvergenceError(
            f"Newton did not converge in {max_iterations} iterations (residual norm {rnorm:.3e})"
        )
    return result
