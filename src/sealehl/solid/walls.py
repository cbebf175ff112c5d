"""Frictionless penalty contact of the seal's boundary with straight rigid walls (a gland).

A wall ``w`` is the line ``n_w . x = c_w + s_w`` with the unit normal ``n_w`` pointing to the
side where the seal may be (``s_w`` a prescribed shift of the wall along its normal, a load);
the gap of a point x is ``g_w(x) = n_w . x - c_w - s_w`` (>= 0: open). The groove of an
axisymmetric rod seal is three such walls (bottom ``n = (0, -1)``, flanks ``n = (+-1, 0)``) and
the rod a fourth (``n = (0, 1)``); ``s`` of the rod is how far it still is below its radius
while the seal is mounted (docs/gland.md).

Discretisation (docs/gland.md, "Contact on the rigid walls"). On a boundary edge e = (a, b)
the wall's normal traction ``p(g) n_w`` (p a penalty law of the gap, e.g.
:func:`sealehl.interface.asperity.hard_wall`) is integrated with the nodal (trapezoidal)
rule over the edge's length projected on the wall, ``L_ew = |t_w . (x_b - x_a)|``
(``t_w`` the wall's tangent; the same projected area as the film's nodal areas, paper
Eq. 3)::

    f_a += p(g_w(x_a)) (L_ew / 2) m(x_a) n_w,     m(x) = 2 pi r (axisymmetric) or the width

and likewise for b. Summed over the edges of a node this is ``p(g_i) A_i n_w`` with the
tributary area A_i of the node along the wall. The force depends on both nodes' current
positions; its Jacobian (4 x 4 per edge and wall, the derivative of the edge's four nodal
force components by its four coordinates) is formed by AD and is checked against finite
differences (tests/unit/solid/test_walls.py). No friction: the force is along ``n_w`` only.

Each wall acts on the edges its ``mask`` column marks (the rod only on the film zone, the
groove walls on the whole boundary). :class:`RigidWalls` is assembled by
:class:`~sealehl.solid.system.SolidSystem` (``walls=``) as one group of edge blocks.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np

from .._jax import jax, jnp


@dataclass(frozen=True)
class RigidWall:
    """The line ``normal . x = level`` [m]; ``normal`` (unit) points to the seal's side."""

    name: str
    normal: tuple[float, float]
    level: float

    def __post_init__(self) -> None:
        n = np.asarray(self.normal, dtype=float)
        if n.shape != (2,) or not np.isclose(np.hypot(*n), 1.0, rtol=0, atol=1e-12):
            raise ValueError(f"RigidWall {self.name!r}: normal = {self.normal!r} must be a unit "
                             "vector (2,)")

    def gap(self, x, shift=0.0):
        """Gap [m] of point(s) x (..., 2) to the wall shifted by ``shift`` along its normal."""
        return x[..., 0] * self.normal[0] + x[..., 1] * self.normal[1] - self.level - shift


