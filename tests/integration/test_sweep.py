"""Sweeps on a Dask LocalCluster (issue 16): a 4-point sweep on 2 workers is, point by point,
the single runs' numbers; a sweep killed halfway computes only its missing points when run
again; a failing point is recorded with its message and does not stop the others."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time

import numpy as np
import pytest
import xarray as xr

import sealehl
from sealehl.studies.engine import POINTS_FOLDER, point_path
from sealehl.studies.sweep import load_sweep, sweep

# the coarse seal of tests/integration/test_error_controlled_steps.py (0.25 mm film cells, no
# rest, the relaxed modulus, no flow factors), its ramp cut to 50 ms at 6 mm/s: the stick
# phase and the start of the breakaway, ~5 s a run once compiled
COARSE = ['geometry.contact_element_size="0.25 mm"', 'geometry.element_size="1 mm"',
          "geometry.contact_layers=2", "output.frames=0", "output.snapshots=[]",
          "output.compare_stationary=false", "motion.points=[[0, 0], [0.05, 0.006]]",
          "load.rest_time=0", 'contact.modulus_source="relaxed"', 'film.flow_factors="none"']

# the rigid-pad wedge, 41 film nodes: compiled in ~4 s, then a run in well under a second
WEDGE = ["geometry.nodes=41", "solver.dt_max=0.25", "solver.dt_initial=0.25"]


@pytest.mark.slow  # ~1 min on 2 idle cores: 4 seal runs on the workers, the same 4 here
def test_a_four_point_sweep_on_two_workers_equals_the_single_runs(tmp_path):
    spec = {"case": "test_rig", "set": COARSE,
            "sweep": {"friction.coefficient": [0.5, 0.8],
                      "lubricant.kinematic_viscosity": ["46 mm^2/s", "137 mm^2/s"]}}
    ds = sweep(spec, tmp_path / "out", workers=2)
    assert dict(ds.sizes)["friction.coefficient"] == 2
    assert list(ds["lubricant.kinematic_viscosity"].values) == pytest.approx([46e-6, 137e-6],
                                                                             rel=1e-12)
    assert ds["lubricant.kinematic_viscosity"].attrs["units"] == "m^2/s"
    assert (ds["status"].values == "completed").all() and ds.attrs["status"] == "completed"
    for mu in (0.5, 0.8):
        for nu in ("46 mm^2/s", "137 mm^2/s"):
            single = sealehl.simulate(sealehl.load_case("test_rig", COARSE + [
                f"friction.coefficient={mu}", f'lubricant.kinematic_viscosity="{nu}"']))
            point = ds.sel({"friction.coefficient": mu}).isel(
                {"lubricant.kinematic_viscosity": 0 if nu.startswith("46") else 1})
            n = single.sizes["time"]
            assert int(point["sample_count"]) == n
            # identical numbers: the same code on the same case in another process (tolerance
            # zero: nothing here is allowed to differ, not even in the last bit)
            for name in ["time", *single.data_vars]:
                np.testing.assert_array_equal(point[name].values[:n], single[name].values,
                                              err_msg=f"{name} at mu = {mu}, nu = {nu}")
                assert np.isnan(point[name].values[n:]).all(), name
    # sweep.nc is the Dataset returned
    xr.testing.assert_identical(xr.load_dataset(tmp_path / "out" / "sweep.nc"), ds)


def _wedge_sweep(tmp_path, viscosities: list[str]) -> str:
    path = tmp_path / "SWEEP.toml"
    # 500 steps of 2 ms a point (a second or more each): the kill comes between two points
    values = ", ".join(f'"{v}"' for v in viscosities)
    path.write_text('case = "journal_wedge"\n'
                    'set = ["geometry.nodes=41", "solver.dt_max=2e-3", "solver.dt_initial=2e-3"]\n'
                    f'[sweep]\n"lubricant.kinematic_viscosity" = [{values}]\n')
    return str(path)


def test_a_rerun_after_a_kill_computes_only_the_missing_points(tmp_path):
    sweep_file = _wedge_sweep(tmp_path, ["20 mm^2/s", "46 mm^2/s", "100 mm^2/s", "137 mm^2/s"])
    out = tmp_path / "out"
    log = tmp_path / "stderr.txt"
    with open(log, "wb") as err:
        proc = subprocess.Popen(
            [sys.executable, "-c", "from sealehl.cli import main; main()", "sweep", sweep_file,
             "-o", str(out), "--workers", "1", "--no-progress"],
            stdout=subprocess.DEVNULL, stderr=err, start_new_session=True)
    try:
        deadline = time.monotonic() + 240
        while time.monotonic() < deadline and proc.poll() is None:
            if list((out / POINTS_FOLDER).glob("*.nc")):
                break
            time.sleep(0.02)
        os.killpg(proc.pid, signal.SIGKILL)  # (the client and its cluster's processes)
        proc.wait(30)
    finally:
        if proc.poll() is None:
            proc.kill()
    kept = {p.stem: p.stat().st_mtime_ns for p in (out / POINTS_FOLDER).glob("*.nc")}
    assert 1 <= len(kept) < 4, (f"killed with {len(kept)} of 4 points stored",
                                log.read_text()[-2000:])
    outcomes = []
    ds = sweep(sweep_file, out, workers=1, outcomes=outcomes)
    assert {o.key for o in outcomes if o.reused} == set(kept)
    assert all(o.status == "completed" for o in outcomes)
    assert sum(not o.reused for o in outcomes) == 4 - len(kept)
    for key, mtime in kept.items():  # the stored points were read, not written again
        assert point_path(out, key).stat().st_mtime_ns == mtime
    # the combined result holds every point whole: 1 s in steps of 2 ms (and t = 0)
    for i, n in enumerate(ds["sample_count"].values):
        assert n >= 501 and not np.isnan(ds["friction_force"].values[i, :n]).any(), (i, n)
        assert float(ds["time"].values[i, n - 1]) == pytest.approx(1.0, rel=1e-12)


def test_a_failing_point_is_recorded_and_does_not_stop_the_others(tmp_path):
    # motion tables a.csv and b.csv x Newton's 2 or 25 iterations at dt_min = dt = 0.25 s:
    # 2 iterations fail the first step (a failed simulation, its Dataset kept); b.csv is
    # removed after the sweep is validated, so its points end in an error (nothing stored)
    for name in ("a", "b"):
        (tmp_path / f"{name}.csv").write_text("time,velocity\n0,0\n1,0.5\n")
    csv_motion = f'motion={{kind="csv", file="{tmp_path / "a.csv"}"}}'
    spec = load_sweep({"case": "journal_wedge", "set": [*WEDGE, "solver.dt_min=0.25", csv_motion],
                       "sweep": {"motion.file": [str(tmp_path / "a.csv"), str(tmp_path / "b.csv")],
                                 "solver.max_iterations": [2, 25]}})
    (tmp_path / "b.csv").unlink()
    outcomes = []
    ds = sweep(spec, tmp_path / "out", workers=2, outcomes=outcomes)
    assert [[str(s) for s in row] for row in ds["status"].values] == [
        ["failed", "completed"], ["error", "error"]]
    assert "Newton did not converge in 2 iterations" in str(ds["message"].values[0, 0])
    assert "motion.file" in str(ds["message"].values[1, 0])
    assert ds.attrs["status"] == "failed" and ds.attrs["points_failed"] == 3
    # the failed run's steps so far are kept (t = 0 only), the completed one's all of them
    # (t = 0, the 0.25 s steps and the snapshot times 0.2 s and 0.5 s: 6)
    assert ds["sample_count"].values.tolist() == [[1, 6], [0, 0]]
    assert np.isnan(ds["friction_force"].values[1]).all()
    # a rerun takes the failed point as it is (the same case fails the same way) and tries
    # the errors again: with b.csv back they complete
    (tmp_path / "b.csv").write_text("time,velocity\n0,0\n1,0.5\n")
    again = []
    ds = sweep(spec, tmp_path / "out", workers=2, outcomes=again)
    assert [(o.status, o.reused) for o in again] == [
        ("failed", True), ("completed", True), ("failed", False), ("completed", False)]
