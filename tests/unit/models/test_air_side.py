"""The oil outside a starved air side (sealehl.models.air_side): laid on the rod on the way
out, brought back on the way in, scraped into the meniscus, and every step changes the oil
outside by exactly the step's outflow."""

from __future__ import annotations

import numpy as np
import pytest

from sealehl.models.air_side import AirSideLayer
from sealehl.protocol.motion import Stroke

MOTION = Stroke(stroke=2e-3, speed=0.02, ramp_time=0.01, cycles=1)
X_EDGE = 1e-3


def _layer():
    return AirSideLayer(MOTION, X_EDGE, cells=400)


def test_the_drag_on_the_way_out_lies_on_the_rod_that_left():
    air = _layer()
    # 0.5 mm of rod out; 4e-10 m^2 left the edge, 3e-10 of it dragged onto the rod
    layer = air.update(air.initial(), 0.0, 0.5e-3, 4e-10, 3e-10)
    assert air.total(layer) == pytest.approx(4e-10, rel=1e-12)
    assert layer[0] == pytest.approx(1e-10, rel=1e-9)  # the rest in the meniscus
    centres = 0.5 * (air.edges[1:] + air.edges[:-1])
    on = layer[1:] > 0
    # on the rod material coordinates X - 0.5 mm .. X (the stretch that passed the edge)
    assert centres[on].min() >= X_EDGE - 0.5e-3 - np.diff(air.edges)[0]
    assert centres[on].max() <= X_EDGE + np.diff(air.edges)[0]


def test_the_way_back_brings_the_layer_to_the_meniscus():
    air = _layer()
    out = air.update(air.initial(), 0.0, 1e-3, 1e-9, 1e-9)  # a layer of 1e-9 / 1e-3 = 1 um
    # back in over half the stretch: 5e-10 reaches the edge, so much can the film draw on
    assert air.reservoir(out, 1e-3, 0.5e-3) == pytest.approx(5e-10, rel=1e-9)
    back = air.update(out, 1e-3, 0.5e-3, -3e-10, 0.0)  # the film took 3e-10
    assert air.total(back) == pytest.approx(1e-9 - 3e-10, rel=1e-12)
    assert back[0] == pytest.approx(2e-10, rel=1e-9)  # left at the edge
    assert np.sum(back[1:]) == pytest.approx(5e-10, rel=1e-9)  # still out on the rod
    # at rest or on the way out, only the meniscus can reach the edge
    assert air.reservoir(back, 0.5e-3, 0.5e-3) == back[0]
    assert air.reservoir(back, 0.5e-3, 0.7e-3) == back[0]


def test_every_step_changes_the_oil_outside_by_its_outflow():
    # a random sequence of rod moves and flows over the whole travel: the total is the sum of
    # the outflows to round-off
    rng = np.random.default_rng(4)
    air = _layer()
    layer, s, total = air.initial(), 0.0, 0.0
    for _ in range(300):
        s_new = float(np.clip(s + rng.normal(0.0, 0.1e-3), 0.0, MOTION.stroke))
        q = float(rng.normal(0.0, 1e-11))
        drag = abs(float(rng.normal(0.0, 1e-11))) if s_new > s else 0.0
        layer = air.update(layer, s, s_new, q, drag)
        s, total = s_new, total + q
        assert air.total(layer) == pytest.approx(total, abs=1e-22)


@pytest.mark.parametrize(("override", "field"), [
    ('film.cavitation="clamp"', r"film\.cavitation = 'clamp'"),
    ("film.transient=false", r"film\.transient = false"),
    ("output.compare_stationary=true", r"output\.compare_stationary = true"),
    ("film.enabled=false", r"film\.enabled = false"),
])
def test_a_starved_air_side_refuses_what_cannot_starve_by_name(override, field):
    # the clamp and the stationary film have no fluid fraction to starve (theta = 1 rows)
    import sealehl
    from sealehl.build import check_film_options
    from sealehl.errors import CaseError

    case = sealehl.load_case(None, ['film.outlet_supply="rod"', "output.compare_stationary=false",
                                    override])
    with pytest.raises(CaseError, match=field + r": film\.outlet_supply = 'rod'"):
        check_film_options(case)
    ok = sealehl.load_case(None, ['film.outlet_supply="rod"', "output.compare_stationary=false"])
    check_film_options(ok)  # the rig's transient mass-conserving film can
