"""Roughness spectra: closed-form integrals, 1D <-> 2D conversion, conventions, synthesis."""

from __future__ import annotations

import math

import numpy as np
import pytest

from sealehl.build.contact import ground_steel_psd, read_profile_psd, read_psd_csv
from sealehl.contact import psd as P
from sealehl.contact import surfaces as S
from sealehl.errors import CaseError

GROUND = {"hurst": 0.8, "q0": 1e4, "q_roll_off": 1e5, "q1": 1e8}


def test_self_affine_moments_match_quadrature():
    # closed forms vs a fine log-trapezoid (second order, 20001 points -> ~1e-7)
    s = P.self_affine(**GROUND, rms_height=0.25e-6)
    q = np.geomspace(s.q0, s.q1, 20001)
    C = s(q)
    h2 = 2 * math.pi * np.trapezoid(q * C, q)
    g2 = 2 * math.pi * np.trapezoid(q**3 * C, q)
    h2_cf, g2_cf = P.self_affine_moments(s.meta["C0"], 0.8, 1e4, 1e5, 1e8)
    assert h2 == pytest.approx(h2_cf, rel=1e-5)
    assert g2 == pytest.approx(g2_cf, rel=1e-5)
    # the rms height asked for is the one delivered (C0 solved from it)
    assert s.rms_height == pytest.approx(0.25e-6, rel=1e-12)
    assert s.rms_slope == pytest.approx(math.sqrt(g2_cf), rel=1e-12)


def test_hurst_one_slope_closed_form():
    # H = 1: the slope integral of the tail is q_r^4 ln(q1/q_r); quadrature agrees to 1e-5
    s = P.self_affine(1.0, 1e4, 1e5, 1e7, C0=1e-24)
    q = np.geomspace(s.q0, s.q1, 20001)
    g2 = 2 * math.pi * np.trapezoid(q**3 * s(q), q)
    assert g2 == pytest.approx(P.self_affine_moments(1e-24, 1.0, 1e4, 1e5, 1e7)[1], rel=1e-5)


def test_powerlaw_integral_is_exact_on_power_laws():
    # ∫_1^10 x^-2.6 dx sampled at only the end points: exact to round-off
    x = np.array([1.0, 10.0])
    assert P.powerlaw_integral(x, x**-2.6) == pytest.approx((1 - 10**-1.6) / 1.6, rel=1e-13)
    # a = -1 (log) branch
    assert P.powerlaw_integral(x, 1 / x) == pytest.approx(math.log(10), rel=1e-9)


def test_one_to_two_dimensional_power_law_factor():
    # in the self-affine region C = Γ(1+H)/(√π Γ(H+1/2)) C_1D/q; the 1/π shortcut is 0.54x off
    s = P.self_affine(**GROUND, rms_height=0.25e-6)
    q = np.array([1e6, 3e6])
    c1 = P.psd_2d_to_1d(s, q)
    f = P.power_law_1d_to_2d_factor(0.8)
    np.testing.assert_allclose(s(q), f * c1 / q, rtol=2e-4)  # q1 truncation: (q/q1)^1.6 ~ 1e-4
    assert (1 / math.pi) / f == pytest.approx(0.543, abs=0.001)


def test_abel_round_trip_recovers_the_2d_spectrum():
    # 2D -> 1D (forward Abel) -> 2D (inverse) within 3 % away from the q0 / q1 cut-offs
    s = P.self_affine(**GROUND, rms_height=0.25e-6)
    q = np.geomspace(1e3, 0.7e8, 60)
    back = P.psd_1d_to_2d(q, P.psd_2d_to_1d(s, q))
    test_q = np.array([2e4, 5e4, 2e5, 1e6, 1e7, 5e7])
    np.testing.assert_allclose(back(test_q), s(test_q), rtol=0.03)


def test_synthesized_surface_spectrum_matches_the_model():
    from sealehl.validation.contact import synthesized_spectrum

    check = synthesized_spectrum()
    assert check.passed, check.description
    # and its rms height is the model's within the scatter of ~60 long-wavelength modes
    model = P.self_affine(0.8, 2 * math.pi, 16 * math.pi, 128 * math.pi, rms_height=1.0)
    h = S.synthesize_surface(model, 256, 1.0, seed=5)
    assert h.std() == pytest.approx(1.0, rel=0.15)


def test_surface_topography_convention_is_two_pi_squared():
    # SurfaceTopography's isotropic PSD of the same map is (2π)² × Persson's C (DESIGN §6)
    ST = pytest.importorskip("SurfaceTopography")
    model = P.self_affine(0.8, 2 * math.pi, 16 * math.pi, 128 * math.pi, rms_height=1.0)
    h = S.synthesize_surface(model, 256, 1.0, seed=1)
    topo = ST.Topography(h, physical_sizes=(1.0, 1.0), periodic=True)
    q_st, c_st = topo.power_spectrum_from_area(nb_points_per_decade=5)
    q_me, c_me = S.psd_from_topography(h, 1.0, per_decade=5, min_count=100)
    ok = np.isfinite(c_st) & (q_st > 30) & (q_st < 350)
    # compare on the model (binning differs): both ratios to the model within 20 % scatter
    r_st = np.mean(c_st[ok] / (2 * math.pi) ** 2 / model(q_st[ok]))
    sel = (q_me > 30) & (q_me < 350)
    r_me = np.mean(c_me[sel] / model(q_me[sel]))
    assert r_st == pytest.approx(r_me, rel=0.1)
    assert r_st == pytest.approx(1.0, rel=0.2)


