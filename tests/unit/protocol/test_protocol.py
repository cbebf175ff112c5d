"""Rod-motion protocols: exact displacements, stroke reversal, kinks, [motion] kinds, CSV."""

import math
import tomllib
from itertools import pairwise
from pathlib import Path

import numpy as np
import pytest
import tomli_w

import sealehl
from sealehl import CaseError
from sealehl.build.motion import end_time, motion_for_case, read_velocity_csv
from sealehl.case import bundled_case_path, case_from_dict, case_to_toml
from sealehl.protocol import MotionProtocol, PiecewiseLinear, Sine, Stroke


def _wedge(motion):
    return {"geometry": {"kind": "slider", "h_inlet": "50 um", "h_outlet": "10 um"},
            "lubricant": {"dynamic_viscosity": 0.1}, "motion": motion}


_GAUSS = np.polynomial.legendre.leggauss(16)


def _quadrature(protocol, t, pieces=64):
    """Integral of v from 0 to t: 16-point Gauss-Legendre on `pieces` panels between kinks
    (exact for the linear pieces; error ~ (w h)^32 / 32! for the sine, below round-off)."""
    edges = sorted({0.0, t, *(k for k in protocol.kinks if 0.0 < k < t)})
    x, w = _GAUSS
    total = 0.0
    for a, b in pairwise(edges):
        panels = np.linspace(a, b, pieces + 1)
        for lo, hi in pairwise(panels):
            mid, half = 0.5 * (lo + hi), 0.5 * (hi - lo)
            total += half * sum(wi * protocol.velocity(mid + half * xi)
                                for xi, wi in zip(x, w, strict=True))
    return total


SINES = [Sine(0.03, 2.0, 1.5), Sine(0.1, 0.7, 3.1, phase=1.1, mean_velocity=-0.02),
         Sine(2e-3, 50.0, 0.1, phase=-0.5 * math.pi, mean_velocity=2e-3)]
STROKES = [Stroke(0.05, 0.1, ramp_time=0.05, cycles=2, dwell_time=0.1),
           Stroke(0.02, 0.1, acceleration=0.5, cycles=3, return_speed=0.04, direction=-1),
           Stroke(0.01, 0.1, ramp_time=0.1)]  # triangular: no constant-speed part


@pytest.mark.parametrize("protocol", [*SINES, *STROKES,
                                      PiecewiseLinear.from_points([(0, 0), (0.3, 0.2), (1, -0.1)])])
def test_displacement_is_the_exact_integral_of_velocity(protocol):
    # the closed forms must equal the quadrature of v to round-off (1e-10 relative), also
    # between kinks and past the end, where the last velocity is held
    assert isinstance(protocol, MotionProtocol)
    T = protocol.end_time
    for t in np.linspace(0.0, 1.2 * T, 37)[1:]:
        ref = _quadrature(protocol, float(t))
        # relative; near a zero of s (the rod back at its start) relative to 1e-4 of the travel
        scale = max(abs(ref), 1e-4 * protocol.max_speed * T)
        assert abs(protocol.displacement(t) - ref) <= 1e-10 * scale, t
    assert protocol.displacement(0.0) == 0.0 and protocol.displacement(-1.0) == 0.0


def test_sine_displacement_is_accurate_at_tiny_times():
    # s = 2 (A/w) sin(wt/2 + phi) sin(wt/2) has no cancellation: s(t) -> v(0) t + a(0) t^2/2
    s = Sine(0.1, 1.0, 1.0, phase=0.4)
    t = 1e-9
    w = 2 * math.pi
    ref = 0.1 * (math.sin(0.4) * t + 0.5 * w * math.cos(0.4) * t * t)
    assert s.displacement(t) == pytest.approx(ref, rel=1e-12)


