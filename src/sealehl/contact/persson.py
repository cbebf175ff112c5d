r"""Persson's contact mechanics for a rigid rough rod against an elastic (rubber) half-space.

Quantities (Persson, J. Chem. Phys. 115 (2001) 3840; PRL 99 (2007) 125502; Yang & Persson,
J. Phys.: Condens. Matter 20 (2008) 215214; paper Eq. 12–13):

.. math::

    E^* = \frac{E}{1-\nu^2}, \qquad
    w(q) = \Bigl(\pi\int_{q_0}^{q} q'^3 C(q')\,dq'\Bigr)^{-1/2}, \qquad
    P(q, p) = \mathrm{erf}\bigl(w(q)\,p/E^*\bigr) = \mathrm{erf}\bigl(1/(2\sqrt{G})\bigr),

    A/A_0(p) = P(q_1, p) \approx \sqrt{8/\pi}\;p/(E^*\bar g) \text{ at small load}
    \quad(\bar g^2 = 2\pi\textstyle\int q^3 C\,dq).

Mean separation. The elastic energy stored in the contact is
:math:`U_{el} = A_0 E^*\frac{\pi}{2}\int q^2 C(q) P(q,p) S(q,p)\,dq` with Yang–Persson's correction
:math:`S = \gamma + (1-\gamma)P^2`, and the load does the work, :math:`p A_0 = -dU_{el}/du`. So

.. math::

    u(p) = \int_p^\infty \frac{1}{A_0 p'}\frac{dU_{el}}{dp'}\,dp'
         = \sqrt\pi\int_{q_0}^{q_1} dq\, q^2 C(q) w(q) \int_p^\infty \frac{dp'}{p'}
           e^{-[w(q)p'/E^*]^2}\bigl[\gamma + 3(1-\gamma)P(q,p')^2\bigr]  .

Paper Eq. 12 is this with the bracket replaced by the constant γ, the small-contact limit; at
larger contact it underestimates the separation (DESIGN.md §6; measured against FFT-BEM in
:mod:`sealehl.validation.contact`). With s = w p'/E* the inner integral is
:math:`\gamma E_1(s_0^2)/2 + 3(1-\gamma)F(s_0)`, :math:`F(s_0) = \int_{s_0}^\infty e^{-s^2}
\mathrm{erf}(s)^2 ds/s` (tabulated once), s_0 = w(q)p/E*. Both forms are available
(``form="corrected"`` default, ``"paper"``).

At small p the separation grows as :math:`u \approx u_0\ln(E^*/p) + \text{const}`, i.e.
:math:`p \propto e^{-u/u_0}` with :math:`u_0 = \sqrt\pi\,\gamma\int q^2 C w\,dq`.

Default γ = 0.45: Yang & Persson (2008) suggest γ ≈ 0.4–0.5 from the elastic energy of
numerically exact contacts; with γ = 0.45 the corrected form stays within +11 %/−9 % of FFT-BEM
separations for A/A0 ≤ 0.33 (DESIGN.md §6, re-measured by the validation case here).
"""

from __future__ import annotations

import hashlib
import math
from dataclasses import dataclass
from functools import lru_cache

import numpy as np
from scipy.special import erf as _erf_np
from scipy.special import exp1

from .laws import ContactTable, NoContact
from .psd import PSD, powerlaw_integral
from .tables import HermiteTable

__all__ = [
    "DEFAULT_GAMMA",
    "ContactTable",
    "NoContact",
    "area_ratio",
    "contact_curves",
    "contact_table",
    "effective_modulus",
    "mean_separation",
    "w_factor",
]

DEFAULT_GAMMA = 0.45


def effective_modulus(youngs_modulus: float, poisson_ratio: float) -> float:
    """E* = E/(1 − ν²) of the rubber against a rigid rod [Pa]."""
    return youngs_modulus / (1.0 - poisson_ratio**2)


# --------------------------------------------------------------------------------------------
# Integration grid and w(q)
# --------------------------------------------------------------------------------------------


@dataclass(frozen=True, eq=False)
class _Grid:
    q: np.ndarray  # quadrature wavenumbers (q0 excluded)
    C: np.ndarray
    w: np.ndarray  # w(q) (E*-free)
    weight: np.ndarray  # trapezoid weights for dq
    w1: float  # w(q1)


