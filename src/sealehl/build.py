"""The case -> model translator: :func:`build_model` turns case sections into model objects.

The rigid-pad film model (:class:`~sealehl.film.slider.SliderFilm`) or the coupled seal model
(:class:`~sealehl.coupled.SealModel`, with its mesh from :func:`mesh_for_case`); a case whose
estimated work exceeds its ``solver`` limits is refused first (:mod:`sealehl.budget`).
"""

from __future__ import annotations

import numpy as np

from .budget import check_mesh, check_work
from .case import Case
from .errors import CaseError
from .motion_from_case import motion_for_case


def check_inputs(case: Case) -> None:
    """The checks of :func:`build_model` that read the user's files or refuse a size — the work
    estimate, the motion table, the mesh, the rod's spectrum — without building the model
    (CaseError; :func:`~sealehl.simulation.run` calls it before it touches the output folder
    and starts the stationary run, then builds the model while that run starts)."""
    check_work(case)  # (reads the motion table too: case.end_time)
    if case.geometry.kind != "slider":
        from .contact.from_case import contact_table_for_case

        case.require_seal_sections()
        check_mesh(mesh_for_case(case), case)
        contact_table_for_case(case)  # (cached: the model's build reuses it)


def build_model(case: Case):
    """The model object for a case: the rigid-pad film model or the coupled seal model.

    A case whose estimated work exceeds its ``solver`` limits is refused first (CaseError)."""
    check_work(case)
    if case.geometry.kind == "slider":
        return _build_slider(case)
    case.require_seal_sections()
    return _build_seal(case)


def _film_parameters(case: Case, p_ref: float):
    from .film import reynolds as rey

    return rey.FilmParameters(
        eta=case.lubricant.eta,
        p_inlet=case.film.inlet_pressure,
        p_outlet=case.film.outlet_pressure,
        p_cav=case.film.cavitation_pressure,
        p_ref=max(p_ref, abs(case.film.inlet_pressure), abs(case.film.outlet_pressure), 1.0),
        mass_conserving=case.film.cavitation == "mass-conserving",
        transient=case.film.transient,
    )


def _build_slider(case: Case):
    from .film.slider import SliderFilm, gap_profile

    g = case.geometry
    motion = motion_for_case(case.motion)
    x = np.linspace(0.0, g.length, g.nodes)
    h0 = gap_profile(
        x, g.profile, length=g.length, h_inlet=g.h_inlet, h_outlet=g.h_outlet, h_land=g.h_land,
        h_pocket=g.h_pocket, pocket_start=g.pocket_start, pocket_end=g.pocket_end,
        step_position=g.step_position,
    )
    # Pressure scale: the hydrodynamic pressure 6 eta U L / h^2 at the largest speed (only the
    # complementarity rows use it).
    u_ref = max(motion.max_speed, abs(g.approach_velocity) * g.length / float(np.min(h0)), 1e-6)
    p_ref = 6.0 * case.lubricant.eta * u_ref * g.length / float(np.min(h0)) ** 2
    return SliderFilm(
        x, h0, motion, _film_parameters(case, p_ref), width=g.width,
        approach_velocity=g.approach_velocity,
        tolerance=case.solver.tolerance, max_iterations=case.solver.max_iterations,
    )


def mesh_for_case(case: Case):
    """The seal mesh of a case's ``[geometry]`` (gmsh; or a user's .msh file); a CaseError of
    the mesh functions names the case field (``geometry.diameter``, not ``oring_mesh``)."""
    from .case import geometry_error

    try:
        return _mesh_for_case(case)
    except CaseError as exc:
        raise geometry_error(exc, case.geometry.kind) from None


def _mesh_for_case(case: Case):
    from . import geometry as geo

    g = case.geometry
    common = {"contact_element_size": g.contact_element_size, "element_size": g.element_size,
              "growth": g.growth}
    if g.kind == "oring":
        center = g.y_offset + g.diameter / 2.0
        return geo.oring_mesh(g.diameter, contact_half_width=g.contact_half_width,
                              held_angle=g.held_angle, center_height=center,
                              contact_layers=g.contact_layers, **common)
    if g.kind == "rectangle":
        return geo.rectangle_mesh(g.length, g.height, y0=g.y_offset, **common)
    if g.kind == "lip":
        return geo.lip_mesh(g.points, film_segment=g.film_segment, held_segment=g.held_segment,
                            spline=g.spline, **common)
    return geo.read_msh(g.file, scale=g.scale)


