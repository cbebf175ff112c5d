"""Case files: units, strict keys with close-match hints, ranges, overrides."""

import pytest

from sealehl import CaseError, load_case
from sealehl.build.motion import end_time
from sealehl.case import case_from_dict, parse_override
from sealehl.units import to_si


def _wedge(**sections):
    data = {"geometry": {"kind": "slider", "h_inlet": "50 um", "h_outlet": "10 um"},
            "lubricant": {"kinematic_viscosity": "137 mm^2/s", "density": "870 kg/m^3"}}
    for k, v in sections.items():
        data.setdefault(k, {}).update(v)
    return data


def test_unit_strings_become_si():
    case = case_from_dict(_wedge(geometry={"length": "5 mm"}))
    assert case.geometry.length == pytest.approx(5e-3, rel=1e-15)
    assert case.geometry.h_inlet == pytest.approx(50e-6, rel=1e-15)
    assert case.lubricant.eta == pytest.approx(137e-6 * 870, rel=1e-15)  # nu * rho
    assert to_si("0.0257 1/MPa", "inverse_pressure") == pytest.approx(2.57e-8, rel=1e-15)
    assert to_si("20 degC", "temperature") == pytest.approx(293.15, rel=1e-15)


def test_bare_numbers_are_si():
    case = case_from_dict(_wedge(geometry={"length": 0.004}))
    assert case.geometry.length == 0.004


def test_unknown_key_suggests_close_match():
    with pytest.raises(CaseError, match=r"lubricant\.kinematic_viscosty: unknown key.*Did you mean 'kinematic_viscosity'"):
        case_from_dict(_wedge(lubricant={"kinematic_viscosty": "1 mm^2/s"}))


def test_unknown_section_suggests_close_match():
    with pytest.raises(CaseError, match=r"Did you mean 'lubricant'"):
        case_from_dict({**_wedge(), "lubricnt": {}})


def test_wrong_dimension_names_field_and_value():
    with pytest.raises(CaseError, match=r"geometry\.length = '5 s'.*not a length"):
        case_from_dict(_wedge(geometry={"length": "5 s"}))


def test_negative_length_rejected_by_name():
    with pytest.raises(CaseError, match=r"geometry\.h_inlet = .*must be positive"):
        case_from_dict(_wedge(geometry={"h_inlet": "-5 um"}))


def test_literal_choice_lists_allowed_values_and_hint():
    with pytest.raises(CaseError, match=r"film\.cavitation = 'mass-conserve'.*Did you mean 'mass-conserving'"):
        case_from_dict(_wedge(film={"cavitation": "mass-conserve"}))


def test_viscosity_given_twice_or_never():
    data = _wedge()
    data["lubricant"]["dynamic_viscosity"] = 0.1
    with pytest.raises(CaseError, match="exactly one of dynamic_viscosity"):
        case_from_dict(data)


def test_motion_times_must_increase():
    with pytest.raises(CaseError, match="times must increase"):
        case_from_dict(_wedge(motion={"points": [[0, 0], [1, 0.1], [0.5, 0.2]]}))


def test_overrides_parse_toml_or_plain_strings():
    assert parse_override("film.transient=false") == (["film", "transient"], False)
    assert parse_override("lubricant.kinematic_viscosity=100 mm^2/s") == (
        ["lubricant", "kinematic_viscosity"], "100 mm^2/s")
    assert parse_override('geometry.nodes=51') == (["geometry", "nodes"], 51)
    with pytest.raises(CaseError, match="section.key=value"):
        parse_override("film.transient")


def test_load_default_case_with_override():
    case = load_case(None, ["lubricant.kinematic_viscosity=100 mm^2/s"])
    assert case.lubricant.kinematic_viscosity == pytest.approx(1e-4, rel=1e-15)


def test_unreadable_or_invalid_toml(tmp_path):
    with pytest.raises(CaseError, match="cannot be read"):
        load_case(tmp_path / "missing.toml")
    bad = tmp_path / "bad.toml"
    bad.write_text("[geometry\nkind = 1")
    with pytest.raises(CaseError, match="not valid TOML"):
        load_case(bad)


def test_override_replaces_a_whole_section_to_switch_its_kind():
    # the bundled rig has a self-affine rod; switching to a smooth rod must drop its spectrum keys
    case = load_case("test_rig", ['rod={roughness="smooth"}',
                                          ('motion={kind="sine", amplitude="5 mm/s", '
                                           'frequency="2 Hz", cycles=1}')])
    assert case.rod.roughness == "smooth" and case.rod.hurst is None
    assert case.motion.kind == "sine" and end_time(case) == pytest.approx(0.5, rel=1e-12)
    with pytest.raises(CaseError, match="section.key"):
        load_case("test_rig", ["rod=smooth"])


def test_friction_inputs_are_checked_by_name():
    # contact-area friction needs its shear strength, and only it uses one; one stiffness only
    with pytest.raises(CaseError, match="shear_strength is required by model = 'contact-area'"):
        load_case("test_rig", ['friction={model="contact-area"}'])
    with pytest.raises(CaseError, match="only used by it"):
        load_case("test_rig", ['friction.shear_strength="1 MPa"'])
    with pytest.raises(CaseError, match="elastic_slip"):
        load_case("test_rig", ['friction.elastic_slip="-1 um"'])
    with pytest.raises(CaseError, match="not both"):
        load_case("test_rig", ['friction.elastic_slip="1 um"',
                               'friction.tangential_stiffness="1e12 Pa/m"'])


@pytest.mark.parametrize("gap", ["1 mm", "1 km"])
def test_a_pad_gap_beyond_the_thin_film_limit_is_refused(gap):
    # the Reynolds equation drops (h/L)^2 terms: a 1 km gap over a 5 mm pad stepped for hours
    with pytest.raises(CaseError, match=r"geometry: h_inlet = .* more than 0.1 x the pad length"):
        case_from_dict(_wedge(geometry={"h_inlet": gap, "h_outlet": gap}))
    case_from_dict(_wedge(geometry={"h_inlet": "0.5 mm", "h_outlet": "0.5 mm"}))  # h/L = 0.1


def test_the_title_can_be_set_from_the_command_line():
    assert load_case("journal_wedge", ['title="pad B"']).title == "pad B"
    with pytest.raises(CaseError, match="the key must be section.key"):
        load_case("journal_wedge", ["density=3"])
