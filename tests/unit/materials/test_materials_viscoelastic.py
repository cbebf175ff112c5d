"""Finite-strain Prony viscoelasticity: state, tangent, dynamic moduli, relaxation, dt order."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.integrate import quad

from sealehl._jax import jax, jnp
from sealehl.errors import CaseError
from sealehl.materials import make_hyperelastic, make_viscoelastic
from sealehl.materials.drivers import history, simple_shear_history

PAPER = {"C10": -0.0416e6, "C01": 1.62e6, "D1": 0.0257e-6}
BASE = make_hyperelastic("mooney-rivlin", **PAPER)
# two well separated terms; g are fractions of the instantaneous modulus (g_inf = 0.45)
VISCO = make_viscoelastic(BASE, [0.3, 0.25], [0.05, 0.5])
F_GEN = jnp.array([[1.3, 0.2, -0.1], [0.05, 0.85, 0.15], [-0.1, 0.1, 0.95]])
STEP = jax.jit(VISCO.pk2_update)  # one compilation shared by the tests below


def _loaded_state():
    """One point's state after a short, non-trivial stretch history (so Q != 0)."""
    state = jax.tree_util.tree_map(lambda a: a[0], VISCO.init_state(1))
    for s in (0.25, 0.5, 1.0):
        F = jnp.eye(3) + s * (F_GEN - jnp.eye(3))
        _, state = STEP(F, state, 0.02)
    return state


def test_state_shapes_and_zero_stress():
    # init_state has a leading point axis; the reference state stays stress free for any dt
    st = VISCO.init_state(7)
    assert st["Q"].shape == (7, 2, 3, 3) and st["S_iso"].shape == (7, 3, 3)
    S, new = jax.vmap(VISCO.pk2_update, in_axes=(0, 0, None))(jnp.tile(jnp.eye(3), (7, 1, 1)), st, 0.1)
    assert float(jnp.max(jnp.abs(S))) < 1e-12 * BASE.small_strain_shear_modulus
    assert float(jnp.max(jnp.abs(new["Q"]))) < 1e-12 * BASE.small_strain_shear_modulus


def test_instantaneous_and_relaxed_limits():
    # dt = 0 step: S = S_vol + S_iso/g_inf (instantaneous modulus G_inf/g_inf);
    # after a hold much longer than tau_max: back to the hyperelastic (long-term) stress
    state = jax.tree_util.tree_map(lambda a: a[0], VISCO.init_state(1))
    S0, st = STEP(F_GEN, state, 0.0)
    C = F_GEN.T @ F_GEN
    expected = BASE.pk2_vol(C) + BASE.pk2_iso(C) / VISCO.g_inf
    np.testing.assert_allclose(S0, expected, rtol=1e-12, atol=1e-6)
    S_inf, _ = STEP(F_GEN, st, 100.0)  # exp(-200) ~ 0
    np.testing.assert_allclose(S_inf, BASE.pk2(F_GEN), rtol=1e-10, atol=1e-6)


def test_consistent_tangent_symmetric_and_vs_fd():
    # the algorithmic tangent dS/dC (jacfwd through the update) has major symmetry, and
    # dS/dF matches central differences of the update (h = 1e-6) to 1e-7 relative
    state = _loaded_state()
    dt = 0.03
    C = F_GEN.T @ F_GEN
    D = jax.jit(jax.jacfwd(lambda c: VISCO.pk2_update_C(c, state, dt)[0]))(C)
    D = np.asarray(D).reshape(9, 9)
    assert np.max(np.abs(D - D.T)) < 1e-9 * np.max(np.abs(D))

    def fun(F):
        return STEP(F, state, dt)[0]

    T = np.asarray(jax.jit(jax.jacfwd(lambda F: VISCO.pk2_update(F, state, dt)[0]))(F_GEN))
    h = 1e-6
    T_fd = np.zeros_like(T)
    for k in range(3):
        for m in range(3):
            dF = jnp.zeros((3, 3)).at[k, m].set(h)
            T_fd[:, :, k, m] = (np.asarray(fun(F_GEN + dF)) - np.asarray(fun(F_GEN - dF))) / (2 * h)
    assert np.max(np.abs(T_fd - T)) < 1e-7 * np.max(np.abs(T))


def _harmonic_fit(t, y, omega, taus):
    """Least squares y = a sin(wt) + b cos(wt) + sum c_i exp(-t/tau_i): returns (a, b)."""
    cols = [np.sin(omega * t), np.cos(omega * t)] + [np.exp(-t / tau) for tau in taus]
    coef, *_ = np.linalg.lstsq(np.stack(cols, axis=1), y, rcond=None)
    return coef[0], coef[1]


