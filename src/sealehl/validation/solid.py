"""Verification of the FE solid: Lame (axisymmetric), locking, Hertz, Lindley, FElupe.

Each function builds a small model, solves it and returns the compared numbers; the registered
cases wrap them into :class:`~sealehl.validation.Check` objects with their tolerances.
"""

from __future__ import annotations

from functools import cache

import numpy as np

from ..interface import RigidContact, RigidRod, default_hard_wall
from ..materials.hyperelastic import make_hyperelastic
from ..solid.holder import DofMap, Holder
from ..solid.model import SolidModel
from ..solid.system import SolidSystem
from ..solver.static import solve_static
from . import Check, verification_case
from ._solid_meshes import quarter_annulus, quarter_disk, rectangle


def _neo_hooke(E: float, nu: float):
    G = E / (2 * (1 + nu))
    K = E / (3 * (1 - 2 * nu))
    return make_hyperelastic("neo-hooke", C10=G / 2, D1=2 / K)


def lame_displacement(r, a, b, p, E, nu):
    """Radial displacement of a thick cylinder (plane strain / long), internal pressure p [Pa].

    u_r = (1 + nu) p a^2 / (E (b^2 - a^2)) [(1 - 2 nu) r + b^2 / r] (Timoshenko & Goodier).
    """
    return (1 + nu) * p * a * a / (E * (b * b - a * a)) * ((1 - 2 * nu) * r + b * b / r)


@cache
def lame_axisymmetric_error() -> float:
    """Max |u_r - Lame| / max u_r, axisymmetric cylinder a = 1, b = 2 m, axially restrained."""
    E, nu, a, b = 1e6, 0.3, 1.0, 2.0
    mesh = rectangle(0.25, b - a, 2, 16, y0=a)
    model = SolidModel(mesh, _neo_hooke(E, nu), plane="axisymmetric")
    dm = DofMap(mesh.n_nodes, fixed=[(mesh.node_sets["left"], 0), (mesh.node_sets["right"], 0)])
    bot = mesh.node_sets["bottom"]
    system = SolidSystem(model, dm, pressure_edges=np.stack([bot[:-1], bot[1:]], axis=1))
    p = 1e-4 * E
    st = solve_static(system.static_fun(lambda lam: {"pressure": lam * p}), np.zeros(dm.n_eq),
                      steps=1)
    u = np.asarray(st[-1].aux["u"])
    ex = lame_displacement(mesh.nodes[:, 1], a, b, p, E, nu)
    return float(np.max(np.abs(u[:, 1] - ex)) / np.max(np.abs(ex)))


@cache
def locking_ratio(fbar: bool) -> float:
    """Mean inner-surface u_r / Lame for a nu = 0.4999 plane-strain quarter ring (8x8 Q1)."""
    E, nu, a, b = 1e6, 0.4999, 1.0, 2.0
    mesh = quarter_annulus(a, b, 8, 8)
    model = SolidModel(mesh, _neo_hooke(E, nu), fbar=fbar)
    dm = DofMap(mesh.n_nodes, fixed=[(mesh.node_sets["xaxis"], 1), (mesh.node_sets["yaxis"], 0)])
    system = SolidSystem(model, dm, pressure_edges=mesh.edge_sets["inner"])
    p = 1e-4 * E
    st = solve_static(system.static_fun(lambda lam: {"pressure": lam * p}), np.zeros(dm.n_eq),
                      steps=1)
    u = np.asarray(st[-1].aux["u"])
    inner = mesh.node_sets["inner"]
    X = mesh.nodes[inner]
    ur = np.sum(u[inner] * X, axis=1) / np.hypot(*X.T)
    return float(np.mean(ur) / lame_displacement(a, a, b, p, E, nu))


