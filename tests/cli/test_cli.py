"""The command line end to end: outputs, exit codes, messages, nothing half-written."""

import json
import subprocess
import sys

import numpy as np
import pytest
import xarray as xr

SEALEHL = [sys.executable, "-c", "from sealehl.cli import main; main()"]

FAST_WEDGE = ["--set", "geometry.nodes=41", "--set", "solver.dt_max=0.25",
              "--set", "solver.dt_initial=0.25"]


def _run(*args, cwd=None):
    return subprocess.run([*SEALEHL, *args], capture_output=True, text=True, cwd=cwd, timeout=600,
                          check=False)


def test_run_journal_wedge_writes_results(tmp_path):
    out = tmp_path / "out"
    proc = _run("run", "journal_wedge", "-o", str(out), "--no-progress", *FAST_WEDGE)
    assert proc.returncode == 0, proc.stderr
    for name in ("results.nc", "timeseries.csv", "friction.png", "profiles.png"):
        assert (out / name).is_file(), name
    ds = xr.load_dataset(out / "results.nc")
    assert ds.attrs["status"] == "completed"
    assert "journal wedge" in ds.attrs["case"] or "slider" in ds.attrs["case"]
    assert ds["fluid_pressure"].attrs["units"] == "Pa"
    assert ds["friction_force"].attrs["units"] == "N"
    # rod at 0.5 m/s at the end: the film carries load, the flow is U h_m / 2 * width
    K = 4.0
    h_m = 2 * 10e-6 * (1 + K) / (2 + K)
    assert float(ds["flow_rate"][-1]) == pytest.approx(0.5 * h_m / 2 * 0.04, rel=2e-3)
    csv = np.genfromtxt(out / "timeseries.csv", delimiter=",", names=True)
    assert len(csv) == ds.sizes["time"]


def test_progress_bar_has_a_row_for_the_stationary_run(tmp_path):
    # with the stationary comparison the bar shows both runs; the child reports its steps
    # through a file, so its row ends at the end time too (not at its last update while the
    # parent was still stepping)
    out = tmp_path / "out"
    proc = _run("run", "journal_wedge", "-o", str(out), *FAST_WEDGE,
                "--set", "output.compare_stationary=true")
    assert proc.returncode == 0, proc.stderr
    rows = [line for line in proc.stdout.splitlines() if line.startswith(("sealehl", "stationary"))]
    assert [r.split()[0] for r in rows[-2:]] == ["sealehl", "stationary"], proc.stdout
    assert all("t = 1 s" in r for r in rows[-2:]), rows
    stationary = xr.load_dataset(out / "results.nc", group="stationary")
    assert stationary.attrs["status"] == "completed"
    assert float(stationary["time"][-1]) == pytest.approx(1.0, rel=1e-14)


def test_invalid_case_exit_2_one_message_nothing_written(tmp_path):
    case = tmp_path / "bad.toml"
    case.write_text('[geometry]\nkind = "slider"\nh_inlet = "50 um"\nh_outlet = "10 um"\n'
                    '[lubricant]\nkinematic_viscosty = "137 mm^2/s"\n')
    out = tmp_path / "out"
    proc = _run("run", str(case), "-o", str(out))
    assert proc.returncode == 2
    assert "Traceback" not in proc.stderr
    assert "kinematic_viscosty" in proc.stderr and "Did you mean 'kinematic_viscosity'" in proc.stderr
    assert not out.exists()


def test_bad_override_exit_2(tmp_path):
    proc = _run("run", "-o", str(tmp_path / "o"), "--set", "film.cavitation=halfsommerfeld")
    assert proc.returncode == 2
    assert "film.cavitation" in proc.stderr and "Traceback" not in proc.stderr


def test_failed_simulation_keeps_results_and_exits_1(tmp_path):
    # the pad closes on the rod within the run: it must stop, say why, keep what it computed
    case = tmp_path / "crash.toml"
    case.write_text(
        '[geometry]\nkind = "slider"\nh_inlet = "20 um"\nh_outlet = "10 um"\nnodes = 21\n'
        'approach_velocity = "1 mm/s"\n[lubricant]\ndynamic_viscosity = 0.1\n'
        '[motion]\npoints = [[0, 0], [0.02, 0]]\n[solver]\ndt_initial = 1e-3\ndt_max = 1e-3\n'
        '[output]\nplots = false\n')
    out = tmp_path / "out"
    proc = _run("run", str(case), "-o", str(out), "--no-progress")
    assert proc.returncode == 1, proc.stderr
    assert "gap" in proc.stderr and "Traceback" not in proc.stderr
    ds = xr.load_dataset(out / "results.nc")
    assert ds.attrs["status"] == "failed"
    assert 0.009 <= float(ds["time"][-1]) < 0.01  # steps up to the touch-down at t = 10 ms


def test_validate_json_lists_cases():
    proc = _run("validate", "--json", "--case", "squeeze_mass_balance", "--case",
                "reversed_wedge_clamp")
    assert proc.returncode == 0, proc.stderr
    checks = json.loads(proc.stdout)
    assert {"name", "passed", "value", "reference", "tolerance"} <= set(checks[0])
    assert all(c["passed"] for c in checks)


def test_validate_unknown_case_exit_2():
    proc = _run("validate", "--case", "journal_wedg")
    assert proc.returncode == 2
    assert "Did you mean 'journal_wedge'" in proc.stderr


def test_usage_error_exit_2_without_traceback():
    # typer's own usage errors (its click may be vendored) keep the exit-code contract
    proc = _run("run", "--no-such-option")
    assert proc.returncode == 2
    assert "No such option" in proc.stderr and "Traceback" not in proc.stderr


def test_snapshots_after_the_end_time_are_named_in_a_warning(tmp_path):
    # the wedge's snapshots are at 0.2, 0.5 and 1 s: a 0.4 s motion cannot record the last two
    proc = _run("run", "journal_wedge", "-o", str(tmp_path / "out"), "--no-progress",
                *FAST_WEDGE, "--set", "motion.points=[[0, 0], [0.4, 0.2]]",
                "--set", "solver.dt_max=0.1", "--set", "solver.dt_initial=0.1")
    assert proc.returncode == 0, proc.stderr
    assert ("warning: output.snapshots at 0.5, 1 s come after the end time 0.4 s: not recorded"
            in proc.stderr)
