"""The one table of output variables: name, units, long name and the models that provide each.

A model hands the recorder its scalars (``model.outputs(state, t)``) and its profiles along the
film nodes (``model.profiles(state, t)``) by these names; the recorder gives each variable of
the results Dataset its ``units`` and ``long_name`` from :data:`VARIABLES`, and the writers
name the ``timeseries.csv`` columns after the units. A new output variable touches the model
that computes it and this table (:func:`register`, or an entry below), nothing else.

The providers: ``"seal"`` (the FE seal model), ``"rigid pad"`` (:class:`~sealehl.models.slider.SliderFilm`),
``"recorder"`` (the stepper's own records: step size, Newton iterations, output times) and
``"cycles"`` (the strokes and cycles of a stroke motion, :mod:`sealehl.cycles`).
"""

from __future__ import annotations

from typing import NamedTuple


class OutputVariable(NamedTuple):
    """One output variable of the results Dataset (SI units)."""

    units: str
    long_name: str
    #: the models whose outputs or profiles hold it ("seal", "rigid pad", "recorder", ...)
    models: tuple[str, ...] = ()


_BOTH = ("seal", "rigid pad")
_SEAL = ("seal",)
_REC = ("recorder",)
_CYC = ("cycles",)

#: Every recorded variable by name (SI); profiles also as ``frame_<name>`` (:data:`FRAME_PREFIX`).
VARIABLES: dict[str, OutputVariable] = {
    "rod_velocity": OutputVariable(
        "m/s", "rod surface velocity along +x at the end of the step", _BOTH),
    "seal_velocity": OutputVariable(
        "m/s", "mean x-velocity of the contact nodes over the step (Eq. 15)", _BOTH),
    "relative_velocity": OutputVariable(
        "m/s", "rod minus seal velocity, both means over the step (may "
        + "exceed rod_velocity while accelerating)", _BOTH),
    "holder_displacement": OutputVariable(
        "m", "displacement of the rigid holder normal to the rod (y)", _SEAL),
    "friction_force": OutputVariable(
        "N", "tangential force of the rod on the seal along +x (solid + fluid)", _BOTH),
    "friction_force_solid": OutputVariable(
        "N", "solid (asperity) part of the friction force", _SEAL),
    "friction_force_fluid": OutputVariable("N", "fluid shear part of the friction force", _BOTH),
    "normal_force_solid": OutputVariable("N", "normal force carried by asperity contact", _SEAL),
    "normal_force_fluid": OutputVariable(
        "N", "normal force carried by the film pressure (gauge)", _BOTH),
    "inertia_force_normal": OutputVariable(
        "N", "the seal's inertia force normal to the rod (y); solid + "
        + "fluid - inertia = the holder load", _SEAL),
    "min_film_thickness": OutputVariable("m", "smallest gap over the film zone", _BOTH),
    "flow_rate": OutputVariable(
        "m^3/s", "lubricant flow through the outlet (x-max) edge, along +x", _BOTH),
    "flow_rate_inlet": OutputVariable(
        "m^3/s", "lubricant flow through the inlet (x-min) edge, along +x", _BOTH),
    "stored_volume": OutputVariable("m^3", "lubricant volume held in the film zone", _BOTH),
    "air_side_oil": OutputVariable(
        "m^3", "oil outside the air-side (x-max) edge: the layer on the rod and the meniscus "
        "(film.outlet_supply = 'rod')", _SEAL),
    "min_fluid_fraction": OutputVariable(
        "1", "smallest fluid fraction theta over the film nodes (0 <= theta <= 1)", _SEAL),
    "max_fluid_fraction": OutputVariable(
        "1", "largest fluid fraction theta over the film nodes", _SEAL),
    "time_step": OutputVariable("s", "size of the step that ended at this time", _REC),
    "newton_iterations": OutputVariable(
        "1", "Newton iterations of that step (with solver.reuse_factorization: their "
        "equivalents, the factorized iterates plus a fifth of the others, rounded up)", _REC),
    "snapshot_time": OutputVariable("s", "time of the snapshot", _REC),
    "x": OutputVariable("m", "x-position of the film node", _BOTH),
    "film_thickness": OutputVariable("m", "gap between seal and rod", _BOTH),
    "fluid_pressure": OutputVariable("Pa", "film pressure (gauge)", _BOTH),
    "solid_pressure": OutputVariable("Pa", "nominal asperity contact pressure", _SEAL),
    "fluid_shear": OutputVariable("Pa", "fluid shear stress on the seal along +x", _BOTH),
    "solid_shear": OutputVariable("Pa", "solid shear stress on the seal along +x", _SEAL),
    "contact_area_ratio": OutputVariable("1", "real over nominal contact area A/A0", _SEAL),
    "fluid_fraction": OutputVariable(
        "1", "fraction of the gap filled with liquid (theta)", _BOTH),
    "frame_time": OutputVariable("s", "time of the animation frame", _REC),
    # stroke motions (sealehl.cycles): over time, and per cycle and stroke
    "leaked_volume": OutputVariable(
        "m^3", "oil that crossed the air-side (x-max) edge since t = 0, positive out (stroke "
        "motions)", _CYC),
    "pressure_side_volume": OutputVariable(
        "m^3", "oil drawn in through the pressure-side (x-min) edge since t = 0 (stroke motions)", _CYC),
    "volume_carried_out": OutputVariable(
        "m^3", "oil carried out through the air-side edge in the cycle's outstroke and its dwell", _CYC),
    "volume_carried_back": OutputVariable(
        "m^3", "oil carried back in through the air-side edge in the cycle's instroke and its "
        "dwell", _CYC),
    "leakage": OutputVariable(
        "m^3", "net oil lost to the air side in the cycle: carried out - carried back", _CYC),
    "volume_from_pressure_side": OutputVariable(
        "m^3", "oil drawn from the pressure side in the cycle", _CYC),
    "stored_volume_change": OutputVariable(
        "m^3", "change of the oil held in the film zone over the cycle", _CYC),
    "transported_film_thickness": OutputVariable(
        "m", "oil carried through the air-side edge in the stroke per rod area swept (stroke x "
        "film width)", _CYC),
    "stroke_friction_mean": OutputVariable(
        "N", "time mean of the friction force while the rod moves in the stroke (along +x)", _CYC),
    "stroke_friction_peak": OutputVariable(
        "N", "friction force of the largest magnitude in the stroke and its dwell (e.g. the "
        "breakaway at the reversal)", _CYC),
    "stroke_min_film_thickness": OutputVariable(
        "m", "smallest gap in the stroke and its dwell", _CYC),
}

#: The profile variables (over ``node``) among :data:`VARIABLES`.
PROFILE_VARIABLES = ("x", "film_thickness", "fluid_pressure", "solid_pressure", "fluid_shear",
                     "solid_shear", "contact_area_ratio", "fluid_fraction")
#: Prefix of the profile variables recorded at animation frames (``frame_fluid_pressure``, ...).
FRAME_PREFIX = "frame_"


def _frame_twin(var: OutputVariable) -> OutputVariable:
    return var._replace(long_name=var.long_name + " (animation frame)")


VARIABLES.update({FRAME_PREFIX + k: _frame_twin(VARIABLES[k]) for k in PROFILE_VARIABLES})


def register(name: str, units: str, long_name: str, models: tuple[str, ...] = (), *,
             profile: bool = False) -> None:
    """Add the output variable ``name`` to :data:`VARIABLES`; a profile (over ``node``) gets
    its animation-frame twin ``frame_<name>`` too."""
    VARIABLES[name] = OutputVariable(units, long_name, tuple(models))
    if profile:
        VARIABLES[FRAME_PREFIX + name] = _frame_twin(VARIABLES[name])