def _grid(psd: PSD, per_decade: int = 40, xi_min: float = 1e-9) -> _Grid:
    """Quadrature in ξ = q/q0 − 1, log-spaced: resolves the integrable q − q0 singularity of w."""
    q0, q1 = psd.q0, psd.q1
    xi_max = q1 / q0 - 1.0
    n = math.ceil(math.log10(xi_max / xi_min) * per_decade) + 1
    xi = np.geomspace(xi_min, xi_max, n)
    corner_xi = psd.q[1:-1] / q0 - 1.0
    xi = np.union1d(xi, corner_xi[corner_xi > xi_min])
    q = q0 * (1.0 + xi)
    q[-1] = q1
    C = psd(q)
    # m(q) = ∫_{q0}^q q'^3 C dq', exact on power-law pieces (grid includes q0 and the corners)
    qq = np.concatenate([[q0], q])
    m = powerlaw_integral(qq, qq**3 * psd(qq), cumulative=True)[1:]
    w = 1.0 / np.sqrt(math.pi * m)
    # trapezoid in ln ξ: dq = q0 ξ dlnξ
    lx = np.log(xi)
    tw = np.zeros_like(lx)
    tw[1:] += 0.5 * np.diff(lx)
    tw[:-1] += 0.5 * np.diff(lx)
    weight = tw * q0 * xi
    return _Grid(q, C, w, weight, float(w[-1]))


def w_factor(psd: PSD, q: np.ndarray) -> np.ndarray:
    r"""w(q) = (π ∫_{q0}^q q'^3 C dq')^{-1/2} [-], so that P(q, p) = erf(w(q) p/E*)."""
    q = np.asarray(q, float)
    qq = np.union1d(np.concatenate([[psd.q0], np.clip(q, psd.q0, psd.q1)]), psd.q)
    m = powerlaw_integral(qq, qq**3 * psd(qq), cumulative=True)
    mq = np.interp(np.clip(q, psd.q0, psd.q1), qq, m)
    with np.errstate(divide="ignore"):
        return 1.0 / np.sqrt(math.pi * mq)


@lru_cache(maxsize=1)
def _erf2_table() -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(s, F, F') with F(s0) = ∫_{s0}^∞ e^{-s²} erf(s)² ds / s on s0 ∈ [0, 7] (Simpson on
    each h = 5e-4 segment, summed from the top) and its exact slope F' = −e^{−s²} erf(s)²/s."""
    s = np.linspace(0.0, 7.0, 14001)

    def g(v):
        with np.errstate(invalid="ignore", divide="ignore"):
            return np.where(v > 0, np.exp(-v * v) * _erf_np(v) ** 2 / np.where(v > 0, v, 1.0),
                            0.0)

    h = s[1] - s[0]
    seg = h / 6.0 * (g(s[:-1]) + 4.0 * g(s[:-1] + h / 2) + g(s[1:]))
    F = np.concatenate([np.cumsum(seg[::-1])[::-1], [0.0]])
    return s, F, -g(s)


def _erf2_integral(s0: np.ndarray) -> np.ndarray:
    """F(s0) by cubic Hermite interpolation of the table with the exact slope (error ~1e-12;
    consistent with the analytic du/dp)."""
    s, F, dF = _erf2_table()
    s0 = np.asarray(s0, float)
    h = s[1] - s[0]
    x = np.clip(s0, 0.0, s[-1])
    i = np.minimum((x / h).astype(int), len(s) - 2)
    t = (x - s[i]) / h
    t2, t3 = t * t, t * t * t
    val = ((2 * t3 - 3 * t2 + 1) * F[i] + (t3 - 2 * t2 + t) * h * dF[i]
           + (-2 * t3 + 3 * t2) * F[i + 1] + (t3 - t2) * h * dF[i + 1])
    return np.where(s0 >= s[-1], 0.0, val)


# --------------------------------------------------------------------------------------------
# Separation and area
# --------------------------------------------------------------------------------------------


def _brackets(s0: np.ndarray, gamma: float, form: str) -> tuple[np.ndarray, np.ndarray]:
    """Inner p'-integral B(s0) and its p-derivative factor b(s0) = −p dB/dp."""
    x = s0 * s0
    with np.errstate(over="ignore"):
        e1 = 0.5 * np.where(x < 700.0, exp1(np.minimum(x, 700.0)), 0.0)
        ex = np.exp(-x)
    if form == "paper":
        return gamma * e1, gamma * ex
    P = _erf_np(s0)
    return (gamma * e1 + 3.0 * (1.0 - gamma) * _erf2_integral(s0),
            ex * (gamma + 3.0 * (1.0 - gamma) * P * P))


def _separation_and_slope(grid: _Grid, p: np.ndarray, E_star: float, gamma: float,
                          form: str) -> tuple[np.ndarray, np.ndarray]:
    p = np.atleast_1d(np.asarray(p, float))
    s0 = grid.w[None, :] * p[:, None] / E_star
    B, b = _brackets(s0, gamma, form)
    k = math.sqrt(math.pi) * grid.q**2 * grid.C * grid.w * grid.weight
    return B @ k, -(b @ k)


