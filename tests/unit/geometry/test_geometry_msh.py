"""Import of a user's gmsh .msh: sets from physical groups, clear errors, roundtrip."""

from __future__ import annotations

import gmsh
import numpy as np
import pytest
from geometry_checks import check_mesh_invariants

from sealehl.errors import CaseError
from sealehl.geometry import oring_mesh, read_msh, write_msh

COARSE = {"contact_element_size": 100e-6, "element_size": 500e-6, "growth": 0.2}


def _user_block(path, *, quads=True, groups=("film", "held", "flank_inlet", "flank_outlet"),
                size=1.0, binary=False):
    """What a user does in gmsh: a 4 x 2 block (units of `size`) with named physical curves."""
    gmsh.initialize(readConfigFiles=False, interruptible=False)
    try:
        gmsh.option.setNumber("General.Terminal", 0)
        geo = gmsh.model.geo
        p = [geo.addPoint(x * size, y * size, 0) for x, y in ((0, 0), (4, 0), (4, 2), (0, 2))]
        lines = [geo.addLine(p[k], p[(k + 1) % 4]) for k in range(4)]
        s = geo.addPlaneSurface([geo.addCurveLoop(lines)])
        geo.synchronize()
        for line, n in zip(lines, (9, 5, 9, 5)):
            gmsh.model.mesh.setTransfiniteCurve(line, n)
        gmsh.model.mesh.setTransfiniteSurface(s)
        if quads:
            gmsh.model.mesh.setRecombine(2, s)
        gmsh.model.addPhysicalGroup(2, [s], name="rubber")
        names = dict(zip(("film", "flank_outlet", "held", "flank_inlet"), lines))
        for name in groups:
            gmsh.model.addPhysicalGroup(1, [names[name]], name=name)
        gmsh.model.mesh.generate(2)
        gmsh.option.setNumber("Mesh.Binary", int(binary))
        gmsh.write(str(path))
    finally:
        gmsh.finalize()
    return path


@pytest.mark.parametrize("binary", [False, True])
def test_user_msh(tmp_path, binary):
    m = read_msh(_user_block(tmp_path / "block.msh", size=1e-3, binary=binary))
    check_mesh_invariants(m, min_quality=0.999)
    assert m.n_cells == 8 * 4
    assert np.allclose(m.film_x, np.linspace(0, 4e-3, 9))
    assert np.allclose(m.nodes[m.node_sets["held"], 1], 2e-3)
    assert m.cell_areas().sum() == pytest.approx(8e-6, rel=1e-12)


def test_scale_for_a_file_in_mm(tmp_path):
    m = read_msh(_user_block(tmp_path / "mm.msh", size=1.0), scale=1e-3)
    assert np.allclose(m.nodes.max(axis=0), [4e-3, 2e-3])


def test_roundtrip_is_exact(tmp_path):
    # write_msh then read_msh gives back the same nodes, cells and sets, bit for bit
    m = oring_mesh(5e-3, **COARSE)
    r = read_msh(write_msh(m, tmp_path / "oring.msh"))
    assert np.array_equal(r.nodes, m.nodes) and np.array_equal(r.cells, m.cells)
    for name in m.node_sets:
        assert np.array_equal(r.node_sets[name], m.node_sets[name])
        assert np.array_equal(r.edge_sets[name], m.edge_sets[name])


def test_missing_group(tmp_path):
    path = _user_block(tmp_path / "b.msh", groups=("film", "held", "flank_inlet"))
    with pytest.raises(CaseError, match="'flank_outlet' missing"):
        read_msh(path)


def test_triangles_are_rejected(tmp_path):
    path = _user_block(tmp_path / "tri.msh", quads=False)
    with pytest.raises(CaseError, match="only 4-node quadrilaterals, found 64 Triangle"):
        read_msh(path)


def test_bad_paths(tmp_path):
    with pytest.raises(CaseError, match="no such file"):
        read_msh(tmp_path / "nothing.msh")
    (tmp_path / "x.vtu").write_text("")
    with pytest.raises(CaseError, match=r"\.msh"):
        read_msh(tmp_path / "x.vtu")
    (tmp_path / "junk.msh").write_text("this is not a mesh\n")
    with pytest.raises(CaseError, match="junk.msh"):
        read_msh(tmp_path / "junk.msh")
