"""The gap that carries the Couette flux (``FilmParameters.couette_gap``): the face mean cannot
see a node-to-node zigzag of the gap, the limited upwind-biased reconstruction ("muscl") does;
both are second order on a smooth gap, and the reconstruction stays positive on steep gaps
(docs/theory/film.md, "The gap of the Couette flux")."""

from __future__ import annotations

import itertools

import numpy as np
import pytest

from sealehl._jax import jax, jnp
from sealehl.film import reynolds as rey

ETA = 0.1
PARAMS = rey.FilmParameters(eta=ETA, p_inlet=0.0, p_outlet=0.0, p_cav=0.0, p_ref=1e6,
                             couette_gap="muscl")


def _kinematics(x, h, u_rod):
    x, h = jnp.asarray(x), jnp.asarray(h)
    zero = jnp.zeros(x.shape[0])
    return rey.FilmKinematics(x=x, h=h, x_old=x, h_old=h, u_rod=u_rod, u_seal=zero, w=zero)


def _couette_divergence(h, scheme, u_rod=0.04):
    """Outflow minus inflow of the Couette flux at the interior nodes (full film, no pressure
    gradient, nodes at rest; the exact switch between the sides, d = 0) [m²/s]."""
    n = h.shape[0]
    kin = _kinematics(np.linspace(0.0, 1e-3, n), h, u_rod)
    params = PARAMS._replace(couette_gap=scheme, couette_gap_velocity=0.0)
    _, _, couette = rey.face_fluxes(jnp.zeros(n), jnp.ones(n), kin, params)
    return np.diff(np.asarray(couette))


@pytest.mark.parametrize("u_rod", [0.04, -0.04])
def test_zigzag_is_a_null_mode_of_the_face_mean_and_seen_by_muscl(u_rod):
    # h_i = h0 (1 + 0.3 (-1)^i): every face mean is h0, so the central Couette divergence is
    # zero to rounding (the mass balance cannot see the mode); the limited reconstruction
    # falls back to the upwind node's gap on a pure zigzag (a = -b: the limiter is 0), so
    # the divergence is (u/2)(h_i - h_{i-1}) = +-(u/2) 0.6 h0 along the flow, at every node
    # away from the two edge faces (where the face mean stands in)
    n, h0 = 21, 1e-6
    h = h0 * (1.0 + 0.3 * (-1.0) ** np.arange(n))
    scale = abs(u_rod) / 2 * h0
    central = _couette_divergence(h, "central", u_rod)
    np.testing.assert_allclose(central, 0.0, atol=1e-14 * scale)
    muscl = _couette_divergence(h, "muscl", u_rod)
    # node j = 2 .. n-2 (u > 0: fed by face j-1 at h_{j-1}, feeding face j at h_j) or
    # j = 1 .. n-3 (u < 0: fed by face j at h_{j+1}, feeding face j-1 at h_j)
    expected = u_rod / 2 * (h[2:-1] - h[1:-2])
    np.testing.assert_allclose(muscl[1:] if u_rod > 0 else muscl[:-1], expected, rtol=1e-9)


def test_zigzag_on_a_sloped_gap_is_seen_like_fromms_scheme():
    # linearised about a smooth slope the limiter is Fromm's, h_L = h_i + (h_{i+1} - h_{i-1})/4
    # in ln h, whose Fourier symbol at wavenumber pi gives the zigzag the first-order upwind
    # response 2 (u/2) delta: a zigzag of 1e-4 relative on a 2 %-per-node ramp must change the
    # Couette divergence by that amount within 2 % (the linearisation's error, O(delta/slope))
    n, h0, u_rod, rel = 31, 1e-6, 0.04, 1e-4
    ramp = h0 * np.exp(0.02 * np.arange(n))
    zig = ramp * (1.0 + rel * (-1.0) ** np.arange(n))
    change = _couette_divergence(zig, "muscl") - _couette_divergence(ramp, "muscl")
    expected = u_rod / 2 * 2 * rel * ramp[1:-1] * (-1.0) ** np.arange(1, n - 1)
    np.testing.assert_allclose(change[2:-2], expected[2:-2], rtol=2e-2)
    central = _couette_divergence(zig, "central") - _couette_divergence(ramp, "central")
    # the face mean sees only the zigzag's product with the slope: 2 % of muscl's response
    assert np.max(np.abs(central[2:-2])) < 0.03 * np.max(np.abs(expected))


CURVED = {"length": 5e-3, "h_min": 10e-6, "K": 4.0, "velocity": 0.5}


def _curved_gap(x):
    """A convergent gap with curvature, h_min (1 + K (1 - x/L)^2): a linear gap (the taper)
    would not tell the schemes apart, since every face gap that is exact for linear h gives
    the same divergence of h c on it."""
    return CURVED["h_min"] * (1.0 + CURVED["K"] * (1.0 - x / CURVED["length"]) ** 2)