@pytest.mark.parametrize("protocol", [*SINES, *STROKES])
def test_max_speed_is_the_largest_sampled_speed(protocol):
    # exact maximum over [0, end]: a fine sample reaches it to (dt w)^2 / 2 ~ 1e-8
    t = [*np.linspace(0.0, protocol.end_time, 20_001), *protocol.kinks]
    sampled = max(abs(protocol.velocity(x)) for x in t)
    assert protocol.max_speed == pytest.approx(sampled, rel=1e-6)
    assert protocol.max_speed >= sampled * (1 - 1e-14)


@pytest.mark.parametrize("stroke", STROKES)
def test_stroke_reverses_and_returns_to_zero_every_cycle(stroke):
    # out by exactly `stroke`, back to the start: after each full cycle the displacement is 0
    # (round-off of a sum of a few trapezoids, 1e-12 of the stroke)
    sign = stroke.direction
    for k in range(1, stroke.cycles + 1):
        assert abs(stroke.displacement(k * stroke.cycle_time)) <= 1e-12 * stroke.stroke
        # the outer reversal point is reached at the end of the outward stroke and held
        t = np.linspace((k - 1) * stroke.cycle_time, k * stroke.cycle_time, 2001)
        s = sign * np.array([stroke.displacement(x) for x in [*t, *stroke.kinks]
                             if (k - 1) * stroke.cycle_time <= x <= k * stroke.cycle_time])
        assert np.max(s) == pytest.approx(stroke.stroke, rel=1e-12)
        assert np.min(s) >= -1e-12 * stroke.stroke  # never behind its start
    assert stroke.velocity(stroke.end_time) == 0.0


def test_stroke_kinks_are_the_ramp_and_dwell_ends():
    # V = 0.1 m/s, t_a = 0.05 s: t_c = 0.05 m / 0.1 m/s - 0.05 s = 0.45 s; dwell 0.1 s
    s = Stroke(0.05, 0.1, ramp_time=0.05, cycles=2, dwell_time=0.1)
    one = [0.0, 0.05, 0.5, 0.55, 0.65, 0.7, 1.15, 1.2, 1.3]
    expected = one + [1.3 + x for x in one[1:]]
    np.testing.assert_allclose(s.kinks, expected, rtol=0, atol=1e-14)
    assert s.end_time == pytest.approx(2.6, abs=1e-14) and s.cycle_time == pytest.approx(1.3)
    # the slope jumps at every interior kink, and v is linear in between (no hidden kinks)
    h = 1e-6
    for k in s.kinks[1:-1]:
        left = (s.velocity(k) - s.velocity(k - h)) / h
        right = (s.velocity(k + h) - s.velocity(k)) / h
        assert abs(left - right) > 1.0  # |dv/dt| changes by V / t_a = 2 m/s^2
    for a, b in zip(s.kinks[:-1], s.kinks[1:], strict=True):
        mid = s.velocity(0.5 * (a + b))
        assert mid == pytest.approx(0.5 * (s.velocity(a) + s.velocity(b)), abs=1e-15)
    # acceleration: each stroke's ramp is V / a; the return at 0.04 m/s ramps over 0.08 s
    s2 = Stroke(0.02, 0.1, acceleration=0.5, return_speed=0.04)
    # (out: t_c = 0.02 / 0.1 - 0.2 = 0, triangular; back: t_c = 0.02 / 0.04 - 0.08 = 0.42 s)
    np.testing.assert_allclose(s2.kinks, [0.0, 0.2, 0.4, 0.48, 0.9, 0.98], rtol=0, atol=1e-14)


def test_sine_kinks_are_its_ends_only():
    s = Sine(0.1, 3.0, 2.0 / 3.0)
    assert s.kinks == (0.0, 2.0 / 3.0) and s.end_time == 2.0 / 3.0


def test_stroke_too_short_for_its_ramps_is_an_error():
    # the two half-ramps alone travel V t_a = 0.1 * 0.5 = 0.05 m > 0.01 m
    with pytest.raises(CaseError, match="ramps at speed = 0.1 m/s alone travel"):
        Stroke(0.01, 0.1, ramp_time=0.5)
    with pytest.raises(CaseError, match="motion: .*ramps"):
        case_from_dict(_wedge({"kind": "stroke", "stroke": "10 mm", "speed": "0.1 m/s",
                               "ramp_time": "0.5 s"}))


