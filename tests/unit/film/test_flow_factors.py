"""The shipped flow-factor models (docs/theory/film.md, "Flow factors"): Patir & Cheng's tables
and the effective-medium model on Persson's contact area — their published values, limits,
percolation, the case keys, the film's shear stress, the AD Jacobian and mass balance."""

from __future__ import annotations

import math

import numpy as np
import pytest

from sealehl._jax import jax, jnp
from sealehl.film import effective_medium as em
from sealehl.film import patir_cheng as pc
from sealehl.film import patir_cheng_tables as tables
from sealehl.film import reynolds as rey
from sealehl.film.flow_factors import FlowFactorInputs, build_flow_factors
from sealehl.film.shear import fluid_shear

GAMMAS = (1 / 9, 1 / 6, 1 / 3, 1.0, 3.0, 6.0, 9.0)


def _np(x):
    return np.asarray(x, float)


# ----------------------------------------------------------------------------- Patir-Cheng


def test_patir_cheng_values_at_gamma_one_are_the_published_fits():
    # Patir & Cheng (1978) Tables 1-2 and (1979) Tables 1-2 at gamma = 1, H = 1, 2, 3: the
    # numbers below are the published fits evaluated by hand (independent of the module's
    # tables); only rounding differs
    H = np.array([1.0, 2.0, 3.0])
    phi_x = 1 - 0.90 * np.exp(-0.56 * H)  # 0.48591, 0.70635, 0.83226
    phi_s = 1.899 * H**0.98 * np.exp(-0.92 * H + 0.05 * H**2)
    phi_fs = 11.1 * H**2.31 * np.exp(-2.38 * H + 0.11 * H**2)
    phi_fp = 1 - 1.40 * np.exp(-0.66 * H)
    np.testing.assert_allclose(_np(pc.pressure_flow_factor(H, 1.0)), phi_x, rtol=1e-12)
    np.testing.assert_allclose(_np(pc.shear_flow_factor(H, 1.0)), phi_s, rtol=1e-12)
    c, fp = pc.stress_factors(H, 1.0)
    np.testing.assert_allclose(_np(fp), phi_fp, rtol=1e-12)
    np.testing.assert_allclose(_np(c) - _np(pc.couette_stress_factor(H)), phi_fs, rtol=1e-12)
    np.testing.assert_allclose(phi_x, [0.48591, 0.70635, 0.83226], atol=5e-6)


def test_couette_stress_factor_closed_form_at_h_equal_3_sigma():
    # at z = H/3 = 1 the logarithm's factor (1 - z^2)^3 vanishes and phi_f = 35/32 * 64/60 =
    # 7/6 exactly; both branches of the closed form meet there
    assert float(pc.couette_stress_factor(3.0)) == pytest.approx(7 / 6, rel=1e-12)
    lo, hi = (float(pc.couette_stress_factor(3.0 + d)) for d in (-1e-7, 1e-7))
    assert abs(hi - lo) < 1e-6


def test_patir_cheng_pressure_factor_agrees_with_tripps_perturbation_far_from_contact():
    # an independent check of sign and size: Tripp's (J. Lubr. Technol. 105 (1983) 458)
    # second-order result for isotropic Gaussian roughness, phi_x = 1 - 3/(2 H^2), is exact as
    # H -> infinity; Patir-Cheng's simulated fit meets it within 1.5 % for 3 <= H <= 6
    H = np.linspace(3.0, 6.0, 7)
    np.testing.assert_allclose(_np(pc.pressure_flow_factor(H, 1.0)), 1 - 1.5 / H**2,
                               rtol=1.5e-2)


@pytest.mark.parametrize("gamma", GAMMAS)
def test_patir_cheng_smooth_limit(gamma):
    # far from contact (H = 30) the film is smooth: phi_x -> 1 (within 1 %: gamma = 9 decays as
    # 0.87 H^-1.5 = 5e-3), phi_s -> 0, phi_f -> 1, phi_fs -> 0, phi_fp -> 1
    H = 30.0
    assert abs(float(pc.pressure_flow_factor(H, gamma)) - 1) < 1e-2
    assert 0 <= float(pc.shear_flow_factor(H, gamma)) < 2e-3
    c, fp = pc.stress_factors(H, gamma)
    assert abs(float(c) - 1) < 2e-3 and abs(float(fp) - 1) < 1e-6