class RigidWalls:
    """Penalty contact of boundary ``edges`` (M, 2) with ``walls`` (see module doc).

    ``mask`` (M, W) bool: which wall acts on which edge (default: all on all).
    ``pressure_law(g)`` [Pa]: a jnp-differentiable penalty law, zero for g >= 0.
    """

    def __init__(self, edges: np.ndarray, walls: Sequence[RigidWall], pressure_law: Callable,
                 *, mask: np.ndarray | None = None, axisymmetric: bool = False,
                 width: float = 1.0):
        self.edges = np.asarray(edges, dtype=np.int64).reshape(-1, 2)
        self.walls = tuple(walls)
        if not self.walls or len(self.edges) == 0:
            raise ValueError("RigidWalls needs at least one wall and one edge")
        shape = (len(self.edges), len(self.walls))
        self.mask = np.ones(shape, bool) if mask is None else np.asarray(mask, dtype=bool)
        if self.mask.shape != shape:
            raise ValueError(f"mask has shape {self.mask.shape}, expected {shape}")
        self.pressure_law = pressure_law
        self.axisymmetric = bool(axisymmetric)
        self.width = float(width)
        self.names = tuple(w.name for w in self.walls)
        self._n = jnp.asarray([w.normal for w in self.walls])  # (W, 2)
        self._c = jnp.asarray([w.level for w in self.walls])  # (W,)
        self._mask = jnp.asarray(self.mask, dtype=float)

    def index(self, name: str) -> int:
        """The position of the wall ``name`` (its row in :meth:`shifts`)."""
        if name not in self.names:
            raise KeyError(f"no wall {name!r}; walls: {', '.join(self.names)}")
        return self.names.index(name)

    def shifts(self, **values: float) -> np.ndarray:
        """The load ``wall_shift`` (W,): each wall's shift along its normal [m] (default 0)."""
        out = np.zeros(len(self.walls))
        for name, value in values.items():
            out[self.index(name)] = float(value)
        return out

    def _measure(self, r):
        return 2.0 * jnp.pi * r if self.axisymmetric else self.width

    def edge_forces(self, xe, mask_e, shift):
        """Forces (W, 2, 2) of each wall on the two nodes of one edge, xe (2, 2) current
        positions, ``mask_e`` (W,) the walls acting on it, ``shift`` (W,). Pure JAX."""
        n, c = self._n, self._c
        t = jnp.stack([-n[:, 1], n[:, 0]], axis=1)  # the walls' tangents
        d = xe[1] - xe[0]
        half = 0.5 * jnp.abs(t @ d)  # (W,): half the edge's length projected on each wall
        g = xe @ n.T - c - shift  # (2, W): gap of each node to each wall
        p = self.pressure_law(g)
        m = self._measure(xe[:, 1])  # (2,)
        scale = mask_e * half  # (W,)
        return (p.T * scale[:, None] * m[None, :])[:, :, None] * n[:, None, :]

    def blocks(self, x_edges, shift):
        """(f (M, 4) forces on the edges' nodes (a_x, a_y, b_x, b_y), K = df/dx (M, 4, 4),
        per-wall forces (M, W, 4)) at current edge positions (M, 2, 2). Pure JAX."""

        def per_wall(v, mk):
            return self.edge_forces(v.reshape(2, 2), mk, shift).reshape(len(self.walls), 4)

        def total(v, mk):
            return per_wall(v, mk).sum(axis=0)

        v = x_edges.reshape(-1, 4)
        fw = jax.vmap(per_wall)(v, self._mask)
        K = jax.vmap(jax.jacfwd(total))(v, self._mask)
        return fw.sum(axis=1), K, fw

    def groups(self, dofmap) -> tuple[np.ndarray, np.ndarray]:
        """(rows (M, 4), cols (M, 4)) equation numbers of the edge blocks."""
        e = dofmap.node_eqs(self.edges).reshape(-1, 4)
        return e, e

    def nodal_forces(self, per_wall_forces, n_nodes: int) -> np.ndarray:
        """Force of each wall on every node (W, N, 2) [N] from :meth:`blocks`' per-wall part."""
        fw = np.asarray(per_wall_forces).reshape(len(self.edges), len(self.walls), 2, 2)
        out = np.zeros((len(self.walls), n_nodes, 2))
        for k in range(2):
            for w in range(len(self.walls)):
                np.add.at(out[w], self.edges[:, k], fw[:, w, k])
        return out

    def nodal_areas(self, x: np.ndarray) -> np.ndarray:
        """Tributary area of every node along each wall (W, N) [m^2] at positions x (N, 2),
        counting only the edges a wall acts on (the areas of the forces of :meth:`blocks`)."""
        x = np.asarray(x)
        n = np.asarray(self._n)
        t = np.stack([-n[:, 1], n[:, 0]], axis=1)
        d = x[self.edges[:, 1]] - x[self.edges[:, 0]]
        half = 0.5 * np.abs(d @ t.T) * self.mask  # (M, W)
        m = 2.0 * np.pi * x[:, 1] if self.axisymmetric else np.full(len(x), self.width)
        out = np.zeros((len(self.walls), len(x)))
        for k in range(2):
            node = self.edges[:, k]
            for w in range(len(self.walls)):
                np.add.at(out[w], node, half[:, w] * m[node])
        return out

    def gaps(self, x: np.ndarray, shift: np.ndarray) -> np.ndarray:
        """Gap of every node to each wall (W, N) [m] at positions x (N, 2)."""
        return (np.asarray(x) @ np.asarray(self._n).T - np.asarray(self._c)
                - np.asarray(shift)).T


__all__ = ["RigidWall", "RigidWalls"]