def _disk_system(R, E, nu, h, fine_extent, ratio, mode):
    mesh = quarter_disk(R, fine_size=h, fine_extent=fine_extent, ratio=ratio)
    model = SolidModel(mesh, _neo_hooke(E, nu))
    dm = DofMap(mesh.n_nodes, fixed=[(mesh.node_sets["symmetry"], 0)],
                holder=Holder(mesh.node_sets["held"], mode, fix_x=False))
    contact = RigidContact(mesh.node_sets["film"], RigidRod(), default_hard_wall(E, h))
    return mesh, model, SolidSystem(model, dm, contact=contact), contact


@cache
def hertz_ratios() -> tuple[float, float, float]:
    """(b/b_Hertz, p_max/p0_Hertz, contact force/holder load) for a cylinder on a flat.

    Quarter model (symmetry at x = 0 and at the mid-plane, held by a force-driven holder free
    in x), R = 1 mm, E = 1 MPa, nu = 0.45, load for b/R = 0.06. Plane strain Hertz with
    E* = E/(1 - nu^2). b from the second moment of the nodal forces (elliptic p: <x^2> = b^2/4).
    """
    E, nu, R = 1e6, 0.45, 1e-3
    Es = E / (1 - nu**2)
    b = 0.06 * R
    w = np.pi * Es * b * b / (4 * R)  # line load of the whole cylinder [N/m]
    p0 = 2 * w / (np.pi * b)
    h = b / 15
    mesh, model, system, contact = _disk_system(R, E, nu, h, 1.5 * b, 1.3, "force")
    # start touching: the C1 wall has no stiffness at zero gap, so a force-driven body resting
    # on it would be singular; translate it into the wall by the onset length l = h/100
    u0 = np.zeros((mesh.n_nodes, 2))
    u0[:, 1] = -1e-2 * h
    st = solve_static(system.static_fun(lambda lam: {"normal_force": lam * w / 2}),
                      system.dofmap.restrict(u0), steps=2, first_step=0.05)
    aux = st[-1].aux
    f = np.asarray(aux["contact_force"])[:, 1]
    x = np.asarray(model.positions(aux["u"], contact.nodes))
    A = np.asarray(contact.nodal_areas(x))
    b_fe = 2.0 * np.sqrt(np.sum(f * x[:, 0] ** 2) / np.sum(f))
    p_max = float(np.max(f / A))
    return float(b_fe / b), p_max / p0, float(np.sum(f) / (w / 2))


@cache
def lindley_ratios() -> tuple[np.ndarray, np.ndarray]:
    """(squeeze eps, F_FE / F_Lindley) for a cord between two frictionless plates, eps to 0.2.

    Quarter model, nearly incompressible neo-Hooke (K = 1000 G), displacement-driven mid-plane.
    Lindley (1967): f = E' d (1.25 eps^1.5 + 50 eps^6) per length, taken with the plane-strain
    modulus E' = E/(1 - nu^2) (= 4G for incompressible rubber; see docs/solid.md).
    """
    G = 1e6
    K = 1000 * G
    E = 9 * K * G / (3 * K + G)
    nu = (3 * K - 2 * G) / (2 * (3 * K + G))
    R = 1e-3
    d = 2 * R
    h = 0.04 * R
    _, _, system, _ = _disk_system(R, E, nu, h, 0.5 * R, 1.4, "displacement")
    eps_max = 0.2
    st = solve_static(
        system.static_fun(lambda lam: {"holder_displacement": -lam * eps_max * d / 2}),
        np.zeros(system.dofmap.n_eq), steps=8, first_step=0.01)
    eps = np.array([s.load * eps_max for s in st])
    f = np.array([2 * float(np.asarray(s.aux["contact_force"])[:, 1].sum()) for s in st])
    Ep = E / (1 - nu**2)
    return eps, f / (Ep * d * (1.25 * eps**1.5 + 50 * eps**6))


