"""The gland of a case (``[gland]`` with an axisymmetric ``[geometry]``) and its static mount.

:func:`gland_for_case` gives the :class:`~sealehl.models.gland.Gland`; :func:`gland_mount_for_case`
the :class:`~sealehl.models.gland_mount.GlandMount` of the case's seal mesh and rubber (the
mesh placed in the groove; an impossible gland is a CaseError naming the field);
:func:`mount_case` solves it and ramps the sealed pressure
(:class:`~sealehl.models.gland_pressure.GlandPressure`); :func:`build_gland_seal` the coupled
run in the gland (:class:`~sealehl.models.gland_run.GlandSealModel`: mount, sealed pressure,
the motion with the film).
"""

from __future__ import annotations

from ..case import Case
from ..errors import CaseError
from ..models.gland_mount import GlandMount, MountedSeal
from ..models.gland_pressure import GlandPressure, PressurisedSeal
from .budget import check_mesh
from .gland_seal import build_gland_seal, gland_for_case
from .material import material_for_case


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


__all__ = ["build_gland_seal", "gland_for_case", "gland_mount_for_case", "mount_case"]
