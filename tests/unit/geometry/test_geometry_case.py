"""[geometry] sections for meshed seals: parsing, units, clear errors, and driving the meshers."""

from __future__ import annotations

import math

import pytest
from geometry_checks import check_mesh_invariants

from sealehl.case import LipGeometry, ORingGeometry, SliderGeometry, case_from_dict
from sealehl.errors import CaseError
from sealehl.geometry import lip_mesh, oring_mesh

LUB = {"kinematic_viscosity": "137 mm^2/s"}


def _geometry(g):
    return case_from_dict({"geometry": g, "lubricant": LUB}).geometry


def test_oring_section_drives_the_mesher():
    g = _geometry({"kind": "oring", "diameter": "5 mm", "width": "40 mm",
                   "contact_element_size": "100 um", "element_size": "0.5 mm", "growth": 0.2,
                   "held_angle": "60 deg"})
    assert isinstance(g, ORingGeometry)
    # units converted to SI; the angle to radians
    assert g.diameter == pytest.approx(5e-3) and g.held_angle == pytest.approx(math.pi / 3)
    m = oring_mesh(g.diameter, contact_element_size=g.contact_element_size,
                   element_size=g.element_size, held_angle=g.held_angle, growth=g.growth,
                   center_height=g.y_offset + g.diameter / 2, contact_layers=g.contact_layers)
    check_mesh_invariants(m)


def test_axisymmetric_offset_and_lip():
    g = _geometry({"kind": "lip", "plane": "axisymmetric", "rod_radius": "10 mm",
                   "points": [["-2 mm", "10.6 mm"], ["0 mm", "10 mm"], ["1 mm", "10.5 mm"],
                              ["2 mm", "11 mm"], ["2 mm", "13 mm"], ["-2 mm", "13 mm"]],
                   "film_segment": [0, 2], "held_segment": [4, 5],
                   "contact_element_size": "50 um", "element_size": "0.4 mm"})
    assert isinstance(g, LipGeometry) and g.y_offset == pytest.approx(10e-3)
    m = lip_mesh(g.points, contact_element_size=g.contact_element_size,
                 element_size=g.element_size, film_segment=g.film_segment,
                 held_segment=g.held_segment, spline=g.spline, growth=0.2)
    check_mesh_invariants(m)
    assert m.nodes[:, 1].min() == pytest.approx(10e-3)


def test_slider_stays_the_default_kind():
    # cases written before the meshed kinds existed have no `kind`
    assert isinstance(_geometry({"h_inlet": "50 um", "h_outlet": "10 um"}), SliderGeometry)


@pytest.mark.parametrize(
    ("g", "match"),
    [
        ({"kind": "orng", "diameter": "5 mm"}, "kind = 'orng'.*Did you mean 'oring'"),
        ({"kind": "oring", "diametr": "5 mm"}, "unknown key 'diametr'.*Did you mean 'diameter'"),
        ({"kind": "oring"}, "geometry.diameter: required"),
        ({"kind": "oring", "diameter": "5 kg"}, "not a length"),
        ({"kind": "oring", "diameter": "5 mm", "plane": "axisymmetric"}, "needs rod_radius"),
        ({"kind": "oring", "diameter": "5 mm", "contact_layers": 3}, "must be even"),
        ({"kind": "oring", "diameter": "5 mm", "contact_half_width": "3 mm"}, "radius"),
        ({"kind": "rectangle", "length": "4 mm", "height": "2 mm"}, "contact_element_size"),
        ({"kind": "mesh", "file": "a.msh", "scale": 0}, "scale"),
        ({"kind": "slider", "h_inlet": 1e-5, "h_outlet": 1e-5, "lenght": 1},
         "unknown key 'lenght'.*Did you mean 'length'"),
    ],
)
def test_errors_name_the_field(g, match):
    with pytest.raises(CaseError, match=match):
        _geometry(g)
