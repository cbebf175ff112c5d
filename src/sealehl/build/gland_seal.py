"""The coupled run of a case's seal in its ``[gland]``: :func:`gland_for_case` (the groove and
rod of the case) and :func:`build_gland_seal` (the :class:`~sealehl.models.gland_run.GlandSealModel`:
mount, sealed pressure, the motion with the film). The static mount is :mod:`.gland`.
"""

from __future__ import annotations

from ..case import Case
from ..errors import CaseError
from ..models.gland import Gland
from .material import material_for_case


def gland_for_case(case: Case) -> Gland:
    """The groove and rod of ``case`` (CaseError when it has no ``[gland]``)."""
    if case.gland is None:
        raise CaseError("gland: the case has no [gland] section (depth, width, position) to "
                        "mount the seal in, e.g. [gland] depth = \"4.25 mm\", width = \"7 mm\"")
    g = case.gland
    return Gland(rod_radius=case.geometry.rod_radius, depth=g.depth, width=g.width,
                 position=g.position)


def build_gland_seal(case: Case, mesh, motion):
    """The coupled model of the case's seal in its gland (``mesh`` from its ``[geometry]``):
    the rod's contact, friction and film of the case (:func:`sealehl.build.seal.seal_setup`),
    the groove's walls, the mount by interference, then ``gland.pressure`` and the motion.
    CaseError for an impossible gland or a gland case the coupled run cannot take."""
    from ..models.gland import place_in_gland  # (JAX: lazy)
    from ..models.gland_run import GlandSealModel
    from ..models.seal_scales import small_strain_E
    from .seal import seal_setup, seal_stages

    if not case.gland.pressure > 0:
        raise CaseError(
            "gland.pressure = 0 Pa: the coupled run in a gland needs a sealed pressure (the "
            "frictionless groove holds the seal axially only by the pressure pushing it onto "
            "the outlet flank); give one, e.g. gland.pressure = \"1 MPa\", or mount the seal "
            "statically with `sealehl mount CASE`")
    gland = gland_for_case(case)
    material = material_for_case(case.material)
    fit = place_in_gland(mesh, gland)[1]  # (CaseError for an impossible gland)
    # the film's pressure scale: the contact pressure the interference makes, or the sealed one
    p_ref = max(small_strain_E(material) * fit.squeeze_ratio, case.gland.pressure)
    return GlandSealModel(mesh, material, gland,
                          seal_setup(case, mesh, material, motion, p_ref), motion,
                          pressure=case.gland.pressure,
                          pressure_steps=case.gland.pressure_steps, **seal_stages(case))


__all__ = ["build_gland_seal", "gland_for_case"]
