"""Implicit time integration: the generalized-alpha family and a quasi-static mode.

One family, :class:`GeneralizedAlpha`, with two members: Chung & Hulbert's (1993) optimal
parameters (the solid dynamics tests), and the Wood-Bossak-Zienkiewicz special case alpha_f = 0
(:meth:`GeneralizedAlpha.wbz`, :func:`wbz_coefficients`: the coupled seal model, whose forces all
act at n+1).

Semi-discrete equations ``M a + r(u, t) = 0`` with ``r = f_int(u) - f_ext(t)`` (reduced DOFs).
Generalized-alpha with spectral radius at infinite frequency ``rho_inf`` in [0, 1]::

    alpha_m = (2 rho_inf - 1)/(rho_inf + 1),  alpha_f = rho_inf/(rho_inf + 1),
    gamma = 1/2 - alpha_m + alpha_f,          beta = (1 - alpha_m + alpha_f)^2 / 4

    M a_{n+1-alpha_m} + r(u_{n+1-alpha_f}, t_{n+1-alpha_f}) = 0,
    x_{n+1-alpha} = (1 - alpha) x_{n+1} + alpha x_n,

with the Newmark updates ``u_{n+1} = u_n + dt v_n + dt^2 [(1/2 - beta) a_n + beta a_{n+1}]``,
``v_{n+1} = v_n + dt [(1 - gamma) a_n + gamma a_{n+1}]``. The unknown is u_{n+1}; the Newton
matrix is ``(1 - alpha_m)/(beta dt^2) M + (1 - alpha_f) K``. Second order accurate for any
rho_inf; rho_inf = 1 gives alpha_m = alpha_f = 1/2, gamma = 1/2, beta = 1/4: no numerical
dissipation (the trapezoidal rule for a linear system, which conserves its energy exactly);
rho_inf < 1 damps the high frequencies, rho_inf = 0 annihilates them in one step.

WBZ (alpha_f = 0): alpha_m = (rho_inf - 1)/(rho_inf + 1), gamma = 1/2 - alpha_m,
beta = (1 - alpha_m)^2 / 4 (the formulas above with alpha_f = 0); second order, unconditionally
stable; rho_inf = 1 is the trapezoidal rule.

The quasi-static mode drops inertia: ``r(u_{n+1}, t_{n+1}) = 0`` per step (history-dependent
laws still see dt).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from .linear import SparseLU
from .newton import NewtonResult, newton, residual_norm_options

VARIANTS = ("chung-hulbert", "wbz")


@dataclass(frozen=True)
class GeneralizedAlpha:
    """Generalized-alpha parameters for a given ``rho_inf`` (see module doc): ``variant``
    "chung-hulbert" (default) or "wbz" (alpha_f = 0)."""

    rho_inf: float = 1.0
    variant: str = "chung-hulbert"

    def __post_init__(self) -> None:
        if not 0.0 <= self.rho_inf <= 1.0:
            raise ValueError(f"rho_inf = {self.rho_inf!r}: must lie in [0, 1]")
        if self.variant not in VARIANTS:
            raise ValueError(f"variant = {self.variant!r}; allowed: {', '.join(VARIANTS)}")

    @classmethod
    def wbz(cls, rho_inf: float) -> GeneralizedAlpha:
        """The Wood-Bossak-Zienkiewicz method (alpha_f = 0)."""
        return cls(rho_inf, "wbz")

    @property
    def alpha_m(self) -> float:
        if self.variant == "wbz":
            return (self.rho_inf - 1.0) / (self.rho_inf + 1.0)
        return (2.0 * self.rho_inf - 1.0) / (self.rho_inf + 1.0)

    @property
    def alpha_f(self) -> float:
        if self.variant == "wbz":
            return 0.0
        return self.rho_inf / (self.rho_inf + 1.0)

    @property
    def gamma(self) -> float:
        return 0.5 - self.alpha_m + self.alpha_f

    @property
    def beta(self) -> float:
        return 0.25 * (1.0 - self.alpha_m + self.alpha_f) ** 2

    def acceleration(self, z1, z, v, a, dt: float):
        """Newmark's a_{n+1} from u_{n+1} = z1 and (u, v, a)_n:
        ``c0 (z1 - z - dt v) - (1/2 - beta)/beta a`` with ``c0 = 1/(beta dt^2)``."""
        beta = self.beta
        c0 = 1.0 / (beta * dt * dt)
        return c0 * (z1 - z - dt * v) - (0.5 - beta) / beta * a

    def velocity(self, a1, v, a, dt: float):
        """Newmark's v_{n+1} = v_n + dt [(1 - gamma) a_n + gamma a_{n+1}]."""
        g = self.gamma
        return v + dt * ((1.0 - g) * a + g * a1)

    def inertia(self, M, a1, a):
        """The inertia force at n+1-alpha_m: ``M [(1 - alpha_m) a_{n+1} + alpha_m a_n]``."""
        am = self.alpha_m
        return M @ ((1.0 - am) * a1 + am * a)

    @property
    def error_constant(self) -> float:
        """C of the local displacement error ``C dt^3 u'''``: ``beta - 1/6 + (alpha_m -
        alpha_f)/2`` (docs/theory/coupled.md; 1/12 for the trapezoidal rule)."""
        return self.beta - 1.0 / 6.0 + 0.5 * (self.alpha_m - self.alpha_f)

    def local_error(self, a1, a, dt: float) -> np.ndarray:
        """The local displacement error of a step, ``|C| dt^2 (a_{n+1} - a_n)`` (the
        Zienkiewicz & Xie 1991 estimate, written for the alpha family; behaves as dt^3)."""
        return abs(self.error_constant) * dt * dt * (np.asarray(a1) - np.asarray(a))

    def initial_acceleration(self, fun: Callable, M, z, t: float = 0.0) -> np.ndarray:
        """a_0 = -M^-1 r(u_0, t_0) (needs a non-singular M)."""
        r, _, _ = fun(z, t)
        lu = SparseLU()
        lu.factor(M)
        return -lu.solve(r)

    def step(self, fun: Callable, M, z, v, a, t: float, dt: float,
             **newton_kw) -> tuple[np.ndarray, np.ndarray, np.ndarray, NewtonResult]:
        """One step from (z, v, a) at t: returns (z1, v1, a1, newton result at t + dt).

        ``fun(z_alpha, t_alpha) -> (r, K, aux)`` (static residual and tangent). The aux of the
        result is that of the converged ``z_{n+1-alpha_f}``. ``newton_kw``: keywords of
        :func:`~sealehl.solver.newton.newton`, the fields of
        :class:`~sealehl.solver.newton.ResidualNorm` among them.
        """
        am, af, b = self.alpha_m, self.alpha_f, self.beta
        z, v, a = (np.asarray(x, dtype=float) for x in (z, v, a))
        t_af = t + (1.0 - af) * dt
        c_m = (1.0 - am) / (b * dt * dt)

        def acc(z1):  # (the divided form: this method's results were verified with it)
            return (z1 - z - dt * v) / (b * dt * dt) - (0.5 - b) / b * a

        def R(z1):
            a1 = acc(z1)
            r, K, aux = fun((1.0 - af) * z1 + af * z, t_af)
            res = self.inertia(M, a1, a) + r
            return res, (c_m * M + (1.0 - af) * K).tocsr(), aux

        z_pred = z + dt * v + dt * dt * (0.5 - b) * a + dt * dt * b * a  # a_{n+1} = a_n
        res = newton(R, z_pred, **residual_norm_options(**newton_kw))
        a1 = acc(res.z)
        return res.z, self.velocity(a1, v, a, dt), a1, res


def quasi_static_step(fun: Callable, z, t: float, dt: float, **newton_kw) -> NewtonResult:
    """One quasi-static step: solve r(z_{n+1}, t + dt) = 0 from z_n."""
    return newton(lambda w: fun(w, t + dt), np.asarray(z, dtype=float),
                  **residual_norm_options(**newton_kw))


def backward_euler_local_error(rate1, rate, dt: float) -> np.ndarray:
    """The local error of a backward Euler step, ``dt/2 (rate1 - rate)`` = ``dt^2 x''/2``, from
    the rates (Delta x / Delta t) of this step and the last: backward Euler's rate is the
    derivative at the step's end, so the two rates lie one step ``dt`` apart whatever the last
    step's length (behaves as dt^2)."""
    return 0.5 * dt * (np.asarray(rate1) - np.asarray(rate))


def wbz_coefficients(rho_inf: float) -> tuple[float, float, float]:
    """(alpha_m, beta, gamma) of the Wood-Bossak-Zienkiewicz alpha method
    (:meth:`GeneralizedAlpha.wbz`)."""
    wbz = GeneralizedAlpha.wbz(rho_inf)
    return wbz.alpha_m, wbz.beta, wbz.gamma