# ------------------------------------------------------------------------- the [motion] kinds


def test_points_stay_the_default_kind():
    case = case_from_dict(_wedge({"points": [[0, 0], ["2 s", "30 mm/s"]]}))
    assert case.motion.kind == "points" and end_time(case) == 2.0
    assert motion_for_case(case.motion).velocity(1.0) == pytest.approx(0.015, rel=1e-15)
    bare = case_from_dict({k: v for k, v in _wedge({}).items() if k != "motion"})
    assert bare.motion.points == [(0.0, 0.0), (1.0, 0.0)] and end_time(bare) == 1.0


def test_sine_keys_with_units_and_defaults():
    case = case_from_dict(_wedge({"kind": "sine", "amplitude": "30 mm/s", "frequency": "2 Hz",
                                  "cycles": 3, "phase": "90 deg"}))
    m = case.motion
    assert (m.amplitude, m.frequency, m.mean_velocity) == (0.03, 2.0, 0.0)
    assert m.phase == pytest.approx(0.5 * math.pi, rel=1e-15)
    assert end_time(case) == pytest.approx(1.5, rel=1e-15)  # 3 cycles at 2 Hz
    p = motion_for_case(m)
    assert p.velocity(0.0) == pytest.approx(0.03, rel=1e-15)  # cos start


def test_stroke_keys_and_end_time():
    case = case_from_dict(_wedge({"kind": "stroke", "stroke": "50 mm", "speed": "100 mm/s",
                                  "acceleration": "2 m/s^2", "cycles": 2,
                                  "dwell_time": "100 ms"}))
    assert case.motion.direction == "positive" and case.motion.dwell_time == pytest.approx(0.1)
    assert end_time(case) == pytest.approx(2.6, rel=1e-14)  # the case above, t_a = V / a


@pytest.mark.parametrize(("motion", "message"), [
    ({"kind": "sine", "amplitude": 0.1, "frequency": 1, "cycles": 1, "points": [[0, 0], [1, 0]]},
     r"points does not belong to kind = 'sine'"),
    ({"points": [[0, 0], [1, 0]], "amplitude": 0.1}, r"amplitude does not belong to kind = 'points'"),
    ({"kind": "stroke", "stroke": 0.05, "speed": 0.1, "ramp_time": 0.1, "phase": 1.0},
     r"phase does not belong to kind = 'stroke' \(it takes stroke, speed"),
    ({"kind": "csv", "file": "v.csv", "cycles": 2}, r"cycles does not belong to kind = 'csv'"),
    ({"kind": "sine", "amplitude": 0.1, "cycles": 1},
     r"kind = 'sine' needs amplitude, frequency; missing frequency"),
    ({"kind": "sine", "amplitude": 0.1, "frequency": 1, "cycles": 1, "duration": 2},
     r"exactly one of duration or cycles"),
    ({"kind": "stroke", "stroke": 0.05, "speed": 0.1}, r"exactly one of ramp_time or acceleration"),
    ({"kind": "stroke", "stroke": 0.05, "speed": 0.1, "ramp_time": 0.1, "cycles": 1.5},
     r"whole number of cycles"),
    ({"kind": "stroke", "stroke": 0.05, "speed": "-0.1 m/s", "ramp_time": 0.1},
     r"motion.speed = '-0.1 m/s': must be positive"),
    ({"kind": "sine", "amplitude": "1 mm", "frequency": 1, "cycles": 1}, r"not a velocity"),
    ({"kind": "sin"}, r"motion.kind = 'sin': not allowed.*Did you mean 'sine'"),
    ({"kind": "sine", "amplitud": 0.1}, r"unknown key 'amplitud'.*Did you mean 'amplitude'"),
])
def test_motion_errors_name_the_field_and_kind(motion, message):
    with pytest.raises(CaseError, match=message):
        case_from_dict(_wedge(motion))


