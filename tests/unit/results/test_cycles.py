"""Strokes and cycles of a stroke motion (sealehl.cycles) on synthetic time series whose
integrals are known: the volumes are the step-wise sums of the recorded rates, the per-cycle
balance holds to round-off, only complete cycles are summarised."""

from __future__ import annotations

import itertools

import numpy as np
import pytest
import xarray as xr

from sealehl.cycles import stroke_cycles
from sealehl.protocol.motion import Stroke

MOTION = Stroke(stroke=2e-3, speed=0.02, ramp_time=0.02, cycles=3, dwell_time=0.01,
                return_speed=0.01)


def _series(motion: Stroke, steps_per_phase: int = 40) -> xr.Dataset:
    """Samples that land on every phase boundary, rates that are smooth functions of time."""
    bounds = sorted({0.0, *(b for p in motion.phases() for b in (p.start, p.stop, p.end))})
    t = np.unique(np.concatenate([np.linspace(a, b, steps_per_phase + 1)
                                  for a, b in itertools.pairwise(bounds)]))
    v = np.array([motion.velocity(x) for x in t])
    q_air = 1e-9 * v / 0.02 + 2e-11 * np.sin(9.0 * t)  # out with the rod, plus a squeeze
    q_p = 1e-9 * v / 0.02 * 0.5
    dt = np.diff(t, prepend=t[0])
    stored = 3e-9 + np.cumsum((q_p - q_air) * dt)  # the film's conservation, exact
    return xr.Dataset({
        "flow_rate": ("time", q_air), "flow_rate_inlet": ("time", q_p),
        "stored_volume": ("time", stored), "friction_force": ("time", 50.0 * v),
        "min_film_thickness": ("time", 1e-7 + 1e-6 * np.abs(v)), "rod_velocity": ("time", v),
    }, coords={"time": t})


def test_stroke_phases_land_on_the_motion_kinks():
    kinks = np.asarray(MOTION.kinks)
    phases = MOTION.phases()
    assert len(phases) == 2 * MOTION.cycles
    for p in phases:
        for b in (p.start, p.stop, p.end):
            assert np.min(np.abs(kinks - b)) == 0.0  # exactly: the stepper lands on kinks
        # out and back: each stroke travels the stroke length in its direction
        travel = MOTION.displacement(p.stop) - MOTION.displacement(p.start)
        assert travel == pytest.approx(p.direction * MOTION.stroke, rel=1e-12)
    assert phases[-1].end == MOTION.end_time


def test_cycle_volumes_are_the_sums_of_the_step_rates():
    ds = stroke_cycles(_series(MOTION), MOTION, film_width=0.04)
    assert ds.sizes["cycle"] == 3 and list(ds["stroke"].values) == ["out", "in"]
    t, q = ds["time"].values, ds["flow_rate"].values
    for p in MOTION.phases():
        m = (t > p.start) & (t <= p.end + 1e-15)
        direct = p.direction * np.sum(q[m] * np.diff(t, prepend=t[0])[m])
        name = "volume_carried_out" if p.direction > 0 else "volume_carried_back"
        assert float(ds[name][p.cycle]) == pytest.approx(direct, rel=1e-12)
    # leakage = out - back; pressure side - leakage = stored change (the film's conservation,
    # exact in this series): to round-off of the volumes
    lk = ds["volume_carried_out"] - ds["volume_carried_back"]
    np.testing.assert_allclose(ds["leakage"], lk, rtol=1e-14)
    bal = ds["volume_from_pressure_side"] - ds["leakage"] - ds["stored_volume_change"]
    assert float(np.max(np.abs(bal))) < 1e-12 * float(np.max(np.abs(ds["leakage"])))
    # the transported film is the carried volume per rod area swept
    np.testing.assert_allclose(ds["transported_film_thickness"].sel(stroke="out"),
                               ds["volume_carried_out"] / (MOTION.stroke * 0.04), rtol=1e-14)
    # the cumulative air-side volume ends at the sum of the cycles' leakage
    assert float(ds["leaked_volume"][-1]) == pytest.approx(float(ds["leakage"].sum()), rel=1e-12)


def test_friction_and_film_per_stroke():
    ds = stroke_cycles(_series(MOTION, 400), MOTION)
    # friction = 50 v [N]: while the rod moves, the mean of v over a stroke is
    # stroke / duration; the peak, signed, is at full speed
    for p in MOTION.phases():
        j = 0 if p.direction > 0 else 1
        mean = p.direction * 50.0 * MOTION.stroke / (p.stop - p.start)
        got = float(ds["stroke_friction_mean"][p.cycle, j])
        # (the step-wise sum of the trapezoid: O(dt) at its two kinks, 1e-4 here)
        assert got == pytest.approx(mean, rel=1e-3)
        v = MOTION.speed if p.direction > 0 else MOTION.return_speed
        assert float(ds["stroke_friction_peak"][p.cycle, j]) == pytest.approx(
            p.direction * 50.0 * v, rel=1e-12)
        assert float(ds["stroke_min_film_thickness"][p.cycle, j]) == pytest.approx(1e-7)
    assert "transported_film_thickness" not in ds  # no film width given


def test_only_complete_cycles_are_summarised():
    full = _series(MOTION)
    cut = full.isel(time=slice(0, int(0.7 * full.sizes["time"])))  # a run that failed in cycle 3
    ds = stroke_cycles(cut, MOTION, film_width=0.04)
    assert ds.sizes["cycle"] == 2
    np.testing.assert_allclose(ds["leakage"], stroke_cycles(full, MOTION)["leakage"][:2],
                               rtol=1e-14)
    # before the end of the first cycle: the cumulative series only
    early = stroke_cycles(full.isel(time=slice(0, 50)), MOTION)
    assert "cycle" not in early.dims and "leaked_volume" in early
