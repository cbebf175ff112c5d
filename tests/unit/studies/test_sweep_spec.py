"""Sweep files read into points: the schema, ranges, labels in SI, keys, and one clear message
for every bad input (before any worker starts). On the rigid-pad wedge: no mesh, no JAX."""

from __future__ import annotations

import math

import pytest

import sealehl
from sealehl.case import bundled_case_path
from sealehl.errors import CaseError
from sealehl.stationary import stationary_variant
from sealehl.studies.engine import make_point, point_key
from sealehl.studies.sweep_spec import read_sweep, sweep_from_dict

WEDGE = {"case": "journal_wedge", "set": ["geometry.nodes=41"]}


def _spec(sweep: dict, **top):
    return sweep_from_dict({**WEDGE, **top, "sweep": sweep})


def test_cartesian_points_are_the_cases_load_case_gives():
    spec = _spec({"lubricant.kinematic_viscosity": ["46 mm^2/s", "137 mm^2/s"],
                  "geometry.h_outlet": ["5 um", "10 um", "20 um"]})
    assert spec.shape == (2, 3) and len(spec.points) == 6
    # C order: the last key varies fastest
    p = spec.points[1 * 3 + 2]
    case = sealehl.load_case("journal_wedge", ["geometry.nodes=41",
                                               'lubricant.kinematic_viscosity="137 mm^2/s"',
                                               'geometry.h_outlet="20 um"'])
    assert p.case == case
    assert p.key == point_key(case)
    # labels are the case's own SI values (the same numbers the run uses)
    assert p.labels == {"lubricant.kinematic_viscosity": case.lubricant.kinematic_viscosity,
                        "geometry.h_outlet": case.geometry.h_outlet}
    assert p.labels["geometry.h_outlet"] == pytest.approx(20e-6, rel=1e-12)
    viscosity = spec.axes[0]
    assert viscosity.units == "m^2/s" and viscosity.labels == pytest.approx((46e-6, 137e-6),
                                                                            rel=1e-12)
    assert len({q.key for q in spec.points}) == 6  # a different case, a different key


def test_nested_keys_mean_the_same_as_quoted_ones():
    quoted = _spec({"lubricant.kinematic_viscosity": ["46 mm^2/s", "137 mm^2/s"]})
    nested = _spec({"lubricant": {"kinematic_viscosity": ["46 mm^2/s", "137 mm^2/s"]}})
    assert [p.key for p in quoted.points] == [p.key for p in nested.points]


def test_zip_takes_the_ith_value_of_each_key():
    spec = _spec({"geometry.h_inlet": ["40 um", "60 um"], "geometry.h_outlet": ["8 um", "12 um"]},
                 combine="zip")
    assert spec.shape == (2,)
    pairs = [v for p in spec.points for v in (p.case.geometry.h_inlet, p.case.geometry.h_outlet)]
    assert pairs == pytest.approx([40e-6, 8e-6, 60e-6, 12e-6], rel=1e-12)


def test_ranges_linear_and_log_in_the_units_of_start():
    spec = _spec({"lubricant.kinematic_viscosity": {"start": "10 mm^2/s", "stop": "1000 mm^2/s",
                                                    "num": 3, "spacing": "log"},
                  "geometry.h_outlet": {"start": 5e-6, "stop": 15e-6, "num": 3},
                  "geometry.nodes": {"start": 21, "stop": 41, "num": 3}},
                 set=[])
    # log: 10, 100, 1000 mm^2/s; endpoints exact up to the unit conversion (1 ulp)
    assert spec.axes[0].labels == pytest.approx((1e-5, 1e-4, 1e-3), rel=1e-12)
    assert spec.axes[1].labels == pytest.approx((5e-6, 10e-6, 15e-6), rel=1e-12)
    # a whole-number range stays whole (a count of nodes)
    assert spec.axes[2].values == (21, 31, 41)


def test_text_and_boolean_keys_are_labelled_by_their_value():
    spec = _spec({"film.cavitation": ["clamp", "mass-conserving"],
                  "film.transient": [True, False]})
    assert spec.axes[0].labels == ("clamp", "mass-conserving") and spec.axes[0].units is None
    assert spec.axes[1].labels == ("true", "false")


def test_a_case_with_the_stationary_comparison_gets_a_stationary_point_beside_each():
    spec = _spec({"geometry.h_outlet": ["5 um", "10 um"]},
                 set=["geometry.nodes=41", "output.compare_stationary=true"])
    assert spec.variants == ("case", "stationary") and spec.shape == (2, 2)
    case, stationary = spec.points[2], spec.points[3]
    assert stationary.case == stationary_variant(case.case)
    assert stationary.labels == {"geometry.h_outlet": case.labels["geometry.h_outlet"],
                                 "variant": "stationary"}


def test_a_sweep_file_takes_its_case_from_its_own_folder(tmp_path):
    case = tmp_path / "cases" / "pad.toml"
    case.parent.mkdir()
    case.write_text(bundled_case_path("journal_wedge.toml").read_text())
    sweep = tmp_path / "cases" / "SWEEP.toml"
    sweep.write_text('case = "pad.toml"\nset = ["geometry.nodes=41"]\n'
                     '[sweep]\n"geometry.h_outlet" = ["5 um", "10 um"]\n')
    spec = read_sweep(sweep)
    assert spec.case == str(case) and spec.text == sweep.read_text()
    assert spec.points[0].case == sealehl.load_case(case, ["geometry.nodes=41",
                                                           'geometry.h_outlet="5 um"'])