@pytest.mark.parametrize("motion", [
    {"kind": "sine", "amplitude": "30 mm/s", "frequency": "2 Hz", "duration": "1 s"},
    {"kind": "stroke", "stroke": "50 mm", "speed": "0.1 m/s", "ramp_time": "50 ms",
     "direction": "negative"},
    {"points": [[0, 0], [1, 0.5]]},
])
def test_stored_case_text_reads_back_to_the_same_motion(motion):
    # results store case_to_toml(case): it must load again (defaults filled in belong to the kind)
    case = case_from_dict(_wedge(motion))
    again = case_from_dict(tomllib.loads(case_to_toml(case)))
    assert again.motion == case.motion


# ------------------------------------------------------------------------------------- CSV


def test_csv_with_units_in_the_header(tmp_path):
    f = tmp_path / "v.csv"
    f.write_text("# rig log\ntime [ms], velocity [mm/s]\n0, 0\n100, 20\n300; -10\n")
    p = read_velocity_csv(f)
    assert p.times == (0.0, 0.1, 0.3)
    np.testing.assert_allclose(p.velocities, (0.0, 0.02, -0.01), rtol=1e-15)
    # displacement: trapezoids 0.5*0.02*0.1 + 0.5*(0.02-0.01)*0.2 = 2e-3 m
    assert p.displacement(0.3) == pytest.approx(2e-3, rel=1e-14)


def test_csv_case_resolves_against_base_dir_and_follows_the_file(tmp_path, monkeypatch):
    (tmp_path / "v.csv").write_text("t\tv\n0\t0\n0.5\t0.1\n2.0\t0.1\n")
    case = case_from_dict(_wedge({"kind": "csv", "file": "v.csv"}))
    p = motion_for_case(case.motion, base_dir=tmp_path)
    assert p.end_time == 2.0 and p.velocity(0.25) == pytest.approx(0.05, rel=1e-15)
    monkeypatch.chdir(tmp_path)  # without a base_dir: the working directory
    assert end_time(case) == 2.0


def test_case_file_names_are_taken_from_its_folder(tmp_path, monkeypatch):
    # a case file names its velocity table relative to itself: it is found from any working
    # directory (and the Case holds the absolute name, so the stationary run's child process,
    # which reads the case from a temporary folder, finds it too); --set names stay as given
    folder = tmp_path / "cases"
    folder.mkdir()
    (folder / "v.csv").write_text("t, v\n0, 0\n0.5, 0.1\n")
    data = tomllib.loads(bundled_case_path("journal_wedge.toml").read_text())
    data["motion"] = {"kind": "csv", "file": "v.csv"}
    (folder / "wedge.toml").write_text(tomli_w.dumps(data))
    elsewhere = tmp_path / "elsewhere"
    elsewhere.mkdir()
    monkeypatch.chdir(elsewhere)
    case = sealehl.load_case("../cases/wedge.toml")
    assert Path(case.motion.file) == (folder / "v.csv").resolve()
    assert motion_for_case(case.motion).velocity(0.25) == pytest.approx(0.05, rel=1e-15)
    assert sealehl.load_case(str(folder / "wedge.toml"),
                             ["motion.file=w.csv"]).motion.file == "w.csv"
    with pytest.raises(CaseError, match=r"motion.file = .*v.csv': no such file"):
        (folder / "v.csv").unlink()
        motion_for_case(sealehl.load_case(folder / "wedge.toml").motion)


def test_working_directory_names_reach_the_stationary_child(tmp_path, monkeypatch):
    # a Case built in Python names its table relative to the working directory; the
    # stationary variant's child process reads its case from a temporary folder, so the name
    # must reach it absolute
    (tmp_path / "v.csv").write_text("t, v\n0, 0\n0.5, 0.1\n")
    monkeypatch.chdir(tmp_path)
    data = _wedge({"kind": "csv", "file": "v.csv"})
    data["output"] = {"compare_stationary": True, "plots": False}
    ds = sealehl.run(case_from_dict(data), tmp_path / "out")
    assert ds.attrs["status"] == "completed"
    assert ds.attrs["stationary_status"] == "completed", ds.attrs.get("stationary_failure")


