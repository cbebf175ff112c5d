"""Homogeneous test loadings of a material point: the numerical "test machine".

Uniaxial tension/compression, equibiaxial tension and planar tension (pure shear) with the
stress-free lateral stretch solved by Newton's method on the AD stress, and simple shear. Used by
the fitting tools (compressible curves), the verification cases and the tests.

Modes (principal stretches, unknown t solved so that the free lateral stress vanishes):

* uniaxial: F = diag(lam, t, t),  S22 = 0
* biaxial:  F = diag(lam, lam, t), S33 = 0
* planar:   F = diag(lam, 1, t),   S33 = 0

The nominal (first Piola-Kirchhoff) stress returned is P11 = lam * S11 [Pa].
"""

from __future__ import annotations

from collections.abc import Callable
from functools import cache

import numpy as np

from .._jax import jax, jnp
from ..errors import CaseError
from .hyperelastic import Hyperelastic
from .invariants import invariants_C, volumetric
from .registry import Law
from .registry import law as registered_law

MODES = ("uniaxial", "biaxial", "planar")

_FREE = {"uniaxial": (1, 1), "biaxial": (2, 2), "planar": (2, 2)}


def check_mode(mode: str) -> str:
    """Return ``mode`` if it is one of :data:`MODES`, else raise CaseError naming it."""
    if mode not in MODES:
        from ..errors import close_match_hint

        raise CaseError(
            f"mode {mode!r}: unknown.{close_match_hint(mode, MODES)} Allowed: {', '.join(MODES)}"
        )
    return mode


def principal_stretches(mode: str, lam) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Incompressible principal stretches (lam1, lam2, lam3) of a test; lam3 is free."""
    check_mode(mode)
    lam = np.asarray(lam, dtype=float)
    if mode == "uniaxial":
        return lam, lam**-0.5, lam**-0.5
    if mode == "biaxial":
        return lam, lam, lam**-2.0
    return lam, np.ones_like(lam), 1.0 / lam


def deformation(mode: str, lam, t) -> jnp.ndarray:
    """3x3 F of a homogeneous test with stretch ``lam`` and lateral stretch ``t``."""
    one = jnp.ones_like(lam)
    if mode == "uniaxial":
        d = [lam, t, t]
    elif mode == "biaxial":
        d = [lam, lam, t]
    else:
        d = [lam, one, t]
    return jnp.diag(jnp.stack(d))


def _pk2_fn(material) -> Callable:
    """A uniform (F, state, dt) -> (S, state) function for hyperelastic or viscoelastic laws."""
    if isinstance(material, Hyperelastic):
        return lambda F, state, dt: (material.pk2(F), state)
    return material.pk2_update


def _initial_state(material):
    if isinstance(material, Hyperelastic):
        return {"none": jnp.zeros(())}
    s = material.init_state(1)
    return jax.tree_util.tree_map(lambda a: a[0], s)


def _guess(mode: str, lam):
    return lam**-0.5 if mode == "uniaxial" else (lam**-2.0 if mode == "biaxial" else 1.0 / lam)


def history(material, mode: str, stretch, times, newton_iterations: int = 12):
    """Run a stretch history lam(t_k) on one material point with free lateral faces.

    Parameters
    ----------
    material
        :class:`Hyperelastic` or :class:`~sealehl.materials.viscoelastic.Viscoelastic`.
    mode
        "uniaxial", "biaxial" or "planar".
    stretch, times
        Arrays of equal length: the stretch at each time [s]; the first entry is the start
        (stress-free state is taken before it; give stretch[0] = 1 for a test from rest).

    Returns
    -------
    (P11, lateral_stretch) : numpy arrays over the time points [Pa], [-].
    """
    check_mode(mode)
    stretch = jnp.asarray(stretch, dtype=float)
    times = jnp.asarray(times, dtype=float)
    dts = jnp.diff(times, prepend=times[:1])
    pk2 = _pk2_fn(material)
    i, j = _FREE[mode]

    def step(carry, inp):
        state, t = carry
        lam, dt = inp

        def free_stress(tt):
            return pk2(deformation(mode, lam, tt), state, dt)[0][i, j]

        def newton(_, tt):
            return tt - free_stress(tt) / jax.grad(free_stress)(tt)

        t = jax.lax.fori_loop(0, newton_iterations, newton, t)
        S, new_state = pk2(deformation(mode, lam, t), state, dt)
        return (new_state, t), (lam * S[0, 0], t)

    t0 = _guess(mode, stretch[0])
    _, (P, lat) = jax.lax.scan(step, (_initial_state(material), t0), (stretch, dts))
    return np.asarray(P), np.asarray(lat)


@cache
def _nominal_stress_kernel(law: Law, mode: str):
    """Jitted P11(lam; iso constants, D1) of a law, compiled once per (law, mode)."""
    i, j = _FREE[mode]

    def pk2(F, c, D1):
        def psi_C(C):
            I1b, I2b, J = invariants_C(C)
            iso = [c[k] for k in range(len(law.iso_parameters))]
            return law.psi(I1b, I2b, *iso) + volumetric(J, D1)

        return 2.0 * jax.grad(psi_C)(F.T @ F)

    def one(l, c, D1):
        def free_stress(tt):
            return pk2(deformation(mode, l, tt), c, D1)[i, j]

        def newton(_, tt):
            return tt - free_stress(tt) / jax.grad(free_stress)(tt)

        t = jax.lax.fori_loop(0, 20, newton, _guess(mode, l))
        return l * pk2(deformation(mode, l, t), c, D1)[0, 0]

    return jax.jit(jax.vmap(one, in_axes=(0, None, None)))


def nominal_stress_params(name: str, mode: str, stretch, c, D1):
    """P11 [Pa] at each stretch for law ``name`` with isochoric constants ``c`` (array, in the
    law's parameter order) and D1 [1/Pa]; lateral stretch solved (JAX, differentiable in c)."""
    check_mode(mode)
    lam = jnp.atleast_1d(jnp.asarray(stretch, dtype=float))
    kernel = _nominal_stress_kernel(registered_law(name), mode)
    return kernel(lam, jnp.asarray(c, dtype=float), D1)


def nominal_stress(material, mode: str, stretch) -> np.ndarray:
    """Elastic nominal stress P11 [Pa] at each stretch (independent points, lateral solved).

    For a viscoelastic material this is the long-term (relaxed) curve of its base law.
    """
    base = material if isinstance(material, Hyperelastic) else material.base
    c = [base.params[k] for k in base.law.iso_parameters]
    return np.asarray(nominal_stress_params(base.name, mode, stretch, c, base.params["D1"]))


def simple_shear_history(material, gamma, times) -> np.ndarray:
    """Shear stress history S12 [Pa] for F = I + gamma(t) e1 (x) e2 (no lateral solve)."""
    gamma = jnp.asarray(gamma, dtype=float)
    times = jnp.asarray(times, dtype=float)
    dts = jnp.diff(times, prepend=times[:1])
    pk2 = _pk2_fn(material)

    def step(state, inp):
        g, dt = inp
        F = jnp.eye(3).at[0, 1].set(g)
        S, new = pk2(F, state, dt)
        return new, S[0, 1]

    _, S12 = jax.lax.scan(step, _initial_state(material), (gamma, dts))
    return np.asarray(S12)