@pytest.mark.parametrize("freq", [0.5, 5.0])
def test_shear_storage_loss_moduli(freq):
    # small sinusoidal simple shear (gamma0 = 1e-4, 300 steps per period, 3 periods): the
    # in-phase / out-of-phase parts of S12/gamma0 equal the Prony G'(w), G''(w). The transient
    # is a sum of exp(-t/tau_i) (fitted out exactly). Tolerance 2e-4: time discretization error
    # O((w dt)^2 / 12) ~ 4e-5 plus O(gamma0^2) nonlinearity.
    omega = 2 * np.pi * freq
    t = np.linspace(0.0, 3.0 / freq, 901)
    gamma0 = 1e-4
    S12 = simple_shear_history(VISCO, gamma0 * np.sin(omega * t), t)
    a, b = _harmonic_fit(t[1:], S12[1:] / gamma0, omega, VISCO.tau)
    Gs, Gl = VISCO.storage_loss_moduli(omega)
    assert a == pytest.approx(Gs, rel=2e-4)
    assert b == pytest.approx(Gl, rel=2e-4)
    assert Gl > 0.05 * Gs  # the test frequency is where the series actually dissipates


def test_tensile_storage_loss_moduli():
    # small sinusoidal uniaxial STRESS test (lateral stretch solved each step): E' and E'' match
    # E* = 9 K G* / (3K + G*) (elastic bulk); 20 periods at 2 Hz leave exp(-10/0.5) of the
    # transient; fit over the last period; tolerance 5e-4 (discretization, 200 steps/period)
    freq, eps0 = 2.0, 1e-5
    omega = 2 * np.pi * freq
    t = np.linspace(0.0, 20.0 / freq, 4001)
    P, _ = history(VISCO, "uniaxial", 1.0 + eps0 * np.sin(omega * t), t)
    last = t >= t[-1] - 1.0 / freq
    a, b = _harmonic_fit(t[last], P[last] / eps0, omega, [])
    E = VISCO.tensile_complex_modulus(omega)
    assert a == pytest.approx(E.real, rel=5e-4)
    assert b == pytest.approx(E.imag, rel=5e-4)


def test_relaxation_reproduces_prony_function():
    # ramp to gamma0 = 1e-4 in t_r = 10 ms, hold to 15 s (steps growing geometrically): the
    # shear stress equals the Prony convolution (gamma0/t_r) int_0^t_r G(t - s) ds exactly for
    # piecewise-linear histories; tolerance 1e-7 (O(gamma0^2) material nonlinearity)
    t_r, gamma0 = 0.01, 1e-4
    t = np.concatenate([np.linspace(0.0, t_r, 11), t_r + np.geomspace(1e-3, 15.0, 60)])
    gamma = gamma0 * np.minimum(t / t_r, 1.0)
    S12 = simple_shear_history(VISCO, gamma, t)
    for k in range(11, t.size, 7):
        ref = gamma0 / t_r * quad(lambda s, tk=t[k]: float(VISCO.relaxation_modulus(tk - s)),
                                  0.0, t_r, epsabs=0, epsrel=1e-12)[0]
        assert S12[k] == pytest.approx(ref, rel=1e-7)
    # and long after the ramp the modulus is the relaxed one G_inf = 2 (C10 + C01)
    assert S12[-1] / gamma0 == pytest.approx(BASE.small_strain_shear_modulus, rel=1e-6)


def _prescribed_history(n: int, T: float = 1.0):
    """S11 at t = T and 2T for isochoric uniaxial F(t), lam = 1 + 0.6 sin^2(pi t / 2T) (ramp)
    then held, integrated with n steps per stage."""
    step = STEP
    state = jax.tree_util.tree_map(lambda a: a[0], VISCO.init_state(1))
    out = []
    for stage in range(2):
        for k in range(1, n + 1):
            tk = stage * T + k * T / n
            lam = 1.0 + 0.6 * np.sin(np.pi * min(tk, T) / (2 * T)) ** 2
            F = jnp.diag(jnp.array([lam, lam**-0.5, lam**-0.5]))
            S, state = step(F, state, T / n)
        out.append(float(S[0, 0]))
    return np.array(out)