def mean_separation(psd: PSD, p: np.ndarray, E_star: float, gamma: float = DEFAULT_GAMMA,
                    form: str = "corrected") -> np.ndarray:
    """Mean separation u(p) [m] between rod and rubber mean planes at nominal pressure p [Pa]."""
    if form not in ("corrected", "paper"):
        raise ValueError(f"form must be 'corrected' or 'paper', got {form!r}")
    return _separation_and_slope(_grid(psd), p, E_star, gamma, form)[0]


def area_ratio(psd: PSD, p: np.ndarray, E_star: float) -> np.ndarray:
    """Real contact area ratio A/A0 = erf(w(q1) p/E*) (Persson 2001) at pressure p [Pa]."""
    return _erf_np(w_factor(psd, np.array([psd.q1]))[0] * np.asarray(p, float) / E_star)


def asymptotic_length(psd: PSD, gamma: float = DEFAULT_GAMMA) -> float:
    r"""u0 = √π γ ∫ q² C w dq [m]: p ∝ exp(−u/u0) at large separation."""
    g = _grid(psd)
    return float(math.sqrt(math.pi) * gamma * np.sum(g.q**2 * g.C * g.w * g.weight))


_CACHE: dict[str, ContactTable] = {}


def _key(psd: PSD, *args) -> str:
    hsh = hashlib.sha1(psd.q.tobytes() + psd.C.tobytes())
    hsh.update(repr(args).encode())
    return hsh.hexdigest()


def contact_table(
    psd: PSD,
    E_star: float,
    gamma: float = DEFAULT_GAMMA,
    form: str = "corrected",
    points_per_decade: int = 20,
    decades: float = 10.0,
    top_argument: float = 2.0,
) -> ContactTable:
    """Tabulate Persson's u(p) and A/A0(p) and build the interpolants (cached per input).

    Pressures are log-spaced from p_max = ``top_argument``·E*/w(q1) (A/A0 = erf(2) = 0.995;
    the separation there is already sub-nanometre) down ``decades`` decades, deep into the
    exponential regime.
    """
    if not E_star > 0:
        raise ValueError(f"E_star must be positive, got {E_star}")
    if not 0.0 < gamma <= 1.0:
        raise ValueError(f"gamma must be in (0, 1], got {gamma}")
    if form not in ("corrected", "paper"):
        raise ValueError(f"form must be 'corrected' or 'paper', got {form!r}")
    key = _key(psd, E_star, gamma, form, points_per_decade, decades, top_argument)
    hit = _CACHE.get(key)
    if hit is not None:
        return hit
    grid = _grid(psd)
    p_area = E_star / grid.w1
    p_max = top_argument * p_area
    n = round(decades * points_per_decade) + 1
    # 4x denser in the top decade, where ln p(u) bends fastest (near full contact)
    exponents = np.union1d(np.round(np.linspace(-decades, 0.0, n), 9),
                           np.round(np.linspace(-1.0, 0.0, 4 * points_per_decade + 1), 9))
    p = p_max * 10.0**exponents
    u, du_dlnp = _separation_and_slope(grid, p, E_star, gamma, form)
    order = np.argsort(u)
    u, p, du_dlnp = u[order], p[order], du_dlnp[order]
    if np.any(np.diff(u) <= 0):
        raise ValueError("Persson separation is not monotone in p: refine the PSD table")
    table = ContactTable(
        separation=u,
        pressure=p,
        area=_erf_np(p / p_area),
        E_star=float(E_star),
        gamma=float(gamma),
        p_area=float(p_area),
        u0=float(math.sqrt(math.pi) * gamma * np.sum(grid.q**2 * grid.C * grid.w * grid.weight)),
        form=form,
        log_pressure=HermiteTable.monotone(u, np.log(p), 1.0 / du_dlnp),
    )
    if len(_CACHE) > 64:
        _CACHE.clear()
    _CACHE[key] = table
    return table


def contact_curves(
    psd: PSD | None,
    E_star: float,
    gamma: float = DEFAULT_GAMMA,
    form: str = "corrected",
) -> ContactTable | NoContact:
    """Persson contact curves p_solid(h), A/A0(h) of a rod spectrum against rubber of modulus E*.

    ``psd=None`` (a smooth rod) gives :class:`NoContact`.
    """
    if psd is None:
        return NoContact()
    return contact_table(psd, E_star, gamma, form)
