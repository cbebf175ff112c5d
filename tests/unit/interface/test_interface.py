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
    # the residual of the Jacobian's evaluation is the residual (to the last bits: the two
    # compiled programs may order a floating-point sum differently, 6.8e-21 of 2.2e-5 seen)
    np.testing.assert_allclose(r, iface.residual(v, inp), rtol=0,
                               atol=1e-14 * np.max(np.abs(r)))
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


def test_rough_rod_film_sees_the_mean_separation_and_open_area_shear():
    # with a capped Persson law the film gap is the table's mean separation at the capped
    # pressure (positive where the FE gap is negative), and the Couette shear without flow
    # factors is (1 - A/A0)^2 theta eta du / u (the oil on the open area only): it vanishes as
    # the contact closes instead of diverging as eta du / u
    from sealehl.contact import MeanSeparation
    from sealehl.interface.fluid import fluid_tractions, kinematics, open_fraction

    table = contact_table(ground_steel_psd(), E_STAR)
    wall = CappedWall.of(table, 2e13)
    sep = MeanSeparation(wall)
    film = rey.FilmParameters(eta=0.12, p_inlet=0.0, p_outlet=0.0, p_cav=0.0, p_ref=1e6)
    c = InterfaceConstants(film=film, mode="rod", axisymmetric=False, width=0.04, y_rod=0.0,
                           separation=sep)
    n = 7
    y = np.array([1e-6, 1e-7, wall.h_star, 0.0, -5e-8, -1.5e-7, -4e-7])
    xy = np.column_stack([np.linspace(-1e-3, 1e-3, n), y])
    inp = InterfaceInputs(jnp.asarray(xy), jnp.asarray(np.ones(n)), 0.03, 1e-3)
    kin = kinematics(jnp.asarray(xy), 0.0, inp, c)
    h = np.asarray(kin.h)
    np.testing.assert_allclose(h, np.asarray(sep(y)), rtol=0, atol=0)
    assert np.all(h > 0.0) and h[0] == y[0]
    p = np.zeros(n)  # no pressure gradient: the shear is the Couette part alone
    theta = np.full(n, 0.5)
    f_open = open_fraction(jnp.asarray(xy), inp, c)
    _, tau = fluid_tractions(jnp.asarray(p), jnp.asarray(theta), kin, inp, c, f_open)
    f = 1.0 - np.asarray(wall.area_at(y))
    expected = f**2 * theta * 0.12 * 0.03 / h
    np.testing.assert_allclose(np.asarray(tau), expected, rtol=1e-4)
    # bounded however hard a node is pressed: f^2/u peaks near A/A0 = 0.8 (1/1.7 nm at these
    # nodes), below the shear of a smooth 1 nm film, and falls to 0 as the contact closes
    assert np.all(np.asarray(tau) < 0.5 * 0.12 * 0.03 / 1e-9)
    assert float(tau[-1]) < 1e-6 * float(np.max(tau))
