"""The film parameters of a case: ``[lubricant]`` and ``[film]`` -> :class:`FilmParameters`."""

from __future__ import annotations

from ..case import Case
from ..contact.laws import NoContact
from ..errors import CaseError
from ..film.flow_factors import FlowFactorFactory, FlowFactorInputs, build_flow_factors
from ..film.flow_factors import flow_factor_model as registry_entry
from ..film.reynolds import FilmParameters
from ..table_cache import table_store
from .contact import contact_table_for_case, psd_for_case


def film_parameters(case: Case, p_ref: float) -> FilmParameters:
    """The Reynolds-film parameters of a case; ``p_ref`` [Pa] the model's pressure scale (at
    least the edge pressures and 1 Pa). Flow factors are scaled with the rms height of the
    rod's spectrum (``[rod]``; without one, the ground-steel default); a model built from the
    case (a factory: ``"patir-cheng"`` at ``film.surface_pattern``, ``"persson"`` from the
    spectrum and the Persson contact table at rest) is built here. A seal in a ``[gland]``
    has the sealed pressure ``gland.pressure`` as its pressure-side (inlet) edge pressure."""
    flow, roughness = flow_factors_for_case(case)
    gland = getattr(case, "gland", None)
    p_inlet = gland.pressure if gland is not None and gland.pressure > 0 else \
        case.film.inlet_pressure
    return FilmParameters(
        eta=case.lubricant.eta,
        p_inlet=p_inlet,
        p_outlet=case.film.outlet_pressure,
        p_cav=case.film.cavitation_pressure,
        p_ref=max(p_ref, abs(p_inlet), abs(case.film.outlet_pressure), 1.0),
        mass_conserving=case.film.cavitation == "mass-conserving",
        transient=case.film.transient,
        couette_gap=case.film.couette_gap,
        conductance=case.film.conductance,
        outlet_supply=case.film.outlet_supply,
        flow_factors=flow,
        roughness=roughness,
    )


def flow_factors_for_case(case: Case, base_dir=None):
    """(model or None, σ [m]): the case's flow-factor model and the rod's rms roughness it is
    scaled with (0 for ``film.flow_factors = "none"``). A factory may keep its tables on disk
    (:func:`sealehl.table_cache.table_store`)."""
    name = case.film.flow_factors
    entry = registry_entry(name)
    if entry is None:
        return None, 0.0
    psd = psd_for_case(case, base_dir)
    if psd is None:
        raise CaseError(f"film.flow_factors = {name!r}: needs a rough rod (its rms roughness "
                        "scales the flow factors), not rod.roughness = 'smooth'")
    contact = None
    if isinstance(entry, FlowFactorFactory) and entry.needs_contact:
        try:
            contact = contact_table_for_case(case, base_dir)
        except CaseError as exc:
            raise CaseError(f"film.flow_factors = {name!r} builds the flow factors from "
                            f"Persson's contact of the rod with the seal: {exc}") from None
        if isinstance(contact, NoContact):
            raise CaseError(f"film.flow_factors = {name!r} builds the flow factors from "
                            "Persson's contact area: it needs contact.model = 'persson' (got "
                            "'none')")
    inputs = FlowFactorInputs(sigma=psd.rms_height, surface_pattern=case.film.surface_pattern,
                              psd=psd, contact=contact, store=table_store())
    try:
        return build_flow_factors(name, inputs), psd.rms_height
    except ValueError as exc:
        raise CaseError(f"film.flow_factors = {name!r}: {exc}") from None