def test_line_scans_give_the_2d_spectrum():
    # rows of a synthesized 2D surface as line scans -> C_1D -> inverse Abel ≈ the 2D model
    n = 1024
    model = P.self_affine(0.8, 2 * math.pi * 2, 2 * math.pi * 16, 2 * math.pi * 256,
                          rms_height=1.0)
    h = S.synthesize_surface(model, n, 1.0, seed=2)
    x = np.arange(n) / n
    spectra = [S.psd_from_profile(x, h[i], per_decade=8) for i in range(0, n, 16)]
    q = spectra[0][0]
    c1 = np.mean([c for _, c in spectra], axis=0)
    c2 = P.psd_1d_to_2d(q, c1)
    test_q = np.array([2 * math.pi * 30, 2 * math.pi * 60, 2 * math.pi * 120])
    # 64 correlated rows: 25 % covers their scatter and the Hann window's leakage
    np.testing.assert_allclose(c2(test_q), model(test_q), rtol=0.25)


def test_ground_steel_file_is_the_documented_model():
    g = ground_steel_psd()
    assert g.rms_height == pytest.approx(0.25e-6, rel=1e-5)  # 6-digit table
    assert 0.1e-6 <= g.rms_height * math.sqrt(2 / math.pi) <= 0.3e-6  # Ra of Gaussian heights
    model = P.self_affine(**GROUND, rms_height=0.25e-6)
    np.testing.assert_allclose(g.C, model(g.q), rtol=5e-6)  # 7 digits of q and C, slope 3.6


def test_psd_csv_conventions(tmp_path):
    s = P.self_affine(**GROUND, rms_height=0.25e-6).refined(5)
    f = tmp_path / "psd.csv"
    f.write_text("q,C\n" + "".join(f"{a},{b * (2 * math.pi) ** 2}\n" for a, b in zip(s.q, s.C)))
    st = read_psd_csv(f, "surface-topography")
    np.testing.assert_allclose(st.C, s.C, rtol=1e-12)
    raw = read_psd_csv(f, "persson")
    np.testing.assert_allclose(raw.C, s.C * (2 * math.pi) ** 2, rtol=1e-12)
    f.write_text("q,C\n1,2\n3,-1\n4,5\n")
    with pytest.raises(CaseError, match="positive"):
        read_psd_csv(f)


def test_profile_csv_file(tmp_path):
    # a two-column x,z file goes through the line-scan path (no SurfaceTopography needed)
    n = 4096
    rng = np.random.default_rng(0)
    x = np.linspace(0, 1e-3, n)
    z = np.cumsum(rng.standard_normal(n)) * 1e-8  # Brownian profile: C_1D ∝ q^-2 (H = 0.5)
    f = tmp_path / "scan.csv"
    f.write_text("x,z\n" + "".join(f"{a},{b}\n" for a, b in zip(x, z)))
    got = read_profile_psd(f)
    mid = (got.q > 1e5) & (got.q < 1e6)
    slope = np.polyfit(np.log(got.q[mid]), np.log(got.C[mid]), 1)[0]
    assert slope == pytest.approx(-3.0, abs=0.3)  # 2D exponent -2(1+H) = -3


def test_topography_file_through_surface_topography(tmp_path):
    # a 2D map written as .x3p (sizes inside) and read back through SurfaceTopography, with the
    # (2π)² convention removed: mid-band spectrum within 30 % (one non-periodic 256² sample,
    # windowed by SurfaceTopography), rms height within 10 %
    ST = pytest.importorskip("SurfaceTopography")
    L = 1e-3
    model = P.self_affine(0.8, 2 * math.pi / L, 16 * math.pi / L, 128 * math.pi / L,
                          rms_height=1e-6)
    h = S.synthesize_surface(model, 256, L, seed=1)
    f = tmp_path / "topo.x3p"
    ST.Topography(h, physical_sizes=(L, L), unit="m", periodic=False).to_x3p(str(f))
    got = read_profile_psd(f)
    q = np.array([5e4, 1e5, 3e5])
    np.testing.assert_allclose(got(q), model(q), rtol=0.3)
    assert got.rms_height == pytest.approx(model.rms_height, rel=0.1)


def test_surface_topography_line_scan_convention_is_two_pi():
    # C_1D^ST = 2π C_1D (DESIGN §6): SurfaceTopography's profile PSD of a scan / 2π vs ours,
    # at high q where both windows leak little (20 %: different windows and binning)
    ST = pytest.importorskip("SurfaceTopography")
    n, L = 4096, 1e-3
    z = np.cumsum(np.random.default_rng(0).standard_normal(n)) * 1e-8
    q_me, c_me = S.psd_from_profile(np.arange(n) * L / n, z, per_decade=5)
    scan = ST.UniformLineScan(z, physical_sizes=L, unit="m", periodic=False).detrend("height")
    q_st, c_st = scan.power_spectrum_from_profile(nb_points_per_decade=5)
    ok = np.isfinite(c_st) & (q_st > 0)
    for q in (3e5, 1e6):
        ratio = np.interp(q, q_st[ok], c_st[ok]) / (2 * math.pi) / np.interp(q, q_me, c_me)
        assert ratio == pytest.approx(1.0, abs=0.2)
