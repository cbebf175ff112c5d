"""Strokes and cycles end to end from the CLI: two out-and-back strokes of the coarse rig give
results.nc with the ``cycle`` and ``stroke`` dimensions, the cumulative volumes in
timeseries.csv and cycles.png, and the per-cycle oil balance holds to the film's Newton
tolerance (measured 1e-10 of the carried volume; the film is conservative at a converged
step, so only the mass rows' residual is left), in plane strain and axisymmetric."""

from __future__ import annotations

import subprocess
import sys

import numpy as np
import pytest

from sealehl.io.netcdf import load_results

# the coarse rig (0.25 mm film cells, no rest, smooth film, face-mean conductance: the case of
# test_error_controlled_steps.py), two cycles of 1 mm strokes at 20 mm/s with 10 ms ramps and
# 5 ms dwells (~20 s)
CASE = ['geometry.contact_element_size="0.25 mm"', 'geometry.element_size="1 mm"',
        "geometry.contact_layers=2", "output.frames=0", "output.snapshots=[]",
        "output.compare_stationary=false", "load.rest_time=0",
        'contact.modulus_source="relaxed"', 'film.flow_factors="none"',
        'film.conductance="face-mean"',
        ('motion={kind="stroke", stroke="1 mm", speed="20 mm/s", ramp_time="10 ms", cycles=2, '
         'dwell_time="5 ms"}')]


# axisymmetric: the same cord around a 10 mm rod, whose film volumes and flow rates are on the
# rod's circumference (measured balance 6e-11 of the carried volume)
@pytest.mark.parametrize("plane", [[], ['geometry.plane="axisymmetric"',
                                        'geometry.rod_radius="10 mm"']],
                         ids=["plane-strain", "axisymmetric"])
def test_two_cycles_from_the_cli(tmp_path, plane):
    out = tmp_path / "out"
    args = [sys.executable, "-c", "from sealehl.cli import main; main()", "run", "-o", str(out),
            "--no-progress"]
    for s in CASE + plane:
        args += ["--set", s]
    proc = subprocess.run(args, check=False, capture_output=True, text=True,
                          timeout=600)
    assert proc.returncode == 0, proc.stderr
    ds, _ = load_results(out / "results.nc")
    assert ds.sizes["cycle"] == 2 and list(ds["stroke"].values) == ["out", "in"]
    carried = float(np.max(np.abs(ds["volume_carried_out"])))
    assert carried > 0.0
    bal = ds["volume_from_pressure_side"] - ds["leakage"] - ds["stored_volume_change"]
    assert float(np.max(np.abs(bal))) < 1e-6 * carried
    # out - back per cycle is the air-side flow over the cycle: the cumulative series ends
    # at their sum
    assert abs(float(ds["leaked_volume"][-1]) - float(ds["leakage"].sum())) < 1e-12 * carried
    # the rod drags the seal along: friction along the rod's motion in each stroke
    assert np.all(ds["stroke_friction_mean"].sel(stroke="out") > 0)
    assert np.all(ds["stroke_friction_mean"].sel(stroke="in") < 0)
    header = (out / "timeseries.csv").read_text().splitlines()[0].split(",")
    assert "leaked_volume_m3" in header and "pressure_side_volume_m3" in header
    assert (out / "cycles.png").is_file()


def test_a_starved_air_side_brings_back_only_what_went_out():
    # film.outlet_supply = "rod", mounted dry (no meniscus of squeezed-out oil at t = 0): the
    # oil outside changes by exactly what crossed the air-side edge (to round-off: measured
    # 4e-25 m^3 against 9e-10 m^3 carried), it never goes negative (the edge and the meniscus
    # are one implicit balance; an explicit supply fraction made the dry edge fill and empty on
    # alternate steps), and an instroke brings back at most the oil that was outside when it
    # started. Measured: carried out 9.2e-10 / 3.9e-10, back 4.5e-10 / 3.5e-10 m^3. With the air
    # side flooded the same case draws oil in at the air side even on the second outstroke
    # (carried out -2.8e-10 m^3): a flooded edge feeds the cavitated trailing film.
    import sealehl

    ds = sealehl.simulate(None, overrides=[*CASE, 'film.outlet_supply="rod"',
                                           "load.mount_film=false"])
    assert ds.attrs["status"] == "completed", ds.attrs.get("failure")
    outside = ds["air_side_oil"].values
    carried = float(np.max(np.abs(ds["volume_carried_out"])))
    np.testing.assert_allclose(outside - outside[0], ds["leaked_volume"].values, rtol=0,
                               atol=1e-12 * carried)
    assert outside.min() >= -1e-9 * carried
    t = ds["time"].values
    motion = sealehl.load_case(None, CASE).motion.protocol()
    for p in motion.phases():
        if p.direction < 0:
            before = outside[int(np.argmin(np.abs(t - p.start)))]
            assert float(ds["volume_carried_back"][p.cycle]) <= before * (1 + 1e-9)
    assert float(ds["volume_carried_out"][1]) > 0.0
    assert float(ds["min_fluid_fraction"].min()) > -1e-12
    # no step-to-step swing of the edge: the air-side flow stays at the flooded run's scale
    # (measured max |q| 2.7e-8 m^3/s; the explicit supply swung by 3e-7 .. 4e-6)
    assert float(np.max(np.abs(ds["flow_rate"]))) < 1e-7
