"""The O-ring cord cross-section: a circle touching the rod at its lowest point.

The circle of diameter ``d`` has its centre at ``(0, center_height)`` (default ``d/2``, so the
lowest point touches the undeformed rod surface at the origin). Its boundary is cut into four
circular arcs (angles measured from the centre, counter-clockwise from +x):

- ``film``: the bottom arc ``|x| <= contact_half_width``, angles ``-pi/2 -+ asin(c/R)``,
  meshed with a uniform node spacing ``contact_element_size``;
- ``flank_outlet``: from the film's x-max end up to the held arc (x > 0 side);
- ``held``: the top arc of opening ``held_angle`` centred on ``+pi/2`` (the specimen holder);
- ``flank_inlet``: from the held arc down to the film's x-min end (x < 0 side).

With ``half=True`` only the lower half is meshed and ``held`` is the straight cut through the
centre (the symmetry plane of a cord between two plates).

Under the film arc lies a structured band (``contact_layers`` layers of near-square cells of
side ``contact_element_size``, between the film arc and a concentric inner arc, as the paper's
structured contact zone). Outside it element sizes grow linearly with the distance ``dist``
from the band, ``h = min(contact_element_size + growth * dist, element_size)``.
"""

from __future__ import annotations

import math

from ..errors import CaseError
from . import _gmsh
from ._checks import growth_rate, positive, sizes
from .mesh import Mesh

#: Default film zone half-width as a fraction of the diameter (see docs/geometry.md): the
#: paper's rig (5 mm NBR cord, 31.1 N over 40 mm) has a Hertz half-width of about 0.09 d, so
#: 0.25 d holds the whole contact plus its inlet and outlet menisci on the fine arc.
DEFAULT_CONTACT_HALF_WIDTH = 0.25

#: Default coarse element size as a fraction of the diameter.
DEFAULT_ELEMENT_SIZE = 1.0 / 40.0

#: Default size growth per unit distance from the structured contact band (5773 quads
#: for the paper's 5 mm cord at 14 um, close to the paper's 5750 elements).
DEFAULT_GROWTH = 0.08

#: Default number of structured element layers under the film arc (square cells of side
#: ``contact_element_size``), as the paper's "structured mesh in the contacting zone".
DEFAULT_CONTACT_LAYERS = 6


