"""The full-film branch of a Stribeck curve against the soft-EHL speed law (issue 16): the
central film of the steady points in full film (h_min / sigma >= 3) follows Moes' isoviscous
line-contact formula for the same case, with its speed exponent 0.6.

The case is the coarse rig of ``tests/integration/test_stribeck.py`` (80 um contact mesh,
relaxed rubber modulus, no rest, second-order Couette gap), at three speeds in full film; the
points are kept in the session folder that test uses (0.1 and 1 m/s are computed once).
"""

from __future__ import annotations

import numpy as np
import pytest

import sealehl
from sealehl.studies.stribeck import stribeck

FAST_RIG = ["geometry.contact_element_size=80 um", "film.couette_gap=muscl",
            "contact.modulus_source=relaxed", "load.rest_time=0"]
SPEEDS = (0.1, 0.3, 1.0)


@pytest.fixture(scope="module")
def curve(tmp_path_factory):
    folder = tmp_path_factory.getbasetemp() / "stribeck_rig"
    folder.mkdir(exist_ok=True)
    case = sealehl.load_case("test_rig", FAST_RIG)
    return stribeck(case, SPEEDS, out_dir=folder, workers=0, plots=False)


def test_full_film_points_are_steady(curve):
    assert list(curve["status"].values) == ["completed"] * 3
    assert list(curve["steady"].values) == [1, 1, 1]
    assert list(curve["regime"].values) == ["full film"] * 3
    # the asperities carry (almost) nothing: the smooth formula's premise
    assert np.all(curve["solid_load_share"].values < 1e-4)


def test_central_film_follows_moes(curve):
    h, moes = curve["central_film_thickness"].values, curve["central_film_moes"].values
    # within 15 % of Moes at each speed: the tolerance of the coupled model's smooth-rod
    # verification (docs/theory/ehl.md); here the 80 um mesh puts ~12 nodes in the contact
    # (measured +6.4 / +1.9 / +1.3 % at 0.1 / 0.3 / 1 m/s)
    np.testing.assert_allclose(h / moes, 1.0, rtol=0.15, err_msg=f"h_c {h}, Moes {moes}")


def test_speed_exponent_of_the_central_film(curve):
    slope = curve.attrs["full_film_speed_exponent"]
    moes = curve.attrs["moes_speed_exponent"]
    # issue 16: 0.6 +- 0.1 (the elastic-isoviscous limit of Moes' formula)
    assert slope == pytest.approx(0.6, abs=0.1)
    # and close to Moes' own exponent over the same speeds (0.602 here, the rigid term adds
    # 0.002): a mesh error of ~6 % at one end of a decade moves the slope by ~0.025
    assert slope == pytest.approx(moes, abs=0.05), (slope, moes)
