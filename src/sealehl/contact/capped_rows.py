"""The stiffness cap of many contact tables at once: :meth:`~.laws.CappedWall.of` row by row.

A sliding-speed law (:mod:`.sliding`) caps each of its ~50 rows at the same ``k_max``. Finding
each row's h* one row at a time costs ~100 scalar bisection steps of a JAX kernel per row (about
2.5 s per model build); :func:`capped_rows` takes the same bisection steps for all rows together
(one vectorized kernel call per step), with the same predicate |dp/dh| > k_max, so each row's
h* and p* are those of :meth:`~.laws.CappedWall.of`.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from .._jax import jax
from .laws import CappedWall, ContactTable, _pressure, _pressure_derivative

__all__ = ["capped_rows"]

_LO, _HI, _ITERATIONS = 1e-15, 1e-2, 100  # the bracket of laws.separation_where

_pressures = jax.jit(jax.vmap(_pressure))
_slopes = jax.jit(jax.vmap(_pressure_derivative))


def capped_rows(rows: Sequence[ContactTable], k_max: float) -> list[CappedWall]:
    """``[CappedWall.of(row, k_max) for row in rows]`` for tables of one length, bisected
    together (module doc)."""
    args = [np.stack([np.asarray(a) for a in arrays])
            for arrays in zip(*(r._args() for r in rows), strict=True)]
    n = len(rows)

    def steep(h):
        return np.abs(np.asarray(_slopes(*args, h))) > k_max

    flat = ~steep(np.full(n, _LO))  # |dp/dh| <= k_max everywhere: no cap (h* = 0)
    lo, hi = np.full(n, _LO), np.full(n, _HI)
    never = steep(hi)  # steeper than k_max even at the top of the bracket: h* = the top
    for _ in range(_ITERATIONS):
        mid = np.sqrt(lo * hi)
        above = steep(mid)
        lo, hi = np.where(above, mid, lo), np.where(above, hi, mid)
    h = np.where(flat, 0.0, np.where(never, _HI, hi))
    p = np.asarray(_pressures(*args, h))
    return [CappedWall(r, float(k_max), float(hs), float(ps))
            for r, hs, ps in zip(rows, h, p, strict=True)]
