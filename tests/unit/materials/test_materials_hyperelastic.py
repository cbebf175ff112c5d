"""Hyperelastic laws: invariants of the AD stresses, closed forms, finite differences, schema."""

from __future__ import annotations

import numpy as np
import pytest

from sealehl._jax import jax, jnp
from sealehl.errors import CaseError
from sealehl.materials import make_hyperelastic, small_strain_moduli
from sealehl.materials.analytic import (
    lateral_stretch,
    nominal_stress_compressible,
    principal_kirchhoff,
)
from sealehl.materials.drivers import deformation, nominal_stress
from sealehl.materials.hyperelastic_fit import nominal_stress_incompressible
from sealehl.materials.laws.mooney_rivlin import mooney_rivlin
from sealehl.materials.laws.neo_hooke import neo_hooke
from sealehl.materials.laws.yeoh import yeoh

PAPER = {"C10": -0.0416e6, "C01": 1.62e6, "D1": 0.0257e-6}
LAWS = {
    "mooney-rivlin": PAPER,
    "neo-hooke": {"C10": 0.8e6, "D1": 0.0257e-6},
    "yeoh": {"C10": 0.8e6, "C20": -0.05e6, "C30": 0.01e6, "D1": 0.0257e-6},
}
# A general (non-symmetric, J != 1) deformation gradient for the pointwise checks.
F_GEN = jnp.array([[1.3, 0.2, -0.1], [0.05, 0.85, 0.15], [-0.1, 0.1, 0.95]])


@pytest.fixture(params=list(LAWS))
def law(request):
    return make_hyperelastic(request.param, **LAWS[request.param])


def test_zero_stress_at_reference(law):
    # the reference state is stress free: |P|, |S| at F = I below 1e-12 of the shear modulus
    G = law.small_strain_shear_modulus
    assert float(jnp.max(jnp.abs(law.pk1(jnp.eye(3))))) < 1e-12 * G
    assert float(jnp.max(jnp.abs(law.pk2(jnp.eye(3))))) < 1e-12 * G
    assert abs(float(law.psi(jnp.eye(3)))) < 1e-12 * G


def test_pure_functions_match_class():
    # the contract's pure energies equal the class energy (same convention) to round-off
    for name, fn in (("mooney-rivlin", mooney_rivlin), ("neo-hooke", neo_hooke), ("yeoh", yeoh)):
        mat = make_hyperelastic(name, **LAWS[name])
        assert float(fn(F_GEN, **LAWS[name])) == pytest.approx(float(mat.psi(F_GEN)), rel=1e-14)


def test_tangent_symmetric_and_stress_symmetric(law):
    # hyperelastic tangent has major symmetry A_iJkL = A_kLiJ; S is symmetric (to round-off)
    A = np.asarray(law.tangent(F_GEN)).reshape(9, 9)
    assert np.max(np.abs(A - A.T)) < 1e-9 * np.max(np.abs(A))
    S = np.asarray(law.pk2(F_GEN))
    assert np.max(np.abs(S - S.T)) < 1e-9 * np.max(np.abs(S))
    # and P = F S (first and second Piola consistent)
    np.testing.assert_allclose(law.pk1(F_GEN), F_GEN @ S, rtol=1e-12, atol=1e-9)


def test_objectivity(law):
    # psi(QF) = psi(F) for a rotation Q (frame indifference), relative 1e-13
    c, s = np.cos(0.7), np.sin(0.7)
    Q = jnp.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])
    assert float(law.psi(Q @ F_GEN)) == pytest.approx(float(law.psi(F_GEN)), rel=1e-13)


def test_ad_vs_finite_differences(law):
    # central differences (h = 1e-6) agree with AD stress and tangent to 1e-7 relative
    h = 1e-6
    P = np.asarray(law.pk1(F_GEN))
    A = np.asarray(law.tangent(F_GEN))
    P_fd = np.zeros((3, 3))
    A_fd = np.zeros((3, 3, 3, 3))
    for k in range(3):
        for m in range(3):
            dF = jnp.zeros((3, 3)).at[k, m].set(h)
            P_fd[k, m] = (float(law.psi(F_GEN + dF)) - float(law.psi(F_GEN - dF))) / (2 * h)
            A_fd[:, :, k, m] = (np.asarray(law.pk1(F_GEN + dF)) - np.asarray(law.pk1(F_GEN - dF))) / (2 * h)
    assert np.max(np.abs(P_fd - P)) < 1e-7 * np.max(np.abs(P))
    assert np.max(np.abs(A_fd - A)) < 1e-7 * np.max(np.abs(A))


@pytest.mark.parametrize("mode", ["uniaxial", "biaxial", "planar"])
def test_ad_stress_vs_closed_form_compressible(law, mode):
    # Compressible law, lateral stretch solved for zero lateral stress from the closed form
    # (independent of AD); AD P11 at that state equals the closed form to 1e-10 relative and the
    # AD lateral stress vanishes there (to 1e-9 of the axial stress).
    lam = np.array([0.6, 0.8, 0.95, 1.05, 1.3, 1.8, 2.5])
    if mode == "biaxial":
        lam = lam[lam <= 1.8]
    t = lateral_stretch(law.name, law.params, mode, lam)
    for l, tt in zip(lam, t):
        F = deformation(mode, jnp.asarray(l), jnp.asarray(tt))
        P = np.asarray(law.pk1(F))
        lams = np.diag(np.asarray(F))
        tau = principal_kirchhoff(law.name, law.params, *lams)
        P_cf = np.array(tau) / lams
        assert P[0, 0] == pytest.approx(P_cf[0], rel=1e-10)
        free = 1 if mode == "uniaxial" else 2
        assert abs(P[free, free]) < 1e-9 * abs(P[0, 0])


