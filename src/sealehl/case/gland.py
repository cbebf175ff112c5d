"""The ``[gland]`` section: the groove an axisymmetric rod seal is mounted in (docs/gland.md).

The groove's bottom lies ``depth`` above the rod radius (``geometry.rod_radius``), its flanks
``width`` apart around ``position``. The seal is placed on the groove bottom and mounted by
interference: its radial height minus ``depth``. What needs the seal's mesh (the interference,
the fit in the groove) is checked when the model is built
(:func:`sealehl.models.gland.check_fit`); what the case alone tells is checked here and in
:func:`check_gland_case`.
"""

from __future__ import annotations

from pydantic import Field

from .quantities import Coordinate, Length, Pressure, Section


class Gland(Section):
    """A rectangular groove in the housing around the rod (frictionless walls)."""

    depth: Length = Field(description='radial depth: groove-bottom radius - rod radius, e.g. '
                          '"4.25 mm"; below the seal\'s radial height by the interference')
    width: Length = Field(description='axial width between the flanks, e.g. "7 mm"; at least '
                          "the seal's axial length")
    position: Coordinate = Field(0.0, description="axial position of the groove's centre (the "
                                 "pressure-side flank at position - width / 2)")
    pressure: Pressure = Field(0.0, ge=0.0, description='sealed (gauge) pressure on the x-min '
                               'side, ramped after the mount, e.g. "10 MPa"; the film\'s '
                               "inlet pressure too; atmospheric (0) on the other side")
    pressure_steps: int = Field(8, ge=1, le=1000, description="equal steps of the pressure ramp")


def check_gland_case(case) -> None:
    """ValueError naming the field for a case whose [gland] contradicts its other sections: a
    gland holds a meshed axisymmetric seal, mounted by interference, not by [load]'s force or
    squeeze (a case without a gland needs one of them)."""
    gland, load, geometry = case.gland, case.load, case.geometry
    if gland is None:
        if load is not None and load.normal_force is None and load.squeeze is None:
            raise ValueError('load: give exactly one of normal_force (e.g. "31.1 N") or squeeze '
                             '(e.g. "0.5 mm"), or mount the seal in a [gland]')
        return
    if geometry.kind == "slider" or geometry.plane != "axisymmetric":
        raise ValueError(
            "gland: a gland holds an axisymmetric seal: needs a meshed [geometry] with plane = "
            f"\"axisymmetric\" and its rod_radius (got kind = {geometry.kind!r}"
            + ("" if geometry.kind == "slider" else f", plane = {geometry.plane!r}") + ")")
    if load is not None and load.normal_force is not None:
        raise ValueError(
            f"load.normal_force = {load.normal_force:g} N: a seal in a [gland] is mounted by "
            "interference (its radial height against gland.depth), not by a force: on an "
            "axisymmetric seal a radial force is not what reaches the rod (the hoop stress "
            "carries part of it, docs/gland.md); remove load.normal_force")
    p_in = case.film.inlet_pressure
    if gland.pressure > 0 and p_in not in (0.0, gland.pressure):
        raise ValueError(
            f"film.inlet_pressure = {p_in:g} Pa and gland.pressure = {gland.pressure:g} Pa: the "
            "sealed pressure is the film's pressure-side edge pressure; give it once, as "
            "gland.pressure")
    if load is not None and load.squeeze is not None:
        raise ValueError(
            f"load.squeeze = {load.squeeze:g} m: a seal in a [gland] is squeezed by the fit: "
            "the interference is its radial height minus gland.depth; remove load.squeeze")
