"""Strokes and cycles of a stroke motion from a run's time series: the oil carried out on the
rod and back in, the leakage per cycle, friction and film per stroke.

Sides and signs (``docs/output.md``, "Strokes and cycles"): the film's x-min edge is the sealed
(pressure) side, its x-max edge the air side. A stroke that moves the rod toward +x is an
**outstroke** (``stroke = "out"``): the rod leaves the cylinder and carries oil out through
the air-side edge; one toward -x is an **instroke** (``"in"``). Each stroke's phase runs from
its start to the start of the next stroke (the dwell after it included); a cycle is one stroke
each way, in the order of the motion.

Volumes are sums of the recorded edge flow rates times the step sizes: the film's backward
Euler rates of each step, so that per cycle

    volume_from_pressure_side - (volume_carried_out - volume_carried_back) = stored_volume_change

holds to the Newton tolerance of the film's mass rows (the film is conservative to round-off
at a converged step). ``leakage = volume_carried_out - volume_carried_back`` is the oil that
crossed the air-side edge per cycle, positive out. Where the air-side edge is flooded (the
film's boundary condition: oil at ``film.outlet_pressure`` is always there to be drawn in),
``volume_carried_back`` is the instroke's transport capacity, whether or not the outstroke left
that much oil on the rod.
"""

from __future__ import annotations

import numpy as np
import xarray as xr

from .protocol.motion import Stroke
from .results import with_units

STROKES = ("out", "in")

def stroke_cycles(ds: xr.Dataset, motion: Stroke, film_width: float | None = None) -> xr.Dataset:
    """``ds`` with the strokes' and cycles' variables added (dims ``cycle``, ``stroke``) and
    the cumulative volumes over ``time``. Only complete cycles (both strokes and dwells within
    the recorded time) are summarised; ``film_width`` [m] (the plane width, or the rod's
    circumference) gives the transported film thickness (omitted when None)."""
    t = ds["time"].values
    if len(t) < 2 or "flow_rate" not in ds:
        return ds
    dt = np.diff(t)
    leaked = np.concatenate([[0.0], np.cumsum(ds["flow_rate"].values[1:] * dt)])
    drawn = np.concatenate([[0.0], np.cumsum(ds["flow_rate_inlet"].values[1:] * dt)])
    out = ds.assign(leaked_volume=("time", leaked), pressure_side_volume=("time", drawn))
    phases = motion.phases()
    tol = 1e-9 * max(motion.end_time, 1e-300)
    n_cycles = sum(1 for k in range(int(motion.cycles))
                   if max(p.end for p in phases if p.cycle == k) <= t[-1] + tol)
    if n_cycles == 0:
        return with_units(out)

    def at(time: float) -> int:  # the step that ends on a phase boundary (the stepper lands
        return int(np.argmin(np.abs(t - time)))  # on the motion's kinks: nearest = equal)

    shape = (n_cycles, 2)
    carried, f_mean, f_peak, h_min = (np.full(shape, np.nan) for _ in range(4))
    pressure_side, stored = np.zeros(n_cycles), np.zeros(n_cycles)
    F, hm, V = (ds[k].values for k in ("friction_force", "min_film_thickness", "stored_volume"))
    for p in phases:
        if p.cycle >= n_cycles:
            continue
        j = 0 if p.direction > 0 else 1
        i0, i_stop, i1 = at(p.start), at(p.stop), at(p.end)
        carried[p.cycle, j] = p.direction * (leaked[i1] - leaked[i0])
        moving = slice(i0 + 1, i_stop + 1)
        f_mean[p.cycle, j] = np.sum(F[moving] * dt[i0:i_stop]) / (t[i_stop] - t[i0])
        seg = slice(i0 + 1, i1 + 1)
        f_peak[p.cycle, j] = F[seg][np.argmax(np.abs(F[seg]))]
        h_min[p.cycle, j] = np.min(hm[seg])
    for k in range(n_cycles):
        ends = [p for p in phases if p.cycle == k]
        i0, i1 = at(ends[0].start), at(ends[-1].end)
        pressure_side[k] = drawn[i1] - drawn[i0]
        stored[k] = V[i1] - V[i0]
    coords = {"cycle": ("cycle", np.arange(1, n_cycles + 1)), "stroke": ("stroke", list(STROKES))}
    cyc = {
        "volume_carried_out": ("cycle", carried[:, 0]),
        "volume_carried_back": ("cycle", carried[:, 1]),
        "leakage": ("cycle", carried[:, 0] - carried[:, 1]),
        "volume_from_pressure_side": ("cycle", pressure_side),
        "stored_volume_change": ("cycle", stored),
        "stroke_friction_mean": (("cycle", "stroke"), f_mean),
        "stroke_friction_peak": (("cycle", "stroke"), f_peak),
        "stroke_min_film_thickness": (("cycle", "stroke"), h_min),
    }
    if film_width is not None:
        cyc["transported_film_thickness"] = (("cycle", "stroke"),
                                             carried / (motion.stroke * film_width))
    out = out.assign_coords(coords).assign(cyc)
    out["cycle"].attrs.update(units="1", long_name="stroke cycle (1 = the first)")
    out["stroke"].attrs.update(long_name="out: the rod moves toward +x (the air side); "
                               "in: toward -x")
    return with_units(out)