@cache
def felupe_reaction_forces() -> tuple[float, float]:
    """Holder reaction of a coarse O-ring (gmsh), plain Q1, neo-Hooke: sealehl vs FElupe.

    BCs: film nodes clamped, held nodes moved by -0.1 mm in y (fixed in x), plane strain.
    """
    import felupe as fem

    from ..geometry.oring import oring_mesh

    mesh = oring_mesh(5e-3, contact_element_size=0.15e-3, element_size=0.6e-3,
                      contact_half_width=1.0e-3, contact_layers=2)
    E, nu, delta = 5e6, 0.45, 1e-4
    mat = _neo_hooke(E, nu)
    G, K = mat.small_strain_shear_modulus, mat.bulk_modulus
    film, held = mesh.node_sets["film"], mesh.node_sets["held"]
    model = SolidModel(mesh, mat, fbar=False)
    dm = DofMap(mesh.n_nodes, fixed=[(film, 0), (film, 1)],
                holder=Holder(held, "displacement"))
    system = SolidSystem(model, dm)
    st = solve_static(system.static_fun(lambda lam: {"holder_displacement": -lam * delta}),
                      np.zeros(dm.n_eq), steps=4, rtol=1e-12)
    ours = system.reactions(st[-1].aux)[1]

    fm = fem.Mesh(mesh.nodes, mesh.cells, "quad")
    field = fem.FieldContainer([fem.FieldPlaneStrain(fem.RegionQuad(fm), dim=2)])
    is_film = np.zeros(mesh.n_nodes, bool)
    is_film[film] = True
    is_held = np.zeros(mesh.n_nodes, bool)
    is_held[held] = True
    bounds = {
        "film": fem.Boundary(field[0], mask=is_film),
        "held_x": fem.Boundary(field[0], mask=is_held, skip=(False, True)),
        "held_y": fem.Boundary(field[0], mask=is_held, skip=(True, False)),
    }
    solid = fem.SolidBody(fem.NeoHooke(mu=G, bulk=K), field)
    step = fem.Step(items=[solid], ramp={bounds["held_y"]: -delta * np.linspace(0, 1, 5)[1:]},
                    boundaries=bounds)
    fem.Job(steps=[step]).evaluate(tol=1e-12, verbose=0)
    forces = solid.assemble.vector(field)
    theirs = float(fem.tools.force(field, forces, bounds["held_y"])[1])
    return float(ours), theirs


@verification_case("solid-lame-axisymmetric")
def _case_lame() -> Check:
    return Check("solid-lame-axisymmetric", lame_axisymmetric_error(), 0.0, 5e-3,
                 description="axisymmetric thick cylinder, internal pressure: max |u_r - Lame| "
                             "/ max u_r (16 Q1 through the wall)")


@verification_case("solid-locking-fbar")
def _case_locking() -> list[Check]:
    return [
        Check("solid-locking-fbar", locking_ratio(True), 1.0, 1e-2,
              description="nu = 0.4999 plane-strain ring, F-bar: inner u_r / Lame"),
        Check("solid-locking-q1-locks", locking_ratio(False), 0.5, 0.0,
              passed=locking_ratio(False) < 0.5,
              description="same ring, plain Q1: u_r / Lame must be < 0.5 (volumetric locking)"),
    ]


@verification_case("solid-hertz-line-contact")
def _case_hertz() -> list[Check]:
    b, p, _ = hertz_ratios()
    return [
        Check("solid-hertz-half-width", b, 1.0, 0.05, relative=True,
              description="cylinder on a rigid flat, b/R = 0.06: contact half-width / Hertz"),
        Check("solid-hertz-peak-pressure", p, 1.0, 0.05, relative=True,
              description="same: peak nodal pressure / Hertz p0"),
    ]


@verification_case("solid-oring-lindley")
def _case_lindley() -> Check:
    eps, ratio = lindley_ratios()
    sel = (eps >= 0.05 - 1e-9) & (eps <= 0.2 + 1e-9)
    worst = float(ratio[sel][np.argmax(np.abs(ratio[sel] - 1.0))])
    return Check("solid-oring-lindley", worst, 1.0, 0.15, relative=True,
                 description="cord between flat plates, 5-20 % squeeze: worst F / Lindley "
                             "(plane-strain modulus)")