def oring_mesh(
    diameter: float,
    *,
    contact_element_size: float = 14e-6,
    element_size: float | None = None,
    contact_half_width: float | None = None,
    held_angle: float = math.pi / 2,
    center_height: float | None = None,
    growth: float = DEFAULT_GROWTH,
    contact_layers: int = DEFAULT_CONTACT_LAYERS,
    half: bool = False,
) -> Mesh:
    """Mesh an O-ring cord cross-section with quadrilaterals (all SI).

    Parameters
    ----------
    diameter
        Cord diameter ``d`` [m].
    contact_element_size
        Node spacing along the film arc [m] (paper: 14 um).
    element_size
        Largest element size, reached far from the film arc [m]; default ``d / 40``.
    contact_half_width
        Half-width ``c`` in x of the film zone [m]; default ``0.25 d``; must be ``< d / 2``.
    held_angle
        Opening angle of the held top arc [rad]; default ``pi / 2`` (90 degrees).
    center_height
        y of the centre [m]; default ``d / 2`` (plane strain: touching ``y = 0``). For an
        axisymmetric seal give ``rod_radius + d / 2`` (y is then the radius).
    growth
        Element-size increase per unit distance from the contact band (0.08: neighbours differ
        by about 8 %).
    contact_layers
        Number of structured layers of square cells (side ``contact_element_size``) in a band
        under the film arc, between the film arc and a concentric arc; an even number, 0 for
        none (then the graded unstructured mesh starts at the film arc).
    half
        Mesh only the lower half of the cord, cut at the centre line ``y = center_height``;
        ``held`` is then that straight cut (``held_angle`` is not used). By symmetry this is
        the cord squeezed between two flat plates (Lindley's test): the cut stays straight.

    Returns
    -------
    Mesh
        With node and edge sets ``held``, ``film`` (ordered by x), ``flank_inlet``,
        ``flank_outlet``.
    """
    what = "oring_mesh"
    d = positive(f"{what}: diameter", diameter)
    r = 0.5 * d
    fine, coarse = sizes(what, contact_element_size, element_size, DEFAULT_ELEMENT_SIZE * d)
    g = growth_rate(what, growth)
    c = DEFAULT_CONTACT_HALF_WIDTH * d if contact_half_width is None else positive(
        f"{what}: contact_half_width", contact_half_width
    )
    if not c < r:
        raise CaseError(
            f"{what}: contact_half_width = {c!r} m must be smaller than the radius {r!r} m"
        )
    if fine > c:
        raise CaseError(
            f"{what}: contact_element_size = {fine!r} m is larger than the film zone half-width "
            f"{c!r} m"
        )
    theta = math.asin(c / r)
    alpha = float(held_angle)
    if not (0.0 < alpha < math.pi):
        raise CaseError(
            f"{what}: held_angle = {held_angle!r} rad must be in (0, pi) (radians; "
            "90 degrees = pi/2)"
        )
    layers = int(contact_layers)
    if layers != contact_layers or layers < 0 or layers % 2:
        raise CaseError(
            f"{what}: contact_layers = {contact_layers!r}: must be an even integer >= 0 "
            "(the all-quad subdivision splits each layer in two)"
        )
    depth = layers * fine
    if depth > 0.5 * min(c, r):
        fit = 2 * int(0.5 * min(c, r) / fine * (1 + 1e-9) // 2)  # the most (even) that fit
        raise CaseError(
            f"{what}: contact_layers * contact_element_size = {layers} x {fine:.3g} m = "
            f"{depth:.3g} m is too deep for the film zone (at most half of "
            f"min(contact_half_width, radius) = {0.5 * min(c, r):.3g} m): use contact_layers "
            f"<= {fit} at this element size"
        )
    yc = r if center_height is None else float(center_height)
    if not yc >= r * (1.0 - 1e-12):
        raise CaseError(
            f"{what}: center_height = {center_height!r} m must be at least the radius {r!r} m "
            "(the cord must not cut into the rod, y >= 0)"
        )

    with _gmsh.gmsh_session("oring") as gmsh:
        geo = gmsh.model.geo
        centre = geo.addPoint(0.0, yc, 0.0)

        def point(angle: float, radius: float = r) -> int:
            return geo.addPoint(radius * math.cos(angle), yc + radius * math.sin(angle), 0.0)

        a_left, a_right = -0.5 * math.pi - theta, -0.5 * math.pi + theta
        film_left, film_right = point(a_left), point(a_right)
        if half:
            held_right, held_left = point(0.0), point(math.pi)
        else:
            held_right = point(0.5 * math.pi - 0.5 * alpha)
            held_left = point(0.5 * math.pi + 0.5 * alpha)
        film = geo.addCircleArc(film_left, centre, film_right)
        outlet = geo.addCircleArc(film_right, centre, held_right)
        if half:
            held = geo.addLine(held_right, held_left)
        else:
            held = geo.addCircleArc(held_right, centre, held_left)
        inlet = geo.addCircleArc(held_left, centre, film_left)
        if layers:
            in_left, in_right = point(a_left, r - depth), point(a_right, r - depth)
            inner = geo.addCircleArc(in_left, centre, in_right)
            side_left = geo.addLine(film_left, in_left)
            side_right = geo.addLine(film_right, in_right)
            band = geo.addPlaneSurface([geo.addCurveLoop([film, side_right, -inner, -side_left])])
            bulk = geo.addPlaneSurface(
                [geo.addCurveLoop([outlet, held, inlet, side_left, inner, -side_right])]
            )
            surfaces = [band, bulk]
            grade_from = [inner, side_left, side_right]
        else:
            surfaces = [geo.addPlaneSurface([geo.addCurveLoop([film, outlet, held, inlet])])]
            grade_from = [film]
        geo.synchronize()

        _gmsh.set_quad_options(gmsh)
        n_film = _gmsh.fix_spacing(gmsh, film, fine)
        if layers:
            mesh = gmsh.model.mesh
            mesh.setTransfiniteCurve(inner, n_film // 2 + 1)
            for side in (side_left, side_right):
                mesh.setTransfiniteCurve(side, layers // 2 + 1)
            mesh.setTransfiniteSurface(band, cornerTags=[film_left, film_right, in_right, in_left])
            mesh.setSmoothing(2, band, 0)  # keep the band's rows and columns straight
        _gmsh.graded_size_field(gmsh, grade_from, fine, coarse, g)
        _gmsh.add_physical_groups(
            gmsh,
            surfaces,
            {"film": [film], "held": [held], "flank_inlet": [inlet], "flank_outlet": [outlet]},
        )
        _gmsh.generate(gmsh, what)
        return _gmsh.extract_mesh(gmsh, what)
