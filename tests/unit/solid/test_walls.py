"""Penalty contact with rigid walls (the gland): forces, their Jacobian against finite
differences, and the assembled system's tangent."""

from __future__ import annotations

import numpy as np
import pytest

from sealehl._jax import jnp
from sealehl.interface import hard_wall
from sealehl.materials.hyperelastic import make_hyperelastic
from sealehl.solid.holder import DofMap
from sealehl.solid.model import SolidModel
from sealehl.solid.system import SolidSystem
from sealehl.solid.walls import RigidWall, RigidWalls
from sealehl.validation._solid_meshes import rectangle

MAT = make_hyperelastic("mooney-rivlin", C10=-0.0416e6, C01=1.62e6, D1=0.0257e-6)
R0, W, H = 5e-3, 2e-3, 1e-3  # ring: inner radius, axial length, radial height [m]
K_WALL, L_WALL = 1e13, 1e-7  # penalty stiffness [Pa/m] and onset [m]


def _gland_walls(mesh, shift_rod=0.0):
    """Rod under the ring's bottom, groove bottom on its top, flanks on its sides."""
    walls = [RigidWall("rod", (0.0, 1.0), R0), RigidWall("bottom", (0.0, -1.0), -(R0 + H)),
             RigidWall("inlet_flank", (1.0, 0.0), 0.0), RigidWall("outlet_flank", (-1.0, 0.0), -W)]
    edges = mesh.boundary_edges()
    bottom = np.isin(edges, mesh.node_sets["bottom"]).all(axis=1)
    mask = np.ones((len(edges), 4), bool)
    mask[:, 0] = bottom  # the rod touches only the film zone (the ring's bottom)
    return RigidWalls(edges, walls, hard_wall(K_WALL, L_WALL), mask=mask, axisymmetric=True)


def test_uniform_penetration_gives_pressure_times_exact_area():
    """Nodal quadrature over the projected length is exact for a uniform pressure on a straight
    edge of a ring: the rod strip 2 pi r L and the flank annulus pi (r_b^2 - r_a^2)."""
    mesh = rectangle(W, H, 4, 3, y0=R0)
    walls = _gland_walls(mesh)
    pen = 5 * L_WALL  # in the linear branch: p = k (pen - l/2)
    p = K_WALL * (pen - 0.5 * L_WALL)
    x = mesh.nodes.copy()
    ed = walls.edges
    shift = walls.shifts(rod=pen, inlet_flank=pen)
    _, _, fw = walls.blocks(jnp.asarray(x[ed]), jnp.asarray(shift))
    f = walls.nodal_forces(fw, mesh.n_nodes)
    # (round-off of the sums: 1e-12)
    assert f[0, :, 1].sum() == pytest.approx(p * 2 * np.pi * R0 * W, rel=1e-12)
    assert f[0, :, 0].sum() == 0.0
    assert f[2, :, 0].sum() == pytest.approx(p * np.pi * ((R0 + H) ** 2 - R0**2), rel=1e-12)
    assert np.abs(f[1]).max() == 0.0 and np.abs(f[3]).max() == 0.0  # open gaps: no force
    # the nodal areas are those of the forces
    A = walls.nodal_areas(x)
    assert f[0, :, 1] == pytest.approx(p * A[0], rel=1e-12)


def test_wall_jacobian_matches_finite_differences():
    mesh = rectangle(W, H, 4, 3, y0=R0)
    walls = _gland_walls(mesh)
    rng = np.random.default_rng(3)
    # nodes on both sides of every wall and in the quadratic onset: all branches
    x = mesh.nodes + rng.normal(size=(mesh.n_nodes, 2)) * 2 * L_WALL
    v = jnp.asarray(x[walls.edges])
    shift = jnp.asarray(walls.shifts(rod=L_WALL, bottom=-L_WALL))
    f, K, _ = walls.blocks(v, shift)
    dv = rng.normal(size=v.shape) * 1e-4 * L_WALL
    fp, _, _ = walls.blocks(v + dv, shift)
    fm, _, _ = walls.blocks(v - dv, shift)
    fd = (np.asarray(fp) - np.asarray(fm)) / 2
    lin = np.einsum("mij,mj->mi", np.asarray(K), np.asarray(dv).reshape(-1, 4))
    # central differences of a C1 law: truncation O(dv^2) except at the kinks of p', 1e-6
    assert np.linalg.norm(fd - lin) / np.linalg.norm(lin) < 1e-6
    assert np.abs(np.asarray(f)).max() > 0.0


@pytest.mark.parametrize("wetted", [False, True])
def test_system_tangent_with_walls_matches_finite_differences(wetted):
    """The solid with the gland's walls, and (wetted) a follower pressure on some of the
    boundary edges, one pressure per edge (the sealed pressure on the wetted side)."""
    mesh = rectangle(W, H, 4, 3, y0=R0)
    walls = _gland_walls(mesh)
    model = SolidModel(mesh, MAT, plane="axisymmetric")
    dm = DofMap(mesh.n_nodes, fixed=[(np.array([0]), 0)])
    edges = mesh.boundary_edges()
    system = SolidSystem(model, dm, walls=walls, pressure_edges=edges if wetted else None)
    rng = np.random.default_rng(5)
    u = rng.normal(size=(mesh.n_nodes, 2)) * 3 * L_WALL
    z = dm.restrict(u)
    loads = {"wall_shift": walls.shifts(rod=2 * L_WALL)}
    if wetted:
        loads["pressure"] = 1e5 * (np.arange(len(edges)) % 3 == 0)
    _, K, aux = system(z, loads)
    assert np.abs(np.asarray(aux["wall_forces"])).max() > 0.0
    errs = []
    for _ in range(3):
        dz = rng.normal(size=z.shape) * 1e-4 * L_WALL
        rp, _, _ = system(z + dz, loads)
        rm, _, _ = system(z - dz, loads)
        errs.append(np.linalg.norm((rp - rm) / 2 - K @ dz) / np.linalg.norm(K @ dz))
    # central differences; the penalty rows dominate K: 1e-6
    assert max(errs) < 1e-6


def test_wall_needs_a_unit_normal():
    with pytest.raises(ValueError, match="unit vector"):
        RigidWall("rod", (0.0, 2.0), 0.0)
