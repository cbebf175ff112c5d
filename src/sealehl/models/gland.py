"""An axisymmetric rod seal in its gland: the groove, the seal placed in it, the interference.

The gland (:class:`Gland`) is a rectangular groove in the housing — its bottom at the radius
``rod_radius + depth``, its flanks at ``position -+ width / 2`` — around a rod of
``rod_radius``. The flanks reach down to the rod (no extrusion gap). The seal's cross-section, as
meshed (stress free), is placed with its outermost point on the groove bottom
(:func:`place_in_gland`); its radial height ``h_s`` then reaches ``delta = h_s - depth`` below
the rod radius: ``delta`` is the radial interference of the fit (the squeeze). An impossible
gland is a :class:`~sealehl.errors.CaseError` naming the field (:func:`check_fit`): no
interference, a seal longer than the groove or outside its flanks, a seal whose volume does not
fit in the groove, a film zone that does not hold the seal's innermost point.

The static mount by interference is :class:`sealehl.models.gland_mount.GlandMount`; the
derivation is in docs/gland.md.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..errors import CaseError
from ..geometry.mesh import Mesh
from ..solid.walls import RigidWall

#: The walls of a gland, in the order of :meth:`Gland.walls`.
WALL_NAMES = ("rod", "bottom", "inlet_flank", "outlet_flank")


def _mm(value: float) -> str:
    return f"{value * 1e3:.6g} mm"


@dataclass(frozen=True)
class Gland:
    """The groove and the rod [m]: ``depth`` = groove-bottom radius - rod radius, ``width``
    the axial distance between the flanks, ``position`` the axial position of the groove's
    centre (the inlet flank, on the pressure side, at ``position - width / 2``)."""

    rod_radius: float
    depth: float
    width: float
    position: float = 0.0

    def __post_init__(self) -> None:
        for name in ("rod_radius", "depth", "width"):
            value = getattr(self, name)
            if not (np.isfinite(value) and value > 0):
                raise CaseError(f"gland.{name} = {value!r} m: must be a positive length, "
                                "e.g. \"4 mm\"")
        if not np.isfinite(self.position):
            raise CaseError(f"gland.position = {self.position!r} m: must be finite")

    @property
    def bottom_radius(self) -> float:
        """Radius of the groove bottom [m]."""
        return self.rod_radius + self.depth

    @property
    def inlet_flank(self) -> float:
        """Axial position of the pressure-side (x-min) flank [m]."""
        return self.position - 0.5 * self.width

    @property
    def outlet_flank(self) -> float:
        """Axial position of the atmospheric-side (x-max) flank [m]."""
        return self.position + 0.5 * self.width

    @property
    def volume(self) -> float:
        """Volume of the groove between the rod and the bottom [m^3] (full ring)."""
        return np.pi * (self.bottom_radius**2 - self.rod_radius**2) * self.width

    def walls(self) -> tuple[RigidWall, ...]:
        """The rod, the groove bottom and the two flanks, each with the normal pointing to the
        seal's side (:data:`WALL_NAMES` order); x axial, y the radius."""
        return (RigidWall("rod", (0.0, 1.0), self.rod_radius),
                RigidWall("bottom", (0.0, -1.0), -self.bottom_radius),
                RigidWall("inlet_flank", (1.0, 0.0), self.inlet_flank),
                RigidWall("outlet_flank", (-1.0, 0.0), -self.outlet_flank))


@dataclass(frozen=True)
class GlandFit:
    """How the placed seal fits the gland: the radial ``interference`` delta [m] (the rod
    starts ``delta`` below its radius), the seal's radial ``height`` and axial ``length`` [m],
    its axial extent ``x_min``, ``x_max`` [m], and the ``fill`` (seal volume / groove
    volume)."""

    interference: float
    height: float
    length: float
    x_min: float
    x_max: float
    fill: float

    @property
    def squeeze_ratio(self) -> float:
        """delta / h_s, the squeeze as a fraction of the seal's radial height."""
        return self.interference / self.height


