"""The gland of a case (``[gland]`` with an axisymmetric ``[geometry]``) and its static mount.

:func:`gland_for_case` gives the :class:`~sealehl.models.gland.Gland`; :func:`gland_mount_for_case`
the :class:`~sealehl.models.gland_mount.GlandMount` of the case's seal mesh and rubber (the
mesh placed in the groove; an impossible gland is a CaseError naming the field);
:func:`mount_case` solves it and ramps the sealed pressure
(:class:`~sealehl.models.gland_pressure.GlandPressure`).
"""

from __future__ import annotations

from ..case import Case
from ..errors import CaseError
from ..models.gland import Gland
from ..models.gland_mount import GlandMount, MountedSeal
from ..models.gland_pressure import GlandPressure, PressurisedSeal
from .budget import check_mesh
from .material import material_for_case


def gland_for_case(case: Case) -> Gland:
    """The groove and rod of ``case`` (CaseError when it has no ``[gland]``)."""
    if case.gland is None:
        raise CaseError("gland: the case has no [gland] section (depth, width, position) to "
                        "mount the seal in, e.g. [gland] depth = \"4.25 mm\", width = \"7 mm\"")
    g = case.gland
    return Gland(rod_radius=case.geometry.rod_radius, depth=g.depth, width=g.width,
                 position=g.position)


def gland_mount_for_case(case: Case) -> GlandMount:
    """The static mount of the case's seal in its gland (meshes the seal)."""
    from . import mesh_for_case

    if case.material is None:
        raise CaseError("material: a seal in a [gland] needs its rubber, the [material] section")
    gland = gland_for_case(case)
    mesh = mesh_for_case(case)
    check_mesh(mesh, case)
    material = material_for_case(case.material)
    # a static mount is the relaxed state: a viscoelastic rubber's long-term (base) law
    return GlandMount(mesh, getattr(material, "base", material), gland)


def mount_case(case: Case) -> tuple[MountedSeal, PressurisedSeal | None]:
    """Mount the case's seal in its gland (static, by interference), then ramp the sealed
    pressure ``gland.pressure`` onto it (None where it is 0)."""
    steps = case.load.mount_steps if case.load is not None else 8
    mount = gland_mount_for_case(case)
    mounted = mount.solve(steps=steps)
    if not case.gland.pressure > 0:
        return mounted, None
    sealed = GlandPressure(mount, case.gland.pressure).solve(
        mounted, levels=case.gland.pressure_steps)
    return mounted, sealed


__all__ = ["gland_for_case", "gland_mount_for_case", "mount_case"]