@pytest.mark.parametrize("gamma", GAMMAS)
def test_patir_cheng_below_the_published_range_is_held_smoothly(gamma):
    # below H = 0.5 the fits diverge (gamma > 1) or turn negative (phi_fp): held at their
    # edge value, smoothly (finite, positive, continuous derivative)
    low = {1 / 9: 1.0, 1 / 6: 1.0, 1 / 3: 0.75}.get(gamma, 0.5)  # 1978 Table 1's ranges
    H = jnp.array([1e-3, 0.1, 0.2, low, low + 0.1])
    phi = _np(pc.pressure_flow_factor(H, gamma))
    C, r, _ = tables.PRESSURE[gamma]
    edge = 1 - C * math.exp(-r * low) if gamma <= 1 else 1 + C * low**-r  # the fit at H_min
    assert np.all(np.isfinite(phi)) and np.all(phi > 0)
    np.testing.assert_allclose(phi[:3], edge, rtol=1e-6)
    _, fp = pc.stress_factors(H, gamma)
    assert np.all(_np(fp) > 0)
    d = _np(jax.vmap(jax.grad(lambda h: pc.pressure_flow_factor(h, gamma)))(H))
    assert np.all(np.isfinite(d))


def test_surface_pattern_is_restricted_to_the_tabulated_values():
    from sealehl.case import load_case
    from sealehl.errors import CaseError

    assert load_case(None, ['film.surface_pattern="1/3"']).film.surface_pattern == 1 / 3
    assert load_case(None, ["film.surface_pattern=0.1111"]).film.surface_pattern == 1 / 9
    with pytest.raises(CaseError, match=r"film.surface_pattern = 2: not tabulated.*1/9, 1/6"):
        load_case(None, ["film.surface_pattern=2"])
    with pytest.raises(ValueError, match="gamma = 1/9"):
        pc.patir_cheng_model(2.0)
    assert pc.patir_cheng_model(1.0) is pc.patir_cheng_model(1.0)  # one model per gamma


def test_patir_cheng_shear_stress_enters_fluid_shear():
    # tau = phi_c theta eta (u_rod - u_seal)/h - phi_fp (h/2) dp/dx on the seal
    n, sigma, eta, U = 11, 0.5e-6, 0.05, 0.1
    x = jnp.linspace(0, 1e-3, n)
    h = jnp.linspace(2e-6, 0.5e-6, n)
    zero = jnp.zeros(n)
    kin = rey.FilmKinematics(x=x, h=h, x_old=x, h_old=h, u_rod=U, u_seal=zero, w=zero)
    params = rey.FilmParameters(eta=eta, p_inlet=1e5, p_outlet=0, p_cav=0, p_ref=1e6)
    p = jnp.linspace(1e5, 0, n) ** 1.0 * (1 + 0.2 * jnp.sin(jnp.arange(n)))
    theta = jnp.full(n, 0.9)
    smooth = _np(fluid_shear(p, theta, kin, params))
    model = pc.patir_cheng_model(1.0)
    rough = _np(fluid_shear(p, theta, kin, params._replace(flow_factors=model,
                                                               roughness=sigma)))
    c, fp = (_np(v) for v in pc.stress_factors(h / sigma, 1.0))
    couette = _np(theta * eta * U / h)
    np.testing.assert_allclose(rough, c * couette + fp * (smooth - couette), rtol=1e-12,
                               atol=1e-12 * np.max(np.abs(rough)))


# ------------------------------------------------------------------------ effective medium


