"""The Stribeck study without a simulation: the speed range, the steady-state criterion, the
contact band and central film, the regimes, the curve Dataset and its files."""

from __future__ import annotations

import pickle

import numpy as np
import pytest
import xarray as xr

import sealehl
from sealehl.errors import CaseError
from sealehl.studies import steady, steady_curve
from sealehl.studies.steady import SteadyCriterion, SteadyRun, constant_speed_case, steady_point
from sealehl.studies.steady_curve import curve_dataset, regime_of, write_curve
from sealehl.studies.stribeck import parse_speeds


@pytest.fixture(scope="module")
def rig():
    return sealehl.load_case("test_rig")


# ------------------------------------------------------------------ speeds
def test_log_range_is_geometric_with_both_ends():
    v = parse_speeds("1e-4:1", 20)
    assert len(v) == 20
    # both ends exactly (geomspace), constant ratio 10^(4/19) to round-off
    assert v[0] == pytest.approx(1e-4, rel=1e-12) and v[-1] == pytest.approx(1.0, rel=1e-12)
    np.testing.assert_allclose(v[1:] / v[:-1], 10 ** (4 / 19), rtol=1e-12)


def test_speeds_with_units_and_lists():
    np.testing.assert_allclose(parse_speeds("0.1 mm/s:1 m/s", 3), [1e-4, 1e-2, 1.0], rtol=1e-12)
    # a list is sorted and deduplicated; --points does not apply to it
    np.testing.assert_array_equal(parse_speeds("0.1, 0.01,0.1,1", 2), [0.01, 0.1, 1.0])
    np.testing.assert_allclose(parse_speeds("30 mm/s,0.1", 7), [0.03, 0.1], rtol=1e-12)


@pytest.mark.parametrize("text, match", [
    ("1e-4;1", r"--speeds '1e-4;1'.*not a velocity"),
    ("1e-4:", r"--speeds '1e-4:': expected LOW:HIGH or V1,V2"),
    ("1:2:3", r"expected LOW:HIGH"),
    ("", r"give a speed range"),
    ("abc:1", r"cannot read 'abc'"),
    ("0:1", r"speed '0' must be positive"),
    ("-0.1,0.2", r"speed '-0.1' must be positive"),
    ("1:1e-4", r"LOW must be below HIGH"),
    ("1 mm:2 mm", r"is not a velocity"),
    ("nan:1", r"must be a finite velocity"),
])
def test_malformed_speeds_name_the_option_and_an_example(text, match):
    with pytest.raises(CaseError, match=match) as err:
        parse_speeds(text, 20)
    assert "e.g. --speeds 1e-4:1" in str(err.value)


@pytest.mark.parametrize("points", [1, 0, -3])
def test_a_range_needs_two_points(points):
    with pytest.raises(CaseError, match=rf"--points {points}: .*at least 2 points"):
        parse_speeds("1e-3:1", points)


# ------------------------------------------------------------------ criterion and point case
@pytest.mark.parametrize("field, value", [("tolerance", -1e-3), ("tolerance", 2.0),
                                          ("window", 0.0), ("max_step", float("nan"))])
def test_criterion_refuses_bad_values_by_name(field, value):
    with pytest.raises(CaseError, match=rf"{field} = "):
        SteadyCriterion(**{field: value})


def test_point_case_is_the_case_at_one_constant_speed(rig):
    c = constant_speed_case(rig, 0.03)
    assert steady.point_speed(c) == 0.03
    assert {v for _, v in c.motion.points} == {0.03}
    # steady sliding has no acceleration: quasi-static; no error control, no comparison run
    assert (c.dynamics.inertia, c.solver.error_tolerance, c.output.compare_stationary,
            c.output.frames) == (False, None, False, 0)
    # the physics of the case is unchanged
    assert (c.film, c.contact, c.friction, c.material, c.load) == (
        rig.film, rig.contact, rig.friction, rig.material, rig.load)
    with pytest.raises(CaseError, match="rigid pad"):
        constant_speed_case(sealehl.load_case("journal_wedge"), 0.1)
    with pytest.raises(CaseError, match="must be positive"):
        constant_speed_case(rig, 0.0)


def test_rest_key_ignores_motion_and_steps_only(rig):
    # points at different speeds share the rested state; another load does not
    a, b = constant_speed_case(rig, 1e-3), constant_speed_case(rig, 1.0)
    b = b.model_copy(update={"solver": b.solver.model_copy(update={"dt_max": 7.0})})
    assert steady._rest_key(a) == steady._rest_key(b)
    other = a.model_copy(update={"load": a.load.model_copy(update={"normal_force": 20.0})})
    assert steady._rest_key(other) != steady._rest_key(a)


