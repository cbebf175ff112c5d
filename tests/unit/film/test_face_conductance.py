"""The Poiseuille conductance of a face (``FilmParameters.conductance``): "series" is exact for
the smooth film's h³ on a linear gap and puts the nodes' flow factors in series, so a sealed
node blocks the flow past it; the face mean leaks past it by an amount set by the mesh. Both
converge at second order on a smooth gap (docs/theory/film.md, "The conductance of a face")."""

from __future__ import annotations

import numpy as np
import pytest

from sealehl._jax import jax, jnp
from sealehl.film import reynolds as rey
from sealehl.film.flow_factor_model import FlowFactorModel

SIGMA = 0.25e-6
SEALED = 1e-6  # the conductance left to a sealed contact (effective_medium.SEALED_CONDUCTANCE)


def _percolating(H):
    """A pressure flow factor that falls from 1 to SEALED over a narrow range about H = 1, the
    shape of the effective medium's at the percolation threshold (smooth, for JAX)."""
    return SEALED + (1.0 - SEALED) * jax.nn.sigmoid((H - 1.0) / 0.02)


ROUGH = FlowFactorModel("percolating", _percolating)
PARAMS = rey.FilmParameters(eta=0.1, p_inlet=0.0, p_outlet=0.0, p_cav=0.0, p_ref=1e6)


def _params(scheme, flow_factors=None):
    return PARAMS._replace(conductance=scheme, flow_factors=flow_factors,
                           roughness=SIGMA if flow_factors is not None else 0.0)


def _resistance(x, h, scheme, flow_factors=None):
    """The discrete film's resistance to a steady pressure flow, sum dx / k over the faces."""
    k = rey.face_conductance(jnp.asarray(h), _params(scheme, flow_factors))
    return float(np.sum(np.diff(x) / np.asarray(k)))


def _exact_resistance(gap, phi, length, n=400_001):
    """The integral of dx / (h³ φ_p(h/σ)) over the film (trapezoid on a fine grid)."""
    x = np.linspace(0.0, length, n)
    h = gap(x)
    return float(np.trapezoid(1.0 / (h**3 * phi(h / SIGMA)), x))


def test_series_is_exact_for_the_smooth_film_on_a_linear_gap():
    # between two nodes with gaps 1 and 3 um the gap is linear (the seal's element edge):
    # the integral of dx/h³ gives k = 2 h_i² h_j² / (h_i + h_j), 2.25 um³; the face mean's
    # (2 um)³ = 8 um³ is that of a uniform gap, here 3.6x too conductive
    h = jnp.asarray([1e-6, 3e-6])
    exact = 1.0 / np.trapezoid(1.0 / np.linspace(1e-6, 3e-6, 200_001) ** 3,
                               dx=1.0 / 200_000)
    assert float(rey.face_conductance(h, _params("series"))[0]) == pytest.approx(exact,
                                                                                   rel=1e-9)
    assert float(rey.face_conductance(h, _params("face-mean"))[0]) == pytest.approx(8e-18)


@pytest.mark.parametrize("scheme", ["series", "face-mean"])
def test_both_converge_at_second_order_on_a_smooth_rough_gap(scheme):
    # h(x) = 0.5 um (2.2 + sin 2 pi x / L), a smooth flow factor (1 - exp(-H)/2): the discrete
    # resistance converges to the integral at an observed order >= 1.8 over 20 .. 160 faces
    def phi(H):
        return 1.0 - 0.5 * jnp.exp(-H)

    length = 1e-3

    def gap(x):
        return 0.5e-6 * (2.2 + np.sin(2 * np.pi * x / length))

    exact = _exact_resistance(gap, lambda H: np.asarray(phi(H)), length)
    errors = []
    for n in (21, 41, 81, 161):
        x = np.linspace(0.0, length, n)
        errors.append(abs(_resistance(x, gap(x), scheme, FlowFactorModel("smooth", phi))
                          / exact - 1.0))
    orders = np.log2(np.asarray(errors[:-1]) / np.asarray(errors[1:]))
    assert orders.min() >= 1.8, (orders, errors)
    assert errors[-1] < 1e-3, errors


def test_a_sealed_band_blocks_the_series_film_and_the_face_mean_leaks_past_it():
    # a V-shaped gap over 1 mm whose middle 20 um lie below the percolation point (h < sigma):
    # the exact resistance is the sealed band's. On 21 .. 101 nodes (50 .. 10 um apart; one or
    # two nodes in the band) the series film's resistance is within a factor 2 of the exact one
    # (measured 0.86 .. 0.96); the face mean sees open faces on both sides of the sealed nodes
    # and its resistance is below 1e-5 of the exact one (measured 2e-7 .. 2e-6: the oil flows
    # past the seal). On 801 nodes (16 in the band) both agree with the integral to 10 %
    # (measured 0.94 and 0.997).
    length, w = 1e-3, 20e-6
    slope = SIGMA / (w / 2)  # h = sigma at the band's edges, 0.5 sigma at the centre

    def gap(x):
        return 0.5 * SIGMA + slope * np.abs(x - length / 2)

    exact = _exact_resistance(gap, lambda H: np.asarray(_percolating(H)), length)
    for n in (21, 41, 101):
        x = np.linspace(0.0, length, n)
        series = _resistance(x, gap(x), "series", ROUGH) / exact
        mean = _resistance(x, gap(x), "face-mean", ROUGH) / exact
        assert 0.5 < series < 2.0, (n, series)
        assert mean < 1e-5, (n, mean)
    x = np.linspace(0.0, length, 801)
    for scheme in ("series", "face-mean"):
        assert _resistance(x, gap(x), scheme, ROUGH) / exact == pytest.approx(1.0, rel=0.1)


def test_case_key_reaches_the_film_parameters_and_refuses_a_typo():
    from sealehl import load_case
    from sealehl.build.film import film_parameters
    from sealehl.errors import CaseError

    assert load_case("test_rig").film.conductance == "series"
    case = load_case("test_rig", ["film.conductance=face-mean", "film.flow_factors=none"])
    assert film_parameters(case, 1e6).conductance == "face-mean"
    with pytest.raises(CaseError, match=r"film\.conductance = 'harmonic': not allowed; "
                       r"allowed: 'series' or 'face-mean'"):
        load_case("test_rig", ["film.conductance=harmonic"])
