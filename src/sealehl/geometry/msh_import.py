"""Import a user's gmsh ``.msh`` file as a seal :class:`Mesh` (and export one for inspection).

The file (any format gmsh reads: MSH 2.2 or 4.x, ASCII or binary) must hold

- 2D cells that are all 4-node quadrilaterals, in the plane z = 0, with x along the rod and y
  from the rod into the seal (plane strain: rod surface y = 0; axisymmetric: y = radius);
- physical *curve* groups named ``held``, ``film``, ``flank_inlet`` and ``flank_outlet``
  (the flanks on the x-min and x-max sides). A physical surface group is needed too, or gmsh
  does not save the cells (``Mesh.SaveAll = 1`` also works).

Cell orientation is made counter-clockwise; nodes not used by any cell are dropped. The file
is read with gmsh itself, so the node/set extraction is the same as for the parametric shapes.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from ..errors import CaseError
from . import _gmsh
from .mesh import Mesh


def read_msh(path: str | Path, *, scale: float = 1.0, field: str = "geometry.file") -> Mesh:
    """Read a gmsh ``.msh`` file into a :class:`Mesh`.

    ``scale`` multiplies the file's coordinates to give metres (``1e-3`` for a file in mm).
    ``field`` names the file in messages (the case field ``geometry.file``). Before gmsh sees
    it, the file must be non-empty and start like a gmsh mesh (``$MeshFormat``, or ``$NOD`` of
    MSH 1): an empty, binary or other file is a CaseError, not a gmsh crash.
    """
    if "\x00" in str(path):
        raise CaseError(f"{field} = {str(path)!r}: a file name cannot contain a NUL byte")
    p = Path(path)
    what = f"{field} = {str(p)!r}: mesh file"
    if not (isinstance(scale, int | float) and math.isfinite(scale) and scale > 0.0):
        raise CaseError(f"{what}: scale = {scale!r} must be a positive number (1e-3 for mm)")
    if not p.is_file():
        raise CaseError(f"{what}: no such file")
    if p.suffix.lower() != ".msh":
        raise CaseError(f"{what}: expected a gmsh .msh file (suffix .msh), got {p.suffix!r}")
    _check_msh_start(p, what)
    with _gmsh.gmsh_session("msh") as gmsh:
        try:
            gmsh.merge(str(p))
        except Exception as exc:  # noqa: BLE001 - gmsh raises a bare Exception
            raise CaseError(f"{what}: gmsh cannot read it ({exc})") from None
        try:
            mesh = _gmsh.extract_mesh(gmsh, what)
        except CaseError:
            raise
        except Exception as exc:  # noqa: BLE001 - e.g. a group name that is not UTF-8
            raise CaseError(f"{what}: gmsh cannot read it ({type(exc).__name__}: {exc})") from None
    nodes = mesh.nodes * scale if scale != 1.0 else mesh.nodes
    if not np.all(np.isfinite(nodes)):
        raise CaseError(f"{what}: node coordinates that are not finite numbers (NaN or inf"
                        f"{', after scale = ' + repr(scale) if scale != 1.0 else ''})")
    if scale == 1.0:
        return mesh
    return Mesh(nodes, mesh.cells, mesh.node_sets, mesh.edge_sets)


def _check_msh_start(p: Path, what: str) -> None:
    """CaseError unless the file is non-empty and begins like a gmsh mesh file."""
    try:
        with p.open("rb") as fh:
            head = fh.read(4096)
    except OSError as exc:
        raise CaseError(f"{what}: cannot be read ({exc.strerror or exc})") from None
    if not head.strip():
        raise CaseError(f"{what}: the file is empty")
    start = head.lstrip()
    if not (start.startswith((b"$MeshFormat", b"$NOD"))):
        raise CaseError(f"{what}: not a gmsh mesh (a .msh file starts with $MeshFormat); "
                        f"it starts with {start[:24]!r}")


def write_msh(mesh: Mesh, path: str | Path) -> Path:
    """Write a :class:`Mesh` as a gmsh MSH 2.2 file that :func:`read_msh` reads back.

    The quads form the physical surface ``"seal"``; each edge set becomes a physical curve
    group of line elements with the set's name. For looking at a mesh in gmsh, or as a
    starting point for a hand-edited mesh.
    """
    import meshio

    p = Path(path)
    blocks = [("quad", mesh.cells)]
    tags = [np.full(mesh.n_cells, 1, dtype=np.int64)]
    field_data = {"seal": np.array([1, 2])}
    for k, name in enumerate(sorted(mesh.edge_sets), start=2):
        edges = mesh.edge_sets[name]
        if len(edges):
            blocks.append(("line", edges))
            tags.append(np.full(len(edges), k, dtype=np.int64))
            field_data[name] = np.array([k, 1])
    points = np.column_stack([mesh.nodes, np.zeros(mesh.n_nodes)])
    out = meshio.Mesh(
        points,
        blocks,
        cell_data={"gmsh:physical": tags, "gmsh:geometrical": tags},
        field_data=field_data,
    )
    meshio.write(str(p), out, file_format="gmsh22", binary=False)
    return p
