"""Invariants every seal mesh must satisfy (shared by the geometry tests)."""

from __future__ import annotations

import numpy as np

from sealehl.geometry import SET_NAMES, Mesh


def check_mesh_invariants(mesh: Mesh, min_quality: float = 0.3) -> None:
    """All-quad, CCW, not inverted, sets consistent with the boundary."""
    assert mesh.cells.shape[1] == 4
    # every node is used by a cell (no stray geometry points)
    assert np.array_equal(np.unique(mesh.cells), np.arange(mesh.n_nodes))
    # CCW and valid: positive area, every corner convex; the gmsh recipe measured a worst
    # corner scaled Jacobian of 0.38 over 54 O-ring size combinations, 0.3 leaves margin
    assert np.all(mesh.cell_areas() > 0.0)
    assert mesh.scaled_jacobian().min() > min_quality
    # node sets: present, film ordered strictly by x, pairwise disjoint
    assert set(mesh.node_sets) == set(SET_NAMES)
    film_x = mesh.film_x
    assert np.all(np.diff(film_x) > 0.0)
    sets = [set(mesh.node_sets[k].tolist()) for k in SET_NAMES]
    for i in range(len(sets)):
        for j in range(i + 1, len(sets)):
            assert not sets[i] & sets[j], (SET_NAMES[i], SET_NAMES[j])
    # the named parts cover the boundary exactly: nodes and directed edges (body on the left)
    boundary = mesh.boundary_edges()
    assert set().union(*sets) == set(np.unique(boundary).tolist())
    named = np.concatenate([mesh.edge_sets[k] for k in SET_NAMES])
    assert len(named) == len(boundary)
    assert set(map(tuple, named.tolist())) == set(map(tuple, boundary.tolist()))
    # film edges chain the film nodes in x order
    fe = mesh.edge_sets["film"]
    film = mesh.node_sets["film"]
    assert np.array_equal(fe[:, 0], film[:-1]) and np.array_equal(fe[:, 1], film[1:])


def film_spacing(mesh: Mesh) -> np.ndarray:
    """Distances between consecutive film nodes [m]."""
    p = mesh.nodes[mesh.node_sets["film"]]
    return np.linalg.norm(np.diff(p, axis=0), axis=1)