@pytest.mark.parametrize(("text", "message"), [
    ("0, 0\n1, 0.1\n1, 0.2\n", r"v.csv line 3: times must increase strictly"),
    ("0.1, 0\n1, 0.1\n", r"v.csv line 1: the first time must be 0"),
    ("t, v\n0, 0\nx, 1\n", r"v.csv line 3: not numbers"),
    ("0, 0\n", r"has 1 data rows; need at least 2"),
    ("time [kg], v\n0, 0\n1, 1\n", r"header 'time \[kg\]'.*not a time"),
    ("0\n1\n", r"expected two columns"),
])
def test_csv_errors_name_file_and_line(tmp_path, text, message):
    f = tmp_path / "v.csv"
    f.write_text(text)
    with pytest.raises(CaseError, match=message):
        read_velocity_csv(f)


def test_csv_missing_file_names_the_field(tmp_path):
    case = case_from_dict(_wedge({"kind": "csv", "file": "nope.csv"}))
    with pytest.raises(CaseError, match=r"motion.file = 'nope.csv': no such file"):
        motion_for_case(case.motion, base_dir=tmp_path)


# ------------------------------------------------------------------------------ end to end


def test_journal_wedge_runs_a_sine_motion(tmp_path):
    # the bundled wedge, its [motion] replaced through --set overrides: the run completes, lands
    # on the protocol's end, and records the sine itself as the rod velocity (to round-off)
    data = tomllib.loads(bundled_case_path("journal_wedge.toml").read_text())
    del data["motion"]  # --set cannot remove the file's points, which a sine does not take
    case_file = tmp_path / "wedge.toml"
    case_file.write_text(tomli_w.dumps(data))
    ds = sealehl.simulate(case_file, overrides=[
        "motion.kind=sine", "motion.amplitude=0.25 m/s", "motion.mean_velocity=0.25 m/s",
        "motion.frequency=1 Hz", "motion.cycles=1", 'motion.phase="-90 deg"',
        "geometry.nodes=41", "solver.dt_max=0.05", "output.snapshots=[0.5]",
    ])
    assert ds.attrs["status"] == "completed", ds.attrs.get("failure")
    t = ds["time"].values
    assert t[-1] == pytest.approx(1.0, rel=1e-14)
    sine = 0.25 + 0.25 * np.sin(2 * np.pi * t - 0.5 * np.pi)
    np.testing.assert_allclose(ds["rod_velocity"].values, sine, rtol=0, atol=1e-12)
    # the film carries load while the rod moves: positive pressure force at the 0.5 m/s peak
    i = int(np.argmin(abs(t - 0.5)))
    assert ds["normal_force_fluid"].values[i] > 0.0


def test_docs_motion_examples_are_valid(tmp_path, monkeypatch, repo):
    # every [motion] example in docs/case-file.md loads; the end times its comments state hold
    doc = (repo / "docs" / "case-file.md").read_text(encoding="utf-8")
    section = doc.split("## `[motion]`", 1)[1].split("\n## ", 1)[0]
    block = section.split("```toml\n", 1)[1].split("```", 1)[0]
    examples = ["[motion]" + text for text in block.split("[motion]")[1:]]
    (tmp_path / "rod_velocity.csv").write_text("time [s], velocity [m/s]\n0, 0\n0.5, 0.1\n")
    monkeypatch.chdir(tmp_path)
    ends = [end_time(case_from_dict(_wedge(tomllib.loads(text)["motion"]))) for text in examples]
    assert ends == pytest.approx([2.0, 3.0, 2.6, 0.5], rel=1e-14)
