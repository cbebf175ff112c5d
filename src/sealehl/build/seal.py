"""The coupled seal model of a case (a meshed ``[geometry]``): the :class:`SealModel`'s arguments.

The material (:mod:`.material`), the asperity contact law of the rod (:mod:`.contact`, or a
smooth penalty wall), the solid friction law of ``[friction]``, the film parameters
(:mod:`.film`), the load and the mount/rest stages of ``[load]``, the time integration of
``[dynamics]``.
"""

from __future__ import annotations

import numpy as np

from ..case import Case
from ..contact.laws import CappedWall, MeanSeparation, NoContact
from ..contact.sliding import SlidingMeanSeparation
from ..errors import CaseError
from ..geometry import Mesh
from ..interface import FRICTION_LAWS, smooth_wall
from ..materials import small_strain_moduli
from ..models.seal import SealModel
from ..models.setup import Numerics, SealSetup
from ..protocol import Load, MotionProtocol, Mount, Rest
from .contact import SLIDING_SPEED_FLOOR, contact_table_for_case, sliding_contact_for_case
from .film import film_parameters
from .material import material_for_case


def friction_law(case: Case, area_ratio, l_c: float):
    """The solid friction law of ``[friction]`` (None: frictionless), with the elastic slip
    of ABAQUS's default penalty friction: the cone is reached after an elastic slip of 0.005 x
    the contact element size ``l_c``, on every node whatever its pressure."""
    fr = case.friction
    if fr.model == "contact-area" and area_ratio is None:
        raise CaseError("friction.model = 'contact-area': needs a rough rod (A/A0 of Persson's "
                        "theory); rod.roughness = 'smooth' has no real contact area")
    if not ((fr.model == "coulomb" and fr.coefficient > 0.0) or fr.model == "contact-area"):
        return None
    slip = None if fr.tangential_stiffness is not None else (
        fr.elastic_slip if fr.elastic_slip is not None else 5e-3 * l_c)
    law = FRICTION_LAWS[fr.model]
    parameters = {key: getattr(fr, field) for key, field in law.case_parameters.items()}
    return law(**parameters, k_t=fr.tangential_stiffness, smoothing=8, elastic_slip=slip)


def _film_gap(kind, law):
    """The film sees Persson's mean separation at the capped pressure, not the penalty's
    negative gap (docs/theory/film.md, "The gap the film sees on a rough rod"); None (the 1 nm
    floor) where the cap lies below the table (a law too soft to need it)."""
    try:
        return kind(law)
    except ValueError:
        return None


def build_seal(case: Case, mesh: Mesh, motion: MotionProtocol) -> SealModel:
    """The coupled seal model of a meshed case (``mesh`` from its ``[geometry]``)."""
    material = material_for_case(case.material)
    E = small_strain_moduli(material)[2]
    g = case.geometry
    film_x = mesh.nodes[mesh.node_sets["film"], 0]
    extent = (film_x.max() - film_x.min()) * (2 * np.pi * g.y_offset
                                              if g.plane == "axisymmetric" else g.width)
    if case.load.normal_force is not None:
        p_ref = case.load.normal_force / extent  # the mean contact pressure over the film zone
    else:
        p_ref = E * case.load.squeeze / float(np.ptp(mesh.nodes[:, 1]))
    ld = case.load
    return SealModel(mesh, material, seal_setup(case, mesh, material, motion, p_ref),
                     Load(normal_force=ld.normal_force, squeeze=ld.squeeze), motion,
                     **seal_stages(case))


def seal_setup(case: Case, mesh: Mesh, material, motion: MotionProtocol,
               p_ref: float) -> SealSetup:
    """The seal's physics of a case (:class:`~sealehl.models.setup.SealSetup`): the rod's
    contact law and friction, the film (``p_ref`` the scale of its pressures [Pa]), the time
    integration."""
    g = case.geometry
    E = small_strain_moduli(material)[2]
    l_c = g.contact_element_size
    sliding = case.contact is not None and case.contact.modulus_source == "sliding"
    table = (sliding_contact_for_case(case, motion.max_speed) if sliding
             else contact_table_for_case(case))
    wall_stiffness = 100.0 * E / l_c  # the penalty scale of FE contact codes (docs/solid.md)
    film_gap = None
    if isinstance(table, NoContact):
        # smooth rod: a C-infinity penalty wall with the same stiffness, whose exponential tail
        # keeps the force-driven mount regular at first touch (the C1 hard wall has no
        # stiffness at zero gap, and Newton diverged there)
        solid_pressure, area_ratio = smooth_wall(wall_stiffness, 1e-3 * l_c), None
    elif sliding:  # p_solid(h, v): RigidContact passes each node's sliding speed
        law = table.capped(wall_stiffness, speed_floor=SLIDING_SPEED_FLOOR)
        solid_pressure, area_ratio = law, law.area_at
        film_gap = _film_gap(SlidingMeanSeparation, law)
    else:
        law = CappedWall.of(table, wall_stiffness)
        solid_pressure, area_ratio = law.pressure_at, law.area_at
        film_gap = _film_gap(MeanSeparation, law)
    friction = friction_law(case, area_ratio, l_c)
    axisym = g.plane == "axisymmetric"
    # a smoother complementarity (ab = 5e-7) keeps the coupled Newton quadratic where the film
    # ruptures at the contact edges (docs/theory/coupled.md)
    film = film_parameters(case, p_ref)._replace(smoothing=1e-3)
    stage_film, stage_velocity = None, None
    if case.load.stage_film_for(case.film.transient) == "transient":
        # the mount and rest on the transient mass-conserving film with the contact-mean seal
        # velocity (a fixed grid cannot follow the nodes as the seal is pressed on)
        stage_film = film._replace(transient=True, mass_conserving=True)
        stage_velocity = "contact-mean"
    return SealSetup(
        plane=g.plane, width=None if axisym else g.width, density=case.material.density,
        solid_pressure=solid_pressure, area_ratio=area_ratio, friction=friction,
        film=film, film_enabled=case.film.enabled,
        relative_velocity=case.film.relative_velocity,
        rho_inf=case.dynamics.rho_inf if case.dynamics.inertia else None,
        stage_film=stage_film, stage_relative_velocity=stage_velocity, film_gap=film_gap,
    )


def seal_stages(case: Case) -> dict:
    """The ``mount``, ``rest`` and ``numerics`` arguments of the seal model of a case."""
    ld = case.load
    stage_transient = case.load.stage_film_for(case.film.transient) == "transient"
    return {
        # a film without storage term at rest is singular with mass-conserving cavitation
        # (p = p_cav everywhere and the fluid fraction undetermined): mount it dry then
        "mount": Mount(steps=ld.mount_steps, time=ld.mount_time,
                    film=(ld.mount_film and case.film.enabled
                          and (stage_transient or case.film.transient
                               or case.film.cavitation == "clamp"))),
        "rest": Rest(duration=ld.rest_time),
        "numerics": Numerics(tolerance=case.solver.tolerance,
                          max_iterations=case.solver.max_iterations,
                          linear_solver=case.solver.linear_solver,
                          reuse_factorization=case.solver.reuse_factorization),
    }
