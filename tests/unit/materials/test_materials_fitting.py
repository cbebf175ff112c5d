"""Fitting: parameter recovery (with and without noise), Drucker range, Prony nnls, CSV errors."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from sealehl.errors import CaseError
from sealehl.materials import make_hyperelastic
from sealehl.materials.analytic import nominal_stress_compressible
from sealehl.materials.drucker import drucker_min_eigenvalue, drucker_stability
from sealehl.materials.fit_data import read_dma_csv, read_stress_stretch_csv
from sealehl.materials.hyperelastic_fit import fit_hyperelastic, nominal_stress_incompressible
from sealehl.materials.library import (
    NBR70_G,
    NBR70_TAU,
    nbr70,
    nbr70_long_term_shear_modulus,
    nbr70_master_curve,
)
from sealehl.materials.prony_fit import fit_prony, prony_moduli

PAPER = {"C10": -0.0416e6, "C01": 1.62e6, "D1": 0.0257e-6}
EXAMPLES = Path(__file__).resolve().parents[3] / "examples" / "materials"


def _synthetic(name, params, compressible, noise=0.0, seed=1):
    lam_modes = [
        ("uniaxial", np.concatenate([np.linspace(0.7, 0.95, 6), np.linspace(1.1, 2.0, 10)])),
        ("biaxial", np.linspace(1.05, 1.5, 10)),
        ("planar", np.linspace(1.05, 1.8, 10)),
    ]
    rng = np.random.default_rng(seed)
    lam, P, modes = [], [], []
    for m, l in lam_modes:
        f = nominal_stress_compressible if compressible else nominal_stress_incompressible
        p = f(name, params, m, l)
        p = p + noise * np.max(np.abs(p)) * rng.standard_normal(p.shape)
        lam.append(l)
        P.append(p)
        modes += [m] * l.size
    return np.concatenate(lam), np.concatenate(P), np.array(modes)


@pytest.mark.parametrize(
    "name,params",
    [
        ("mooney-rivlin", PAPER),
        ("neo-hooke", {"C10": 0.8e6, "D1": 0.0257e-6}),
        ("yeoh", {"C10": 0.8e6, "C20": -0.05e6, "C30": 0.01e6, "D1": 0.0257e-6}),
    ],
)
def test_fit_recovers_parameters_exact_data(name, params):
    # noise-free data: the incompressible fit of incompressible data and the compressible fit
    # (D1 given) of compressible data both return the generating constants to 1e-8 of G
    G = make_hyperelastic(name, **params).small_strain_shear_modulus
    for compressible in (False, True):
        lam, P, modes = _synthetic(name, params, compressible)
        fit = fit_hyperelastic(lam, P, modes, model=name, D1=params["D1"] if compressible else None)
        for k, v in params.items():
            if k != "D1":
                assert abs(fit.material.params[k] - v) < 1e-8 * G, (k, compressible)
        assert fit.rms_error < 1e-6 * G


def test_fit_with_noise_mooney_rivlin():
    # 1 % noise (of each mode's largest stress), 36 points: G within 1 %, C01 within 2 %, C10
    # within 0.03 MPa (it is small and poorly determined), and the rms error is the noise level
    lam, P, modes = _synthetic("mooney-rivlin", PAPER, True, noise=0.01, seed=7)
    fit = fit_hyperelastic(lam, P, modes, model="mooney-rivlin", D1=PAPER["D1"])
    p = fit.material.params
    assert fit.material.small_strain_shear_modulus == pytest.approx(3.1568e6, rel=0.01)
    assert p["C01"] == pytest.approx(PAPER["C01"], rel=0.02)
    assert abs(p["C10"] - PAPER["C10"]) < 0.03e6
    assert 0.005 < fit.rms_relative_error < 0.02


def test_d1_from_poisson():
    # without D1 the compressibility comes from nu: K = 2G(1+nu)/(3(1-2nu)), D1 = 2/K
    lam, P, modes = _synthetic("neo-hooke", {"C10": 0.5e6, "D1": 1e-9}, False)
    fit = fit_hyperelastic(lam, P, modes, model="neo-hooke", poisson=0.45)
    G = 1.0e6
    assert fit.material.params["D1"] == pytest.approx(2.0 / (2 * G * 1.45 / (3 * 0.1)), rel=1e-8)


def test_drucker_range_paper_law():
    # the paper's C10 < 0 makes the law unstable in equibiaxial tension beyond ~2.5 and in strong
    # uniaxial compression; at each reported limit the smallest Drucker eigenvalue changes sign
    # (bisection to 1e-12), and a pure neo-Hooke law is stable over the whole 0.1..10 range
    mat = make_hyperelastic("mooney-rivlin", **PAPER)
    rng_ = drucker_stability(mat)
    assert 2.3 < rng_["biaxial"][1] < 2.7
    assert 0.1 < rng_["uniaxial"][0] < 0.2
    for mode, (lo, hi) in rng_.items():
        for edge in (lo, hi):
            if 0.1 < edge < 10.0:
                below, above = drucker_min_eigenvalue(mat, mode, [edge * (1 - 1e-6), edge * (1 + 1e-6)])
                assert below * above < 0.0, (mode, edge)
        inside = drucker_min_eigenvalue(mat, mode, np.geomspace(lo * 1.001, hi * 0.999, 50))
        assert np.all(inside > 0.0)
    nh = make_hyperelastic("neo-hooke", C10=0.5e6, D1=1e-8)
    assert drucker_stability(nh) == {m: (0.1, 10.0) for m in ("uniaxial", "biaxial", "planar")}


def test_drucker_matches_finite_difference_hessian():
    # the AD Drucker matrix equals a central-difference Hessian of the incompressible
    # w(e1, e2) = W(I1, I2) (h = 1e-4, 1e-5 relative): checks the strain-space mapping
    mat = make_hyperelastic("mooney-rivlin", **PAPER)

    def w(e1, e2):
        l = np.exp([e1, e2, -e1 - e2])
        return PAPER["C10"] * (np.sum(l**2) - 3) + PAPER["C01"] * (np.sum(l**-2.0) - 3)

    lam = 2.2
    e = np.log(lam)
    h = 1e-4
    H = np.zeros((2, 2))
    for i in range(2):
        for j in range(2):
            di, dj = np.eye(2)[i] * h, np.eye(2)[j] * h
            x = np.array([e, e])
            H[i, j] = (w(*(x + di + dj)) - w(*(x + di - dj)) - w(*(x - di + dj))
                       + w(*(x - di - dj))) / (4 * h * h)
    ref = np.linalg.eigvalsh(H)[0]
    assert drucker_min_eigenvalue(mat, "biaxial", [lam])[0] == pytest.approx(ref, rel=1e-5)


def test_prony_fit_on_grid_recovers_terms():
    # a master curve made from a Prony series whose times lie on the fitting grid is recovered
    # term by term (nnls is exact on consistent data): 1e-8 relative
    tau = np.logspace(-6, 2, 9)
    E = np.array([5, 20, 40, 30, 10, 4, 2, 1, 0.5]) * 1e6
    f = np.logspace(-3, 6, 60)
    Es, El = prony_moduli(5e6, E, tau, 2 * np.pi * f)
    fit = fit_prony(f, Es, El, tau=tau)
    np.testing.assert_allclose(fit.E, E, rtol=1e-8)
    assert fit.E_inf == pytest.approx(5e6, rel=1e-8)
    assert fit.g.sum() == pytest.approx(E.sum() / (5e6 + E.sum()), rel=1e-8)


def test_prony_fit_off_grid_and_noise():
    # a continuous (Cole-Cole) curve, 2 per decade: curve within 1 %; with 2 % noise the fitted
    # curve stays close to the truth (noise averages out); every term is non-negative
    f = np.logspace(-2, 8, 81)
    G = nbr70_master_curve(f)
    fit = fit_prony(f, G.real, G.imag, per_decade=2)
    Sf, Lf = fit.moduli(2 * np.pi * f)
    assert np.max(np.abs(Sf / G.real - 1)) < 0.01 and np.max(np.abs(Lf / G.imag - 1)) < 0.01
    rng = np.random.default_rng(3)
    noisy = fit_prony(f, G.real * (1 + 0.02 * rng.standard_normal(f.size)),
                      G.imag * (1 + 0.02 * rng.standard_normal(f.size)), per_decade=2)
    Sn, Ln = noisy.moduli(2 * np.pi * f)
    assert np.all(noisy.E >= 0.0) and noisy.E_inf >= 0.0
    # noise through ~28 free terms from 162 values: rms ~ 2 % * sqrt(28/162) = 0.8 %, max ~ 3x
    err = np.concatenate([Sn / G.real - 1, Ln / G.imag - 1])
    assert np.sqrt(np.mean(err**2)) < 0.01 and np.max(np.abs(err)) < 0.03


def test_nbr70_table_rederived():
    # the bundled table is the nnls fit of the documented Cole-Cole curve (G_inf fixed),
    # rounded to 5 digits: re-deriving it agrees to 1e-5 absolute in g
    f = np.logspace(-4, 10, 281)
    G = nbr70_master_curve(f)
    fit = fit_prony(f, G.real, G.imag, tau=NBR70_TAU, E_inf=nbr70_long_term_shear_modulus())
    g = np.zeros_like(NBR70_TAU)
    g[np.isin(NBR70_TAU, fit.tau)] = fit.g
    np.testing.assert_allclose(g, NBR70_G, atol=1e-5)
    # and the bundled material reproduces the curve within 0.2 % / 1 % over 1e-2..1e8 Hz
    fr = np.logspace(-2, 8, 101)
    Gm, Gp = nbr70_master_curve(fr), nbr70().complex_modulus(2 * np.pi * fr)
    assert np.max(np.abs(Gp.real / Gm.real - 1)) < 2e-3
    assert np.max(np.abs(Gp.imag / Gm.imag - 1)) < 1e-2


def test_example_files_read_and_fit():
    # the shipped (synthetic) examples fit back to the paper's constants: G within 1 %
    lam, P, modes = read_stress_stretch_csv(EXAMPLES / "nbr70_stress_stretch.csv")
    assert set(modes) == {"uniaxial", "biaxial", "planar"} and lam.size == 36
    fit = fit_hyperelastic(lam, P, modes, D1=PAPER["D1"])
    assert fit.material.small_strain_shear_modulus == pytest.approx(3.1568e6, rel=0.01)
    f, Es, El = read_dma_csv(EXAMPLES / "nbr70_dma.csv")
    assert f.size == 41 and np.all(Es > 0) and np.all(El > 0)


@pytest.mark.parametrize(
    "text,match",
    [
        ("stretch,stress,mode\n1.1,1e5,uniaxial\n", "missing column.*stress_Pa.*Did you mean 'stress'"),
        ("stretch,stress_Pa,mode\n1.1,abc,uniaxial\n", "line 2, column 'stress_Pa': 'abc' is not a number"),
        ("stretch,stress_Pa,mode\n1.1,1e5,uniaxal\n", "line 2, column 'mode'.*Did you mean 'uniaxial'"),
        ("stretch,stress_Pa,mode\n-1,1e5,uniaxial\n", "line 2, column 'stretch'.*positive"),
        ("# note\nstretch,stress_Pa,mode\n1.1,1e5\n", "line 3: 2 values, expected 3"),
        ("stretch,stress_Pa,mode\n", "no data rows"),
    ],
)
def test_bad_stress_csv_named(tmp_path, text, match):
    p = tmp_path / "d.csv"
    p.write_text(text)
    with pytest.raises(CaseError, match=match):
        read_stress_stretch_csv(p)


def test_bad_dma_csv_named(tmp_path):
    p = tmp_path / "d.csv"
    p.write_text("frequency_Hz,storage_Pa,loss_Pa\n1,1e6,1e5\n10,-1e6,1e5\n")
    with pytest.raises(CaseError, match="line 3, column 'storage_Pa'"):
        read_dma_csv(p)
    with pytest.raises(CaseError, match="cannot be read"):
        read_dma_csv(tmp_path / "missing.csv")


def test_example_files_are_reproducible(tmp_path):
    # the shipped example CSVs are exactly what the documented generator writes (seed 4)
    import importlib.util

    spec = importlib.util.spec_from_file_location("gen", EXAMPLES / "make_synthetic_data.py")
    gen = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(gen)
    for new in gen.write(tmp_path):
        assert new.read_text() == (EXAMPLES / new.name).read_text()


def test_relative_and_absolute_weighting():
    # both residual weightings return exact constants from exact data (1e-8 of G), for the
    # hyperelastic fit and for the Prony fit
    lam, P, modes = _synthetic("mooney-rivlin", PAPER, False)
    fit = fit_hyperelastic(lam, P, modes, weighting="relative")
    assert abs(fit.material.params["C10"] - PAPER["C10"]) < 1e-8 * 3.1568e6
    tau = np.logspace(-4, 0, 5)
    E = np.array([1.0, 3.0, 2.0, 1.0, 0.5]) * 1e6
    f = np.logspace(-2, 4, 40)
    fit_p = fit_prony(f, *prony_moduli(2e6, E, tau, 2 * np.pi * f), tau=tau, weighting="absolute")
    np.testing.assert_allclose(fit_p.E, E, rtol=1e-7)
    with pytest.raises(CaseError, match="weighting"):
        fit_hyperelastic(lam, P, modes, weighting="log")
