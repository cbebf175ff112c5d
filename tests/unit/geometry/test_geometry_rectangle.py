"""Rectangular block mesh: structured grid by default, graded on request."""

from __future__ import annotations

import numpy as np
import pytest
from geometry_checks import check_mesh_invariants, film_spacing

from sealehl.errors import CaseError
from sealehl.geometry import rectangle_mesh

W, H = 2e-3, 1e-3


def test_structured_grid():
    m = rectangle_mesh(W, H, contact_element_size=0.1e-3)
    check_mesh_invariants(m, min_quality=0.999)
    # an exact 20 x 10 grid of 0.1 mm squares, centred on x = 0 and standing on y = 0
    assert m.n_cells == 200 and m.n_nodes == 21 * 11
    assert np.allclose(m.cell_areas(), 1e-8, rtol=1e-9)
    assert np.allclose(m.nodes.min(axis=0), [-W / 2, 0.0]) and np.allclose(
        m.nodes.max(axis=0), [W / 2, H]
    )
    assert np.allclose(m.nodes[m.node_sets["film"], 1], 0.0)
    assert np.allclose(m.nodes[m.node_sets["held"], 1], H)
    assert np.allclose(m.nodes[m.node_sets["flank_inlet"], 0], -W / 2)
    assert np.allclose(m.nodes[m.node_sets["flank_outlet"], 0], W / 2)
    # film and held include their corners; flanks hold only the 9 interior side nodes
    assert len(m.node_sets["film"]) == len(m.node_sets["held"]) == 21
    assert len(m.node_sets["flank_inlet"]) == len(m.node_sets["flank_outlet"]) == 9


def test_graded_block():
    m = rectangle_mesh(W, H, contact_element_size=20e-6, element_size=200e-6, x0=1e-3, y0=5e-3)
    check_mesh_invariants(m)
    # straight edges: the cells tile the rectangle exactly
    assert m.cell_areas().sum() == pytest.approx(W * H, rel=1e-12)
    assert np.allclose(film_spacing(m), 20e-6, rtol=1e-6)
    assert np.allclose(m.nodes.min(axis=0), [1e-3, 5e-3])
    # graded: far fewer cells than the 100 x 50 uniform grid at the contact size
    assert m.n_cells < 0.5 * 100 * 50
    assert m.edge_lengths().max() > 5 * 20e-6


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [
        ({"contact_element_size": 2e-3}, "contact_element_size"),
        ({"contact_element_size": 1e-4, "element_size": 1e-5}, "element_size"),
        ({"contact_element_size": 1e-4, "y0": -1.0}, "y0"),
    ],
)
def test_bad_arguments(kwargs, match):
    with pytest.raises(CaseError, match=match):
        rectangle_mesh(W, H, **kwargs)