def test_change_over_the_window():
    # marks (sliding, friction, film): nothing to judge until the window is covered, then the
    # change against the last mark at least the window back; friction relative to
    # max(|F|, 1e-3 x the load)
    marks = [(0.0, 1.0, 100e-9), (2e-3, 0.5, 200e-9)]
    assert steady._change(marks, 5e-3, 31.1) is None
    marks.append((6e-3, 0.52, 202e-9))
    df, dh = steady._change(marks, 5e-3, 31.1)
    assert df == pytest.approx(0.48 / 0.52, rel=1e-12) and dh == pytest.approx(102 / 202, rel=1e-12)
    marks.append((13e-3, 0.0, 202e-9))  # friction through zero: relative to 1e-3 x 31.1 N
    assert steady._change(marks, 5e-3, 31.1)[0] == pytest.approx(0.52 / 0.0311, rel=1e-12)


def test_compute_is_named_by_its_criterion_and_pickles():
    from sealehl.studies.engine import compute_name

    assert compute_name(steady_point) == "sealehl.studies.steady.steady_point"
    a, b = SteadyRun(SteadyCriterion(tolerance=1e-3)), SteadyRun(SteadyCriterion(tolerance=1e-4))
    assert compute_name(a) != compute_name(b)
    assert "tolerance=0.0001" in compute_name(b)
    assert pickle.loads(pickle.dumps(b)) == b


# ------------------------------------------------------------------ contact band, central film
def test_contact_band_of_a_hertz_pressure():
    # p = sqrt(1 - (x/b)^2): above 10 % of its peak where |x| < b sqrt(0.99); the ends are
    # bracketed by nodes 5 um apart, and linear interpolation of the steep edge between them
    # puts each within half a spacing (measured 1.1 um)
    b = 0.45e-3
    x = np.linspace(-1e-3, 1e-3, 401)
    p = np.sqrt(np.clip(1 - (x / b) ** 2, 0, None))
    lo, hi = steady.contact_band(x, p)
    assert lo == pytest.approx(-b * np.sqrt(0.99), abs=2.5e-6)
    assert hi == pytest.approx(b * np.sqrt(0.99), abs=2.5e-6)
    assert lo == pytest.approx(-hi, rel=1e-12)  # (a symmetric profile on symmetric nodes)


def test_central_film_is_the_mean_over_the_central_fifth():
    # a linear film under a contact centred at 0.2 mm (nodes symmetric about it): its mean over
    # the central 20 % is its value at the centre, exactly for a linear profile; the pressure
    # is shared between fluid and solid, the band is of their sum
    x = 0.2e-3 + np.linspace(-1e-3, 1e-3, 201)
    p = 1e6 * np.sqrt(np.clip(1 - ((x - 0.2e-3) / 0.5e-3) ** 2, 0, None))
    h = 1e-6 + 1e-4 * x
    h_c, width = steady.central_film({"x": x, "film_thickness": h, "fluid_pressure": 0.3 * p,
                                      "solid_pressure": 0.7 * p})
    assert width == pytest.approx(1e-3 * np.sqrt(0.99), abs=1e-5)  # (two ends, 5 um each)
    assert h_c == pytest.approx(1e-6 + 1e-4 * 0.2e-3, rel=1e-12)


# ------------------------------------------------------------------ regimes and the curve
@pytest.mark.parametrize("share, ratio, regime", [
    (0.95, 0.1, "boundary"), (0.9, 0.5, "boundary"), (0.5, 1.0, "mixed"), (0.006, 1.7, "mixed"),
    (1e-3, 3.0, "full film"), (0.0, 24.0, "full film"), (np.nan, np.nan, ""),
    (0.005, np.nan, "full film"), (0.02, np.nan, "mixed")])  # (nan ratio: a smooth rod)
def test_regime_thresholds(share, ratio, regime):
    assert regime_of(share, ratio) == regime


def _point(speed, F, Fs, Ns, h_c, h_min, steady_=1, status="completed", n=4):
    """A point Dataset as SteadyRun returns it, with constant values over n steps."""
    data = {"friction_force": F, "friction_force_solid": Fs, "friction_force_fluid": F - Fs,
            "normal_force_solid": Ns, "normal_force_fluid": 31.1 - Ns,
            "min_film_thickness": h_min, "central_film_thickness": h_c,
            "contact_width": 1e-3, "flow_rate": 0.0, "sliding_distance": 0.1}
    ds = xr.Dataset({k: ("time", np.full(n, v)) for k, v in data.items()},
                    coords={"time": np.arange(n, dtype=float)})
    ds.attrs.update(status=status, steady=steady_, speed=speed)
    if status == "failed":
        ds.attrs["failure"] = "step failed at dt_min"
    return ds


