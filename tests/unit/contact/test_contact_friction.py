"""Persson's viscoelastic rubber friction μ(v)."""

from __future__ import annotations

import numpy as np
import pytest

from sealehl.contact import psd as P
from sealehl.contact import rubber_friction as R

SURF = P.self_affine(0.8, 1e4, 1e5, 1e8, rms_height=0.25e-6)


def test_prony_complex_modulus_limits():
    # E(0) = E_inf (relaxed), E(∞) = E_inf + Σ E_i (glassy); Im E of one term peaks at ωτ = 1
    E_inf, E_i, tau = 3e6, np.array([100e6, 50e6]), np.array([1e-3, 1e-6])
    assert R.complex_modulus(0.0, E_inf, E_i, tau) == pytest.approx(E_inf)
    assert R.complex_modulus(1e15, E_inf, E_i, tau).real == pytest.approx(E_inf + 150e6, rel=1e-6)
    assert R.loss_peak_frequency(3e6, [1e8], [1e-3], "imag") == pytest.approx(1e3, rel=0.01)
    E_inf2, Ei2 = R.prony_from_relative(300e6, [0.5, 0.49], [1e-3, 1e-6])
    assert E_inf2 == pytest.approx(3e6) and Ei2.sum() == pytest.approx(297e6)


def test_friction_is_bell_shaped_in_log_velocity():
    # one Maxwell term on the broadband rod spectrum: a single maximum inside the range, and
    # μ at both ends of the 12-decade range is below 5 % of the peak
    v = np.logspace(-9, 3, 49)
    mu = R.friction_coefficient(SURF, v, 1e6, R.prony_modulus(3e6, [300e6], [1e-4]))
    i = int(np.argmax(mu))
    assert 4 < i < len(v) - 5
    assert np.all(np.diff(mu[: i + 1]) > 0) and np.all(np.diff(mu[i:]) < 0)
    assert mu[0] < 0.05 * mu[i] and mu[-1] < 0.05 * mu[i]
    assert 0.01 < mu[i] < 2.0  # the usual range of hysteretic friction


def test_friction_peak_matches_the_loss_peak():
    # narrow band q ≈ q_c, full contact: μ ∝ ∫ cos φ Im E(q v cos φ) dφ, maximal at
    # q_c v τ = a* ≈ 1.27 (ωτ = q v τ cos φ = 1 near cos φ ≈ 0.8)
    from sealehl.validation.contact import friction_peak_velocity

    for tau in (1e-3, 1e-5):
        v_peak, v_star = friction_peak_velocity(tau=tau)
        assert v_peak == pytest.approx(v_star, rel=0.02)  # band width 1 %, optimizer 1e-4
    # the peak moves with τ exactly as 1/τ (a material time shift)
    assert friction_peak_velocity(1e-3)[0] * 1e-3 == pytest.approx(
        friction_peak_velocity(1e-5)[0] * 1e-5, rel=1e-3)


def test_friction_grows_with_roughness_and_vanishes_without_loss():
    v = np.array([1e-4])
    E = R.prony_modulus(3e6, [300e6], [1e-4])
    rough = P.self_affine(0.8, 1e4, 1e5, 1e8, rms_height=0.5e-6)
    assert R.friction_coefficient(rough, v, 1e6, E)[0] > R.friction_coefficient(SURF, v, 1e6, E)[0]
    # a purely elastic rubber dissipates nothing
    assert R.friction_coefficient(SURF, v, 1e6, lambda w: np.full_like(w, 5e6, dtype=complex))[
        0] == pytest.approx(0.0, abs=1e-15)


def test_bad_inputs():
    E = R.prony_modulus(3e6, [300e6], [1e-4])
    with pytest.raises(ValueError, match="positive"):
        R.friction_coefficient(SURF, [0.0], 1e6, E)
    with pytest.raises(ValueError, match="sum"):
        R.prony_from_relative(1e6, [0.6, 0.5], [1, 2])
