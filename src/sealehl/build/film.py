"""The film parameters of a case: ``[lubricant]`` and ``[film]`` -> :class:`FilmParameters`."""

from __future__ import annotations

from ..case import Case
from ..errors import CaseError
from ..film.flow_factors import flow_factor_model
from ..film.reynolds import FilmParameters
from .contact import psd_for_case


def film_parameters(case: Case, p_ref: float) -> FilmParameters:
    """The Reynolds-film parameters of a case; ``p_ref`` [Pa] the model's pressure scale (at
    least the edge pressures and 1 Pa). Flow factors are scaled with the rms height of the
    rod's spectrum (``[rod]``; without one, the ground-steel default)."""
    flow = flow_factor_model(case.film.flow_factors)
    roughness = 0.0
    if flow is not None:
        psd = psd_for_case(case)
        if psd is None:
            raise CaseError(f"film.flow_factors = {case.film.flow_factors!r} needs a rough rod "
                            "(its rms roughness scales the flow factors), not rod.roughness = "
                            "'smooth'")
        roughness = psd.rms_height
    return FilmParameters(
        eta=case.lubricant.eta,
        p_inlet=case.film.inlet_pressure,
        p_outlet=case.film.outlet_pressure,
        p_cav=case.film.cavitation_pressure,
        p_ref=max(p_ref, abs(case.film.inlet_pressure), abs(case.film.outlet_pressure), 1.0),
        mass_conserving=case.film.cavitation == "mass-conserving",
        transient=case.film.transient,
        flow_factors=flow,
        roughness=roughness,
    )