def _build_seal(case: Case):
    from .contact import CappedWall, NoContact
    from .contact.from_case import contact_table_for_case
    from .coupled import SealModel
    from .materials import from_case as material_from_case
    from .materials import small_strain_moduli
    from .solid.rigid_contact import Coulomb, smooth_wall

    g = case.geometry
    mesh = mesh_for_case(case)
    check_mesh(mesh, case)
    material = material_from_case(case.material)
    E = small_strain_moduli(material)[2]
    l_c = g.contact_element_size
    table = contact_table_for_case(case)
    wall_stiffness = 100.0 * E / l_c  # the penalty scale of FE contact codes (docs/solid.md)
    if isinstance(table, NoContact):
        # smooth rod: a C-infinity penalty wall with the same stiffness, whose exponential tail
        # keeps the force-driven mount regular at first touch (the C1 hard wall has no
        # stiffness at zero gap, and Newton diverged there)
        solid_pressure, area_ratio = smooth_wall(wall_stiffness, 1e-3 * l_c), None
    else:
        law = CappedWall.of(table, wall_stiffness)
        solid_pressure, area_ratio = law.pressure_at, law.area_at
    fr = case.friction
    friction = None
    if fr.model == "contact-area" and area_ratio is None:
        raise CaseError("friction.model = 'contact-area' needs a rough rod (A/A0 of Persson's "
                        "theory); rod.roughness = 'smooth' has no real contact area")
    if (fr.model == "coulomb" and fr.coefficient > 0.0) or fr.model == "contact-area":
        # ABAQUS's default penalty friction: the cone is reached after an elastic slip of
        # 0.005 x the contact element size, on every node whatever its pressure
        slip = None if fr.tangential_stiffness is not None else (
            fr.elastic_slip if fr.elastic_slip is not None else 5e-3 * l_c)
        friction = Coulomb(fr.coefficient, k_t=fr.tangential_stiffness, smoothing=8,
                           elastic_slip=slip, shear_strength=fr.shear_strength)
    film_x = mesh.nodes[mesh.node_sets["film"], 0]
    axisym = g.plane == "axisymmetric"
    extent = (film_x.max() - film_x.min()) * (2 * np.pi * g.y_offset if axisym else g.width)
    if case.load.normal_force is not None:
        p_ref = case.load.normal_force / extent  # the mean contact pressure over the film zone
    else:
        p_ref = E * case.load.squeeze / float(np.ptp(mesh.nodes[:, 1]))
    return SealModel(
        mesh, material, plane=g.plane, width=None if axisym else g.width,
        density=case.material.density, solid_pressure=solid_pressure, area_ratio=area_ratio,
        friction=friction,
        # a smoother complementarity (ab = 5e-7) keeps the coupled Newton quadratic where the
        # film ruptures at the contact edges (docs/theory/coupled.md)
        film=_film_parameters(case, p_ref)._replace(smoothing=1e-3),
        film_enabled=case.film.enabled,
        relative_velocity=case.film.relative_velocity, normal_force=case.load.normal_force,
        squeeze=case.load.squeeze,
        motion=motion_for_case(case.motion),
        rho_inf=case.dynamics.rho_inf if case.dynamics.inertia else None,
        mount_steps=case.load.mount_steps, mount_time=case.load.mount_time,
        # a film without storage term at rest is singular with mass-conserving cavitation
        # (p = p_cav everywhere and the fluid fraction undetermined): mount it dry then
        mount_film=(case.load.mount_film and case.film.enabled
                    and (case.film.transient or case.film.cavitation == "clamp")),
        dwell_time=case.load.dwell_time,
        tolerance=case.solver.tolerance, max_iterations=case.solver.max_iterations,
    )
