"""A law sealehl does not ship, added in this file alone, works end to end in the materials layer.

The Gent-Thomas law (A. N. Gent and A. G. Thomas, J. Polym. Sci. 28 (1958) 625), in the ABAQUS
form with the shared volumetric part:

    psi = C1 (I1bar - 3) + C2 ln(I2bar / 3) + (J - 1)^2 / D1,   G = 2 (C1 + C2 / 3),  K = 2 / D1.

It depends on I2bar non-linearly (W2 = C2 / I2bar), unlike the shipped laws, and is still linear
in its constants, so the registry entry below is all it needs: ``register(...)`` and then
``make_hyperelastic``, the closed-form stresses (:mod:`sealehl.materials.analytic`), the AD test
machine (:mod:`sealehl.materials.drivers`), the fits and ``sealehl material fit`` take it by
name with no other file touched.
"""

from __future__ import annotations

import json
from dataclasses import replace

import numpy as np
import pytest
from typer.testing import CliRunner

from sealehl._jax import jnp
from sealehl.cli import app
from sealehl.materials import make_hyperelastic, small_strain_moduli
from sealehl.materials.analytic import lateral_stretch, principal_kirchhoff
from sealehl.materials.drivers import deformation, nominal_stress
from sealehl.materials.hyperelastic import moduli_from_tangent
from sealehl.materials.hyperelastic_fit import fit_hyperelastic
from sealehl.materials.registry import LAWS, Law, law, law_names, register

NAME = "gent-thomas"
#: A soft filled rubber: G = 2 (C1 + C2/3) = 0.9 MPa, K = 2/D1 = 77.8 MPa (the paper's D1).
PARAMS = {"C1": 0.4e6, "C2": 0.15e6, "D1": 0.0257e-6}
MODES = ("uniaxial", "biaxial", "planar")


def psi(I1b, I2b, C1, C2):
    """W = C1 (I1bar - 3) + C2 ln(I2bar / 3) [Pa]."""
    return C1 * (I1b - 3.0) + C2 * jnp.log(I2b / 3.0)


def psi_derivatives(I1b, I2b, C1, C2):
    """(W1, W2) = (C1, C2 / I2bar)."""
    return np.full_like(I1b, C1), C2 / I2b


def fit_basis(I1, I2, a1, a2):
    """P = a1 W1 + a2 W2 = C1 a1 + C2 a2 / I2."""
    return [a1, a2 / I2]


GENT_THOMAS = Law(
    name=NAME,
    parameters={"C1": "pressure", "C2": "pressure", "D1": "inverse_pressure"},
    psi=psi,
    psi_derivatives=psi_derivatives,
    fit_basis=fit_basis,
    shear_modulus=lambda C1, C2: 2.0 * (C1 + C2 / 3.0),
    shear_formula="2 (C1 + C2 / 3)",
    description="W = C1 (I1bar - 3) + C2 ln(I2bar / 3)",
)


@pytest.fixture
def gent_thomas():
    """The law registered for one test, removed afterwards (the registry is left as found)."""
    assert NAME not in LAWS
    register(GENT_THOMAS)
    yield law(NAME)
    del LAWS[NAME]


def test_registered_by_name(gent_thomas):
    assert gent_thomas is GENT_THOMAS and law_names()[-1] == NAME
    mat = make_hyperelastic(NAME, **PARAMS)
    assert mat.params == PARAMS and mat.law is GENT_THOMAS
    # the generic checks read the entry: a parameter of another law is refused by name
    with pytest.raises(ValueError, match="'C10' does not belong.*It takes C1, C2, D1"):
        make_hyperelastic(NAME, C10=1e5, C2=1e5, D1=1e-8)
    with pytest.raises(ValueError, match=r"\(2 \(C1 \+ C2 / 3\) > 0\)"):
        make_hyperelastic(NAME, C1=-1e6, C2=1e5, D1=1e-8)


def test_registry_refuses_malformed_entries():
    # a dimension that sealehl.units does not know, or no D1 last, fails at registration
    with pytest.raises(ValueError, match="not one of sealehl.units.RANGES"):
        register(replace(GENT_THOMAS, parameters={"C1": "stress", "D1": "inverse_pressure"}))
    with pytest.raises(ValueError, match="must end with"):
        register(replace(GENT_THOMAS, parameters={"C1": "pressure"}))
    assert NAME not in LAWS


