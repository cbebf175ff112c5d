"""Drucker stability of an incompressible hyperelastic law along the three test paths.

ABAQUS's check for incompressible laws: with log strains e1, e2 and e3 = -e1 - e2,
dtau : de = d2w/de_a de_b de_a de_b for w(e1, e2) = W(lam = exp e); the law is stable at a state
if that 2x2 Hessian is positive definite. :func:`drucker_stability` scans the three test paths
(tension and compression) and reports the interval around lam = 1 that is stable.
"""

from __future__ import annotations

from functools import cache

import numpy as np

from .._jax import jax, jnp
from .drivers import MODES, principal_stretches
from .hyperelastic import Hyperelastic
from .registry import Law


@cache
def _drucker_kernel(law: Law):
    """Jitted smallest eigenvalue of the Drucker matrix along strain pairs, per law."""

    def w(e, c):
        l1, l2 = jnp.exp(e[0]), jnp.exp(e[1])
        l3 = 1.0 / (l1 * l2)
        i1 = l1**2 + l2**2 + l3**2
        i2 = l1**-2 + l2**-2 + l3**-2
        return law.psi(i1, i2, *[c[k] for k in range(len(law.iso_parameters))])

    hess = jax.hessian(w)

    def min_eig(e1, e2, c):
        return jnp.linalg.eigvalsh(hess(jnp.stack([e1, e2]), c))[0]

    return jax.jit(jax.vmap(min_eig, in_axes=(0, 0, None)))


def drucker_min_eigenvalue(hyper: Hyperelastic, mode: str, lam) -> np.ndarray:
    """Smallest eigenvalue [Pa] of the incompressible Drucker matrix d2w/de de along a test
    path at stretches ``lam`` (positive = stable)."""
    c = jnp.asarray([hyper.params[k] for k in hyper.law.iso_parameters])
    e1, e2 = _path_strains(mode, np.atleast_1d(np.asarray(lam, dtype=float)))
    return np.asarray(_drucker_kernel(hyper.law)(jnp.asarray(e1), jnp.asarray(e2), c))


def _path_strains(mode: str, lam: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    l1, l2, _ = principal_stretches(mode, lam)
    return np.log(l1), np.log(l2)


def drucker_stability(
    hyper: Hyperelastic, lam_min: float = 0.1, lam_max: float = 10.0, points: int = 1601
) -> dict[str, tuple[float, float]]:
    """Stretch interval around lam = 1 where the law is Drucker-stable, per test mode.

    Returns ``{mode: (lo, hi)}``; ``lo == lam_min`` / ``hi == lam_max`` means stable up to the
    edge of the scanned range (ABAQUS scans 0.1..10 too). The limits are refined by bisection
    of the smallest eigenvalue of the Drucker matrix (incompressible form; see module doc).
    """
    from scipy.optimize import brentq

    def f(mode, lam):
        return drucker_min_eigenvalue(hyper, mode, lam)

    out = {}
    for mode in MODES:
        side = {}
        for name, grid in (
            ("hi", np.geomspace(1.0, lam_max, points)),
            ("lo", np.geomspace(1.0, lam_min, points)),
        ):
            vals = f(mode, grid)
            bad = np.nonzero(vals <= 0.0)[0]
            if bad.size == 0:
                side[name] = float(grid[-1])
                continue
            k = int(bad[0])
            if k == 0:
                side[name] = 1.0
                continue
            side[name] = float(
                brentq(lambda lam, m=mode: float(f(m, lam)[0]), grid[k - 1], grid[k], xtol=1e-12)
            )
        out[mode] = (side["lo"], side["hi"])
    return out
