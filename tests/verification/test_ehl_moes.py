"""Moes' line-contact film formula, the half-space EHL reference, and the coupled seal model
against both (issue 6: smooth steady sliding, small load)."""

import numpy as np
import pytest
from scipy.integrate import quad
from scipy.optimize import brentq

from sealehl.film import ehl_formulas as ehl


def test_reduced_modulus_rigid_and_symmetric():
    # E' = 2/((1-nu1^2)/E1 + (1-nu2^2)/E2): rigid rod -> 2E/(1-nu^2); two equal bodies -> E/(1-nu^2)
    assert ehl.reduced_modulus(9e6, 0.48) == pytest.approx(2 * 9e6 / (1 - 0.48**2), rel=1e-14)
    assert ehl.reduced_modulus(2e11, 0.3, 2e11, 0.3) == pytest.approx(2e11 / 0.91, rel=1e-14)


@pytest.mark.parametrize("M, limit, key", [(1e5, "EI", "EI"), (1e-4, "RI", "RI")])
def test_moes_central_tends_to_its_asymptotes(M, limit, key):
    # isoviscous blend (H_RI^(7/3) + H_EI^(7/3))^(3/7): at M = 1e5 the rigid term is
    # (3e-5 / 0.26)^(7/3) ~ 1e-9 of the elastic one, and vice versa at M = 1e-4
    a = ehl.moes_asymptotes(M)
    assert float(ehl.moes_central(M)) == pytest.approx(float(a[key]), rel=1e-6)


def test_moes_elastic_limit_in_dimensional_form():
    # h_c = 2.621 R (eta u_s/(E'R))^0.6 (w/(E'R))^-0.2 when M >> 1 (heavy load, slow):
    # here M ~ 2000, the rigid term shifts H_c by ~1e-7
    w, R, Ep, eta, u = 5e4, 2.5e-3, 2.4e7, 0.12, 1e-4
    ref = 2.621 * R * (eta * u / (Ep * R)) ** 0.6 * (w / (Ep * R)) ** -0.2
    assert ehl.moes_groups(w, R, Ep, eta, u)["M"] > 1e3
    assert ehl.moes_central_film(w, R, Ep, eta, u) == pytest.approx(ref, rel=1e-5)


@pytest.mark.parametrize("M", [0.3, 3.0, 30.0])
def test_speed_exponent_matches_finite_difference(M):
    # d ln h_c / d ln u of the formula vs a central difference in u (1e-4 relative step)
    w, R, Ep, eta = 50.0, 2.5e-3, 2.4e7, 0.12
    two_u = (w / (Ep * R) / M) ** 2
    u = two_u * Ep * R / eta
    f = lambda uu: np.log(ehl.moes_central_film(w, R, Ep, eta, uu))
    fd = (f(u * 1.0001) - f(u / 1.0001)) / (2 * np.log(1.0001))
    assert float(ehl.moes_speed_exponent(M)) == pytest.approx(fd, abs=1e-6)
    assert 0.6 < float(ehl.moes_speed_exponent(M)) < 1.0


def test_piezoviscosity_thickens_the_film():
    # L > 0 adds the piezoviscous bracket: H_c grows with L; L -> 0 recovers the isoviscous value
    M = 10.0
    assert float(ehl.moes_central(M, 1e-6)) == pytest.approx(float(ehl.moes_central(M)), rel=1e-6)
    assert float(ehl.moes_central(M, 10.0)) > 1.5 * float(ehl.moes_central(M))


def test_martin_rigid_constant():
    # rigid cylinder, Reynolds outlet condition: P' = (X^2 - Xe^2)/(1 + X^2)^3, P(Xe) = 0 gives
    # w = 12 int P dX eta u_s R / h0 (docs/theory/ehl.md); 2.4475 to 1e-4
    def P(X, Xe):
        return quad(lambda s: (s * s - Xe * Xe) / (1 + s * s) ** 3, -np.inf, X)[0]

    Xe = brentq(lambda a: P(a, a), 0.1, 1.0)
    C = 12 * quad(lambda X: P(X, Xe), -np.inf, Xe)[0]
    assert C == pytest.approx(ehl.MARTIN_RIGID, abs=1e-4)


