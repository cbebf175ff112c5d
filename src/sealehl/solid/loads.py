"""Follower pressure on boundary edges (current configuration).

An edge (a, b) has the body on its left. Its outward normal times length is
``n L = (t_y, -t_x)`` with ``t = x_b - x_a`` (current positions), and a pressure p [Pa] acting on
it gives the consistent nodal forces

    plane strain:  f_a = f_b = -p w (t_y, -t_x) / 2
    axisymmetric:  f_a = -p 2 pi (2 r_a + r_b)/6 (t_y, -t_x),  f_b likewise with a <-> b

(linear interpolation of the radius along the edge; exact integration of N_a r). The tangent
(load stiffness) is by AD; it is not symmetric in general.
"""

from __future__ import annotations

from .._jax import jax, jnp


def edge_pressure_force(xe: jnp.ndarray, p, *, axisymmetric: bool, width: float = 1.0):
    """Forces (2, 2) on the two nodes of one edge, xe (2, 2) current positions."""
    t = xe[1] - xe[0]
    nL = jnp.array([t[1], -t[0]])
    if axisymmetric:
        ra, rb = xe[0, 1], xe[1, 1]
        wa = 2.0 * jnp.pi * (2.0 * ra + rb) / 6.0
        wb = 2.0 * jnp.pi * (ra + 2.0 * rb) / 6.0
        return -p * jnp.stack([wa * nL, wb * nL])
    return -p * 0.5 * width * jnp.stack([nL, nL])


def edge_pressure_blocks(x_edges: jnp.ndarray, p, *, axisymmetric: bool, width: float = 1.0):
    """(f (M, 4), K = df/dx (M, 4, 4)) for edges with positions x_edges (M, 2, 2); ``p`` one
    pressure for all edges or one per edge (M,) [Pa] (a gland's wetted edges)."""

    def f(v, pe):
        return edge_pressure_force(v.reshape(2, 2), pe, axisymmetric=axisymmetric,
                                   width=width).ravel()

    v = x_edges.reshape(-1, 4)
    pe = jnp.broadcast_to(jnp.asarray(p, dtype=float), v.shape[:1])
    return jax.vmap(f)(v, pe), jax.vmap(jax.jacfwd(f))(v, pe)
