"""The one place where sealehl talks to gmsh: session, all-quad options, size fields, extraction.

Every parametric shape (:mod:`.oring`, :mod:`.rectangle`, :mod:`.lip`) and the ``.msh`` import
(:mod:`.msh_import`) go through these helpers, so the meshing recipe and the conversion into a
:class:`~sealehl.geometry.mesh.Mesh` exist once.

All-quad recipe (measured on the 5 mm O-ring over 54 size combinations, see
``docs/geometry.md``): Frontal-Delaunay triangles (``Mesh.Algorithm = 6``) at *twice* the target
size, simple recombination into a quad-dominant mesh (``Mesh.RecombinationAlgorithm = 0``), then
one subdivision pass (``Mesh.SubdivisionAlgorithm = 1``: every quad into 4, every triangle into 3
quads). This gave the best worst-cell quality (smallest corner scaled Jacobian 0.38, against
0.01-0.11 for Blossom or the other 2D algorithms). The result has only quadrilaterals and exactly the requested
spacing on curves whose node count is fixed. gmsh's own "Blossom full-quad" recombination does
the same internally but needs an even segment count on *every* curve, which graded curves do
not guarantee.
"""

from __future__ import annotations

import threading
from collections.abc import Iterator, Mapping, Sequence
from contextlib import contextmanager

import numpy as np

from ..errors import CaseError
from .mesh import SET_NAMES, Mesh

_LOCK = threading.RLock()

#: Names of the physical curve groups that become node and edge sets.
BOUNDARY_GROUPS = SET_NAMES


@contextmanager
def gmsh_session(name: str = "sealehl") -> Iterator[object]:
    """Initialise gmsh quietly for one model and always clean up.

    gmsh keeps global state, so sessions are serialised by a lock. If gmsh was already
    initialised by the caller, only a fresh model is added (and removed again); otherwise gmsh
    is initialised with ``interruptible=False`` (no signal handler: safe in threads) and
    finalised in ``finally``. Nothing is written to disk.
    """
    import gmsh

    with _LOCK:
        own = not gmsh.isInitialized()
        if own:
            gmsh.initialize(readConfigFiles=False, interruptible=False)
        try:
            gmsh.option.setNumber("General.Terminal", 0)
            gmsh.option.setNumber("General.Verbosity", 1)
            gmsh.model.add(name)
            yield gmsh
        except Exception as exc:
            if type(exc) is not Exception:  # gmsh raises a bare Exception (e.g. "Zero radius")
                raise
            raise CaseError(
                f"{name}_mesh: gmsh could not build this geometry ({exc}); check the dimensions "
                "and sizes (contact_element_size, element_size)"
            ) from None
        finally:
            if own:
                gmsh.finalize()
            else:
                gmsh.model.remove()


def set_quad_options(gmsh, *, subdivide: bool = True, algorithm: int = 6) -> None:
    """Mesh options for an all-quad mesh whose sizes come from a background field only."""
    opt = gmsh.option.setNumber
    opt("Mesh.MeshSizeFromPoints", 0)
    opt("Mesh.MeshSizeFromCurvature", 0)
    opt("Mesh.MeshSizeExtendFromBoundary", 0)
    opt("Mesh.Algorithm", algorithm)
    opt("Mesh.RecombineAll", 1)
    opt("Mesh.RecombinationAlgorithm", 0)  # simple (better worst cells than Blossom here)
    opt("Mesh.SubdivisionAlgorithm", 1 if subdivide else 0)
    opt("Mesh.Smoothing", 5)
    opt("Mesh.ElementOrder", 1)


def curve_length(gmsh, tag: int, samples: int = 2001) -> float:
    """Length of a model curve [m], from its parametrisation (works for lines, arcs, splines)."""
    lo, hi = gmsh.model.getParametrizationBounds(1, tag)
    t = np.linspace(lo[0], hi[0], samples)
    xyz = np.asarray(gmsh.model.getValue(1, tag, t)).reshape(-1, 3)
    return float(np.sum(np.linalg.norm(np.diff(xyz, axis=0), axis=1)))


def fix_spacing(gmsh, tag: int, spacing: float, *, subdivide: bool = True) -> int:
    """Make a curve transfinite with uniform node spacing as close to ``spacing`` as possible.

    With subdivision every segment is later split in two, so the curve gets
    ``n = max(1, round(L / (2 spacing)))`` segments now and ``2 n`` in the final mesh.
    Returns the final number of segments.
    """
    length = curve_length(gmsh, tag)
    factor = 2 if subdivide else 1
    n = max(1, round(length / (factor * spacing)))
    gmsh.model.mesh.setTransfiniteCurve(tag, n + 1)
    return factor * n


