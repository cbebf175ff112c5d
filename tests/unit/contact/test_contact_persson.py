"""Persson contact curves and their JAX-traceable interpolants."""

from __future__ import annotations

import math
import time

import numpy as np
import pytest
from scipy.integrate import quad
from scipy.special import erf

from sealehl._jax import jax, jnp
from sealehl.contact import persson as Pe
from sealehl.contact import psd as P
from sealehl.contact.tables import HermiteTable

E_STAR = 10e6
SURF = P.self_affine(0.8, 1e4, 1e5, 1e8, rms_height=0.25e-6)


@pytest.fixture(scope="module")
def table():
    return Pe.contact_table(SURF, E_STAR)


def test_erf_squared_table_matches_quadrature():
    # the tabulated F(s0) = ∫ e^{-s²} erf² / s ds: Simpson h = 5e-4 + linear interpolation
    for s0 in (0.0, 0.13, 0.8, 2.1, 4.0):
        ref = quad(lambda s: math.exp(-s * s) * math.erf(s) ** 2 / s if s > 0 else 0.0,
                   s0, np.inf, limit=200)[0]
        assert Pe._erf2_integral(np.array(s0)) == pytest.approx(ref, rel=1e-6, abs=1e-12)


def test_separation_against_direct_double_integral():
    # u(p) from the closed inner integral vs brute-force nested quadrature of the γ form
    p = 2e4
    gamma = 0.45
    qs = np.geomspace(SURF.q0 * (1 + 1e-6), SURF.q1, 400)
    w = Pe.w_factor(SURF, qs)

    def inner(wq):
        f = lambda s: math.exp(-s * s) / s * (gamma + 3 * (1 - gamma) * math.erf(s) ** 2)
        return quad(f, wq * p / E_STAR, np.inf, limit=200)[0]

    vals = np.array([q**3 * SURF(q) * wq * inner(wq) for q, wq in zip(qs, w)])
    u_ref = math.sqrt(math.pi) * np.trapezoid(vals, np.log(qs))
    u = Pe.mean_separation(SURF, p, E_STAR, gamma)[0]
    assert u == pytest.approx(u_ref, rel=5e-3)  # 400-point log trapezoid of the reference


def test_gamma_one_makes_both_forms_equal():
    # γ = 1: γ + 3(1 − γ)P² = 1 = the paper's constant prefactor
    p = np.array([1e3, 1e5])
    np.testing.assert_allclose(Pe.mean_separation(SURF, p, E_STAR, 1.0, "corrected"),
                               Pe.mean_separation(SURF, p, E_STAR, 1.0, "paper"), rtol=1e-12)


def test_small_load_area_is_linear_in_pressure():
    # A/A0 = erf(w1 p/E*) → √(8/π) p/(E* ḡ): relative error ~ (x²/3) = 1e-5 at A/A0 = 0.005
    p = np.array([1e2, 1e3, 5e3])
    a = Pe.area_ratio(SURF, p, E_STAR)
    lin = math.sqrt(8 / math.pi) * p / (E_STAR * SURF.rms_slope)
    np.testing.assert_allclose(a, lin, rtol=2e-5)


def test_large_separation_exponential_asymptote(table):
    # −du/d ln p → u0 = √π γ ∫ q² C w dq as p → 0 (here 10 decades below full contact)
    lnp = np.log(table.pressure)
    local = -np.diff(table.separation) / np.diff(lnp)
    assert local[-1] == pytest.approx(table.u0, rel=1e-4)
    assert local[0] < 0.05 * table.u0  # near full contact the curve is far steeper


def test_exact_slope_matches_finite_differences():
    grid = Pe._grid(SURF)
    p = np.array([3e3, 3e4, 3e5])
    _u, du = Pe._separation_and_slope(grid, p, E_STAR, 0.45, "corrected")
    eps = 1e-5
    up, _ = Pe._separation_and_slope(grid, p * (1 + eps), E_STAR, 0.45, "corrected")
    um, _ = Pe._separation_and_slope(grid, p * (1 - eps), E_STAR, 0.45, "corrected")
    fd = (up - um) / (math.log1p(eps) - math.log1p(-eps))
    np.testing.assert_allclose(du, fd, rtol=1e-6)


def test_table_is_monotone_and_interpolant_reproduces_knots(table):
    assert np.all(np.diff(table.separation) > 0)
    assert np.all(np.diff(table.pressure) < 0)
    assert np.all(np.diff(table.area) < 0)
    np.testing.assert_allclose(np.asarray(table.pressure_at(table.separation)), table.pressure,
                               rtol=1e-12)
    np.testing.assert_allclose(np.asarray(table.area_at(table.separation)), table.area,
                               rtol=1e-10)
    h = np.linspace(-0.1e-6, 3e-6, 20001)
    assert np.all(np.diff(np.asarray(table.pressure_at(h))) < 0)