def test_the_key_covers_the_compute_and_the_input_files(tmp_path):
    table = tmp_path / "v.csv"
    table.write_text("time,velocity\n0,0\n1,0.5\n")
    case = sealehl.load_case("journal_wedge", [f'motion={{kind="csv", file="{table}"}}'])
    key = point_key(case)
    assert make_point(case, {}).key == key  # stable: the same case, the same key
    assert point_key(case, compute=sealehl.stationary_variant) != key
    table.write_text("time,velocity\n0,0\n1,0.25\n")  # the same name, another motion
    assert point_key(case) != key


@pytest.mark.parametrize(("sweep", "top", "message"), [
    ({"lubricant.kinematic_viscosty": ["46 mm^2/s"]}, {},
     r"kinematic_viscosty.*value 1 of 1.*Did you mean 'kinematic_viscosity'"),
    ({"lubricant.kinematic_viscosity": ["46 mm^2/s", "5 mm"]}, {},
     r"value 2 of 2 \('5 mm'\).*lubricant.kinematic_viscosity = '5 mm'.*kinematic viscosity"),
    ({"lubricant.kinematic_viscosity": ["46 mm^2/s", "46e-6 m^2/s"]}, {},
     r"values 1 and 2 .* are the same"),
    ({"geometry.h_inlet": ["40 um"], "geometry.h_outlet": ["8 um", "12 um"]}, {"combine": "zip"},
     r"same number of values.*geometry.h_inlet 1, geometry.h_outlet 2"),
    ({"geometry.h_outlet": ["8 um"]}, {"combine": "zipp"}, r"combine = 'zipp'.*Did you mean 'zip'"),
    ({"geometry.h_outlet": ["8 um"]}, {"case": "journal_wedg"},
     r"no bundled case of that name. Did you mean 'journal_wedge'"),
    ({"geometry.h_outlet": ["8 um"]}, {"combin": "zip"}, r"unknown key 'combin'.*'combine'"),
    ({"geometry.nodes": ["8 um"]}, {}, r"geometry.nodes"),
    ({"geometry.h_outlet": "8 um"}, {}, r"give a list of values"),
    ({"geometry.h_outlet": {"start": "1 um", "stop": "2 um", "nmu": 3}}, {},
     r"unknown range key 'nmu'.*Did you mean 'num'"),
    ({"geometry.h_outlet": {"start": "1 um", "stop": "2 s", "num": 3}}, {},
     r"not two quantities of one dimension"),
    ({"geometry.h_outlet": {"start": 0, "stop": 1e-5, "num": 3, "spacing": "log"}}, {},
     r"'log' needs start and stop above zero"),
    ({"output.compare_stationary": [True, False]}, {}, r"cannot be swept"),
    ({"h_outlet": ["8 um"]}, {}, r"a dotted case path"),
    ({}, {}, r"\[sweep\] is missing or empty"),
])
def test_bad_input_is_one_message_naming_the_field(sweep, top, message):
    with pytest.raises(CaseError, match="(?s)" + message):
        _spec(sweep, **top)


def test_a_combination_that_is_invalid_names_the_point():
    # each value is valid on the base case, the pair (2 mm long, step at 3 mm) is not
    with pytest.raises(CaseError, match=r"(?s)the point geometry.length = '2 mm', "
                       r"geometry.step_position = '3 mm'.*0 < step_position < length"):
        _spec({"geometry.length": ["2 mm", "5 mm"], "geometry.step_position": ["1 mm", "3 mm"]},
              set=["geometry.nodes=41", 'geometry.profile="step"',
                   'geometry.step_position="1 mm"'])


def test_a_swept_key_replaces_its_value_in_set():
    spec = _spec({"geometry.nodes": [21, 61]})  # (set has geometry.nodes=41)
    assert [p.case.geometry.nodes for p in spec.points] == [21, 61]


def test_a_point_too_large_to_run_is_refused_before_it_runs():
    # the work estimate of each point (solver.max_steps): 1 s at dt_max = 1e-6 s
    with pytest.raises(CaseError, match=r"(?s)the point solver.dt_max = '1e-6 s'.*max_steps"):
        _spec({"solver.dt_max": ["0.05 s", "1e-6 s"]},
              set=["geometry.nodes=41", "solver.dt_initial=1e-7", "solver.dt_min=1e-8"])


def test_the_example_sweep_file_is_valid(repo):
    spec = read_sweep(repo / "examples" / "sweeps" / "speed_viscosity.toml")
    assert spec.shape == (3, 2) and spec.variants == ("case",)
    speeds = spec.axes[0].labels
    assert speeds == pytest.approx((1e-3, math.sqrt(1e-3 * 3e-2), 3e-2), rel=1e-12)


def test_too_many_points_are_refused_before_any_is_validated():
    big = {"start": 1e-6, "stop": 2e-5, "num": 200}
    with pytest.raises(CaseError, match="40000 points; a sweep may have at most 10000"):
        _spec({"geometry.h_outlet": big, "geometry.h_inlet": {**big, "start": 3e-5,
                                                              "stop": 6e-5}})
