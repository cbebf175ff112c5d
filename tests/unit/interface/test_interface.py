"""The seal-rod interface: exact AD Jacobian (banded + ubar border) vs finite differences."""

import numpy as np
import pytest

from sealehl._jax import jnp
from sealehl.build.contact import ground_steel_psd
from sealehl.contact import CappedWall
from sealehl.contact.persson import contact_table
from sealehl.film import reynolds as rey
from sealehl.interface import FilmInterface, InterfaceConstants, InterfaceInputs, pack

E_STAR = 12.6e6


def _setup(mode, n=9, seed=1):
    rng = np.random.default_rng(seed)
    table = CappedWall.of(contact_table(ground_steel_psd(), E_STAR), 2e13)
    film = rey.FilmParameters(eta=0.12, p_inlet=1e5, p_outlet=0.0, p_cav=0.0, p_ref=1e6)
    c = InterfaceConstants(film=film, mode=mode, axisymmetric=False, width=0.04, y_rod=0.0)
    iface = FilmInterface(c, table.pressure_at, n)
    x_old = np.column_stack([np.linspace(-1e-3, 1e-3, n), 0.2e-6 + 1e-6 * rng.random(n)])
    xy = x_old + np.column_stack([2e-6 * rng.standard_normal(n), 5e-8 * rng.standard_normal(n)])
    p = np.where(rng.random(n) > 0.3, 2e5 * rng.random(n), 0.0)
    theta = np.where(p > 0, 1.0, 0.4 + 0.5 * rng.random(n))
    v = pack(xy, p, theta, 1e-3)
    inp = InterfaceInputs(jnp.asarray(x_old), jnp.asarray(0.9 * np.ones(n)), 0.02, 1e-3)
    return iface, v, inp


@pytest.mark.parametrize("mode", ["contact-mean", "local", "rod"])
def test_interface_jacobian_matches_finite_differences(mode):
    # every block the coupled Newton uses (positions, pressures, fractions, ubar), exact by AD;
    # central differences with per-variable steps agree to ~1e-6 of the largest entry
    iface, v, inp = _setup(mode)
    r, J = iface.jacobian(v, inp)
    np.testing.assert_allclose(r, iface.residual(v, inp), rtol=0, atol=0)
    J = J.toarray()
    steps = np.tile([1e-10, 1e-12, 1.0, 1e-7], len(v) // 4)
    steps = np.append(steps, 1e-9)
    fd = np.empty_like(J)
    for k, hstep in enumerate(steps):
        dv = np.zeros_like(v)
        dv[k] = hstep
        fd[:, k] = (iface.residual(v + dv, inp) - iface.residual(v - dv, inp)) / (2 * hstep)
    scale = np.abs(fd).max(axis=1, keepdims=True) + 1e-300
    np.testing.assert_allclose(J / scale, fd / scale, rtol=0, atol=2e-5)


def test_fluid_force_equals_pressure_times_area():
    # the normal fluid force on node i is A_i p_i with A_i = w (x_{i+1} - x_{i-1})/2 (Eq. 1, 3)
    iface, v, inp = _setup("local")
    r = iface.residual(v, inp)
    n = (len(v) - 1) // 4
    xy = v[:-1].reshape(n, 4)[:, :2]
    p = v[:-1].reshape(n, 4)[:, 2]
    A = 0.04 * np.asarray(rey.control_lengths(jnp.asarray(xy[:, 0])))
    fy = -r[:-1].reshape(n, 4)[:, 1]
    np.testing.assert_allclose(fy, A * p, rtol=1e-12)


def test_capped_wall_is_c1_and_caps_the_stiffness():
    table = contact_table(ground_steel_psd(), E_STAR)
    k = 2e13
    law = CappedWall.of(table, k)
    h = law.h_star
    # continuous value and slope at h*, the cap below, the table above
    assert float(law.pressure_at(h * (1 - 1e-9))) == pytest.approx(float(table.pressure_at(h)),
                                                                     rel=1e-6)
    assert float(law.pressure_derivative(h * 0.5)) == -k
    assert float(table.pressure_derivative(h)) == pytest.approx(-k, rel=1e-6)
    assert float(law.pressure_at(3 * h)) == float(table.pressure_at(3 * h))
    assert float(law.pressure_at(-1e-8)) > float(law.pressure_at(0.0)) > 0.0


def test_nodal_areas_are_one_definition_in_both_shapes():
    # paper Eq. 3 is evaluated node by node (asperity and friction forces, AD per node) and for
    # the whole film (fluid forces): the same operations, so the same bits, plain and jitted
    from sealehl._jax import jax, jnp
    from sealehl.interface.geometry import neighbours, nodal_areas, tributary_area

    rng = np.random.default_rng(7)
    x = np.sort(rng.uniform(0.0, 2e-3, 41))
    xy = jnp.asarray(np.column_stack([x, 1e-2 + rng.uniform(-1e-6, 1e-6, 41)]))
    xm, xp = neighbours(xy)
    for axisymmetric, width in ((False, 0.04), (True, 1.0)):
        def per_node(xm, x, xp, a=axisymmetric, w=width):
            return jax.vmap(lambda m, c, p: tributary_area(m, c, p, a, w))(xm, x, xp)

        whole = np.asarray(nodal_areas(xy, axisymmetric, width))
        assert np.array_equal(np.asarray(per_node(xm, xy, xp)), whole)
        assert np.array_equal(np.asarray(jax.jit(per_node)(xm, xy, xp)), whole)
        assert np.array_equal(np.asarray(jax.jit(nodal_areas, static_argnums=(1, 2))(
            xy, axisymmetric, width)), whole)
