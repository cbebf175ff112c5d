"""Static mount of an axisymmetric seal in its gland: an independent FE code, exact linear
elasticity, Lindley, and the force balances of an axisymmetric body."""

from __future__ import annotations

import numpy as np
import pytest

from sealehl.validation import gland as cases
from sealehl.validation._solid_meshes import rectangle


def test_felupe_gives_the_same_reactions_on_the_contact_set():
    pytest.importorskip("felupe")
    out = cases.felupe_gland_reactions()
    # same mesh, plain Q1, same neo-Hooke energy, the same displacements on sealehl's contact
    # set: the same equilibrium, so only the Newton tolerances differ (measured 1e-12)
    for key in ("rod", "bottom", "max_node"):
        ours, theirs = out[key]
        assert ours == pytest.approx(theirs, rel=1e-6), key
    assert out["node_error"][0] < 1e-6  # every rod node's force, relative to the largest


def test_small_interference_matches_open_ended_lame():
    ratio, compression = cases.lame_ring_ratio()
    # 16 x 16 Q1 and a 0.1 % squeeze: discretisation and nonlinearity ~1e-3 each (measured
    # 0.9989); 0.5 %
    assert ratio == pytest.approx(1.0, abs=5e-3)
    # the penalty walls give way by l_c/200 + p/k each: 6 % of this 2 um interference
    assert 0.9 < compression < 1.0


def test_oring_in_gland_matches_lindley():
    # Lindley's empirical free-cord fit with the plane-strain modulus; the ring (d / r = 0.5)
    # is not a straight cord: 15 % as for the free cord (measured 1.032)
    assert cases.lindley_gland_ratio() == pytest.approx(1.0, abs=0.15)


@pytest.mark.parametrize("fbar", [False, True])
def test_force_balance_of_the_mounted_ring(fbar):
    """Axial: the walls' axial forces and the anchor's reaction add up to zero. Radial: in an
    axisymmetric body the radial forces do not cancel; they add up to the hoop force
    2 pi int P_33 dA_0, so the rod's and the groove bottom's radial forces differ by it."""
    mat = cases.neo_hooke(5e6, 0.45)
    from sealehl.models.gland_mount import GlandMount

    mount = GlandMount(cases.coarse_oring_mesh(), mat, cases.oring_gland(0.15), fbar=fbar)
    res = mount.solve(steps=6)
    F = res.wall_forces
    scale = res.rod_force
    axial = sum(f[0] for f in F.values()) + res.anchor_force
    assert abs(axial) < 1e-9 * scale  # round-off of the sums and the Newton tolerance
    assert abs(res.anchor_force) < 1e-9 * scale  # no flank touched: nothing to balance
    radial = sum(f[1] for f in F.values())
    # plain Q1: the nodal sum of the radial internal forces IS the hoop force (round-off);
    # F-bar: up to its correction term (measured 5e-4 of the hoop force, 2e-5 of the rod's)
    tol = 1e-9 * scale if not fbar else 1e-4 * scale
    assert radial == pytest.approx(res.hoop_force, abs=tol)
    # the ring is stretched on the rod and pressed into the groove: the bottom carries more
    assert res.groove_force > res.rod_force > 0
    assert res.hoop_force < 0
    # the rod's contact lies inside the film zone, its pressure peaks in the middle
    assert res.rod_contact_in_film
    k = int(np.argmax(res.rod_pressure))
    assert abs(res.rod_x[k]) < 0.1 * cases.CORD


@pytest.mark.parametrize("shape", ["rectangle", "lip"])
def test_other_cross_sections_mount_in_a_gland(shape):
    """A rectangular ring and a lip profile (gmsh) placed and mounted the same way: the same
    balances hold (axial to round-off, radial with the hoop force to the F-bar term)."""
    from sealehl.geometry import lip_mesh, rectangle_mesh
    from sealehl.models.gland import Gland
    from sealehl.models.gland_mount import GlandMount

    R = cases.ROD_RADIUS
    if shape == "rectangle":
        mesh = rectangle_mesh(3e-3, 3e-3, contact_element_size=150e-6, element_size=300e-6,
                              y0=R)
        gland = Gland(R, depth=2.7e-3, width=4e-3)
    else:  # the rod-seal lip of docs/geometry.md, its film from (-2, 0.6) to (1, 0.5) mm
        pts = np.array([[-2, 0.6], [0, 0], [1, 0.5], [2, 1], [2, 3], [-2, 3], [-2.5, 1.5]])
        mesh = lip_mesh(pts * 1e-3 + [0, R], contact_element_size=80e-6, element_size=400e-6,
                        film_segment=(0, 2), held_segment=(4, 5), spline=True)
        gland = Gland(R, depth=2.85e-3, width=5e-3, position=-0.25e-3)
    res = GlandMount(mesh, cases.neo_hooke(5e6, 0.45), gland).solve(steps=8)
    assert res.fit.interference == pytest.approx(res.fit.height - gland.depth, rel=1e-12)
    assert abs(sum(f[0] for f in res.wall_forces.values()) + res.anchor_force) < 1e-9 * \
        res.rod_force
    radial = sum(f[1] for f in res.wall_forces.values())
    assert radial == pytest.approx(res.hoop_force, abs=1e-4 * res.rod_force)
    assert res.groove_force > res.rod_force > 0
    # a lip touches the rod with its tip, inside its film zone; a rectangle along its whole
    # bottom, which is its film zone (so the contact reaches the zone's ends)
    assert res.rod_contact_in_film == (shape == "lip")