def ring_volume(mesh: Mesh) -> float:
    """Volume of the axisymmetric seal [m^3]: sum of the cells' 2 pi r_centroid A (exact for
    the polygonal cross-section: Pappus)."""
    p = mesh.nodes[mesh.cells]
    x, y = p[..., 0], p[..., 1]
    xn, yn = np.roll(x, -1, axis=1), np.roll(y, -1, axis=1)
    cross = x * yn - xn * y
    # Pappus on each cell: 2 pi * (first moment about the axis) = 2 pi * sum (y + yn) cross / 6
    return float(2 * np.pi * np.sum((y + yn) * cross) / 6.0)


def check_fit(mesh: Mesh, gland: Gland) -> GlandFit:
    """The fit of the seal ``mesh`` (as placed: its outermost point on the groove bottom) in
    ``gland``; CaseError naming the gland field for an impossible gland."""
    y = mesh.nodes[:, 1]
    x = mesh.nodes[:, 0]
    height = float(y.max() - y.min())
    length = float(x.max() - x.min())
    delta = height - gland.depth
    if not delta > 0:
        raise CaseError(
            f"gland.depth = {_mm(gland.depth)}: the seal's radial height is {_mm(height)}, so the "
            f"interference (height - depth = {_mm(delta)}) is not positive and the seal does not "
            f"touch the rod; the depth must be below {_mm(height)} (an O-ring squeeze of 10-30 % "
            f"is depth = {_mm(0.8 * height)} for 20 %)")
    if length > gland.width:
        raise CaseError(
            f"gland.width = {_mm(gland.width)}: the seal is larger than the groove (its axial "
            f"length is {_mm(length)}); the width must be at least {_mm(length)}, and more to "
            "leave the seal room to bulge (an O-ring groove is ~1.3-1.5 cord diameters wide)")
    if x.min() < gland.inlet_flank - 1e-12 * length or x.max() > gland.outlet_flank + 1e-12 * length:
        raise CaseError(
            f"gland.position = {_mm(gland.position)}: the seal (x from {_mm(x.min())} to "
            f"{_mm(x.max())}) lies outside the flanks (x from {_mm(gland.inlet_flank)} to "
            f"{_mm(gland.outlet_flank)}); put the groove's centre at the seal's, e.g. "
            f"position = \"{(x.min() + x.max()) / 2 * 1e3:.6g} mm\"")
    volume = ring_volume(mesh)
    fill = volume / gland.volume
    if not fill < 1.0:
        raise CaseError(
            f"gland.depth = {_mm(gland.depth)}, gland.width = {_mm(gland.width)}: the seal is "
            f"larger than the groove: its volume is {fill:.1%} of the groove's (rubber is nearly "
            "incompressible: it must be below 100 %, usually 70-90 %); make the groove deeper "
            "or wider")
    film = mesh.node_sets.get("film")
    if film is None or len(film) < 2 or y[film].min() > y.min() + 1e-9 * height:
        raise CaseError("gland: the seal's innermost point is not in its film zone (the node "
                        "set 'film', where the rod touches); the film must face the rod")
    return GlandFit(interference=delta, height=height, length=length, x_min=float(x.min()),
                    x_max=float(x.max()), fill=fill)


def place_in_gland(mesh: Mesh, gland: Gland) -> tuple[Mesh, GlandFit]:
    """The seal moved radially so that its outermost point lies on the groove bottom, and its
    :class:`GlandFit` (CaseError for an impossible gland). The meshed cross-section is the
    free, stress-free seal; it keeps its axial position."""
    nodes = mesh.nodes.copy()
    nodes[:, 1] += gland.bottom_radius - nodes[:, 1].max()
    if nodes[:, 1].min() <= 0.0:
        raise CaseError(
            f"gland.depth = {_mm(gland.depth)}: the seal (radial height "
            f"{_mm(float(np.ptp(nodes[:, 1])))}) would reach the axis with the groove bottom at "
            f"{_mm(gland.bottom_radius)}; check geometry.rod_radius and the units")
    placed = Mesh(nodes, mesh.cells, mesh.node_sets, mesh.edge_sets)
    return placed, check_fit(placed, gland)


__all__ = ["WALL_NAMES", "Gland", "GlandFit", "check_fit", "place_in_gland", "ring_volume"]