def graded_size_field(
    gmsh,
    curves: Sequence[int],
    fine: float,
    coarse: float,
    growth: float,
    *,
    subdivide: bool = True,
) -> None:
    """Background size ``h(d) = min(fine + growth * d, coarse)``, d = distance to ``curves``.

    A linear size growth is the continuous form of a geometric progression of element sizes
    with ratio ``1 + growth`` between neighbours. With subdivision the field is doubled, so
    the final elements have size ``h(d)``.
    """
    factor = 2.0 if subdivide else 1.0
    field = gmsh.model.mesh.field
    dist = field.add("Distance")
    field.setNumbers(dist, "CurvesList", list(curves))
    field.setNumber(dist, "Sampling", 500)
    size = field.add("MathEval")
    field.setString(size, "F", f"{factor}*Min({fine!r} + {growth!r}*F{dist}, {coarse!r})")
    field.setAsBackgroundMesh(size)


def add_physical_groups(
    gmsh, surfaces: Sequence[int], groups: Mapping[str, Sequence[int]]
) -> None:
    """Physical groups: the surfaces ``"seal"`` and one curve group per named boundary part."""
    gmsh.model.addPhysicalGroup(2, list(surfaces), name="seal")
    for name, curves in groups.items():
        if len(curves):
            gmsh.model.addPhysicalGroup(1, list(curves), name=name)


def generate(gmsh, what: str) -> None:
    """``gmsh.model.mesh.generate(2)`` with gmsh's failure turned into a CaseError."""
    try:
        gmsh.model.mesh.generate(2)
    except Exception as exc:  # noqa: BLE001 - gmsh raises a bare Exception
        raise CaseError(
            f"{what}: gmsh could not mesh this geometry ({exc}); check the sizes "
            "(contact_element_size, element_size) against the dimensions"
        ) from None


def _physical_groups(gmsh) -> dict[str, list[tuple[int, int]]]:
    out: dict[str, list[tuple[int, int]]] = {}
    for dim, tag in gmsh.model.getPhysicalGroups():
        out.setdefault(gmsh.model.getPhysicalName(dim, tag), []).append((dim, tag))
    return out


