"""Verification of the static mount in a gland: an independent FE code, open-ended Lame, Lindley.

- :func:`felupe_gland_reactions`: sealehl's converged contact set, its normal displacements
  prescribed in FElupe (same mesh, plain Q1, same neo-Hooke energy): the same reactions;
  :func:`felupe_sealed_reactions` the same sealing a pressure.
- :func:`lame_ring_ratio`: a rectangular ring squeezed radially between the frictionless rod
  and groove bottom by a small interference, free ends: the radial force against the exact
  linear-elastic solution (Lame with sigma_xx = 0).
- :func:`lindley_gland_ratio`: an O-ring in a gland against Lindley's force-squeeze formula.
"""

from __future__ import annotations

from functools import cache

import numpy as np

from ..materials.hyperelastic import make_hyperelastic
from ..models.gland import Gland
from ..models.gland_mount import GlandMount, MountedSeal
from . import Check, verification_case
from ._solid_meshes import rectangle

ROD_RADIUS = 10e-3  # [m]
CORD = 5e-3  # the O-ring's cord diameter [m]


def neo_hooke(E: float, nu: float):
    """The compressible neo-Hooke law of Young's modulus E [Pa] and Poisson ratio nu."""
    G = E / (2 * (1 + nu))
    K = E / (3 * (1 - 2 * nu))
    return make_hyperelastic("neo-hooke", C10=G / 2, D1=2 / K)


def coarse_oring_mesh(diameter: float = CORD):
    """A coarse gmsh O-ring (453 quads) touching the rod radius, film zone +-0.32 d."""
    from ..geometry.oring import oring_mesh

    return oring_mesh(diameter, contact_element_size=0.03 * diameter,
                      element_size=0.12 * diameter, contact_half_width=0.32 * diameter,
                      contact_layers=2, center_height=ROD_RADIUS + diameter / 2)


def oring_gland(squeeze: float = 0.15, diameter: float = CORD) -> Gland:
    """A gland for the O-ring: depth (1 - squeeze) d, width 1.4 d, centred on it."""
    return Gland(rod_radius=ROD_RADIUS, depth=(1 - squeeze) * diameter, width=1.4 * diameter)


def prescribed_contact_dofs(mounted: MountedSeal, walls) -> dict[int, float]:
    """Flat DOF index (2 node + component) -> displacement of every DOF a wall holds in the
    converged mount (the normal component of each contact node) and the anchor's x."""
    out = {2 * mounted.anchor: float(mounted.u[mounted.anchor, 0])}
    for k, wall in enumerate(walls.walls):
        comp = 0 if wall.normal[0] != 0.0 else 1
        for node in mounted.contact_sets[wall.name]:
            out[2 * int(node) + comp] = float(mounted.u[node, comp])
    return out


def felupe_reactions(mesh, mat, fixed: dict[int, float], f_ext=None, u0=None) -> np.ndarray:
    """f_int - f_ext (N, 2) [N] of FElupe's equilibrium on ``mesh`` (axisymmetric, plain Q1,
    neo-Hooke of ``mat``'s small-strain G and K) with the flat DOFs ``fixed`` prescribed and
    the dead nodal forces ``f_ext`` (N, 2), both ramped in 6 steps from zero, or, from the
    start ``u0`` (N, 2), at once; by its own Newton: the reactions at the prescribed DOFs, ~0
    elsewhere."""
    import felupe as fem
    import scipy.sparse.linalg as spla

    dofs = np.array(sorted(fixed))
    values = np.array([fixed[d] for d in dofs])
    G, K = mat.small_strain_shear_modulus, mat.bulk_modulus
    field = fem.FieldContainer([fem.FieldAxisymmetric(fem.RegionQuad(
        fem.Mesh(mesh.nodes, mesh.cells, "quad")), dim=2)])
    solid = fem.SolidBody(fem.NeoHooke(mu=G, bulk=K), field)
    n = 2 * mesh.n_nodes
    f_ext = np.zeros(n) if f_ext is None else np.ravel(f_ext)
    free = np.setdiff1d(np.arange(n), dofs)
    u = np.zeros(n) if u0 is None else np.ravel(u0).copy()
    for level in np.linspace(0.0, 1.0, 7)[1:] if u0 is None else [1.0]:
        u[dofs] = level * values
        for _ in range(30):
            field[0].values[:] = u.reshape(-1, 2)
            r = np.asarray(solid.assemble.vector(field).todense()).ravel() - level * f_ext
            if np.linalg.norm(r[free]) <= 1e-12 * np.linalg.norm(r[dofs]):
                break
            Kmat = solid.assemble.matrix(field).tocsr()
            u[free] -= spla.spsolve(Kmat[free][:, free].tocsc(), r[free])
        else:
            raise RuntimeError(f"FElupe's Newton did not converge: {np.linalg.norm(r[free]):.3g} "
                               f"of {np.linalg.norm(r[dofs]):.3g} at level {level:.3g}")
    field[0].values[:] = u.reshape(-1, 2)
    return (np.asarray(solid.assemble.vector(field).todense()).ravel() - f_ext).reshape(-1, 2)