@pytest.mark.parametrize("mode", ["uniaxial", "biaxial", "planar"])
def test_incompressible_limit(mode):
    # with D1 -> 0 (K = 2e6 G) the compressible closed form (checked against AD above)
    # approaches the textbook incompressible formulas used for fitting, e.g.
    # P = 2 (lam - lam^-2)(C10 + C01/lam); the gap is O(G/K), so 1e-5 relative
    for name, p in LAWS.items():
        G = make_hyperelastic(name, **p).small_strain_shear_modulus
        q = {**p, "D1": 1e-6 / G}
        lam = np.array([0.7, 0.9, 1.2, 1.6, 2.0])
        P_c = nominal_stress_compressible(name, q, mode, lam)
        P_inc = nominal_stress_incompressible(name, q, mode, lam)
        np.testing.assert_allclose(P_c, P_inc, rtol=1e-5)


def test_textbook_mooney_rivlin_uniaxial():
    # explicit textbook formula (Treloar): P = 2 (lam - lam^-2) (C10 + C01 / lam)
    lam = np.linspace(0.5, 3.0, 11)
    ref = 2 * (lam - lam**-2) * (PAPER["C10"] + PAPER["C01"] / lam)
    np.testing.assert_allclose(
        nominal_stress_incompressible("mooney-rivlin", PAPER, "uniaxial", lam), ref, rtol=1e-14
    )


def test_small_strain_moduli_paper():
    # G = 2 (C10 + C01) = 3.1568 MPa, K = 2/D1 = 77.82 MPa, E = 9KG/(3K+G) = 9.344 MPa;
    # and the uniaxial slope at 1e-6 strain from the AD driver is E (1e-5 relative)
    mat = make_hyperelastic("mooney-rivlin", **PAPER)
    G, K, E, nu = small_strain_moduli(mat)
    assert G == pytest.approx(3.1568e6, rel=1e-12)
    assert K == pytest.approx(2 / 0.0257e-6, rel=1e-12)
    assert E == pytest.approx(9 * K * G / (3 * K + G), rel=1e-12)
    assert nu == pytest.approx(0.47999, abs=1e-5)
    eps = 1e-6
    slope = nominal_stress(mat, "uniaxial", [1 + eps])[0] / eps
    assert slope == pytest.approx(E, rel=1e-5)


def test_small_strain_moduli_of_any_law_from_its_tangent():
    # the tangent dP/dF at F = I gives the same moduli as the closed forms: for the paper's
    # Mooney-Rivlin (to round-off), a bare psi(F) callable (compressible neo-Hooke with
    # G = 1 MPa, K = 50 MPa), and a stateful law taken relaxed (NBR 70 Prony series on the
    # paper's law, wrapped so that it has no .base: its long-term moduli are the base law's)
    from sealehl.materials import make_viscoelastic
    from sealehl.materials.hyperelastic import moduli_from_tangent

    mat = make_hyperelastic("mooney-rivlin", **PAPER)
    np.testing.assert_allclose(moduli_from_tangent(mat), small_strain_moduli(mat), rtol=1e-10)

    def psi(F):
        J = jnp.linalg.det(F)
        return 0.5e6 * (jnp.trace(F.T @ F) * J ** (-2.0 / 3.0) - 3.0) + 25e6 * (J - 1.0) ** 2

    G, K, _, _ = small_strain_moduli(psi)
    assert (G, K) == (pytest.approx(1e6, rel=1e-10), pytest.approx(50e6, rel=1e-10))

    visco = make_viscoelastic(mat, g=[0.5, 0.3], tau=[1e-3, 1.0])

    class Bare:  # only what the solid model needs of a stateful law
        pk1_update = staticmethod(visco.pk1_update)
        init_state = staticmethod(visco.init_state)

    np.testing.assert_allclose(small_strain_moduli(Bare()), small_strain_moduli(mat),
                               rtol=1e-10)
    with pytest.raises(TypeError, match="no small-strain moduli"):
        moduli_from_tangent(object())


def test_jit_and_vmap():
    # the energies are pure JAX: vmapped stresses over points equal the pointwise ones
    mat = make_hyperelastic("mooney-rivlin", **PAPER)
    Fs = jnp.stack([F_GEN, jnp.eye(3), 1.1 * F_GEN])
    P = jax.jit(jax.vmap(mat.pk1))(Fs)
    np.testing.assert_allclose(P[2], mat.pk1(1.1 * F_GEN), rtol=1e-13)


def test_parameter_errors_named():
    with pytest.raises(CaseError, match="needs C10, C01, D1; missing C01"):
        make_hyperelastic("mooney-rivlin", C10=1e5, D1=1e-8)
    with pytest.raises(CaseError, match="'C01' does not belong"):
        make_hyperelastic("neo-hooke", C10=1e5, C01=1e5, D1=1e-8)
    with pytest.raises(CaseError, match="D1.*must be positive"):
        make_hyperelastic("neo-hooke", C10=1e5, D1=0.0)
    with pytest.raises(CaseError, match="Did you mean 'mooney-rivlin'"):
        make_hyperelastic("mooney-rivlen", C10=1e5, C01=1e5, D1=1e-8)
    with pytest.raises(CaseError, match="shear modulus"):
        make_hyperelastic("mooney-rivlin", C10=-2e6, C01=1e6, D1=1e-8)
