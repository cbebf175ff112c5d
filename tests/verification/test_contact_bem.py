"""Persson against numerically exact rough contact (FFT-BEM, tamaas: the ``test`` extra)."""

from __future__ import annotations

import numpy as np
import pytest

from sealehl.contact import surfaces as S
from sealehl.validation import contact as V


def test_stored_reference_checks_pass():
    # the registered cases on the stored 512² BEM data (no tamaas needed)
    for check in V.separation_vs_bem() + [V.area_vs_bem()]:
        assert check.passed, f"{check.name}: {check.value} vs {check.reference}; {check.description}"


@pytest.fixture(scope="module")
def live_rows():
    pytest.importorskip("tamaas")
    n = 256
    model = V.bem_model_psd(n)
    rows = []
    for seed in (10, 11, 12):
        h = S.synthesize_surface(model, n, 1.0, seed)
        p = V.bem_pressures(model, 1.0)
        gaps, areas = V.bem_solve(h, 1.0, p, 1.0)
        rows += [{"seed": seed, "n": n, "pressure": pi, "mean_gap": g, "area": a}
                 for pi, g, a in zip(p, gaps, areas)]
    return V.persson_vs_bem(rows)


def test_persson_separation_within_15_percent_of_bem(live_rows):
    # issue 3: mean separation within 15 % where A/A0 is 0.01-0.1 (here 0.013-0.15 in BEM)
    areas = np.array([r["area"] for r in live_rows])
    assert areas.min() > 0.005 and areas.max() < 0.2
    err = np.array([r["persson_gap"] / r["mean_gap"] - 1 for r in live_rows])
    assert np.abs(err).max() < 0.15, err


def test_persson_area_deficit_is_the_known_one(live_rows):
    # Persson's A/A0 lies 25-40 % below exact BEM at small contact (8 points per shortest
    # wavelength; DESIGN §6): every ratio in 0.55-0.85, the mean in 0.6-0.8
    ratio = np.array([r["persson_area"] / r["area"] for r in live_rows])
    assert np.all((ratio > 0.55) & (ratio < 0.85)), ratio
    assert 0.6 < ratio.mean() < 0.8


def test_tamaas_and_contactmechanics_agree():
    # the BEM reference is code-independent: ContactMechanics gives the same gap and area
    pytest.importorskip("tamaas")
    CM = pytest.importorskip("ContactMechanics")
    from SurfaceTopography import Topography

    n = 128
    model = V.bem_model_psd(n, q1_modes=16)
    h = S.synthesize_surface(model, n, 1.0, seed=4)
    p = float(V.bem_pressures(model, 1.0)[1])
    gap_t, area_t = V.bem_solve(h, 1.0, np.array([p]), 1.0)
    sub = CM.PeriodicFFTElasticHalfSpace((n, n), 1.0, physical_sizes=(1.0, 1.0))
    system = CM.make_system(Topography(h, physical_sizes=(1.0, 1.0), periodic=True), sub)
    sol = system.minimize_proxy(external_force=p * 1.0, pentol=1e-10)  # force = p · L²
    assert sol.success
    gap_c = float(np.mean(system.compute_gap(system.disp, system.offset)))
    area_c = float(np.mean(system.contact_zone))
    # two independent solvers of the same discrete problem: gap to 1e-4, area to 2 %
    assert gap_c == pytest.approx(float(gap_t[0]), rel=1e-4)
    assert area_c == pytest.approx(float(area_t[0]), rel=0.02)