def _curved_pressure(x):
    """The full-film pressure of :func:`_curved_gap`, p = 0 at both ends, by quadrature: the
    flux q = -h^3 p'/(12 eta) + U h/2 is uniform, so p' = 6 eta U (h^-2 - h_q h^-3) with
    h_q = int h^-2 / int h^-3 [Pa]."""
    from scipy.integrate import quad

    length, u = CURVED["length"], CURVED["velocity"]
    i2 = quad(lambda s: _curved_gap(s) ** -2, 0.0, length, epsrel=1e-12)[0]
    i3 = quad(lambda s: _curved_gap(s) ** -3, 0.0, length, epsrel=1e-12)[0]
    h_q = i2 / i3
    edges = np.concatenate([[0.0], np.asarray(x, dtype=float)])
    parts = [quad(lambda s: _curved_gap(s) ** -2 - h_q * _curved_gap(s) ** -3, a, b,
                  epsabs=0.0, epsrel=1e-12)[0] for a, b in itertools.pairwise(edges)]
    return 6.0 * ETA * u * np.cumsum(parts)


def _curved_errors(nodes, scheme, reverse=False, stretch=0.0):
    """Max pressure error / p_max of the steady full-film curved pad solved with the discrete
    fluxes of :func:`face_fluxes` (the mass rows are affine in p at theta = 1)."""
    length, u = CURVED["length"], CURVED["velocity"]
    xi = np.linspace(0.0, 1.0, nodes)
    x = length * (xi + stretch * np.sin(np.pi * xi) / np.pi)  # a smooth grading
    h, u_rod = _curved_gap(x), u
    if reverse:  # the mirror image: the gap opens along +x, the rod moves along -x
        x, h, u_rod = length - x[::-1], h[::-1], -u
    kin = _kinematics(x, h, u_rod)
    params = PARAMS._replace(couette_gap=scheme)

    def rows(p_inner):
        p = jnp.concatenate([jnp.zeros(1), p_inner, jnp.zeros(1)])
        F, _, _ = rey.face_fluxes(p, jnp.ones(nodes), kin, params)
        return F[1:] - F[:-1]

    zero = jnp.zeros(nodes - 2)
    A = np.asarray(jax.jacfwd(rows)(zero))
    p = np.linalg.solve(A, -np.asarray(rows(zero)))
    ref = _curved_pressure(x[1:-1] if not reverse else (length - x[1:-1])[::-1])
    if reverse:
        ref = ref[::-1]
    return float(np.max(np.abs(p - ref)) / np.max(ref))


NODES = (26, 51, 101, 201)


def _order(errs):
    return -np.polyfit(np.log(np.array(NODES) - 1.0), np.log(errs), 1)[0]


@pytest.mark.parametrize("scheme", ["muscl", "central"])
@pytest.mark.parametrize(("reverse", "stretch"), [(False, 0.0), (True, 0.0), (False, 0.3)])
def test_curved_pad_pressure_converges_at_second_order(scheme, reverse, stretch):
    # either face gap is second order on a smooth gap: the observed order of the pressure
    # error over 26 .. 201 nodes is >= 1.8 (measured 2.05-2.27 muscl, 2.00 central), for both
    # flow directions (h_L and h_R) and uniform or smoothly graded nodes; the error at 201
    # nodes is below 1e-4 of the peak (measured 1.1e-5 .. 3e-5)
    errs = [_curved_errors(n, scheme, reverse, stretch) for n in NODES]
    assert _order(errs) >= 1.8, (_order(errs), errs)
    assert errs[-1] < 1e-4, errs


def test_curved_pad_tells_first_order_upwinding_apart(monkeypatch):
    # the same check with the limiter switched off (h_L = h_i: first-order upwind gap)
    # observes order ~1 (measured 0.99, error 8.8e-3 at 201 nodes): the test above can fail
    monkeypatch.setattr(rey, "smooth_van_albada", lambda a, b: 0.0 * a)
    errs = [_curved_errors(n, "muscl") for n in NODES]
    assert _order(errs) < 1.2, (_order(errs), errs)


def test_reconstructed_gap_is_positive_and_bounded_on_steep_gaps():
    # gaps spanning six decades node to node (a contact edge on a coarse mesh): the compressed
    # relative differences bound the limited slope to |L| <= 1, so h_i/2 <= h_L <= 3 h_i/2
    # (and h_R likewise from the right node): positive; an unlimited linear reconstruction in
    # h (h_i + (h_i - h_{i-1})/2) goes negative on the same gaps
    rng = np.random.default_rng(5)
    h = 10.0 ** rng.uniform(-9.0, -3.0, 200)
    h_l, h_r = (np.asarray(a) for a in rey.couette_face_gaps(jnp.asarray(h), "muscl"))
    assert np.all(h_l > 0.0) and np.all(h_r > 0.0)
    up, down = h[1:-2], h[2:-1]  # the interior faces' left and right nodes
    assert np.all(h_l[1:-1] >= 0.5 * up * (1 - 1e-12))
    assert np.all(h_l[1:-1] <= 1.5 * up * (1 + 1e-12))
    assert np.all(h_r[1:-1] >= 0.5 * down * (1 - 1e-12))
    assert np.all(h_r[1:-1] <= 1.5 * down * (1 + 1e-12))
    assert np.any(h[1:-1] + 0.5 * (h[1:-1] - h[:-2]) < 0.0)  # the unlimited one fails