def test_interpolant_converges_to_the_theory(table):
    # between knots the cubic in ln p vs the direct Persson value: 20 points/decade -> < 1e-3
    p_mid = np.sqrt(table.pressure[1:] * table.pressure[:-1])[::10]
    u_mid = Pe.mean_separation(SURF, p_mid, E_STAR)
    p_int = np.asarray(table.pressure_at(u_mid))
    np.testing.assert_allclose(p_int, p_mid, rtol=1e-3)


def test_jax_gradient_equals_exact_derivative_and_finite_differences(table):
    h = jnp.array([-2e-9, 0.0, 1e-12, 5e-8, 3e-7, 1.2e-6, 5e-6])
    g = jax.vmap(jax.grad(table.pressure_at))(h)
    np.testing.assert_allclose(np.asarray(g), np.asarray(table.pressure_derivative(h)),
                               rtol=1e-10)
    ga = jax.vmap(jax.grad(table.area_at))(h)
    np.testing.assert_allclose(np.asarray(ga), np.asarray(table.area_derivative(h)), rtol=1e-10)
    # central differences where the curve is smooth on the step scale
    hs = np.array([5e-8, 3e-7, 1.2e-6, 5e-6])
    d = 1e-11
    fd = (np.asarray(table.pressure_at(hs + d)) - np.asarray(table.pressure_at(hs - d))) / (2 * d)
    np.testing.assert_allclose(np.asarray(table.pressure_derivative(hs)), fd, rtol=1e-4)


def test_extensions_are_c1_and_finite(table):
    u0, u1 = table.separation[0], table.separation[-1]
    for x in (u0, u1):
        lo, hi = x * (1 - 1e-9), x * (1 + 1e-9)
        assert float(table.pressure_at(lo)) == pytest.approx(float(table.pressure_at(hi)),
                                                             rel=1e-6)
        assert float(table.pressure_derivative(lo)) == pytest.approx(
            float(table.pressure_derivative(hi)), rel=1e-6)
    # beyond the table: p ∝ exp(−h/ℓ) with ℓ the end slope (≈ u0)
    ratio = float(table.pressure_at(u1 + table.u0) / table.pressure_at(u1))
    assert ratio == pytest.approx(math.exp(-1), rel=1e-3)
    # below it: linear, finite at h = 0 and h < 0, area → 1
    for h in (0.0, -1e-9):
        assert np.isfinite(float(table.pressure_at(h)))
    assert float(table.area_at(-1e-9)) == pytest.approx(1.0, abs=1e-6)


def test_interpolant_is_jittable(table):
    f = jax.jit(lambda h: jnp.sum(table.pressure_at(h) * table.area_at(h)))
    h = jnp.linspace(0.0, 1e-6, 50)
    assert float(f(h)) == pytest.approx(float(jnp.sum(table.pressure_at(h) * table.area_at(h))),
                                        rel=1e-12)


def test_hermite_limiter_keeps_monotone_data_monotone():
    # data with a sharp step: raw slopes would overshoot; limited slopes must not
    x = np.arange(6.0)
    y = np.array([0.0, 0.0, 0.1, 5.0, 5.1, 5.1])
    t = HermiteTable.monotone(x, y, np.gradient(y, x) * 3)
    xs = np.linspace(0, 5, 2001)
    assert np.all(np.diff(np.asarray(t(xs))) >= -1e-12)


def test_paper_form_underestimates_separation():
    # DESIGN §6: the constant-γ form lies below the corrected one, more at larger contact
    p = np.array([1e3, 1e5])
    ratio = (Pe.mean_separation(SURF, p, E_STAR, form="paper")
             / Pe.mean_separation(SURF, p, E_STAR))
    assert np.all(ratio < 1) and ratio[1] < ratio[0]


def test_table_is_cached_and_fast():
    Pe._CACHE.clear()
    t0 = time.perf_counter()
    a = Pe.contact_table(SURF, 7e6)
    dt = time.perf_counter() - t0
    assert Pe.contact_table(SURF, 7e6) is a  # cached per input
    assert dt < 0.5  # the budget (typically ~0.02 s)


def test_area_is_erf_of_w1():
    t = Pe.contact_table(SURF, E_STAR)
    w1 = Pe.w_factor(SURF, np.array([SURF.q1]))[0]
    np.testing.assert_allclose(t.area, erf(w1 * t.pressure / E_STAR), rtol=1e-12)
    assert 1.0 / w1 == pytest.approx(SURF.rms_slope / math.sqrt(2), rel=1e-9)


def test_no_contact_is_zero():
    nc = Pe.contact_curves(None, E_STAR)
    assert float(nc.pressure_at(0.0)) == 0.0 and float(nc.area_at(1e-7)) == 0.0
