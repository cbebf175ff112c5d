"""The [gland] section: units, defaults, and the cases a gland contradicts, refused by name."""

from __future__ import annotations

import pytest

from sealehl.case import case_from_dict
from sealehl.errors import CaseError


def _case(gland=None, **sections):
    data = {
        "geometry": {"kind": "oring", "diameter": "3.53 mm", "plane": "axisymmetric",
                     "rod_radius": "10 mm", "contact_element_size": "50 um"},
        "lubricant": {"kinematic_viscosity": "137 mm^2/s"},
        "material": {"model": "neo-hooke", "C10": "1 MPa", "D1": "0.01 1/MPa"},
    }
    if gland is not None:
        data["gland"] = gland
    for k, v in sections.items():
        data.setdefault(k, {}).update(v)
    return data


def test_gland_keys_are_lengths_in_si():
    case = case_from_dict(_case({"depth": "2.9 mm", "width": "4.8 mm"}))
    assert case.gland.depth == pytest.approx(2.9e-3, rel=1e-15)
    assert case.gland.width == pytest.approx(4.8e-3, rel=1e-15)
    assert case.gland.position == 0.0
    assert case.load is None  # mounted by interference: no [load] needed


@pytest.mark.parametrize("gland,match", [
    ({"depth": "-2.9 mm", "width": "4.8 mm"}, r"gland.depth = '-2.9 mm': .*positive"),
    ({"width": "4.8 mm"}, r"gland.depth: required but missing"),
    ({"depth": "2.9 mm", "width": "4.8 mm", "dept": 1}, r"unknown key 'dept'.*Did you mean"),
    ({"depth": "2.9 s", "width": "4.8 mm"}, r"gland.depth = '2.9 s'"),
])
def test_bad_gland_keys_are_named(gland, match):
    with pytest.raises(CaseError, match=match):
        case_from_dict(_case(gland))


def test_force_control_is_refused_in_a_gland():
    with pytest.raises(CaseError, match=r"load.normal_force = 31.1 N: a seal in a \[gland\] is "
                                        r"mounted by interference .* hoop stress"):
        case_from_dict(_case({"depth": "2.9 mm", "width": "4.8 mm"},
                             load={"normal_force": "31.1 N"}))


def test_squeeze_is_refused_in_a_gland():
    with pytest.raises(CaseError, match=r"load.squeeze = 0.0005 m: .*gland.depth"):
        case_from_dict(_case({"depth": "2.9 mm", "width": "4.8 mm"},
                             load={"squeeze": "0.5 mm"}))


def test_a_gland_needs_an_axisymmetric_seal():
    data = _case({"depth": "2.9 mm", "width": "4.8 mm"})
    data["geometry"].pop("plane")
    data["geometry"].pop("rod_radius")
    with pytest.raises(CaseError, match=r"gland: a gland holds an axisymmetric seal.*"
                                        r"plane = 'strain'"):
        case_from_dict(data)


def test_a_seal_without_gland_still_needs_a_load():
    with pytest.raises(CaseError, match=r"give exactly one of normal_force .* or mount the "
                                        r"seal in a \[gland\]"):
        case_from_dict(_case(load={"mount_steps": 4}))
    with pytest.raises(CaseError, match="give exactly one of normal_force"):
        case_from_dict(_case(load={"normal_force": "1 N", "squeeze": "0.1 mm"}))


def test_gland_of_the_case():
    from sealehl.build.gland import gland_for_case

    g = gland_for_case(case_from_dict(_case({"depth": "2.9 mm", "width": "4.8 mm",
                                             "position": "-0.5 mm"})))
    assert (g.rod_radius, g.bottom_radius) == pytest.approx((10e-3, 12.9e-3), rel=1e-15)
    assert (g.inlet_flank, g.outlet_flank) == pytest.approx((-2.9e-3, 1.9e-3), rel=1e-12)


def test_sealed_pressure_is_given_once():
    case = case_from_dict(_case({"depth": "2.9 mm", "width": "4.8 mm", "pressure": "10 MPa"}))
    assert case.gland.pressure == pytest.approx(10e6, rel=1e-15)
    with pytest.raises(CaseError, match=r"film.inlet_pressure = 5e\+06 Pa and gland.pressure = "
                                        r"1e\+07 Pa: .* give it once"):
        case_from_dict(_case({"depth": "2.9 mm", "width": "4.8 mm", "pressure": "10 MPa"},
                             film={"inlet_pressure": "5 MPa"}))
    with pytest.raises(CaseError, match=r"gland.pressure"):
        case_from_dict(_case({"depth": "2.9 mm", "width": "4.8 mm", "pressure": "-1 MPa"}))


def test_sealed_pressure_is_the_films_inlet_pressure():
    from sealehl.build.film import film_parameters

    case = case_from_dict(_case({"depth": "2.9 mm", "width": "4.8 mm", "pressure": "10 MPa"}))
    film = film_parameters(case, 1e6)
    assert (film.p_inlet, film.p_outlet) == (10e6, 0.0)  # atmospheric on the other side
    assert film.p_ref >= 10e6
