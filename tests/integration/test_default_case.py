"""The bundled default case (the paper's test rig) end to end from the CLI, on a short history.

A coarse version of `sealehl run`: the same case, mesh and solver settings, but only the first
0.3 s of the velocity history (rest -> stick -> breakaway -> sliding at up to 9 mm/s) and fewer
animation frames. The full 2 s history is `benchmarks/bench_default_case.py`.
"""

import subprocess
import sys

import numpy as np
import pytest

import sealehl

SHORT = ["--set", "motion.points=[[0, 0], [0.3, 0.009]]", "--set", "output.frames=4",
         "--set", "output.snapshots=[0.05, 0.3]"]


def _breakaway_index(ds) -> int:
    """The first step after 5 ms where the cord slides at more than half the rod velocity."""
    t = ds["time"].values
    return int(np.argmax((t > 0.005)
                         & (ds["relative_velocity"].values > 0.5 * ds["rod_velocity"].values)))


@pytest.fixture(scope="module")
def default_run(tmp_path_factory):
    out = tmp_path_factory.mktemp("default") / "out"
    proc = subprocess.run([sys.executable, "-c", "from sealehl.cli import main; main()", "run",
                           "-o", str(out), "--no-progress", *SHORT], capture_output=True,
                          text=True, timeout=1200, check=False)
    assert proc.returncode == 0, proc.stderr
    ds, stationary = sealehl.load_results(out)
    return out, ds, stationary


def test_default_case_writes_every_output(default_run):
    out, ds, stationary = default_run
    for name in ("results.nc", "timeseries.csv", "timeseries_stationary.csv", "friction.png",
                 "profiles.png", "friction_cycle.png", "contact.gif", "vtu/seal.pvd"):
        assert (out / name).is_file(), name
    assert ds.attrs["status"] == "completed" and stationary.attrs["status"] == "completed"
    assert "test rig" in ds.attrs["case_title"]


def test_stick_then_breakaway(default_run):
    # paper Fig. 12: first the contact nodes follow the rod (v_rel << v_rod) while the friction
    # rises; then the seal breaks away and v_rel -> v_rod
    _, ds, _ = default_run
    t = ds["time"].values
    v_rod = ds["rod_velocity"].values
    v_rel = ds["relative_velocity"].values
    f = ds["friction_force"].values
    stick = (t > 0.005) & (t < 0.05)
    assert np.all(np.abs(v_rel[stick]) < 0.05 * v_rod[stick])
    assert np.all(np.diff(f[(t > 0.005) & (t < 0.05)]) > 0)
    late = t > 0.25
    assert np.all(v_rel[late] > 0.9 * v_rod[late])
    # breakaway: the solid friction reaches the Coulomb limit mu N_solid (smoothed cone: within
    # 8 %, docs/theory/coupled.md) at the end of the stick phase
    k = _breakaway_index(ds)
    assert 0.05 < t[k] < 0.25, t[k]
    ratio = ds["friction_force_solid"].values[k] / (0.8 * ds["normal_force_solid"].values[k])
    assert 0.9 < ratio <= 1.0 + 1e-6, ratio


def test_normal_force_balance_every_step(default_run):
    # solid + fluid - the seal's inertia force normal to the rod = the 31.1 N holder load, at
    # every step to the Newton tolerance on the force rows (1e-8 of the load); the inertia
    # force itself is small (a 1 g cord), below 1e-3 of the load
    _, ds, stationary = default_run
    for run in (ds, stationary):
        total = (run["normal_force_solid"].values + run["normal_force_fluid"].values
                 - run["inertia_force_normal"].values)
        np.testing.assert_allclose(total, 31.1, rtol=1e-7)
    assert np.max(np.abs(ds["inertia_force_normal"].values)) < 1e-3 * 31.1
    # the stationary film drops the squeeze film it starts from at t = 0+ (no storage term):
    # the cord falls onto the asperities (inertia force up to 25 N for some us), settled by 3 ms
    late = stationary["time"].values > 3e-3
    assert np.max(np.abs(stationary["inertia_force_normal"].values[late])) < 1e-3 * 31.1


def test_film_mass_balance_every_step(default_run):
    # inflow - outflow - change of stored oil = 0 on the moving seal nodes at every step
    from sealehl.validation.film import mass_balance_errors

    _, ds, _ = default_run
    err = mass_balance_errors(ds.isel(time=slice(1, None)))
    assert err.max() <= 1e-6, err.max()