def test_bruggeman_far_from_contact_is_tripps_perturbation():
    # second order in sigma/h the 2D Bruggeman conductance of k = u^3 is <k> - var(k)/(2<k>)
    # = h^3 (1 - 3/(2H^2)) (Tripp's isotropic result) and the Couette gap h - 1.5 sigma^2/h
    # (docs/theory/film.md): the deviations fall as H^-4 and H^-3 (a convergence-rate check,
    # observed rates 3.97 and 3.02; asserted within 0.2)
    dev_p, dev_c = [], []
    for a in (10.0, 20.0, 40.0):
        kappa, h_c = em.bruggeman_truncated_gaussian(a)
        g = float(em.mean_gap(a))  # = a here to 1e-16
        dev_p.append(abs(kappa / g**3 - (1 - 1.5 / a**2)))
        dev_c.append(abs((g - h_c) - 1.5 / a))
    rate_p = np.log2(dev_p[0] / dev_p[1])
    rate_c = np.log2(dev_c[0] / dev_c[1])
    assert abs(rate_p - 4) < 0.2 and abs(rate_c - 3) < 0.2, (rate_p, rate_c)
    assert dev_p[2] < dev_p[1] and dev_c[2] < dev_c[1]


def test_bruggeman_vanishes_at_half_contact():
    # the contact patches (k = 0, fraction Phi(-a)) block the flow once they cover half of
    # the area: <(k - K)/(k + K)> -> 1 - 2 A/A0 as K -> 0
    assert em.bruggeman_truncated_gaussian(0.0) == (0.0, 0.0)
    assert em.bruggeman_truncated_gaussian(-0.5) == (0.0, 0.0)
    # onset: 1 - 2 Phi(-a) ~ 2 phi(0) a balances 2 phi(0) int kappa/(t^3 + kappa) dt ~
    # kappa^(1/3): kappa ~ a^3 (the first open channels are themselves gaps of size ~ a)
    k1, _ = em.bruggeman_truncated_gaussian(0.01)
    k2, _ = em.bruggeman_truncated_gaussian(0.02)
    assert 0 < k1 < k2 and k2 / k1 == pytest.approx(8.0, rel=0.05)


class _Law:
    """A contact law whose A/A0 falls from 0.9 to 0 with the mean separation (test double)."""

    def __init__(self, sigma):
        self.sigma = sigma

    def area_at(self, h):
        return 0.9 * np.exp(-np.asarray(h) / (0.05 * self.sigma))


@pytest.fixture(scope="module")
def persson():
    sigma = 0.25e-6
    return build_flow_factors("persson", FlowFactorInputs(sigma=sigma, contact=_Law(sigma))), sigma


def test_persson_model_percolates_where_half_the_area_touches(persson):
    model, _ = persson
    Hc = 0.05 * math.log(0.9 / 0.5)  # A/A0 = 0.5
    below = _np(model.pressure(jnp.array([0.3, 0.9, 0.99]) * Hc))
    np.testing.assert_allclose(below, em.SEALED_CONDUCTANCE, rtol=1e-9)
    assert float(model.pressure(1.2 * Hc)) > 100 * em.SEALED_CONDUCTANCE
    # a sealed contact carries the oil in the rod's valleys: phi_s -> H (flux = u_rod * h)
    assert float(model.shear(0.5 * Hc)) == pytest.approx(0.5 * Hc, rel=1e-6)
    # smooth limit: phi_p -> 1, phi_s -> 0, phi_c -> 1
    assert abs(float(model.pressure(30.0)) - 1) < 2e-3
    assert 0 < float(model.shear(30.0)) < 0.06
    assert abs(float(model.stress(30.0)[0]) - 1) < 5e-3


def test_persson_model_is_monotone_and_differentiable(persson):
    model, _ = persson
    H = jnp.geomspace(1e-3, 40.0, 400)
    phi = _np(model.pressure(H))
    assert np.all(np.diff(phi) >= -1e-15) and phi[0] > 0
    d = _np(jax.vmap(jax.grad(model.pressure))(H))
    assert np.all(np.isfinite(d)) and np.all(d >= -1e-12)


def _problem(n=15):
    x = jnp.linspace(0.0, 1e-3, n)
    h = jnp.linspace(1.0e-6, 0.2e-6, n)
    kin = rey.FilmKinematics(x=x, h=h, x_old=x, h_old=h * 1.01, u_rod=0.05,
                             u_seal=jnp.zeros(n), w=jnp.zeros(n))
    params = rey.FilmParameters(eta=0.05, p_inlet=2e5, p_outlet=0.0, p_cav=0.0, p_ref=1e6)
    return x, kin, params