@pytest.mark.parametrize("mode", MODES)
def test_ad_stress_vs_closed_form(gent_thomas, mode):
    # the stress-free lateral stretch from the closed form (independent of AD); there the AD
    # P11 equals the closed form to 1e-10 relative (round-off of two evaluations of the same
    # formula) and the AD lateral stress vanishes to 1e-9 of the axial stress; the AD test
    # machine (its own Newton on the AD stress) gives the same P11 to 1e-9
    mat = make_hyperelastic(NAME, **PARAMS)
    lam = np.array([0.6, 0.8, 0.95, 1.05, 1.3, 1.8])
    t = lateral_stretch(NAME, mat.params, mode, lam)
    free = 1 if mode == "uniaxial" else 2
    P11 = []
    for l, tt in zip(lam, t):
        F = deformation(mode, jnp.asarray(l), jnp.asarray(tt))
        P = np.asarray(mat.pk1(F))
        lams = np.diag(np.asarray(F))
        P_cf = np.array(principal_kirchhoff(NAME, mat.params, *lams)) / lams
        assert P[0, 0] == pytest.approx(P_cf[0], rel=1e-10)
        assert abs(P[free, free]) < 1e-9 * abs(P[0, 0])
        P11.append(P_cf[0])
    np.testing.assert_allclose(nominal_stress(mat, mode, lam), P11, rtol=1e-9)


def test_small_strain_moduli_vs_tangent(gent_thomas):
    # the entry's G = 2 (C1 + C2/3), K = 2/D1 equal the tangent dP/dF at F = I (to 1e-10)
    mat = make_hyperelastic(NAME, **PARAMS)
    G, K = gent_thomas.small_strain_moduli(**PARAMS)
    assert (G, K) == (pytest.approx(0.9e6, rel=1e-12), pytest.approx(2.0 / PARAMS["D1"], rel=1e-12))
    np.testing.assert_allclose(moduli_from_tangent(mat), small_strain_moduli(mat), rtol=1e-10)
    np.testing.assert_allclose(moduli_from_tangent(mat)[:2], (G, K), rtol=1e-10)


def _data(mat):
    """Noise-free compressible test data from the AD test machine (not the fit's closed forms)."""
    lam, P, modes = [], [], []
    for mode, l in (("uniaxial", np.linspace(0.7, 2.0, 12)), ("biaxial", np.linspace(1.05, 1.5, 8)),
                    ("planar", np.linspace(1.05, 1.8, 8))):
        lam.append(l)
        P.append(nominal_stress(mat, mode, l))
        modes += [mode] * l.size
    return np.concatenate(lam), np.concatenate(P), np.array(modes)


def test_fit_recovers_parameters(gent_thomas):
    # D1 given: the compressible fit returns the generating constants to 1e-7 of G (the data
    # come from the AD driver, whose Newton stops at ~1e-12); D1 left to a Poisson ratio: the
    # incompressible fit of these slightly compressible data (G/K = 0.012) is off by O(G/K),
    # within 5 % of G
    lam, P, modes = _data(make_hyperelastic(NAME, **PARAMS))
    G = 0.9e6
    fit = fit_hyperelastic(lam, P, modes, model=NAME, D1=PARAMS["D1"])
    for k in ("C1", "C2"):
        assert abs(fit.material.params[k] - PARAMS[k]) < 1e-7 * G, k
    assert fit.rms_error < 1e-6 * G
    assert fit.stability["uniaxial"][0] < 0.7 and fit.stability["uniaxial"][1] > 2.0
    inc = fit_hyperelastic(lam, P, modes, model=NAME)
    assert inc.material.small_strain_shear_modulus == pytest.approx(G, rel=0.05)


def test_cli_fit_takes_the_new_law(gent_thomas, tmp_path):
    # `sealehl material fit --model gent-thomas` reads the law from the registry
    lam, P, modes = _data(make_hyperelastic(NAME, **PARAMS))
    data = tmp_path / "gt.csv"
    data.write_text("stretch,stress_Pa,mode\n" + "".join(
        f"{float(l)!r},{float(p)!r},{m}\n" for l, p, m in zip(lam, P, modes)), encoding="utf-8")
    res = CliRunner().invoke(app, ["material", "fit", str(data), "--model", NAME,
                                   "--d1", "0.0257 1/MPa", "--json"])
    assert res.exit_code == 0, res.output
    out = json.loads(res.output)
    assert out["model"] == NAME
    assert out["C1"] == pytest.approx(PARAMS["C1"], abs=1e-7 * 0.9e6)
    assert out["C2"] == pytest.approx(PARAMS["C2"], abs=1e-7 * 0.9e6)