@pytest.fixture(scope="module")
def curve(rig):
    speeds = np.array([1e-3, 1e-2, 0.1, 0.3, 1.0])
    moes = steady_curve.moes_central_films(rig, speeds)
    results = [("completed", _point(1e-3, 9.0, 8.9, 28.5, 40e-9, 20e-9), None),
               ("failed", _point(1e-2, 5.0, 4.0, 5.0, 0.2e-6, 0.1e-6, status="failed"), "x"),
               ("completed", _point(0.1, 0.3, 0.01, 0.005, moes[2], 0.8 * moes[2]), None),
               ("completed", _point(0.3, 0.45, 0.0, 0.0, moes[3], 0.8 * moes[3], 0), None),
               ("error", None, "RuntimeError: worker died")]
    return curve_dataset(rig, speeds, results, SteadyCriterion())


def test_curve_dataset_values_and_statuses(curve):
    ds = curve
    assert ds["speed"].attrs["units"] == "m/s" and ds["friction_force"].attrs["units"] == "N"
    assert list(ds["status"].values) == ["completed", "failed", "completed", "completed", "error"]
    assert ds["message"].values[1] == "step failed at dt_min"  # the point's own reason
    # failed and errored points are NaN, not their last partial step
    assert np.isnan(ds["friction_force"].values[[1, 4]]).all()
    assert list(ds["regime"].values) == ["boundary", "", "full film", "full film", ""]
    assert list(ds["steady"].values) == [1, 0, 1, 0, 0]
    np.testing.assert_allclose(ds["solid_load_share"].values[0], 28.5 / 31.1, rtol=1e-12)
    np.testing.assert_allclose(ds["friction_coefficient"].values[2], 0.3 / 31.1, rtol=1e-12)
    sigma = ds.attrs["rms_roughness"]
    assert sigma == pytest.approx(0.25e-6, rel=0.02)  # the bundled ground-steel drum
    np.testing.assert_allclose(ds["min_film_ratio"].values[0], 20e-9 / sigma, rtol=1e-12)
    # one steady full-film point: no exponent (needs two)
    assert np.isnan(ds.attrs["full_film_speed_exponent"])


def test_moes_reference_of_the_rig(rig):
    # R = 2.5 mm, w = 31.1 N / 40 mm, E' from the rubber's small-strain moduli
    from sealehl.film.ehl_formulas import moes_central_film, moes_groups, moes_speed_exponent

    h = steady_curve.moes_central_films(rig, [0.1, 1.0])
    E, nu = 9.344e6, 0.480  # docs/theory/ehl.md
    Ep = 2 * E / (1 - nu**2)
    ref = moes_central_film(31.1 / 0.04, 2.5e-3, Ep, rig.lubricant.eta, 0.1)
    assert h[0] == pytest.approx(ref, rel=2e-3)  # (E, nu rounded to 4 digits in the doc)
    M = moes_groups(31.1 / 0.04, 2.5e-3, Ep, rig.lubricant.eta, 0.3)["M"]
    assert steady_curve.speed_exponent([0.1, 1.0], h) == pytest.approx(
        float(moes_speed_exponent(M)), abs=0.01)  # (the local exponent mid-range)
    squeeze = sealehl.load_case("test_rig", ['load={squeeze="0.3 mm"}'])
    assert np.isnan(steady_curve.moes_central_films(squeeze, [0.1])).all()


def test_curve_files(curve, tmp_path):
    write_curve(curve, tmp_path)
    back = xr.load_dataset(tmp_path / "stribeck.nc")
    np.testing.assert_array_equal(back["friction_force"].values, curve["friction_force"].values)
    assert list(back["regime"].values) == list(curve["regime"].values)
    rows = (tmp_path / "stribeck.csv").read_text().splitlines()
    header = rows[0].split(",")
    assert header[:3] == ["speed_m_per_s", "friction_force_N", "friction_force_solid_N"]
    assert "regime" in header and "flow_rate_m3_per_s" in header
    assert len(rows) == 1 + curve.sizes["speed"]
    assert (tmp_path / "stribeck.png").stat().st_size > 10_000
    assert not [p for p in tmp_path.iterdir() if p.name.startswith(".")]  # no temp left


def test_regime_bands_of_the_figure():
    from sealehl.plots.stribeck import regime_spans

    spans = regime_spans([1e-3, 1e-2, 1e-1, 1.0], ["mixed", "mixed", "full film", "full film"])
    # two bands meeting at the geometric mid-point of 1e-2 and 1e-1, half a decade beyond ends
    assert [s[2] for s in spans] == ["mixed", "full film"]
    assert spans[0][1] == pytest.approx(10**-1.5, rel=1e-12) == spans[1][0]
    assert spans[0][0] == pytest.approx(10**-3.5, rel=1e-12)
    assert spans[1][1] == pytest.approx(10**0.5, rel=1e-12)