@pytest.mark.parametrize("name", ["patir-cheng", "persson"])
def test_film_jacobian_with_shipped_models_matches_finite_differences(name, persson):
    # the coupled Newton differentiates the film residual by AD: against central differences
    # on a converging gap whose H = h/sigma runs 4 .. 0.8 (Patir-Cheng, sigma = 0.25 um) or
    # through the effective-medium table (sigma = 0.25 um)
    n = 15
    _, kin, params = _problem(n)
    model = pc.patir_cheng_model(1.0) if name == "patir-cheng" else persson[0]
    params = params._replace(flow_factors=model, roughness=0.25e-6)
    p = jnp.linspace(2e5, 0.0, n) * (1 + 0.3 * jnp.sin(jnp.arange(n)))
    theta = jnp.clip(0.9 + 0.05 * jnp.cos(jnp.arange(n)), 0.0, 1.0)
    z = jnp.stack([p / 1e6, theta], axis=1).reshape(-1)

    def fun(z):
        zz = z.reshape(n, 2)
        return rey.residual(zz[:, 0] * 1e6, zz[:, 1], jnp.ones(n), kin, params, 1e-3)

    J = np.asarray(jax.jacfwd(fun)(z))
    eps = 1e-6
    fd = np.stack([(np.asarray(fun(z.at[k].add(eps))) - np.asarray(fun(z.at[k].add(-eps))))
                   / (2 * eps) for k in range(2 * n)], axis=1)
    # central differences: truncation ~ eps^2 |f'''|, round-off ~ 1e-16 |f| / eps
    np.testing.assert_allclose(J, fd, rtol=1e-6, atol=1e-8 * np.max(np.abs(J)))


@pytest.mark.parametrize("name", ["patir-cheng", "persson"])
def test_film_with_flow_factors_conserves_mass_to_round_off(name, persson):
    # a converging pad closing at 1 % per step while the rod slides: Newton to machine
    # precision, then inflow - outflow = d(stored volume)/dt to round-off (the fluxes of the
    # average Reynolds equation telescope exactly, like the smooth ones)
    n = 21
    _, kin, params = _problem(n)
    model = pc.patir_cheng_model(1.0) if name == "patir-cheng" else persson[0]
    params = params._replace(flow_factors=model, roughness=0.25e-6, p_inlet=1e5)
    dt = 1e-3
    theta_old = jnp.ones(n)

    def fun(z):
        zz = z.reshape(n, 2)
        return rey.residual(zz[:, 0] * 1e6, zz[:, 1], theta_old, kin, params, dt)

    z = jnp.stack([jnp.linspace(0.1, 0.0, n), jnp.ones(n)], axis=1).reshape(-1)
    jac = jax.jit(jax.jacfwd(fun))
    for _ in range(40):
        r = fun(z)
        if float(jnp.max(jnp.abs(r))) < 1e-15:
            break
        z = z - jnp.linalg.solve(jac(z), r)
    zz = z.reshape(n, 2)
    p, theta = zz[:, 0] * 1e6, zz[:, 1]
    q_in, q_out = rey.edge_flow_rates(p, theta, theta_old, kin, params, dt)
    stored = rey.stored_volume_per_node(theta, kin.h, kin.x)
    stored_old = rey.stored_volume_per_node(theta_old, kin.h_old, kin.x_old)
    dvdt = float(jnp.sum(stored - stored_old)) / dt
    scale = max(abs(float(q_in)), abs(float(q_out)), abs(dvdt))
    assert abs(float(q_in) - float(q_out) - dvdt) <= 1e-12 * scale
    # and the factors matter: the smooth film's inflow differs
    q_smooth, _ = rey.edge_flow_rates(p, theta, theta_old, kin, params._replace(
        flow_factors=None, roughness=0.0), dt)
    assert abs(float(q_smooth) - float(q_in)) > 1e-3 * scale
