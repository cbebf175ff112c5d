"""Static verification of the FE solid against analytic solutions and an independent FE code."""

from __future__ import annotations

import numpy as np
import pytest

from sealehl.interface import Coulomb, RigidContact, RigidRod, default_hard_wall
from sealehl.materials.hyperelastic import make_hyperelastic
from sealehl.solid.holder import DofMap, Holder
from sealehl.solid.model import SolidModel
from sealehl.solid.system import SolidSystem
from sealehl.solver.static import solve_static
from sealehl.validation import solid as cases
from sealehl.validation._solid_meshes import rectangle


def neo_hooke(E, nu):
    G = E / (2 * (1 + nu))
    K = E / (3 * (1 - 2 * nu))
    return make_hyperelastic("neo-hooke", C10=G / 2, D1=2 / K)


def test_axisymmetric_thick_cylinder_matches_lame():
    err = cases.lame_axisymmetric_error()
    # 16 Q1 elements through the wall, p = 1e-4 E (geometric nonlinearity ~1e-4): 0.5 %
    assert err < 5e-3


def test_fbar_removes_volumetric_locking():
    ratio_fbar = cases.locking_ratio(fbar=True)
    ratio_q1 = cases.locking_ratio(fbar=False)
    # nu = 0.4999 plane strain ring, 8x8 mesh: F-bar within 1 % of Lame, plain Q1 locks (>50 % off)
    assert ratio_fbar == pytest.approx(1.0, abs=1e-2)
    assert ratio_q1 < 0.5


@pytest.mark.slow  # ~10-15 s: contact Newton on a graded mesh
def test_hertz_line_contact():
    b_ratio, p_ratio, force_ratio = cases.hertz_ratios()
    # b/R = 0.06, contact cells b/15: half-width and peak pressure within 5 % of Hertz
    assert b_ratio == pytest.approx(1.0, abs=0.05)
    assert p_ratio == pytest.approx(1.0, abs=0.05)
    # force balance between holder load and contact forces is exact (self-consistency)
    assert force_ratio == pytest.approx(1.0, abs=1e-8)


@pytest.mark.slow  # ~10-15 s: contact Newton on a graded mesh
def test_oring_squeeze_matches_lindley():
    eps, ratio = cases.lindley_ratios()
    sel = (eps >= 0.05 - 1e-9) & (eps <= 0.2 + 1e-9)
    assert sel.sum() >= 3
    # Lindley's empirical fit, with the plane-strain modulus E/(1 - nu^2): within 15 %
    assert np.all(np.abs(ratio[sel] - 1.0) < 0.15), dict(zip(eps[sel], ratio[sel]))


@pytest.mark.slow  # ~10-15 s: contact Newton on a graded mesh
def test_friction_is_the_holder_reaction_and_slips_at_mu():
    """Block pressed on the rod by the holder, rod slides: stick, then sliding at mu N."""
    E, nu, mu = 5e6, 0.45, 0.3
    mesh = rectangle(2e-3, 1e-3, 8, 4)
    model = SolidModel(mesh, neo_hooke(E, nu), width=0.01)
    dm = DofMap(mesh.n_nodes, holder=Holder(mesh.node_sets["held"], "force"))
    contact = RigidContact(mesh.node_sets["film"], RigidRod(),
                           default_hard_wall(E, 0.25e-3),
                           friction=Coulomb(mu=mu, k_t=100 * E / 0.25e-3), width=0.01)
    system = SolidSystem(model, dm, contact=contact)
    N = 0.05 * E * 2e-3 * 0.01  # mean pressure 5 % of E
    u0 = np.zeros((mesh.n_nodes, 2))
    u0[:, 1] = -2.5e-6  # start touching: the C1 wall has no stiffness at zero gap
    steps = solve_static(system.static_fun(lambda lam: {"normal_force": lam * N}),
                         dm.restrict(u0), steps=2, first_step=0.1)
    z, cstate = steps[-1].z, steps[-1].aux["contact_state"]
    frictions = []
    for s_rod in (5e-9, 5e-4):  # tiny: all stick; 10x the shear deflection: gross slip
        fun = system.static_fun(lambda lam, s=s_rod: {"normal_force": N, "s_rod": lam * s},
                                cstate=cstate)
        st = solve_static(fun, z, steps=4)
        aux = st[-1].aux
        rx, ry = system.reactions(aux)
        fx = float(np.asarray(aux["contact_force"])[:, 0].sum())
        # static equilibrium: the holder's x reaction balances the friction force exactly
        assert rx + fx == pytest.approx(0.0, abs=1e-8 * N)
        assert ry == pytest.approx(-N, rel=1e-8)
        frictions.append(fx)
    # the rod moves +x and drags the seal along: friction on the seal points +x
    assert 0 < frictions[0] < 0.5 * mu * N  # partial/elastic stick
    assert frictions[1] == pytest.approx(mu * N, rel=1e-6)  # gross slip: Coulomb limit


def test_felupe_gives_the_same_reaction_force():
    pytest.importorskip("felupe")
    ours, theirs = cases.felupe_reaction_forces()
    # same mesh, same plain-Q1 elements, same energy, same BCs: only solver tolerances differ
    assert ours == pytest.approx(theirs, rel=1e-6)


@pytest.mark.slow  # ~10 s
def test_paper_rig_mounting_on_gmsh_oring():
    """The rig: 5 mm NBR cord, 31.1 N over w = 40 mm, held top (fixed in x), Mooney-Rivlin."""
    from sealehl.geometry.oring import oring_mesh

    mesh = oring_mesh(5e-3, contact_element_size=50e-6, element_size=0.4e-3,
                      contact_half_width=1.25e-3, contact_layers=4)
    mat = make_hyperelastic("mooney-rivlin", C10=-0.0416e6, C01=1.62e6, D1=0.0257e-6)
    G, K = mat.small_strain_shear_modulus, mat.bulk_modulus
    E, nu = 9 * K * G / (3 * K + G), (3 * K - 2 * G) / (2 * (3 * K + G))
    w, N, R = 0.04, 31.1, 2.5e-3
    model = SolidModel(mesh, mat, width=w)
    dm = DofMap(mesh.n_nodes, holder=Holder(mesh.node_sets["held"], "force"))
    contact = RigidContact(mesh.node_sets["film"], RigidRod(), default_hard_wall(E, 50e-6),
                           width=w)
    system = SolidSystem(model, dm, contact=contact)
    u0 = np.zeros((mesh.n_nodes, 2))
    u0[:, 1] = -0.5e-6  # start touching (the C1 wall has no stiffness at zero gap)
    st = solve_static(system.static_fun(lambda lam: {"normal_force": lam * N}),
                      dm.restrict(u0), steps=4, first_step=0.02)
    aux = st[-1].aux
    f = np.asarray(aux["contact_force"])
    x = np.asarray(model.positions(aux["u"], contact.nodes))
    p = f[:, 1] / np.asarray(contact.nodal_areas(x))
    rx, ry = system.reactions(aux)
    # self-consistency: holder load = contact force; frictionless: no x reaction (no sway)
    assert f[:, 1].sum() == pytest.approx(N, rel=1e-8)
    assert ry == pytest.approx(-N, rel=1e-10)
    assert abs(rx) < 1e-9 * N
    Es = E / (1 - nu**2)
    wl = N / w
    p0 = np.sqrt(wl * Es / (np.pi * R))
    # b/R ~ 0.18 and a held top: Hertz is a loose reference here (measured: 1 %); 10 %
    assert p.max() == pytest.approx(p0, rel=0.1)
