"""Banded Jacobians from colored Jacobian-vector products.

The residual functions of sealehl are JAX functions; their Jacobians come from automatic
differentiation. For banded couplings (the film: each node talks to its neighbours) the
Jacobian is recovered from ``lower + upper + 1`` Jacobian-vector products with "colored"
seed vectors (columns that never share a row are probed together) and assembled sparse.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
import scipy.sparse as sp

from .._jax import jax, jnp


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