def _compare(ours, theirs: np.ndarray) -> dict[str, tuple[float, float]]:
    fw = ours.nodal_wall_forces
    rod, bottom = (np.array(sorted(ours.contact_sets[k])) for k in ("rod", "bottom"))
    mine = {"rod": ours.wall_forces["rod"][1], "bottom": ours.wall_forces["bottom"][1],
            "max_node": float(np.abs(fw[0, rod, 1]).max())}
    other = {"rod": float(theirs[rod, 1].sum()), "bottom": float(theirs[bottom, 1].sum()),
             "max_node": float(np.abs(theirs[rod, 1]).max())}
    out = {k: (mine[k], other[k]) for k in mine}
    out["node_error"] = (float(np.abs(theirs[rod, 1] - fw[0, rod, 1]).max()
                               / np.abs(fw[0, rod, 1]).max()), 0.0)
    return out


@cache
def felupe_gland_reactions(squeeze: float = 0.15) -> dict[str, tuple[float, float]]:
    """{quantity: (sealehl, FElupe)}: the radial force of the rod and of the groove bottom on
    the seal and the largest nodal contact force [N], an O-ring (neo-Hooke, E = 5 MPa,
    nu = 0.45, plain Q1) mounted in a gland by sealehl; FElupe solves the same mesh with the
    normal displacements of sealehl's contact nodes (and the anchor's axial one) prescribed,
    tangential ones free (frictionless), by its own Newton (:func:`felupe_reactions`), and its
    reactions are the internal forces at those DOFs. ``node_error``: the largest difference
    of a rod node's force over the largest."""
    mat = neo_hooke(5e6, 0.45)
    mount = GlandMount(coarse_oring_mesh(), mat, oring_gland(squeeze), fbar=False)
    ours = mount.solve(steps=6, rtol=1e-13)
    theirs = felupe_reactions(ours.mesh, mat, prescribed_contact_dofs(ours, mount.walls))
    return _compare(ours, theirs)


@cache
def felupe_sealed_reactions(pressure: float = 0.5e6) -> dict[str, tuple[float, float]]:
    """As :func:`felupe_gland_reactions`, sealing ``pressure`` [Pa]: the flank's contact set
    prescribed too, and the follower pressure on sealehl's wetted edges given to FElupe as the
    dead nodal forces it has at sealehl's solution (:func:`~sealehl.solid.loads.
    edge_pressure_blocks` there): the same equilibrium. Also ``outlet_flank`` (axial)."""
    from .._jax import jnp
    from ..models.gland_pressure import GlandPressure
    from ..solid.loads import edge_pressure_blocks

    mat = neo_hooke(5e6, 0.45)
    mount = GlandMount(coarse_oring_mesh(), mat, oring_gland(0.15), fbar=False)
    sealed = GlandPressure(mount, pressure).solve(mount.solve(steps=6), rtol=1e-13)
    ours = sealed.mounted
    x = ours.mesh.nodes + ours.u
    f, _ = edge_pressure_blocks(jnp.asarray(x[sealed.wetted]), pressure, axisymmetric=True)
    f_ext = np.zeros((ours.mesh.n_nodes, 2))
    np.add.at(f_ext, sealed.wetted.ravel(), np.asarray(f).reshape(-1, 2))
    # (from sealehl's solution: the seal's millimetre of axial travel onto the flank, put on
    # the contact nodes alone, would invert FElupe's cells on a ramp from zero; its Newton
    # still has to bring its own residual to 1e-12)
    theirs = felupe_reactions(ours.mesh, mat, prescribed_contact_dofs(ours, mount.walls), f_ext,
                              u0=ours.u)
    out = _compare(ours, theirs)
    flank = ours.contact_sets["outlet_flank"]
    out["outlet_flank"] = (ours.wall_forces["outlet_flank"][0], float(theirs[flank, 0].sum()))
    return out


