"""Geometry of the seal–rod interface: the rigid rod, the gap to it and the nodal areas (Eq. 3).

Everything on the film nodes that depends only on where they are, used by the asperity contact
(:mod:`.asperity`), the solid friction (:mod:`.friction`, through the contact) and the fluid
forces (:mod:`.fluid`) alike.

Gap. Plane strain, flat rod: ``h_i = y_i - y0`` with normal ``n = (0, 1)``. Plane strain on a
drum of radius R (convex, centre ``(x_c, y0 - R)``, the surface falls away from the seal):
``h_i = |x_i - c| - R`` with the radial normal ``n = (x_i - c)/|x_i - c|``. Axisymmetric: y is
the radius and the rod surface is ``r = y0`` (the rod radius): ``h_i = y_i - y0``.

Nodal (tributary) areas, paper Eq. 3, at the current positions::

    A_i = L_i w          (plane strain, out-of-plane width w)
    A_i = L_i 2 pi r_i   (axisymmetric, r_i = y_i)
    L_i = (x_{i+1} - x_{i-1}) / 2

At the ends of the film the missing neighbour is the node itself (half a segment). L_i is
the film's control-volume length (:func:`sealehl.film.reynolds.control_lengths`), so that the
fluid force ``p_i A_i`` acts on the area whose mass balance the film solves, formed as
``((x_i - x_{i-1}) + (x_{i+1} - x_i)) / 2``. It is evaluated in two shapes with the same
floating-point operations, so both give the same bits (tested): :func:`tributary_area`, one node
from its neighbours (the asperity and friction forces of a node are differentiated by AD node by
node), and :func:`nodal_areas`, the whole film at once (the fluid forces).
"""

from __future__ import annotations

from dataclasses import dataclass

from .._jax import jnp
from ..film.reynolds import control_lengths


def flat_gap(y, y_rod):
    """Gap [m] of seal points at height (plane) or radius (axisymmetric) ``y`` to a flat rod
    surface / the rod radius ``y_rod`` [m]: ``h = y - y_rod``."""
    return y - y_rod


def gap(xy: jnp.ndarray, y_rod: float) -> jnp.ndarray:
    """Gap (n,) [m] between the seal nodes ``xy`` (n, 2) and a flat rod (or the rod radius)."""
    return flat_gap(xy[:, 1], y_rod)


@dataclass(frozen=True)
class RigidRod:
    """Rigid rod surface: flat at ``y0`` or (plane strain) a convex drum of ``drum_radius``."""

    y0: float = 0.0
    drum_radius: float | None = None
    x_center: float = 0.0

    def gap(self, x: jnp.ndarray) -> tuple[jnp.ndarray, jnp.ndarray]:
        """(h, n) at a current position x (2,): gap [m] and the unit normal into the seal."""
        if self.drum_radius is None:
            return flat_gap(x[1], self.y0), jnp.array([0.0, 1.0])
        R = self.drum_radius
        d = x - jnp.array([self.x_center, self.y0 - R])
        rho = jnp.sqrt(d @ d)
        return rho - R, d / rho


def tributary_length(x_prev, x, x_next):
    """L_i = ((x_i - x_{i-1}) + (x_{i+1} - x_i)) / 2 [m] of paper Eq. 3 from the x coordinates of
    a node and its neighbours (the node itself where a neighbour is missing): the operations of
    :func:`sealehl.film.reynolds.control_lengths`, node by node."""
    return ((x - x_prev) + (x_next - x)) / 2


def out_of_plane(r, axisymmetric: bool, width: float):
    """The out-of-plane measure of a node at radius ``r`` [m]: ``2 pi r`` or ``width`` [m]."""
    return 2.0 * jnp.pi * r if axisymmetric else width


def tributary_area(xm, x, xp, axisymmetric: bool, width: float):
    """A_i [m^2] (paper Eq. 3) of one node from the current positions (2,) of its neighbour
    before, itself and its neighbour after (pure JAX; differentiable in all three)."""
    return tributary_length(xm[0], x[0], xp[0]) * out_of_plane(x[1], axisymmetric, width)


def neighbours(xy: jnp.ndarray) -> tuple[jnp.ndarray, jnp.ndarray]:
    """(previous, next) positions (n, 2) of film nodes ordered by x, each end node standing in
    for its missing neighbour."""
    return jnp.concatenate([xy[:1], xy[:-1]]), jnp.concatenate([xy[1:], xy[-1:]])


def nodal_areas(xy: jnp.ndarray, axisymmetric: bool, width: float) -> jnp.ndarray:
    """A_i (n,) [m^2] (paper Eq. 3) of all film nodes (ordered by x) at current positions
    ``xy`` (n, 2), with L_i as the film's control lengths (module doc)."""
    return control_lengths(xy[:, 0]) * out_of_plane(xy[:, 1], axisymmetric, width)