def _reference_history(T: float = 1.0):
    """Exact S11 at T and 2T: Q_i(t) = beta_i int_0^T exp(-(t - s)/tau_i) dS_iso/ds ds by
    200-point Gauss-Legendre quadrature of the smooth ramp (no time stepping involved)."""
    def F_of(lam):
        return jnp.diag(jnp.stack([lam, lam**-0.5, lam**-0.5]))

    def S_iso(lam):
        F = F_of(lam)
        return BASE.pk2_iso(F.T @ F)

    x, w = np.polynomial.legendre.leggauss(200)
    s = 0.5 * T * (x + 1.0)
    ws = 0.5 * T * w
    lam = 1.0 + 0.6 * np.sin(np.pi * s / (2 * T)) ** 2
    dlam = 0.6 * np.pi / T * np.sin(np.pi * s / (2 * T)) * np.cos(np.pi * s / (2 * T))
    rate = jax.jit(jax.vmap(lambda l, d: jax.jvp(S_iso, (l,), (d,))[1]))
    dS = np.asarray(rate(jnp.asarray(lam), jnp.asarray(dlam)))
    out = []
    for t_end in (T, 2 * T):
        S = np.asarray(jax.jit(BASE.pk2)(F_of(jnp.asarray(1.6))))
        for beta, tau in zip(VISCO.beta, VISCO.tau):
            S = S + beta * np.einsum("k,kij->ij", ws * np.exp(-(t_end - s) / tau), dS)
        out.append(S[0, 0])
    return np.array(out)


def test_large_strain_relaxation_dt_order():
    # stretch to 1.6 then hold: the error of the exponential recurrence falls as dt^2 (it is exact
    # for piecewise-linear S_iso); the observed order on the finest pair lies in 1.8..2.2
    ref = _reference_history()
    errs = np.array([np.abs(_prescribed_history(n) - ref) for n in (8, 16, 32, 64)])
    orders = np.log2(errs[:-1] / errs[1:])
    assert np.all((orders[-1] > 1.8) & (orders[-1] < 2.2)), orders
    assert np.max(errs[-1] / np.abs(ref)) < 1e-3  # and 64 steps are accurate to 0.1 %


def test_prony_input_errors():
    with pytest.raises(CaseError, match="sum of g_i"):
        make_viscoelastic(BASE, [0.6, 0.5], [1.0, 2.0])
    with pytest.raises(CaseError, match="tau_i must be > 0"):
        make_viscoelastic(BASE, [0.1], [0.0])
    with pytest.raises(CaseError, match="equally long"):
        make_viscoelastic(BASE, [0.1, 0.2], [1.0])


def test_update_with_tangent_matches_separate_calls():
    # the one-pass helper returns the same S, dS/dF and state as pk2_update + jacfwd (1e-12)
    state = _loaded_state()
    S, dS, new = jax.jit(VISCO.pk2_update_with_tangent)(F_GEN, state, 0.03)
    S2, new2 = STEP(F_GEN, state, 0.03)
    dS2 = jax.jacfwd(lambda F: STEP(F, state, 0.03)[0])(F_GEN)
    np.testing.assert_allclose(S, S2, rtol=1e-12, atol=1e-6)
    np.testing.assert_allclose(dS, dS2, rtol=1e-12, atol=1e-3)
    np.testing.assert_allclose(new["Q"], new2["Q"], rtol=1e-12, atol=1e-6)
    # and the C path (pk2_update_C, used for the symmetry check) gives the same stress
    S3, _ = VISCO.pk2_update_C(F_GEN.T @ F_GEN, state, 0.03)
    np.testing.assert_allclose(S3, S, rtol=1e-11, atol=1e-6)


@pytest.mark.slow
def test_free_lateral_relaxation_observed_order():
    # uniaxial STRESS (lateral stretch solved by Newton each step), stretch 1 -> 1.6 then hold:
    # Richardson differences P(n) - P(2n) shrink as dt^2 (observed 1.99..2.00 on 32/64/128 steps)
    T = 1.0
    out = {}
    for n in (32, 64, 128):
        t = np.linspace(0.0, 2 * T, 2 * n + 1)
        lam = 1.0 + 0.6 * np.sin(np.pi * np.minimum(t, T) / (2 * T)) ** 2
        P, _ = history(VISCO, "uniaxial", lam, t)
        out[n] = np.array([P[n], P[-1]])
    order = np.log2(np.abs(out[32] - out[64]) / np.abs(out[64] - out[128]))
    assert np.all((order > 1.9) & (order < 2.1)), order


def test_viscoelastic_is_a_static_jit_argument():
    # hashing/equality by identity: usable as a static argument (value equality of the arrays
    # would be ambiguous); the result equals the direct call
    f = jax.jit(lambda F, m: m.pk2_update(F, _zero_state(m), 0.1)[0], static_argnums=1)
    np.testing.assert_allclose(f(1.01 * jnp.eye(3), VISCO),
                               STEP(1.01 * jnp.eye(3), _zero_state(VISCO), 0.1)[0], rtol=1e-13)


def _zero_state(m):
    return jax.tree_util.tree_map(lambda a: a[0], m.init_state(1))