def open_ended_lame_force(a: float, b: float, length: float, delta: float, E: float,
                          nu: float) -> float:
    """Radial force [N] that pushes the inner face r = a of a ring (a <= r <= b, axial length
    ``length``) out by ``delta`` with the outer face held radially, both faces shear-free
    and the ends free (linear elasticity, sigma_xx = 0 everywhere, exact):
    u = C1 r + C2 / r, C2 = -C1 b^2, C1 = delta a / (a^2 - b^2);
    sigma_rr = E / (1 - nu^2) [(1 + nu) C1 - (1 - nu) C2 / r^2]; F = -sigma_rr(a) 2 pi a L."""
    C1 = delta * a / (a * a - b * b)
    C2 = -C1 * b * b
    s_rr = E / (1 - nu * nu) * ((1 + nu) * C1 - (1 - nu) * C2 / (a * a))
    return -s_rr * 2 * np.pi * a * length


@cache
def lame_ring_ratio(squeeze: float = 1e-3) -> tuple[float, float]:
    """(rod force / open-ended Lame force, compression achieved / interference) of a mounted
    rectangular ring (2 x 2 mm on a 10 mm rod, 16 x 16 Q1, F-bar, neo-Hooke nu = 0.45,
    ``squeeze`` of its height). The Lame force is that of the ring's actual compression, the
    rod face's mean radial displacement minus the bottom face's: the penalty walls give way by
    l_c / 200 + p / k each (6 % of a 2 um interference on this mesh, 0.2 % of a 15 % O-ring
    squeeze on the default one), which is the walls' law, not the solid's stiffness."""
    E, nu, h, L = 5e6, 0.45, 2e-3, 2e-3
    mesh = rectangle(L, h, 16, 16, x0=-L / 2, y0=ROD_RADIUS)
    gland = Gland(rod_radius=ROD_RADIUS, depth=(1 - squeeze) * h, width=1.5 * L)
    res = GlandMount(mesh, neo_hooke(E, nu), gland).solve(steps=2)
    rod, bottom = res.contact_sets["rod"], res.contact_sets["bottom"]
    compression = float(res.u[rod, 1].mean() - res.u[bottom, 1].mean())
    a = ROD_RADIUS
    F = open_ended_lame_force(a, a + h, L, compression, E, nu)
    return res.rod_force / F, compression / res.fit.interference


@cache
def lindley_gland_ratio(squeeze: float = 0.15) -> float:
    """Rod force per unit circumference of the O-ring (Mooney-Rivlin NBR of the paper) in its
    gland over Lindley's f = E' d (1.25 eps^1.5 + 50 eps^6), E' = E / (1 - nu^2)."""
    mat = make_hyperelastic("mooney-rivlin", C10=-0.0416e6, C01=1.62e6, D1=0.0257e-6)
    res = GlandMount(coarse_oring_mesh(), mat, oring_gland(squeeze)).solve()
    G, K = mat.small_strain_shear_modulus, mat.bulk_modulus
    E, nu = 9 * K * G / (3 * K + G), (3 * K - 2 * G) / (2 * (3 * K + G))
    lindley = E / (1 - nu**2) * CORD * (1.25 * squeeze**1.5 + 50 * squeeze**6)
    return res.rod_force / (2 * np.pi * ROD_RADIUS) / lindley


@verification_case("gland-lame-ring")
def _case_lame_ring() -> Check:
    return Check("gland-lame-ring", lame_ring_ratio()[0], 1.0, 5e-3, relative=True,
                 description="rectangular ring mounted in a gland, 0.1 % squeeze: rod force / "
                             "open-ended Lame (16 x 16 Q1)")


@verification_case("gland-oring-lindley")
def _case_lindley() -> Check:
    return Check("gland-oring-lindley", lindley_gland_ratio(), 1.0, 0.15, relative=True,
                 description="O-ring in a gland, 15 % squeeze: rod force per circumference / "
                             "Lindley (plane-strain modulus)")
