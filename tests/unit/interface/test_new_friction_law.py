"""A new solid friction law is one class and one registry entry (sealehl.interface.friction).

The law below, a Coulomb coefficient that falls with the asperity pressure, is defined and
registered here, then run through :class:`RigidContact`, the contact object the seal model
assembles: its nodal forces against the formula, their tangent against finite differences.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pytest

from sealehl._jax import jax, jnp
from sealehl.interface import (
    FRICTION_LAWS,
    Coulomb,
    ElasticSlip,
    RigidContact,
    RigidRod,
    register,
)

WIDTH = 0.04  # [m]
P_REF, H_REF = 1e6, 1e-7  # the smooth asperity law p(h) = P_REF exp(-h / H_REF)


@dataclass(frozen=True)
class PressureDependentCoulomb(ElasticSlip):
    """mu(p) = mu0 / (1 + p / p0): the cone ``tau_max = mu(p) p`` [Pa] saturates at mu0 p0."""

    mu0: float
    p0: float  # [Pa]

    def limit(self, p, area_ratio):
        return self.mu0 * p / (1.0 + p / self.p0)


@pytest.fixture
def law_name():
    name = "test-pressure-dependent"
    register(name)(PressureDependentCoulomb)
    yield name
    del FRICTION_LAWS[name]


def pressure(h):
    return P_REF * jnp.exp(-h / H_REF)


def _setup(law, n=7, seed=3):
    """A line of n film nodes above a flat rod at y = 0, displaced at random; old slips."""
    rng = np.random.default_rng(seed)
    X = np.column_stack([np.linspace(0.0, 1e-3, n), np.full(n, 1e-7)])
    u = np.column_stack([2e-6 * rng.standard_normal(n), 5e-8 * rng.standard_normal(n)])
    contact = RigidContact(np.arange(n), RigidRod(y0=0.0), pressure, friction=law, width=WIDTH)
    slip = jnp.asarray(1e-6 * rng.standard_normal(n))
    return contact, jnp.asarray(X), u, {"slip": slip}


def _expected(law, X, u, slip, s_rod):
    """Forces (n, 2) from the law's formula with the exact return mapping (numpy)."""
    x = np.asarray(X) + u
    A = np.empty(len(x))
    A[1:-1] = 0.5 * (x[2:, 0] - x[:-2, 0])
    A[0], A[-1] = 0.5 * (x[1, 0] - x[0, 0]), 0.5 * (x[-1, 0] - x[-2, 0])
    A *= WIDTH
    p = P_REF * np.exp(-x[:, 1] / H_REF)
    limit = law.mu0 * p / (1.0 + p / law.p0)
    tau_tr = law.k_t * (u[:, 0] - s_rod - np.asarray(slip))
    tau = np.where(np.abs(tau_tr) > limit, limit * np.sign(tau_tr), tau_tr)
    return np.column_stack([-tau * A, p * A]), np.abs(tau_tr) > limit


def test_registered_law_gives_its_forces(law_name):
    law = FRICTION_LAWS[law_name](mu0=0.6, p0=2e6, k_t=1e11)
    contact, X, u, state = _setup(law)
    s_rod = 1e-6
    f, _K, new, p = contact.blocks(jnp.asarray(u), X, state, s_rod)
    want, slipping = _expected(law, X, u, state["slip"], s_rod)
    assert 0 < slipping.sum() < len(slipping)  # both stick and slip nodes are tested
    np.testing.assert_allclose(np.asarray(f), want, rtol=1e-12, atol=0)
    np.testing.assert_allclose(np.asarray(p), P_REF * np.exp(-(np.asarray(X) + u)[:, 1] / H_REF),
                               rtol=1e-12)
    # slipping nodes end on the cone: the new plastic slip leaves tau = tau_max
    g = u[:, 0] - s_rod
    tau = law.k_t * (g - np.asarray(new["slip"]))
    x = np.asarray(X) + u
    p_np = P_REF * np.exp(-x[:, 1] / H_REF)
    cone = law.mu0 * p_np / (1.0 + p_np / law.p0)
    np.testing.assert_allclose(np.abs(tau[slipping]), cone[slipping], rtol=1e-6)


@pytest.mark.parametrize("smoothing", [0, 8])
def test_registered_law_tangent_matches_finite_differences(law_name, smoothing):
    # K = df/dq over the triplet (i-1, i, i+1) by AD, scattered to df/du, against central
    # differences of f in every displacement (steps 1e-12 m in x, 1e-13 m in y: the gap scale
    # is 1e-7 m); relative to the largest entry of each row (truncation + round-off ~4e-9)
    law = FRICTION_LAWS[law_name](mu0=0.6, p0=2e6, k_t=1e11, smoothing=smoothing)
    contact, X, u, state = _setup(law)
    n = len(u)
    s_rod = 1e-6

    blocks = jax.jit(contact.blocks)

    def forces(uu):
        return np.asarray(blocks(jnp.asarray(uu), X, state, s_rod)[0]).ravel()

    _f, K, _s, _p = blocks(jnp.asarray(u), X, state, s_rod)
    K = np.asarray(K)
    J = np.zeros((2 * n, 2 * n))
    for i, tri in enumerate(contact.triplets):
        for j, node in enumerate(tri):
            J[2 * i:2 * i + 2, 2 * node:2 * node + 2] += K[i, :, 2 * j:2 * j + 2]
    fd = np.empty_like(J)
    for k in range(2 * n):
        step = 1e-12 if k % 2 == 0 else 1e-13
        du = np.zeros(2 * n)
        du[k] = step
        fd[:, k] = (forces(u + du.reshape(n, 2)) - forces(u - du.reshape(n, 2))) / (2 * step)
    scale = np.abs(fd).max(axis=1, keepdims=True)
    np.testing.assert_allclose(J / scale, fd / scale, rtol=0, atol=1e-7)  # observed 4e-9


def test_register_refuses_a_second_law_under_a_taken_name():
    assert FRICTION_LAWS["coulomb"] is Coulomb
    with pytest.raises(ValueError, match="'coulomb' is already registered"):
        register("coulomb")(PressureDependentCoulomb)
