"""The material of a case: the ``[material]`` section -> a hyperelastic or viscoelastic law."""

from __future__ import annotations

from ..case import Material
from ..materials import law
from ..materials.hyperelastic import Hyperelastic, make_hyperelastic
from ..materials.library import PRONY_SETS
from ..materials.viscoelastic import Viscoelastic, make_viscoelastic


def material_for_case(section: Material) -> Hyperelastic | Viscoelastic:
    """Build the material of a case ``[material]`` section (:class:`sealehl.case.Material`).

    Returns a :class:`Hyperelastic` when ``prony = "none"``, else a :class:`Viscoelastic` whose
    base law is the section's hyperelastic law (long-term response): ``prony = "nbr70"`` takes
    the bundled NBR 70 Prony series, a table of [g, tau] pairs takes those terms.
    """
    names = tuple(law(section.model).parameters)
    params = {k: getattr(section, k) for k in names if getattr(section, k) is not None}
    base = make_hyperelastic(section.model, **params)
    prony = section.prony
    if isinstance(prony, str):
        if prony == "none":
            return base
        g, tau = PRONY_SETS[prony]()
        return make_viscoelastic(base, g, tau, name=prony)
    g = [p[0] for p in prony]
    tau = [p[1] for p in prony]
    return make_viscoelastic(base, g, tau, name="table")
