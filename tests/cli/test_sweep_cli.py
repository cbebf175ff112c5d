"""``sealehl sweep`` end to end: the combined file, the exit codes, one message for bad input
and nothing written then."""

from __future__ import annotations

import subprocess
import sys

import xarray as xr

SEALEHL = [sys.executable, "-c", "from sealehl.cli import main; main()"]


def _run(*args, cwd=None):
    return subprocess.run([*SEALEHL, *args], capture_output=True, text=True, cwd=cwd, timeout=600,
                          check=False)


def _sweep_file(tmp_path, body: str):
    path = tmp_path / "SWEEP.toml"
    path.write_text('case = "journal_wedge"\n'
                    'set = ["geometry.nodes=41", "solver.dt_max=0.25", "solver.dt_initial=0.25",'
                    ' "solver.dt_min=0.25"]\n' + body)
    return path


def test_a_sweep_with_a_failing_point_writes_both_and_exits_1(tmp_path):
    # Newton's 2 iterations fail the first step at dt_min (a failed simulation); 25 do not
    path = _sweep_file(tmp_path, '[sweep]\n"solver.max_iterations" = [2, 25]\n')
    proc = _run("sweep", str(path), "-o", str(tmp_path / "out"), "--workers", "2",
                "--no-progress")
    assert proc.returncode == 1, proc.stderr
    assert "2 points: 1 completed, 1 failed" in proc.stdout, proc.stdout
    assert "failed: step from t = 0 s failed" in proc.stderr, proc.stderr
    ds = xr.load_dataset(tmp_path / "out" / "sweep.nc")
    assert ds["status"].values.tolist() == ["failed", "completed"]
    assert ds["solver.max_iterations"].values.tolist() == [2.0, 25.0]
    assert len(list((tmp_path / "out" / "points").glob("*.nc"))) == 2
    # run again: nothing to compute, the same file, exit 1 again (the failure is the result)
    proc = _run("sweep", str(path), "-o", str(tmp_path / "out"), "--no-progress")
    assert proc.returncode == 1 and "2 reused from an earlier run" in proc.stdout, proc.stdout
    xr.testing.assert_identical(xr.load_dataset(tmp_path / "out" / "sweep.nc"), ds)


def test_a_bad_sweep_file_is_exit_2_one_message_nothing_written(tmp_path):
    path = _sweep_file(tmp_path, '[sweep]\n"lubricant.kinematic_viscosty" = ["46 mm^2/s"]\n')
    proc = _run("sweep", str(path), "-o", str(tmp_path / "out"))
    assert proc.returncode == 2, proc.stderr
    assert "Did you mean 'kinematic_viscosity'" in proc.stderr
    assert "Traceback" not in proc.stderr and proc.stderr.count("error:") == 1
    assert not (tmp_path / "out").exists()


def test_bad_options_are_exit_2(tmp_path):
    path = _sweep_file(tmp_path, '[sweep]\n"solver.max_iterations" = [2, 25]\n')
    proc = _run("sweep", str(path), "-o", str(tmp_path / "out"), "--workers", "0")
    assert proc.returncode == 2 and "workers = 0: must be a whole number" in proc.stderr
    proc = _run("sweep", str(tmp_path / "missing.toml"))
    assert proc.returncode == 2 and "sweep file" in proc.stderr and "missing.toml" in proc.stderr
    assert not (tmp_path / "out").exists()