def test_both_variants_start_from_the_same_rested_state(default_run):
    # like for like: the stationary variant is mounted and rested on the main run's transient
    # film (load.stage_film), so both start the motion with the same solid and fluid loads (to
    # the Newton tolerance of the force rows, 1e-8 of the load). On the ground-steel drum the
    # squeeze film drains slowly: after the 30 s rest the oil still carries most of the load
    # (full run: 24.9 N oil, 6.2 N asperities), but less than right after the mount (26.1 N on
    # the rougher 1 um drum; more here)
    _, ds, stationary = default_run
    for name in ("normal_force_solid", "normal_force_fluid"):
        assert float(stationary[name][0]) == pytest.approx(float(ds[name][0]), abs=1e-7 * 31.1)
    assert 0.1 * 31.1 < float(ds["normal_force_solid"][0]) < 0.5 * 31.1


def test_stroke_reversal_sticks_then_slides_back():
    # one out-and-back stroke of the rig (2 mm at 10 mm/s, 50 ms ramps): at the reversal the
    # cord sticks to the drum again (|v_rel| << |v_rod|) while the friction turns over, then
    # slides the other way with a friction of the opposite sign, reaching the Coulomb limit
    # of the solid part again (smoothed cone: within 8 %)
    ds = sealehl.simulate("test_rig", overrides=[
        'motion={kind="stroke", stroke="2 mm", speed="10 mm/s", ramp_time="0.05 s", cycles=1}',
        "output.frames=0", "output.snapshots=[]"])
    assert ds.attrs["status"] == "completed", ds.attrs.get("failure")
    t = ds["time"].values
    v_rod = ds["rod_velocity"].values
    v_rel = ds["relative_velocity"].values
    f = ds["friction_force"].values
    # windows (rod reversing through zero at t = 0.25 s, measured on the 20 um default case):
    # the cord still creeps forward to ~0.255 s, sticks (|v_rel| 1.3 % and 2.1 % of |v_rod| at
    # the samples 0.2571 and 0.2607 s) to ~0.262 s and slides back at more than 0.9 v_rod from
    # ~0.33 s (the former 80 um default, whose film leaked at rest, held it to ~0.275 s)
    out = (t > 0.1) & (t < 0.2)
    back = (t > 0.33) & (t < 0.45)
    assert np.all(f[out] > 0) and np.all(f[back] < 0)
    assert np.all(v_rel[out] > 0.9 * v_rod[out]) and np.all(v_rel[back] < 0.9 * v_rod[back])
    reversal = (t > 0.256) & (t < 0.262)  # rod at -1.4 .. -2.1 mm/s, the cord held
    assert reversal.sum() >= 2
    assert np.all(np.abs(v_rel[reversal]) < 0.05 * np.abs(v_rod[reversal]))
    k = int(np.argmax(back))
    ratio = -ds["friction_force_solid"].values[k] / (0.8 * ds["normal_force_solid"].values[k])
    assert 0.9 < ratio <= 1.0 + 1e-6, ratio


def test_transient_vs_stationary_as_in_the_paper(default_run):
    # paper Fig. 12-13, like for like after the default's 30 s rest (both variants start from
    # the same state): the stationary film drops part of the squeeze film at t = 0+ and lifts
    # the cord with the steady pressure of the rod speed, while the transient film keeps what is
    # left and must build the rest, so the transient breakaway is the higher one (full run at
    # the 20 um default: 5.37 N at 0.089 s vs 2.53 N at 0.060 s) and it stays higher through
    # the acceleration (2.77 vs 1.04 N at 0.3 s); at 30 mm/s they agree to 3 % (0.408 vs
    # 0.396 N). Margins: well inside the measured differences (the former 80 um default:
    # 8.06 vs 7.54 N, 7.09 vs 6.09 N at 0.3 s).
    _, ds, st = default_run
    t, f = ds["time"].values, ds["friction_force"].values
    ts, fs = st["time"].values, st["friction_force"].values
    assert f[t < 0.3].max() > 1.03 * fs[ts < 0.3].max()
    late = np.linspace(0.28, 0.3, 5)
    assert np.all(np.interp(late, t, f) > 1.07 * np.interp(late, ts, fs))
