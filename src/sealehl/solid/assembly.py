"""Fixed-pattern sparse assembly: element (and other) blocks scattered into one CSR matrix.

The pattern is built once from *groups*: a group is a pair of equation-number arrays
``rows (G, kr)`` and ``cols (G, kc)``; block g contributes ``values[g, a, b]`` to entry
``(rows[g, a], cols[g, b])``. Equation number -1 marks a constrained DOF: those entries are
dropped. Duplicates (e.g. two held nodes of one element tied to the same holder DOF) add up.

Assembly is then one ``segment_sum`` of the flattened blocks into the CSR data array (pure JAX,
jit-able); :meth:`SparsePattern.csr` wraps the data in a ``scipy.sparse.csr_matrix`` without
copying the structure.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
import scipy.sparse as sp

from .._jax import jnp


class SparsePattern:
    """CSR structure of an ``n x n`` matrix assembled from fixed groups of blocks."""

    def __init__(self, n: int, groups: Sequence[tuple[np.ndarray, np.ndarray]]):
        self.n = int(n)
        keys, shapes = [], []
        for rows, cols in groups:
            rows = np.asarray(rows, dtype=np.int64)
            cols = np.asarray(cols, dtype=np.int64)
            if rows.ndim != 2 or cols.ndim != 2 or len(rows) != len(cols):
                raise ValueError("a group is (rows (G, kr), cols (G, kc)) with the same G")
            r = np.broadcast_to(rows[:, :, None], (len(rows), rows.shape[1], cols.shape[1]))
            c = np.broadcast_to(cols[:, None, :], r.shape)
            k = np.where((r >= 0) & (c >= 0), r * self.n + c, -1).ravel()
            keys.append(k)
            shapes.append(r.shape)
        allk = np.concatenate(keys) if keys else np.zeros(0, np.int64)
        uniq = np.unique(allk[allk >= 0])
        self.nnz = len(uniq)
        self.indices = (uniq % self.n).astype(np.int32)
        rows_of = uniq // self.n
        self.indptr = np.searchsorted(rows_of, np.arange(self.n + 1)).astype(np.int32)
        self.shapes = shapes
        # slot of each block entry in the data array; dropped entries go to a dump slot nnz
        self.slots = [
            np.where(k >= 0, np.searchsorted(uniq, np.maximum(k, 0)), self.nnz).astype(np.int32)
            for k in keys
        ]
        self._slots_j = [jnp.asarray(s) for s in self.slots]
        empty = np.flatnonzero(np.diff(self.indptr) == 0)
        self.empty_rows = empty

    def assemble(self, values: Sequence[jnp.ndarray | None]) -> jnp.ndarray:
        """CSR data (nnz,) from one block array per group (``None`` skips a group). Pure JAX."""
        data = jnp.zeros(self.nnz + 1)
        for v, s in zip(values, self._slots_j, strict=True):
            if v is not None:
                data = data.at[s].add(jnp.ravel(v))
        return data[: self.nnz]

    def assemble_numpy(self, values: Sequence[np.ndarray | None]) -> np.ndarray:
        """As :meth:`assemble`, for numpy block arrays outside a jit (one ``bincount`` each)."""
        data = np.zeros(self.nnz + 1)
        for v, s in zip(values, self.slots, strict=True):
            if v is not None:
                data += np.bincount(s, weights=np.ravel(v), minlength=self.nnz + 1)
        return data[: self.nnz]

    def csr(self, data) -> sp.csr_matrix:
        """A scipy CSR matrix with this pattern and the given data (copied to numpy)."""
        return sp.csr_matrix((np.asarray(data, dtype=float), self.indices, self.indptr),
                             shape=(self.n, self.n))


def scatter_vector(n: int, eqs: jnp.ndarray, values: jnp.ndarray) -> jnp.ndarray:
    """Vector (n,) with ``values`` added at equation numbers ``eqs`` (-1 dropped). Pure JAX."""
    eqs = jnp.ravel(eqs)
    out = jnp.zeros(n + 1).at[jnp.where(eqs >= 0, eqs, n)].add(jnp.ravel(values))
    return out[:n]


__all__ = ["SparsePattern", "scatter_vector"]