def extract_mesh(gmsh, what: str, *, required: Sequence[str] = BOUNDARY_GROUPS) -> Mesh:
    """Turn the current gmsh model's 2D mesh and physical curve groups into a :class:`Mesh`.

    - cells: every 2D element, which must be a 4-node quadrilateral; reordered CCW;
    - nodes: only those used by cells, renumbered 0..N-1, ``z`` dropped (must be 0);
    - node sets: nodes of each physical group of dimension 0 or 1 named in ``required``;
      ``"film"`` sorted by x; the flank sets exclude nodes that are also held or film;
    - edge sets: the 1D elements of each curve group, oriented with the body on the left.

    Raises :class:`CaseError` (naming ``what``) for missing groups, non-quad cells, a mesh that
    is not planar, or degenerate cells.
    """
    etypes, etags, enodes = gmsh.model.mesh.getElements(2)
    quads = None
    others = []
    for etype, tags, conn in zip(etypes, etags, enodes):
        ename, _, order, nnode, *_ = gmsh.model.mesh.getElementProperties(etype)
        if nnode == 4 and order == 1 and ename.lower().startswith("quadrilateral"):
            quads = np.asarray(conn, dtype=np.int64).reshape(-1, 4)
        else:
            others.append(f"{len(tags)} {ename.strip()}")
    if others:
        raise CaseError(
            f"{what}: the mesh must contain only 4-node quadrilaterals, found "
            f"{', '.join(others)}; mesh with recombination (e.g. Mesh.RecombineAll = 1, "
            "Mesh.SubdivisionAlgorithm = 1, Mesh.ElementOrder = 1)"
        )
    if quads is None or len(quads) == 0:
        raise CaseError(f"{what}: the mesh has no 2D cells")

    tags, coords, _ = gmsh.model.mesh.getNodes()
    coords = np.asarray(coords, dtype=float).reshape(-1, 3)
    tags = np.asarray(tags, dtype=np.int64)
    used = np.unique(quads)
    lookup = np.full(max(int(tags.max()), int(used.max())) + 1, -1, dtype=np.int64)
    lookup[tags] = np.arange(len(tags))
    if np.any(lookup[used] < 0):
        raise CaseError(f"{what}: cells refer to nodes that are not in the file")
    xyz = coords[lookup[used]]
    scale = max(float(np.ptp(xyz[:, :2], axis=0).max()), 1e-300)
    if np.max(np.abs(xyz[:, 2])) > 1e-9 * scale:
        raise CaseError(f"{what}: the mesh must lie in the z = 0 plane (x along the rod, y normal)")
    new = np.full(lookup.shape, -1, dtype=np.int64)
    new[used] = np.arange(len(used))
    nodes = xyz[:, :2].copy()
    cells = orient_ccw(nodes, new[quads], what)

    groups = _physical_groups(gmsh)
    missing = [g for g in required if g not in groups]
    if missing:
        raise CaseError(
            f"{what}: physical group(s) {', '.join(map(repr, missing))} missing; a seal mesh "
            f"needs curve groups named {', '.join(map(repr, required))} "
            f"(found: {', '.join(map(repr, sorted(groups))) or 'none'})"
        )

    directed = _directed_cell_edges(cells)
    node_sets: dict[str, np.ndarray] = {}
    edge_sets: dict[str, np.ndarray] = {}
    for name in required:
        set_nodes: list[np.ndarray] = []
        set_edges: list[np.ndarray] = []
        for dim, ptag in groups[name]:
            if dim > 1:
                raise CaseError(
                    f"{what}: physical group {name!r} must be a curve (or point) group, "
                    f"it has dimension {dim}"
                )
            ntags, _ = gmsh.model.mesh.getNodesForPhysicalGroup(dim, ptag)
            ntags = np.asarray(ntags, dtype=np.int64)
            ids = new[ntags[ntags < len(new)]] if len(ntags) else ntags
            if len(ids) != len(ntags) or np.any(ids < 0):
                raise CaseError(
                    f"{what}: physical group {name!r} has nodes that belong to no quad cell"
                )
            set_nodes.append(ids)
            if dim == 1:
                for entity in gmsh.model.getEntitiesForPhysicalGroup(dim, ptag):
                    _, _, conn = gmsh.model.mesh.getElements(1, entity)
                    for c in conn:
                        e = new[np.asarray(c, dtype=np.int64).reshape(-1, 2)]
                        set_edges.append(_orient_edges(e, directed, name, what))
        node_sets[name] = np.unique(np.concatenate(set_nodes)) if set_nodes else np.zeros(0, int)
        edge_sets[name] = (
            np.concatenate(set_edges) if set_edges else np.zeros((0, 2), dtype=np.int64)
        )
    for flank in ("flank_inlet", "flank_outlet"):
        if flank in node_sets:
            taken = np.concatenate([node_sets.get(k, np.zeros(0, int)) for k in ("held", "film")])
            node_sets[flank] = np.setdiff1d(node_sets[flank], taken)
    if "film" in node_sets:
        film = node_sets["film"]
        film = film[np.argsort(nodes[film, 0], kind="stable")]
        if len(film) > 1 and np.any(np.diff(nodes[film, 0]) <= 0.0):
            raise CaseError(
                f"{what}: the film zone must be a graph over x (one node per x, no vertical "
                "or overhanging part)"
            )
        node_sets["film"] = film
        if len(edge_sets["film"]):
            mid = nodes[edge_sets["film"]].mean(axis=1)[:, 0]
            edge_sets["film"] = edge_sets["film"][np.argsort(mid, kind="stable")]
    return Mesh(nodes=nodes, cells=cells, node_sets=node_sets, edge_sets=edge_sets)


def orient_ccw(nodes: np.ndarray, cells: np.ndarray, what: str) -> np.ndarray:
    """Return the cells ordered counter-clockwise; CaseError for degenerate or folded cells."""
    area = Mesh(nodes, cells).cell_areas()
    cells = np.where((area < 0.0)[:, None], cells[:, [0, 3, 2, 1]], cells)
    bad = int(np.sum(Mesh(nodes, cells).scaled_jacobian() <= 0.0))
    if bad:
        raise CaseError(f"{what}: {bad} cell(s) are degenerate or not convex (inverted corners)")
    return cells


def _directed_cell_edges(cells: np.ndarray) -> set[tuple[int, int]]:
    a = cells.reshape(-1)
    b = np.roll(cells, -1, axis=1).reshape(-1)
    return set(zip(a.tolist(), b.tolist()))


def _orient_edges(
    edges: np.ndarray, directed: set[tuple[int, int]], name: str, what: str
) -> np.ndarray:
    out = edges.copy()
    for k, (a, b) in enumerate(edges.tolist()):
        if (a, b) in directed:
            continue
        if (b, a) in directed:
            out[k] = (b, a)
        else:
            raise CaseError(f"{what}: an edge of group {name!r} is not an edge of any cell")
    return out
