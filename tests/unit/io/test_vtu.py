"""VTU series of the deformed seal: files meshio (and so ParaView) reads, with the arrays."""

from __future__ import annotations

import xml.etree.ElementTree as ET

import meshio
import numpy as np
import pytest

from sealehl.geometry import rectangle_mesh
from sealehl.io.vtu import VTUSeries, stress_cell_data, write_vtu_series


@pytest.fixture(scope="module")
def block():
    return rectangle_mesh(2e-3, 1e-3, contact_element_size=0.25e-3)


def _squeeze(mesh, strain):
    """Uniform compression in y with lateral expansion, u = (strain/2 x, -strain y)."""
    x, y = mesh.nodes.T
    return np.column_stack([0.5 * strain * x, -strain * y])


def test_series_roundtrip(tmp_path, block):
    times = [0.0, 0.5, 1.0]
    u = [_squeeze(block, s) for s in (0.0, 0.05, 0.1)]
    v = [np.full((block.n_nodes, 2), 1e-3 * k) for k in range(3)]
    stress = [np.tile([1.0, -2.0, 0.5, 0.3], (block.n_cells, 1)) * k for k in range(3)]
    n_film = len(block.node_sets["film"])
    pvd = write_vtu_series(
        tmp_path / "vtu", block, times, u, velocities=v,
        cell_data=[stress_cell_data(s) for s in stress],
        film_data=[{"fluid_pressure": np.linspace(0, 1e5, n_film) * k} for k in range(3)],
    )
    entries = ET.parse(pvd).getroot().find("Collection").findall("DataSet")
    assert [float(e.get("timestep")) for e in entries] == times
    for k, entry in enumerate(entries):
        r = meshio.read(pvd.parent / entry.get("file"))
        # points are the deformed positions X + u, z = 0; quads with the same connectivity
        assert np.allclose(r.points[:, :2], block.nodes + u[k], rtol=0, atol=1e-15)
        assert np.all(r.points[:, 2] == 0.0)
        assert np.array_equal(r.cells_dict["quad"], block.cells)
        assert np.allclose(r.point_data["displacement"][:, :2], u[k])
        assert r.point_data["velocity"].shape == (block.n_nodes, 3)
        fp = r.point_data["fluid_pressure"]
        assert np.allclose(fp[block.node_sets["film"]], np.linspace(0, 1e5, n_film) * k)
        assert np.count_nonzero(fp) <= n_film
        for name in ("stress_xx", "stress_xy", "von_mises", "hydrostatic_pressure"):
            assert r.cell_data[name][0].shape == (block.n_cells,)
        assert np.allclose(r.cell_data["stress_yy"][0], -2.0 * k)
    # nothing temporary left behind
    assert sorted(p.name for p in pvd.parent.iterdir()) == [
        "seal.pvd", "seal_00000.vtu", "seal_00001.vtu", "seal_00002.vtu"
    ]


def test_pvd_valid_after_each_step(tmp_path, block):
    series = VTUSeries(tmp_path, block, name="run", deformed=False)
    series.write(0.25, np.ones((block.n_nodes, 2)))
    entries = ET.parse(series.pvd_path).getroot().find("Collection").findall("DataSet")
    assert [(e.get("timestep"), e.get("file")) for e in entries] == [("0.25", "run_00000.vtu")]
    # deformed=False keeps the reference positions
    r = meshio.read(tmp_path / "run_00000.vtu")
    assert np.allclose(r.points[:, :2], block.nodes)


def test_stress_invariants():
    s = np.array(
        [[100.0, 0, 0, 0], [0, 0, 0, 50.0], [-30.0, -30.0, -30.0, 0]]
    )
    d = stress_cell_data(s)
    # uniaxial: von Mises = |s|; pure shear: sqrt(3) tau; hydrostatic: 0 and p = 30
    assert np.allclose(d["von_mises"], [100.0, np.sqrt(3) * 50.0, 0.0])
    assert np.allclose(d["hydrostatic_pressure"], [-100 / 3, 0.0, 30.0])
    full = np.zeros((3, 3, 3))
    full[:, 0, 0], full[:, 1, 1], full[:, 2, 2] = s[:, 0], s[:, 1], s[:, 2]
    full[:, 0, 1] = full[:, 1, 0] = s[:, 3]
    assert np.allclose(stress_cell_data(full)["von_mises"], d["von_mises"])


def test_shape_errors(tmp_path, block):
    series = VTUSeries(tmp_path, block)
    with pytest.raises(ValueError, match="displacement"):
        series.write(0.0, np.zeros((3, 2)))
    with pytest.raises(ValueError, match="cell data 'von_mises'"):
        series.write(0.0, np.zeros((block.n_nodes, 2)), cell_data={"von_mises": np.zeros(2)})
    with pytest.raises(ValueError, match="film data"):
        series.write(0.0, np.zeros((block.n_nodes, 2)), film_data={"p": np.zeros(2)})
    assert not list(tmp_path.iterdir())
