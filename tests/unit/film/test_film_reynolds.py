"""The discrete Reynolds equation: Jacobian by AD vs finite differences, conservation, GCL."""

import numpy as np
import pytest

from sealehl._jax import jax, jnp
from sealehl.film import reynolds as rey
from sealehl.film.shear import fluid_shear
from sealehl.solver.jacobians import banded_jacobian

PARAMS = rey.FilmParameters(eta=0.1, p_inlet=2e5, p_outlet=0.0, p_cav=0.0, p_ref=1e6)


def _moving_state(n=12, seed=0):
    rng = np.random.default_rng(seed)
    x_old = np.linspace(0.0, 1e-3, n) + rng.uniform(-5e-6, 5e-6, n) * np.r_[0, np.ones(n - 2), 0]
    x = x_old + rng.uniform(-2e-6, 2e-6, n)
    h_old = 5e-6 + 3e-6 * rng.random(n)
    h = h_old + 1e-7 * rng.standard_normal(n)
    kin = rey.FilmKinematics(jnp.asarray(x), jnp.asarray(h), jnp.asarray(x_old), jnp.asarray(h_old),
                             0.03, jnp.asarray(0.01 * rng.standard_normal(n)),
                             jnp.asarray((x - x_old) / 1e-3))
    p = 1e5 * (1 + rng.random(n)) * (rng.random(n) > 0.3)
    theta = np.where(p > 0, 1.0, 0.5 + 0.4 * rng.random(n))
    return kin, jnp.asarray(p), jnp.asarray(theta), jnp.asarray(0.9 * np.ones(n))


def _fd_jacobian(f, z, eps):
    z = np.asarray(z, dtype=float)
    cols = []
    for j in range(len(z)):
        dz = np.zeros_like(z)
        dz[j] = eps[j]
        cols.append((np.asarray(f(z + dz)) - np.asarray(f(z - dz))) / (2 * eps[j]))
    return np.array(cols).T


@pytest.mark.parametrize("mass_conserving", [True, False])
def test_film_jacobian_matches_finite_differences(mass_conserving):
    # AD Jacobian (colored JVPs) of the residual in (p, theta) must equal central differences;
    # FD truncation + round-off at these steps is ~1e-7 relative to the largest entry.
    params = PARAMS._replace(mass_conserving=mass_conserving)
    kin, p, theta, theta_old = _moving_state()

    def f(z):
        zz = jnp.asarray(z).reshape(-1, 2)
        return rey.residual(zz[:, 0], zz[:, 1], theta_old, kin, params, 1e-3)

    z = np.stack([np.asarray(p), np.asarray(theta)], 1).reshape(-1)
    ad = banded_jacobian(f, jnp.asarray(z), 3, 3).toarray()
    dense = np.asarray(jax.jacfwd(f)(jnp.asarray(z)))
    np.testing.assert_allclose(ad, dense, rtol=0, atol=1e-12 * np.abs(dense).max(),
                               err_msg="colored JVP decompression lost entries")
    eps = np.where(np.arange(len(z)) % 2 == 0, 1.0, 1e-7)
    fd = _fd_jacobian(f, z, eps)
    np.testing.assert_allclose(ad, fd, rtol=0, atol=1e-6 * np.abs(fd).max())


def test_film_jacobian_wrt_gaps_and_positions_matches_finite_differences():
    # the coupled model needs d(residual)/d(h) and d(residual)/d(x): check AD vs FD
    kin, p, theta, theta_old = _moving_state(seed=3)

    def f_of(hx):
        n = hx.shape[0] // 2
        k = kin._replace(h=hx[:n], x=hx[n:])
        return rey.residual(p, theta, theta_old, k, PARAMS, 1e-3)

    hx = np.concatenate([np.asarray(kin.h), np.asarray(kin.x)])
    ad = np.asarray(jax.jacfwd(f_of)(jnp.asarray(hx)))
    fd = _fd_jacobian(lambda v: f_of(jnp.asarray(v)), hx, np.full(len(hx), 1e-10))
    np.testing.assert_allclose(ad, fd, rtol=0, atol=2e-5 * np.abs(fd).max())


