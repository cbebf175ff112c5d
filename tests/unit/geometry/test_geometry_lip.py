"""Profile from a closed polyline (optionally splines): sets, orientation, area, errors."""

from __future__ import annotations

import numpy as np
import pytest
from geometry_checks import check_mesh_invariants, film_spacing

from sealehl.errors import CaseError
from sealehl.geometry import lip_mesh

# a rod-seal-like lip in mm: film from point 0 (-2, 0.6) over the tip (0, 0) to point 2
LIP = np.array(
    [[-2, 0.6], [0, 0.0], [1.0, 0.5], [2.0, 1.0], [2.0, 3.0], [-2.0, 3.0], [-2.5, 1.5]]
) * 1e-3
KW = {"contact_element_size": 50e-6, "element_size": 400e-6, "growth": 0.2}


def _shoelace(p):
    x, y = p.T
    return 0.5 * np.sum(x * np.roll(y, -1) - np.roll(x, -1) * y)


@pytest.fixture(scope="module")
def lip():
    return lip_mesh(LIP, film_segment=(0, 2), held_segment=(4, 5), **KW)


def test_invariants_and_area(lip):
    check_mesh_invariants(lip)
    # straight segments: the cells tile the polygon exactly
    assert lip.cell_areas().sum() == pytest.approx(_shoelace(LIP), rel=1e-12)


def test_sets_follow_the_segments(lip):
    film = lip.nodes[lip.node_sets["film"]]
    assert np.allclose(film[0], LIP[0]) and np.allclose(film[-1], LIP[2])
    # every film node on one of the two film segments (distance to the segment ~ 0)
    for a, b in ((LIP[0], LIP[1]), (LIP[1], LIP[2])):
        t = (film - a) @ (b - a) / ((b - a) @ (b - a))
        on = (t >= -1e-9) & (t <= 1 + 1e-9)
        e, r = b - a, film[on] - a
        d = np.abs(e[0] * r[:, 1] - e[1] * r[:, 0]) / np.linalg.norm(e)
        assert d.max() < 1e-12
    # each film segment gets a uniform spacing within 5 % of the requested size
    ds = film_spacing(lip)
    assert np.all(np.abs(ds / KW["contact_element_size"] - 1) < 0.05)
    held = lip.nodes[lip.node_sets["held"]]
    assert np.allclose(held[:, 1], 3e-3)
    # the outlet flank is on the x-max side (points 2..4), the inlet on x-min (5..0)
    assert lip.nodes[lip.node_sets["flank_outlet"], 0].min() >= 1e-3 - 1e-12
    assert lip.nodes[lip.node_sets["flank_inlet"], 0].max() <= -2e-3 + 1e-12


def test_clockwise_input_gives_the_same_mesh(lip):
    # reversed point order: the same stretches are named by reversed indices
    k = len(LIP)
    rev = lip_mesh(LIP[::-1], film_segment=(k - 1 - 2, k - 1 - 0), held_segment=(1, 2), **KW)
    assert rev.n_cells == lip.n_cells
    for name in lip.node_sets:
        a = np.sort(lip.nodes[lip.node_sets[name]], axis=0)
        b = np.sort(rev.nodes[rev.node_sets[name]], axis=0)
        assert np.allclose(a, b, atol=1e-12)


def test_spline_profile():
    m = lip_mesh(LIP, film_segment=(0, 2), held_segment=(4, 5), spline=True, **KW)
    check_mesh_invariants(m)
    film = m.nodes[m.node_sets["film"]]
    # the film spline starts and ends at points 0 and 2 and passes through point 1 (the tip)
    assert np.allclose(film[0], LIP[0]) and np.allclose(film[-1], LIP[2])
    assert np.min(np.linalg.norm(film - LIP[1], axis=1)) < KW["contact_element_size"]
    ds = film_spacing(m)
    assert np.all(np.abs(ds / KW["contact_element_size"] - 1) < 0.05)


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [
        ({"film_segment": (0, 2), "held_segment": (1, 5)}, "overlap"),
        ({"film_segment": (2, 0), "held_segment": (4, 5)}, "overlap"),
        ({"film_segment": (0, 9), "held_segment": (4, 5)}, "film_segment"),
        ({"film_segment": (5, 6), "held_segment": (0, 2)}, r"\+x"),
    ],
)
def test_bad_segments(kwargs, match):
    with pytest.raises(CaseError, match=match):
        lip_mesh(LIP, **KW, **kwargs)


def test_bad_points():
    with pytest.raises(CaseError, match="points"):
        lip_mesh(LIP[:2], film_segment=(0, 1), held_segment=(1, 0), **KW)