def test_hertz_pressure_gives_a_flat_gap_on_the_half_space():
    # the log kernel of ehl_line: Hertz P = sqrt(1 - X^2) deforms the half-space into the
    # parabola's complement, so X^2/2 - (1/pi) int ln|X - X'| P dX' is constant in |X| < 1
    from sealehl.film.ehl_line import log_kernel

    X = np.linspace(-3, 3, 601)
    P = np.sqrt(np.clip(1 - X**2, 0, None))
    gap = 0.5 * X**2 + log_kernel(X) @ P
    assert np.ptp(gap[np.abs(X) < 0.95]) < 1e-3  # vs the parabola's own 0.45 over that range


@pytest.fixture(scope="module")
def halfspace():
    from sealehl.film.ehl_line import solve_isoviscous_line

    return {M: solve_isoviscous_line(M) for M in (6.0, 18.0)}


@pytest.mark.parametrize("M", [6.0, 18.0])
def test_halfspace_central_film_matches_moes(halfspace, M):
    # Moes' formula is a fit of numerical solutions such as this one: within 4 % (measured
    # +2.4 % at M = 5.9, -1.4 % at M = 18.6; docs/theory/ehl.md)
    s = halfspace[M]
    assert s["H_c"] == pytest.approx(float(ehl.moes_central(M)), rel=0.04)
    # the load balance holds and the pressure is nearly Hertzian at these M
    dX = s["X"][1] - s["X"][0]
    assert np.sum(s["P"]) * dX == pytest.approx(np.pi / 2, rel=1e-8)
    assert s["P"].max() == pytest.approx(1.0, rel=0.1)


def test_halfspace_minimum_film_is_the_exit_constriction(halfspace):
    # soft EHL: the film is nearly parallel in the contact and narrows at the exit (X > 0):
    # H_min / H_c ~ 0.78-0.79 for M = 6-19 (measured), the minimum downstream of the centre
    for s in halfspace.values():
        assert 0.7 < s["H_min"] / s["H_c"] < 0.85
        assert s["X"][np.argmin(s["H"])] > 0.5


@pytest.mark.slow
def test_coupled_seal_film_against_moes():
    # the verification case (validation/ehl.py): the FE seal on a smooth rod at three speeds,
    # h_c within 15 % of Moes, h_min within 15 % of the half-space solution, exponent 0.6 +- 0.1
    from sealehl.validation.ehl import moes_line_contact

    checks = moes_line_contact()
    failed = [c for c in checks if not c.passed]
    assert not failed, failed


def test_moes_case_is_registered_and_valid():
    # `sealehl validate` lists the case; its case dictionary passes the schema, with the steady
    # (stationary-film), frictionless, quasi-static setup on a smooth rod
    from sealehl.case import case_from_dict
    from sealehl.validation import registered
    from sealehl.validation.ehl import moes_case, step_times

    assert "moes_line_contact" in registered()
    case = case_from_dict(moes_case())
    assert (case.film.transient, case.friction.model, case.dynamics.inertia,
            case.rod.roughness) == (False, "none", False, "smooth")
    times, ends = step_times(3)
    assert np.all(np.diff(times) > 0)
    # both steps of each plateau run at the plateau speed (the rod's mean speed over the step)
    from sealehl.protocol import PiecewiseLinear

    motion = PiecewiseLinear.from_points(case.motion.points)
    for k, v in zip(ends, (1e-3, 3e-3, 1e-2), strict=True):
        for t0, t1 in ((times[k - 2], times[k - 1]), (times[k - 1], times[k])):
            mean = (motion.displacement(t1) - motion.displacement(t0)) / (t1 - t0)
            assert mean == pytest.approx(v, rel=1e-12)