def test_discrete_conservation_telescopes_for_moving_nodes():
    # Sum of interior mass balances = edge flows + storage change: holds to round-off for any
    # state (not just solutions), because the scheme is conservative on moving volumes.
    kin, p, theta, theta_old = _moving_state(seed=5)
    dt = 1e-3
    r = rey.residual(p, theta, theta_old, kin, PARAMS, dt).reshape(-1, 2)[:, 0]
    L = rey.control_lengths(kin.x)
    interior = np.asarray(r * L)[1:-1].sum()
    q_in, q_out = rey.edge_flow_rates(p, theta, theta_old, kin, PARAMS, dt)
    v_new = rey.stored_volume_per_node(theta, kin.h, kin.x).sum()
    v_old = rey.stored_volume_per_node(theta_old, kin.h_old, kin.x_old).sum()
    balance = float(q_in - q_out - (v_new - v_old) / dt)
    scale = float(abs(q_in) + abs(q_out))
    assert abs(balance + interior) <= 1e-12 * scale


def test_geometric_conservation_law():
    # A uniform gap full of oil at rest, seen by nodes that move non-uniformly: the moving
    # control volumes must neither create nor destroy oil (ALE geometric conservation).
    n = 9
    x_old = np.linspace(0, 1e-3, n)
    x = x_old * (1 + 0.01 * np.sin(np.arange(n)))
    dt = 1e-3
    w = (x - x_old) / dt
    kin = rey.FilmKinematics(jnp.asarray(x), jnp.full(n, 5e-6), jnp.asarray(x_old),
                             jnp.full(n, 5e-6), 0.0, jnp.zeros(n), jnp.asarray(w))
    params = PARAMS._replace(p_inlet=0.0)
    r = rey.residual(jnp.zeros(n), jnp.ones(n), jnp.ones(n), kin, params, dt)
    mass = np.asarray(r).reshape(-1, 2)[:, 0]
    # mass rows are [m/s]; each term is ~ w h / L ~ 4e-4 m/s, so 1e-16 is round-off
    np.testing.assert_allclose(mass, 0.0, atol=1e-16)


def test_fischer_burmeister_complementarity():
    a = np.array([0.0, 1.0, 0.0, 2.0, -1.0])
    b = np.array([1.0, 0.0, 0.0, 3.0, 0.0])
    phi = np.asarray(rey.fischer_burmeister(jnp.asarray(a), jnp.asarray(b)))
    # zero exactly where a >= 0, b >= 0, ab = 0 (up to the 1e-14 regularisation)
    np.testing.assert_allclose(phi[:3], 0.0, atol=1e-13)
    assert phi[3] > 0.1 and phi[4] < -0.1


def test_fluid_shear_couette_and_poiseuille():
    # Eq. 9 on a uniform gap with a linear pressure: tau = eta U/h - (h/2) dp/dx exactly
    n = 11
    x = jnp.linspace(0, 1e-3, n)
    h = jnp.full(n, 4e-6)
    kin = rey.FilmKinematics(x, h, x, h, 0.02, jnp.zeros(n), jnp.zeros(n))
    p = 1e6 * (1 - x / 1e-3)
    tau = np.asarray(fluid_shear(p, jnp.ones(n), kin, PARAMS))
    expected = 0.1 * 0.02 / 4e-6 - 0.5 * 4e-6 * (-1e9)
    np.testing.assert_allclose(tau, expected, rtol=1e-12)


