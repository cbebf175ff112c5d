"""``sealehl stribeck`` end to end on the test rig at three speeds (one per branch of the
curve): the files, the friction minimum between the mixed and the full-film branch, the
balances of each steady point, and a rerun that reuses the points.

The case is the bundled rig with the relaxed rubber modulus in the asperity law (the
sliding-speed modulus tabulates the law up to twice each point's speed, so every speed would
compile its own program: ~30 s each), no rest (it changes the start, not the steady state) and
the second-order Couette gap (the default face mean lets the 80 um film zigzag, which carries
asperity load: docs/performance.md). The points are kept in one folder for the session, which
``tests/verification/test_stribeck_ehl.py`` shares (the speeds both use are computed once).
"""

from __future__ import annotations

import contextlib
import io
import sys
import warnings

import numpy as np
import pytest
import xarray as xr

import sealehl.cli.stribeck  # noqa: F401  (the command registers itself on the app)
from sealehl.cli import main

#: The coarse rig of the Stribeck tests (module docstring).
FAST_RIG = ["geometry.contact_element_size=80 um", "film.couette_gap=muscl",
            "contact.modulus_source=relaxed", "load.rest_time=0"]
SPEEDS = (1e-3, 0.1, 1.0)


def shared_folder(tmp_path_factory):
    """The session's folder of Stribeck points (shared with the verification test)."""
    folder = tmp_path_factory.getbasetemp() / "stribeck_rig"
    folder.mkdir(exist_ok=True)
    return folder


def run_cli(*args) -> tuple[int, str, str]:
    """``sealehl ARGS`` in this process (its compiled programs and rested state are reused):
    (exit code, stdout, stderr)."""
    out, err = io.StringIO(), io.StringIO()
    code = 0
    with pytest.MonkeyPatch.context() as mp:
        mp.setattr(sys, "argv", ["sealehl", *args])
        mp.setattr(warnings, "showwarning", warnings.showwarning)  # (main replaces it)
        with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
            try:
                main()
            except SystemExit as exc:
                code = exc.code
    return code, out.getvalue(), err.getvalue()


def _args(out):
    sets = [a for s in FAST_RIG for a in ("--set", s)]
    return ["stribeck", "--speeds", ",".join(map(str, SPEEDS)), "-o", str(out),
            "--workers", "0", "--no-progress", *sets]


@pytest.fixture(scope="module")
def curve(tmp_path_factory):
    out = shared_folder(tmp_path_factory)
    code, stdout, stderr = run_cli(*_args(out))
    assert code == 0, (stdout, stderr)
    return out, stdout, xr.load_dataset(out / "stribeck.nc")


def test_cli_writes_the_curve(curve):
    out, stdout, ds = curve
    assert "3 speeds: 3 completed, 3 steady" in stdout
    for name in ("stribeck.nc", "stribeck.csv", "stribeck.png"):
        assert (out / name).is_file(), name
    np.testing.assert_allclose(ds["speed"].values, SPEEDS, rtol=1e-12)
    assert len((out / "stribeck.csv").read_text().splitlines()) == 1 + len(SPEEDS)
    assert list(ds["status"].values) == ["completed"] * 3
    assert list(ds["steady"].values) == [1, 1, 1]


def test_friction_minimum_between_the_mixed_and_the_full_film_branch(curve):
    _, _, ds = curve
    f = ds["friction_force"].values
    assert list(ds["regime"].values) == ["mixed", "full film", "full film"]
    # the Stribeck minimum: friction falls through the mixed branch and rises again in full
    # film (measured 2.6 / 0.26 / 0.64 N: each side differs from the minimum by far more than
    # the steady state's own 1e-3)
    assert f[1] < 0.5 * f[0] and f[1] < 0.8 * f[2]
    # the falling branch is the asperities' friction, the rising one the oil's shear
    solid, fluid = ds["friction_force_solid"].values, ds["friction_force_fluid"].values
    assert solid[0] > 0.5 * f[0]
    assert np.all(fluid[1:] > 0.9 * f[1:])
    # the film grows and the asperities' share of the load falls with the speed
    assert np.all(np.diff(ds["central_film_thickness"].values) > 0)
    assert np.all(np.diff(ds["solid_load_share"].values) < 0)
    assert np.all(ds["min_film_ratio"].values[1:] >= 3)


def test_each_steady_point_balances_and_meets_its_criterion(curve):
    out, _, _ = curve
    files = sorted((out / "points").glob("*.nc"))
    assert len(files) >= len(SPEEDS)
    for path in files:
        p = xr.load_dataset(path)
        if p.attrs["speed"] not in SPEEDS:
            continue  # (a point of the verification test, run first)
        # quasi-static: asperities + film carry the 31.1 N holder load at every step (Newton's
        # scaled tolerance 1e-8 on the force rows; 1e-6 leaves room for the rest's 1e-6)
        n = p["normal_force_solid"].values + p["normal_force_fluid"].values
        np.testing.assert_allclose(n, 31.1, rtol=1e-6)
        # the friction is its two parts (self-consistency)
        np.testing.assert_allclose(p["friction_force"].values, p["friction_force_solid"].values
                                   + p["friction_force_fluid"].values, rtol=1e-12, atol=1e-15)
        # steady: the last judged change is below the tolerance, over at least the window
        assert p.attrs["steady"] == 1
        assert max(p.attrs["friction_change"], p.attrs["film_change"]) <= 1e-3
        assert p["sliding_distance"].values[-1] >= 5 * p.attrs["contact_width_at_rest"]
        # the rested state at t = 0, then the rod at the point's speed from the first step
        assert p["rod_velocity"].values[0] == 0.0
        np.testing.assert_allclose(p["rod_velocity"].values[1:], p.attrs["speed"], rtol=1e-12)


def test_rerun_reuses_the_points(curve):
    out, _, ds = curve
    stamps = {p: p.stat().st_mtime_ns for p in (out / "points").glob("*.nc")}
    code, _, stderr = run_cli(*_args(out))
    assert code == 0, stderr
    assert {p: p.stat().st_mtime_ns for p in (out / "points").glob("*.nc")} == stamps
    again = xr.load_dataset(out / "stribeck.nc")
    np.testing.assert_array_equal(again["friction_force"].values, ds["friction_force"].values)
