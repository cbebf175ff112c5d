"""O-ring cord mesh: geometry of the named sets, spacing, area, quality, argument errors."""

from __future__ import annotations

import math

import numpy as np
import pytest
from geometry_checks import check_mesh_invariants, film_spacing

from sealehl.errors import CaseError
from sealehl.geometry import oring_mesh

D = 5e-3
R = D / 2
COARSE = {"contact_element_size": 100e-6, "element_size": 500e-6, "growth": 0.2}


@pytest.fixture(scope="module")
def coarse():
    return oring_mesh(D, **COARSE)


def test_invariants(coarse):
    check_mesh_invariants(coarse)
    # a few hundred quads: fast enough for every solid test
    assert 200 < coarse.n_cells < 1000


def _radius(mesh, nodes, yc=R):
    p = mesh.nodes[nodes]
    return np.hypot(p[:, 0], p[:, 1] - yc)


def test_film_on_bottom_arc(coarse):
    film = coarse.node_sets["film"]
    c = 0.25 * D  # documented default contact_half_width
    # on the circle to round-off (gmsh places curve nodes on the exact arc)
    assert np.allclose(_radius(coarse, film), R, rtol=1e-9)
    x = coarse.film_x
    assert x[0] == pytest.approx(-c, rel=1e-9) and x[-1] == pytest.approx(c, rel=1e-9)
    # lowest point touches the rod at (0, 0): the middle film node (even segment count)
    mid = coarse.nodes[film[len(film) // 2]]
    assert np.allclose(mid, 0.0, atol=1e-8 * R)  # gmsh transfinite arc round-off ~2e-9 R
    assert coarse.nodes[:, 1].min() >= -1e-15


def test_film_spacing_is_contact_element_size(coarse):
    ds = film_spacing(coarse)
    # uniform (transfinite arc) and within 5 %: the segment count is rounded to an even number
    assert np.ptp(ds) < 1e-6 * ds.mean()  # equal to gmsh round-off (measured 3e-8)
    assert ds.mean() == pytest.approx(COARSE["contact_element_size"], rel=0.05)


def test_held_and_flanks_on_their_arcs(coarse):
    held = coarse.node_sets["held"]
    assert np.allclose(_radius(coarse, held), R, rtol=1e-9)
    p = coarse.nodes[held]
    angle = np.arctan2(p[:, 1] - R, p[:, 0])
    # default held_angle = pi/2 centred on the top
    assert np.all(np.abs(angle - math.pi / 2) <= math.pi / 4 * (1 + 1e-9))
    assert np.abs(angle - math.pi / 2).max() == pytest.approx(math.pi / 4, rel=1e-9)
    for name, sign in (("flank_inlet", -1.0), ("flank_outlet", 1.0)):
        nodes = coarse.node_sets[name]
        assert len(nodes) > 3
        assert np.allclose(_radius(coarse, nodes), R, rtol=1e-9)
        assert np.all(sign * coarse.nodes[nodes, 0] > 0.0)


def test_area_is_inscribed_polygon(coarse):
    # the cells tile the polygon through the boundary nodes exactly; that polygon misses one
    # circular segment R^2/2 (phi - sin phi), phi = 2 asin(L / 2R), per boundary edge of length L
    b = coarse.boundary_edges()
    length = np.linalg.norm(np.diff(coarse.nodes[b], axis=1)[:, 0], axis=1)
    phi = 2 * np.arcsin(length / (2 * R))
    expected = math.pi * R**2 - np.sum(0.5 * R**2 * (phi - np.sin(phi)))
    assert coarse.cell_areas().sum() == pytest.approx(expected, rel=1e-10)
    # and the deficit is below the bound h_max^2 / (6 R^2) of a polygon with edges <= h_max
    rel_deficit = 1 - coarse.cell_areas().sum() / (math.pi * R**2)
    assert 0 < rel_deficit < length.max() ** 2 / (6 * R**2)


def test_structured_band_under_film(coarse):
    # cells on the film edges are the structured band: near-squares of side h
    film_edges = {tuple(sorted(e)) for e in coarse.edge_sets["film"].tolist()}
    cells = [
        k
        for k, c in enumerate(coarse.cells.tolist())
        if any(tuple(sorted((c[i], c[(i + 1) % 4]))) in film_edges for i in range(4))
    ]
    assert len(cells) == len(film_edges)
    # trapezoids between concentric arcs: sides off 90 deg by half the 2.3 deg an element
    # subtends, plus smoothing of the subdivided band (measured 3.2 deg worst): 5 deg bound
    assert coarse.scaled_jacobian()[cells].min() > math.cos(math.radians(5))
    edges = coarse.edge_lengths()[cells]
    assert np.allclose(edges, COARSE["contact_element_size"], rtol=0.05)


def test_center_height_and_options():
    offset = 10e-3  # axisymmetric: rod radius 10 mm, y is the radius
    m = oring_mesh(
        D, **COARSE, center_height=offset + R, contact_half_width=1e-3, held_angle=math.pi / 3,
        contact_layers=0,
    )
    check_mesh_invariants(m)
    assert m.nodes[:, 1].min() == pytest.approx(offset, rel=1e-12)
    assert m.film_x[0] == pytest.approx(-1e-3) and m.film_x[-1] == pytest.approx(1e-3)
    p = m.nodes[m.node_sets["held"]]
    angle = np.arctan2(p[:, 1] - offset - R, p[:, 0])
    assert np.abs(angle - math.pi / 2).max() == pytest.approx(math.pi / 6, rel=1e-9)


def test_paper_size_mesh():
    # the paper: 14 um node spacing in the contact zone, 5750 elements in total
    m = oring_mesh(D)
    check_mesh_invariants(m)
    assert film_spacing(m).mean() == pytest.approx(14e-6, rel=0.01)
    # defaults chosen to land near the paper's element count (measured 5773)
    assert m.n_cells == pytest.approx(5750, rel=0.2)


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [
        ({"contact_half_width": 3e-3}, "contact_half_width"),
        ({"held_angle": 6.0}, "held_angle"),
        ({"contact_layers": 3}, "contact_layers"),
        ({"contact_element_size": -1e-6}, "contact_element_size"),
        ({"element_size": 1e-6}, "element_size"),
        ({"center_height": 1e-3}, "center_height"),
        ({"growth": 0.0}, "growth"),
        # 6 layers of 160 um are deeper than the 0.5 mm allowed under a 1 mm half-width: the
        # message says how many fit
        ({"contact_element_size": 160e-6, "element_size": 0.5e-3, "contact_half_width": 1e-3},
         r"6 x 0.00016 m = 0.00096 m is too deep .* use contact_layers <= 2"),
    ],
)
def test_bad_arguments(kwargs, match):
    with pytest.raises(CaseError, match=match):
        oring_mesh(D, **{**COARSE, **kwargs})


def test_bad_diameter():
    with pytest.raises(CaseError, match="diameter"):
        oring_mesh(0.0)


def test_meshing_in_threads(coarse):
    # gmsh is initialised without its signal handler and behind a lock: meshing from worker
    # threads (a progress-bar thread, a Dask worker) works and gives the same mesh
    from concurrent.futures import ThreadPoolExecutor

    with ThreadPoolExecutor(max_workers=2) as pool:
        meshes = list(pool.map(lambda _: oring_mesh(D, **COARSE), range(2)))
    for m in meshes:
        assert np.array_equal(m.nodes, coarse.nodes) and np.array_equal(m.cells, coarse.cells)


def test_half_cord_for_two_plates():
    # lower half, cut at the centre line: the symmetry plane of a cord between two plates
    m = oring_mesh(D, **COARSE, half=True)
    check_mesh_invariants(m)
    held = m.nodes[m.node_sets["held"]]
    assert np.allclose(held[:, 1], R, rtol=0, atol=1e-12 * R)
    assert held[:, 0].min() == pytest.approx(-R) and held[:, 0].max() == pytest.approx(R)
    assert m.nodes[:, 1].max() == pytest.approx(R)
    for name in ("flank_inlet", "flank_outlet", "film"):
        assert np.allclose(_radius(m, m.node_sets[name]), R, rtol=1e-9)
    # the half disk minus the circular segments cut off by the curved boundary edges only
    curved = np.concatenate([m.edge_sets[k] for k in ("film", "flank_inlet", "flank_outlet")])
    length = np.linalg.norm(np.diff(m.nodes[curved], axis=1)[:, 0], axis=1)
    phi = 2 * np.arcsin(length / (2 * R))
    expected = 0.5 * math.pi * R**2 - np.sum(0.5 * R**2 * (phi - np.sin(phi)))
    assert m.cell_areas().sum() == pytest.approx(expected, rel=1e-10)