def test_an_imported_mesh_mounts_like_the_meshed_oring(tmp_path):
    """geometry.kind = "mesh": the O-ring written as .msh and read back is placed and mounted
    by the case path (sealehl.mount_case) with the same rod force as the mesh itself (the
    roundtrip is bit-identical: 1e-12)."""
    import sealehl
    from sealehl.geometry import write_msh
    from sealehl.models.gland_mount import GlandMount

    mesh = cases.coarse_oring_mesh()
    write_msh(mesh, tmp_path / "oring.msh")
    case = sealehl.case_from_dict({
        "geometry": {"kind": "mesh", "file": str(tmp_path / "oring.msh"),
                     "plane": "axisymmetric", "rod_radius": cases.ROD_RADIUS},
        "gland": {"depth": 0.85 * cases.CORD, "width": 1.4 * cases.CORD},
        "material": {"model": "neo-hooke", "C10": 5e6 / (4 * 1.45), "D1": 2 / (5e6 / 0.3)},
        "lubricant": {"kinematic_viscosity": 1e-4},
    })
    mounted, sealed = sealehl.mount_case(case)
    assert sealed is None
    direct = GlandMount(mesh, cases.neo_hooke(5e6, 0.45), cases.oring_gland(0.15)).solve()
    assert mounted.rod_force == pytest.approx(direct.rod_force, rel=1e-12)


def test_force_control_on_an_axisymmetric_seal_reaches_the_rod_as_load_plus_hoop_force():
    """Why a gland mounts by interference: a holder pressing an axisymmetric ring onto the
    rod with a total radial force N puts N + H on the rod, H = 2 pi int P_33 dA_0 the hoop
    force (plain Q1: exact to round-off); how much of N that is depends on the hoop stress the
    holder's travel causes (here 0.945; the rig's O-ring made axisymmetric: 0.673)."""
    from sealehl.interface import RigidContact, RigidRod, default_hard_wall
    from sealehl.models.gland_mount import hoop_force
    from sealehl.solid.holder import DofMap, Holder
    from sealehl.solid.model import SolidModel
    from sealehl.solid.system import SolidSystem
    from sealehl.solver.static import solve_static

    E, R, h = 5e6, cases.ROD_RADIUS, 1e-3
    mesh = rectangle(2e-3, h, 8, 4, y0=R)
    model = SolidModel(mesh, cases.neo_hooke(E, 0.45), plane="axisymmetric", fbar=False)
    dm = DofMap(mesh.n_nodes, holder=Holder(mesh.node_sets["held"], "force"))
    contact = RigidContact(mesh.node_sets["film"], RigidRod(y0=R),
                           default_hard_wall(E, 0.25e-3), axisymmetric=True)
    system = SolidSystem(model, dm, contact=contact)
    N = 0.05 * E * 2e-3 * 2 * np.pi * (R + h)  # 5 % of E on the held face
    u0 = np.zeros((mesh.n_nodes, 2))
    u0[:, 1] = -2.5e-6  # start touching: the C1 wall has no stiffness at zero gap
    st = solve_static(system.static_fun(lambda lam: {"normal_force": lam * N}),
                      dm.restrict(u0), steps=2, first_step=0.1, rtol=1e-12)
    aux = st[-1].aux
    f_rod = float(np.asarray(aux["contact_force"])[:, 1].sum())
    H = hoop_force(model, np.asarray(aux["u"]))
    assert f_rod - N == pytest.approx(H, abs=1e-9 * N)  # radial balance, round-off
    # the held face moves inward: compressive hoop stress, less than N reaches the rod
    assert H < 0 and 0.9 < f_rod / N < 1.0  # measured 0.945