def test_reconstructed_gap_is_smooth_for_newton():
    # the Jacobian is AD: d h_L / d h must equal central differences (relative step 1e-6,
    # truncation ~1e-10) at a gap with a flat stretch (zero differences, where a |a b|- or
    # max-type limiter would have a kink), a zigzag, an extremum and a smooth ramp
    h = 1e-6 * np.array([1.0, 1.0, 1.0, 1.0, 1.3, 0.7, 1.3, 0.9, 1.1, 1.2, 1.3, 1.4, 1.5])

    def f(hh):
        h_l, h_r = rey.couette_face_gaps(hh, "muscl")
        return jnp.concatenate([h_l, h_r])

    ad = np.asarray(jax.jacfwd(f)(jnp.asarray(h)))
    assert np.all(np.isfinite(ad))
    fd = np.zeros_like(ad)
    for j in range(h.shape[0]):
        dh = np.zeros_like(h)
        dh[j] = 1e-6 * h[j]
        fd[:, j] = (np.asarray(f(jnp.asarray(h + dh))) - np.asarray(f(jnp.asarray(h - dh)))) \
            / (2 * dh[j])
    np.testing.assert_allclose(ad, fd, rtol=0, atol=1e-6 * np.abs(fd).max())


@pytest.mark.parametrize("d", [0.0, 1e-3])
def test_full_film_couette_flux_is_carried_by_the_upwind_sides_gap(d):
    # theta = 1: the Couette part is h_c c with h_c = (h_L + h_R)/2 + s (h_L - h_R)/2,
    # s = c/sqrt(c^2 + d^2): h_L where c > 0 and h_R where c < 0 for the exact switch (d = 0)
    rng = np.random.default_rng(2)
    n = 15
    x = np.sort(rng.uniform(0.0, 1e-3, n))
    h = 1e-6 * (1.0 + 0.5 * rng.random(n))
    kin = rey.FilmKinematics(jnp.asarray(x), jnp.asarray(h), jnp.asarray(x), jnp.asarray(h),
                             0.0, jnp.asarray(0.004 * rng.standard_normal(n)), jnp.zeros(n))
    params = PARAMS._replace(couette_gap_velocity=d)
    _, _, couette = rey.face_fluxes(jnp.zeros(n), jnp.ones(n), kin, params)
    c = 0.25 * (np.asarray(kin.u_seal)[1:] + np.asarray(kin.u_seal)[:-1])
    assert np.any(c > 0) and np.any(c < 0) and np.any(np.abs(c) < 1e-3)
    h_l, h_r = (np.asarray(a) for a in rey.couette_face_gaps(jnp.asarray(h)))
    s = np.sign(c) if d == 0.0 else c / np.sqrt(c * c + d * d)
    h_c = 0.5 * (h_l + h_r) + 0.5 * s * (h_l - h_r)
    tol = 1e-14 * h  # rounding: s = +-1 gives h_L or h_R to an ulp
    assert np.all(h_c >= np.minimum(h_l, h_r) - tol[1:])
    assert np.all(h_c <= np.maximum(h_l, h_r) + tol[1:])
    np.testing.assert_allclose(np.asarray(couette), h_c * c, rtol=1e-12, atol=1e-24)


def test_couette_flux_is_smooth_where_the_velocity_changes_sign():
    # in full film on an uneven gap (h_L != h_R) the exact switch has a kink at c = 0 of
    # h_L - h_R in dF/dc (the one-sided slopes differ by ~10 %: it fails the check below);
    # the default blend (d = 1 mm/s) has a continuous derivative: one-sided differences of
    # the face fluxes in u_rod at c = 0 agree to 1e-6 of the slope (step 1e-9 m/s << d)
    n = 9
    x = np.linspace(0.0, 1e-3, n)
    h = 1e-6 * np.array([1.0, 1.4, 0.9, 1.6, 1.1, 1.3, 2.0, 1.2, 1.5])

    def flux(u_rod, d):
        kin = _kinematics(x, h, u_rod)
        return np.asarray(rey.face_fluxes(jnp.zeros(n), jnp.ones(n), kin,
                                          PARAMS._replace(couette_gap_velocity=d))[2])

    step = 1e-9
    for d, smooth in ((1e-3, True), (0.0, False)):
        right = (flux(step, d) - flux(0.0, d)) / step
        left = (flux(0.0, d) - flux(-step, d)) / step
        close = np.allclose(right, left, rtol=1e-6, atol=0.0)
        assert close == smooth, (d, right, left)


def test_case_key_reaches_the_film_parameters_and_refuses_a_typo():
    from sealehl import load_case
    from sealehl.build.film import film_parameters
    from sealehl.errors import CaseError

    assert load_case("test_rig").film.couette_gap == "muscl"  # the default
    case = load_case("test_rig", ["film.couette_gap=central", "film.flow_factors=none"])
    assert film_parameters(case, 1e6).couette_gap == "central"
    with pytest.raises(CaseError, match=r"film\.couette_gap = 'upwind': not allowed; allowed: "
                       r"'muscl' or 'central'"):
        load_case("test_rig", ["film.couette_gap=upwind"])
