"""The gland's geometry: placing the seal, the interference, and impossible glands refused."""

from __future__ import annotations

import numpy as np
import pytest

from sealehl.errors import CaseError
from sealehl.models.gland import Gland, place_in_gland, ring_volume
from sealehl.validation._solid_meshes import rectangle

R, L, H = 10e-3, 2e-3, 1e-3  # rod radius, seal length and height [m]


def _seal():
    return rectangle(L, H, 4, 2, x0=-L / 2, y0=R)


def test_placed_seal_touches_the_bottom_and_the_interference_is_height_minus_depth():
    placed, fit = place_in_gland(_seal(), Gland(R, depth=0.8 * H, width=1.5 * L))
    assert placed.nodes[:, 1].max() == pytest.approx(R + 0.8 * H, rel=1e-15)
    assert fit.interference == pytest.approx(0.2 * H, rel=1e-12)
    assert fit.squeeze_ratio == pytest.approx(0.2, rel=1e-12)
    # Pappus: 2 pi r_c A of the placed rectangle; fill = that / groove volume
    r_c = R + 0.8 * H - H / 2
    assert ring_volume(placed) == pytest.approx(2 * np.pi * r_c * L * H, rel=1e-12)
    assert fit.fill == pytest.approx(2 * np.pi * r_c * L * H
                                     / (np.pi * ((R + 0.8 * H) ** 2 - R**2) * 1.5 * L), rel=1e-12)


@pytest.mark.parametrize("gland,match", [
    (Gland(R, depth=H, width=1.5 * L), r"gland.depth = 1 mm: .*interference .* not positive"),
    (Gland(R, depth=1.2 * H, width=1.5 * L), r"gland.depth = 1.2 mm"),
    (Gland(R, depth=0.8 * H, width=0.9 * L),
     r"gland.width = 1.8 mm: the seal is larger than the groove \(its axial length is 2 mm\)"),
    (Gland(R, depth=0.8 * H, width=1.5 * L, position=1e-3),
     r"gland.position = 1 mm: the seal \(x from -1 mm to 1 mm\) lies outside the flanks"),
    (Gland(R, depth=0.8 * H, width=1.05 * L), r"volume is 1\d\d.\d% of the groove's"),
])
def test_impossible_glands_are_refused_by_name(gland, match):
    with pytest.raises(CaseError, match=match):
        place_in_gland(_seal(), gland)


def test_gland_lengths_must_be_positive():
    with pytest.raises(CaseError, match=r"gland.width = -0.001 m: must be a positive length"):
        Gland(R, depth=H, width=-1e-3)