@pytest.mark.parametrize("upwind_velocity", [0.0, 1e-3])
def test_full_film_fluxes_are_the_central_fluxes(upwind_velocity):
    # with theta = 1 on both sides of every face the positive split must give back the
    # full-film flux -k/(12 eta) dp/dx + h c (k the face's conductance,
    # tests/unit/film/test_face_conductance.py; what makes the wedge second order), to rounding
    # (1e-13 of the largest part), with or without a smoothed split (the face-mean Couette
    # gap; the default upwind-biased one: tests/unit/film/test_couette_gap.py)
    kin, p, _, _ = _moving_state(seed=7)
    params = PARAMS._replace(upwind_velocity=upwind_velocity, couette_gap="central")
    F, poiseuille, couette = rey.face_fluxes(p, jnp.ones(p.shape[0]), kin, params)
    h_f = 0.5 * (kin.h[1:] + kin.h[:-1])
    c = 0.5 * (kin.u_rod + 0.5 * (kin.u_seal[1:] + kin.u_seal[:-1])) - 0.5 * (kin.w[1:] + kin.w[:-1])
    k = rey.face_conductance(kin.h, params)
    central_p = -k / (12.0 * params.eta) * jnp.diff(p) / jnp.diff(kin.x)
    scale = float(jnp.max(jnp.abs(central_p)) + jnp.max(jnp.abs(h_f * c)))
    np.testing.assert_allclose(poiseuille, central_p, rtol=0, atol=1e-13 * scale)
    np.testing.assert_allclose(couette, h_f * c, rtol=0, atol=1e-13 * scale)
    np.testing.assert_allclose(F, central_p + h_f * c, rtol=0, atol=1e-13 * scale)


def test_outflow_is_carried_by_the_node_it_leaves():
    # each face flux depends on the fluid fraction of its upstream node only (exact split):
    # zeroing the downstream node's theta must not change a face's flux, for both the
    # Couette and the Poiseuille part and both directions
    kin, p, theta, _ = _moving_state(seed=11)
    _, poiseuille, couette = (np.asarray(a) for a in rey.face_fluxes(p, theta, kin, PARAMS))
    for part, full in ((1, poiseuille), (2, couette)):
        for k in range(len(full)):
            down = k + 1 if full[k] > 0 else k  # the node the flow enters
            th = theta.at[down].set(0.0)
            moved = np.asarray(rey.face_fluxes(p, th, kin, PARAMS)[part])[k]
            assert moved == pytest.approx(full[k], rel=1e-14, abs=1e-30), (part, k)


@pytest.mark.parametrize("reservoir", [0.0, 2e-9])
def test_starved_outlet_row_jacobian_and_balance(reservoir):
    # film.outlet_supply = "rod": the x-max edge's theta row is the complementarity of its fill
    # and the meniscus M = R + (q_out - D) dt (reynolds.outlet_meniscus). Its AD Jacobian in
    # (p, theta) must equal central differences (the same FD tolerance as above), and where the
    # edge is partly filled at a root of the row the meniscus is ~0 (1 - theta > 0, so M is
    # eps^2/2 over it, scaled by the edge volume)
    params = PARAMS._replace(outlet_supply="rod", smoothing=1e-3)
    kin, p, theta, theta_old = _moving_state(seed=5)

    def f(z):
        zz = jnp.asarray(z).reshape(-1, 2)
        return rey.residual(zz[:, 0], zz[:, 1], theta_old, kin, params, 1e-3, reservoir)

    z = np.stack([np.asarray(p), np.asarray(theta)], 1).reshape(-1)
    ad = np.asarray(jax.jacfwd(f)(jnp.asarray(z)))
    eps = np.where(np.arange(len(z)) % 2 == 0, 1.0, 1e-7)
    fd = _fd_jacobian(f, z, eps)
    np.testing.assert_allclose(ad, fd, rtol=0, atol=1e-6 * np.abs(fd).max())
    assert np.abs(ad[-1, -1]) > 0  # the edge's theta enters its own row
    # solve the last row for theta_e alone (the rest held): the meniscus it leaves is >= 0
    from scipy.optimize import brentq

    def row(te):
        zz = z.copy()
        zz[-1] = te
        return float(f(zz)[-1])

    lo, hi = 1e-9, 1.0 - 1e-12
    assert row(lo) * row(hi) < 0  # (a root in between: the row decides theta_e)
    te = brentq(row, lo, hi, xtol=1e-14)
    th = theta.at[-1].set(te)
    _, q_out = rey.edge_flow_rates(p, th, theta_old, kin, params, 1e-3)
    m = float(rey.outlet_meniscus(q_out, th, kin, 1e-3, reservoir))
    fill = float(kin.h[-1] * rey.control_lengths(kin.x)[-1])
    assert -1e-12 * fill <= m <= 1e-5 * fill / (1.0 - te)
