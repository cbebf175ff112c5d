r"""Persson's contact curves of a viscoelastic rubber on a sliding rough rod: p_solid(h, v), A/A0(h, v).

A rod sliding at speed v past the rubber excites its roughness component of wavevector q at the
angular frequency ω = q·v = q v cos φ (φ the angle between q and the sliding direction).
Persson's theory (J. Chem. Phys. 115 (2001) 3840, Eqs. for G(q) and P(q); Persson, Albohr,
Tartaglino, Volokitin & Tosatti, J. Phys.: Condens. Matter 17 (2005) R1, Sec. 3) then has

.. math::

    P(q, p) = \mathrm{erf}\bigl(1/(2\sqrt{G})\bigr), \qquad
    G(q) = \frac{1}{8}\int_{q_0}^{q} dq'\,q'^3 C(q')\int_0^{2\pi} d\phi\,
           \Bigl|\frac{E(q' v\cos\phi)}{(1-\nu^2)\,p}\Bigr|^2 .

With the angular root-mean-square plane-strain modulus of the mode q (:func:`sliding_modulus`)

.. math::

    E_v(q)^2 = \frac{1}{2\pi}\int_0^{2\pi} |E^*(q v\cos\phi)|^2 d\phi, \qquad
    E^*(\omega) = \frac{4G(\omega)\,(3K + G(\omega))}{3K + 4G(\omega)} = \frac{E(\omega)}{1-\nu(\omega)^2},

this is :math:`P = \mathrm{erf}(W(q) p)` with :math:`W(q) = (\pi\int_{q_0}^q q'^3 C E_v^2 dq')^{-1/2}`
(the elastic :math:`w(q)/E^*` of :mod:`.persson` when E_v = E*).

Mean separation. As in :mod:`.persson` (Persson, PRL 99 (2007) 125502; Yang & Persson, J. Phys.:
Condens. Matter 20 (2008) 215214), the load does the work of the elastic energy stored in the
asperity deformations, :math:`p A_0 = -dU_{el}/du`; each mode stores its energy with its own
modulus, :math:`U_{el} = A_0\frac{\pi}{2}\int q^2 C(q) E_v(q) P(q,p) S(q,p)\,dq`,
:math:`S = \gamma + (1-\gamma)P^2`. With :math:`dP/dp = (2/\sqrt\pi) W e^{-(Wp)^2}`:

.. math::

    u(p, v) = \sqrt\pi\int_{q_0}^{q_1} dq\,q^2 C(q)\,E_v(q) W(q)\int_p^\infty\frac{dp'}{p'}
              e^{-(W p')^2}\bigl[\gamma + 3(1-\gamma)P(q,p')^2\bigr],

the elastic formula with :math:`w/E^* \to W` and :math:`w \to E_v W`; ``form="paper"`` again
replaces the bracket by γ. (Persson & Scaraggi, J. Chem. Phys. 143 (2015) 224111, compute
u(v) the same way, with the sliding modulus in the contact-area diffusion; that each mode's
stored energy uses |E| — not Re E, the dissipated part being the friction of
:mod:`.rubber_friction` — is the quasi-elastic approximation of these theories.)

Limits: v → 0 gives E_v = E*(0) (the relaxed modulus) at every q, so the curves of
:func:`sealehl.contact.persson.contact_table` with the relaxed E*; v → ∞ gives E*(∞) (glassy)
except on a set of angles cos φ < 1/(q v τ_min) that shrinks as 1/v. E_v depends on q and v only
through Q = q v, so one table F(Q) = E_v serves every speed (:class:`SlidingModulus`).

The tabulated law (:class:`SlidingContactTable`) holds one :class:`~.laws.ContactTable` per
speed, log-spaced, and interpolates ln p between them with a Catmull–Rom cubic in ln v (C¹ in
ln v); in h each row is the C¹ monotone Hermite interpolant of :mod:`.laws`. Below the lowest
speed it is the lowest row, above the highest the highest. The speed is data of a step: the law
is JAX-traceable and differentiable in h (``jax.grad``), not meant to be differentiated in v.
"""

from __future__ import annotations

import hashlib
import math
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
from jax.scipy.special import erf as _erf_jax
from scipy.special import erf as _erf_np

from .._jax import jax, jnp
from .capped_rows import capped_rows
from .laws import ContactTable, MeanSeparation
from .persson import DEFAULT_GAMMA, _brackets, _grid
from .psd import PSD
from .table_arrays import contact_table_arrays, contact_tables_from_arrays
from .tables import HermiteTable, hermite_value

__all__ = [
    "SLIDING_TABLE_TAG",
    "SlidingContactTable",
    "SlidingModulus",
    "plane_strain_modulus",
    "sliding_contact_table",
    "sliding_modulus",
    "sliding_row",
]


def plane_strain_modulus(G, K: float):
    """E*(ω) = E/(1 − ν²) = 4G(3K + G)/(3K + 4G) [Pa] for a (complex) shear modulus G, bulk K."""
    G = np.asarray(G)
    return 4.0 * G * (3.0 * K + G) / (3.0 * K + 4.0 * G)


def sliding_modulus(modulus: Callable, Q, angles: int = 400) -> np.ndarray:
    r"""E_v(Q) = sqrt((2/π) ∫_0^{π/2} |E*(Q sin ψ)|² dψ) [Pa] at Q = q v [rad/s].

    ``modulus(ω)``: the complex plane-strain modulus E*(ω) [Pa] (ω in rad/s). The angular
    integral (over φ = π/2 − ψ, the quarter period by symmetry: |E*(−ω)| = |E*(ω)|) uses the
    trapezoid rule in ln ψ from 1e-12 to π/2 (``angles`` points; |E*| changes at ψ ~ 1/(Q τ)
    for each relaxation time τ, resolved on every decade), plus [0, 1e-12] at E*(0); the
    weights are normalised to sum to π/2, so a constant modulus is averaged exactly.
    """
    Q = np.atleast_1d(np.asarray(Q, float))
    psi = np.geomspace(1e-12, 0.5 * math.pi, angles)
    lp = np.log(psi)
    tw = np.zeros_like(lp)
    tw[1:] += 0.5 * np.diff(lp)
    tw[:-1] += 0.5 * np.diff(lp)
    weight = tw * psi  # dψ = ψ dlnψ
    e2 = np.abs(modulus(Q[:, None] * np.sin(psi)[None, :])) ** 2
    e0 = float(np.abs(modulus(np.zeros(1)))[0]) ** 2
    mean = (e2 @ weight + e0 * psi[0]) / (np.sum(weight) + psi[0])
    return np.sqrt(mean)


@dataclass(frozen=True, eq=False)
class SlidingModulus:
    """F(Q) = E_v(Q) tabulated once in ln Q (linear interpolation in ln Q of ln F); F(0) =
    E*(0), F(Q) = E_v(Q_max) beyond the table. ``relaxed``, ``glassy``: E*(0), E*(∞) [Pa]."""

    lnQ: np.ndarray
    lnF: np.ndarray
    relaxed: float
    glassy: float

    @classmethod
    def of(cls, modulus: Callable, Q_min: float, Q_max: float, per_decade: int = 40,
           glassy: float | None = None) -> SlidingModulus:
        n = math.ceil(math.log10(Q_max / Q_min) * per_decade) + 1
        Q = np.geomspace(Q_min, Q_max, n)
        F = sliding_modulus(modulus, Q)
        relaxed = float(np.abs(modulus(np.zeros(1)))[0])
        top = float(np.abs(modulus(np.array([1e300])))[0]) if glassy is None else glassy
        return cls(np.log(Q), np.log(F), relaxed, top)

    def __call__(self, Q) -> np.ndarray:
        Q = np.asarray(Q, float)
        with np.errstate(divide="ignore"):
            lq = np.log(np.maximum(Q, 1e-300))
        val = np.exp(np.interp(lq, self.lnQ, self.lnF))
        return np.where(Q <= 0.0, self.relaxed, val)


def sliding_row(psd: PSD, modulus: SlidingModulus, speed: float, gamma: float = DEFAULT_GAMMA,
                form: str = "corrected", points_per_decade: int = 20, decades: float = 10.0,
                top_argument: float = 2.0) -> ContactTable:
    """Persson's curves at one sliding speed [m/s] (module doc), as a :class:`ContactTable`
    with the knots of :func:`sealehl.contact.persson.contact_table` (same pressures relative
    to the row's p_area = 1/W(q1)); its ``E_star`` is E_v(q1) [Pa]."""
    if form not in ("corrected", "paper"):
        raise ValueError(f"form must be 'corrected' or 'paper', got {form!r}")
    if not 0.0 < gamma <= 1.0:
        raise ValueError(f"gamma must be in (0, 1], got {gamma}")
    grid = _grid(psd)
    m = 1.0 / (math.pi * grid.w**2)  # ∫_{q0}^{q} q'^3 C dq', exact on power-law pieces
    dm = np.diff(np.concatenate([[0.0], m]))
    F = modulus(grid.q * speed)
    F_left = np.concatenate([[float(modulus(np.array([psd.q0 * speed]))[0])], F[:-1]])
    mF = np.cumsum(dm * 0.5 * (F_left**2 + F**2))  # ∫ q'^3 C E_v^2 dq', trapezoid in E_v^2
    W = 1.0 / np.sqrt(math.pi * mF)
    kern = math.sqrt(math.pi) * grid.q**2 * grid.C * F * W * grid.weight
    p_area = 1.0 / float(W[-1])
    n = round(decades * points_per_decade) + 1
    exponents = np.union1d(np.round(np.linspace(-decades, 0.0, n), 9),
                           np.round(np.linspace(-1.0, 0.0, 4 * points_per_decade + 1), 9))
    p = top_argument * p_area * 10.0**exponents
    B, b = _brackets(W[None, :] * p[:, None], gamma, form)
    u, du_dlnp = B @ kern, -(b @ kern)
    order = np.argsort(u)
    u, p, du_dlnp = u[order], p[order], du_dlnp[order]
    if np.any(np.diff(u) <= 0):
        raise ValueError(f"Persson separation is not monotone in p at v = {speed:g} m/s: "
                         "refine the PSD table")
    return ContactTable(
        separation=u, pressure=p, area=_erf_np(p / p_area), E_star=float(F[-1]),
        gamma=float(gamma), p_area=p_area, u0=float(gamma * np.sum(kern)), form=form,
        log_pressure=HermiteTable.monotone(u, np.log(p), 1.0 / du_dlnp),
    )


@dataclass(frozen=True, eq=False)
class SlidingContactTable:
    """p_solid(h, v), A/A0(h, v): one :class:`ContactTable` per speed (``rows``, at ``speeds``
    log-spaced [m/s]), each optionally stiffness-capped (:meth:`capped`); ln p and A/A0
    interpolated across rows by Catmull–Rom in ln v (module doc). Call as ``law(h, v)``."""

    speeds: np.ndarray
    rows: tuple
    k_max: float | None = None
    speed_floor: float = 0.0

    #: the pressure law takes the sliding speed as its second argument
    speed_dependent = True

    def __post_init__(self) -> None:
        ls = np.log(self.speeds)
        if len(ls) < 2 or not np.allclose(np.diff(ls), ls[1] - ls[0], rtol=1e-9, atol=0.0):
            raise ValueError("SlidingContactTable needs at least two log-uniform speeds")
        rows = self.rows
        caps = (capped_rows(rows, self.k_max) if self.k_max is not None
                else [None] * len(rows))
        object.__setattr__(self, "_caps", caps)  # (shared with SlidingMeanSeparation)
        stack = {
            "x": np.stack([r.log_pressure.x for r in rows]),
            "y": np.stack([r.log_pressure.y for r in rows]),
            "d": np.stack([r.log_pressure.d for r in rows]),
            "u_min": np.array([r.separation[0] for r in rows]),
            "p_top": np.array([r.pressure[0] for r in rows]),
            "wall": np.array([r._wall_slope for r in rows]),
            "p_area": np.array([r.p_area for r in rows]),
            "h_star": np.array([c.h_star if c else -np.inf for c in caps]),
            "p_star": np.array([c.p_star if c else 0.0 for c in caps]),
        }
        object.__setattr__(self, "_j", {k: jnp.asarray(v) for k, v in stack.items()})
        object.__setattr__(self, "_lv", (float(ls[0]), float(ls[1] - ls[0])))
        object.__setattr__(self, "_k", (0.0 if self.k_max is None else float(self.k_max),
                                        float(self.speed_floor)))

    def capped(self, k_max: float, speed_floor: float = 0.0) -> SlidingContactTable:
        """The same law with every row's stiffness capped at ``k_max`` [Pa/m]
        (:class:`~.laws.CappedWall`, row by row, so the blend stays C¹ in h), evaluated at
        the speed sqrt(v² + ``speed_floor``²): smooth through v = 0 where the speed is an
        unknown of the step (a sticking node's slip rate changes sign)."""
        return SlidingContactTable(self.speeds, self.rows, float(k_max), float(speed_floor))

    def row(self, speed: float) -> ContactTable:
        """The tabulated row nearest ``speed`` in ln v."""
        i = int(np.argmin(np.abs(np.log(self.speeds) - math.log(max(speed, 1e-300)))))
        return self.rows[i]

    def pressure_at(self, h, speed=0.0):
        """Nominal solid pressure p_solid(h, v) [Pa] at separation h [m] and sliding speed
        |v| [m/s] (array shapes broadcast)."""
        return _sliding(self._j, *self._lv, *self._k, jnp.asarray(h, dtype=float),
                        jnp.asarray(speed, dtype=float))[0]

    __call__ = pressure_at

    def pressure_derivative(self, h, speed=0.0):
        """dp_solid/dh [Pa/m] (by AD; the speed is held fixed)."""
        h = jnp.asarray(h, dtype=float)
        f = jnp.vectorize(jax.grad(lambda a, b: self.pressure_at(a, b)))
        return f(h, jnp.asarray(speed, dtype=float))

    def area_at(self, h, speed=0.0):
        """Real contact area ratio A/A0(h, v) [-]."""
        return _sliding(self._j, *self._lv, *self._k, jnp.asarray(h, dtype=float),
                        jnp.asarray(speed, dtype=float))[1]


@dataclass(frozen=True, eq=False)
class SlidingMeanSeparation:
    """The film gap of a capped sliding law (:class:`~.laws.MeanSeparation` row by row): at a
    node's sliding speed v, ln ū is blended across the rows with the weights of the law's own
    ln p (so that ū(h, v) is each row's mean separation at its capped pressure where v is a
    tabulated speed); the gap itself above every row's h*. ``open_fraction_of_gap`` is
    1 - A/A0(h, v) of the law."""

    law: SlidingContactTable

    speed_dependent = True

    def __post_init__(self) -> None:
        law = self.law
        if law.k_max is None:
            raise ValueError("SlidingMeanSeparation needs a capped sliding law")
        inv = [MeanSeparation(c)._inverse for c in law._caps]
        m = max(len(t.x) for t in inv)
        xs, ys, ds = [], [], []
        for t in inv:  # pad on the linear continuation beyond the end: the same function
            extra = t.x[-1] + np.arange(1, m - len(t.x) + 1)
            xs.append(np.concatenate([t.x, extra]))
            ys.append(np.concatenate([t.y, t.y[-1] + t.d[-1] * (extra - t.x[-1])]))
            ds.append(np.concatenate([t.d, np.full(len(extra), t.d[-1])]))
        object.__setattr__(self, "_inv", tuple(jnp.asarray(np.stack(a)) for a in (xs, ys, ds)))

    def film_gap(self, h, speed=0.0):
        """The film gap [m] at the finite-element gap ``h`` and sliding speed ``speed``."""
        return _sliding_gap(self.law._j, *self.law._lv, *self.law._k, self._inv,
                            jnp.asarray(h, dtype=float), jnp.asarray(speed, dtype=float))

    def open_fraction_of_gap(self, h, speed=0.0):
        """1 - A/A0(h, v) of the law."""
        return 1.0 - self.law.area_at(h, speed)


def _row_weights(t, lv0, dlv, floor, speed):
    """(i, the four Catmull–Rom weights) of the rows around ln v (as :func:`_sliding`)."""
    n = t["x"].shape[0]
    v = jnp.sqrt(speed * speed + floor * floor)
    s = jnp.clip((jnp.log(jnp.maximum(v, 1e-300)) - lv0) / dlv, 0.0, n - 1.0)
    i = jnp.clip(jnp.floor(s).astype(int), 0, n - 2)
    f = s - i
    f2, f3 = f * f, f * f * f
    return i, (0.5 * (-f3 + 2 * f2 - f), 0.5 * (3 * f3 - 5 * f2 + 2),
               0.5 * (-3 * f3 + 4 * f2 + f), 0.5 * (f3 - f2))


@jax.jit
def _sliding_gap(t, lv0, dlv, k_max, floor, inv, h, speed):
    h, speed = jnp.broadcast_arrays(h, speed)
    n = t["x"].shape[0]
    i, wts = _row_weights(t, lv0, dlv, floor, speed)
    logu = jnp.zeros_like(h)
    for j, wj in zip(range(-1, 3), wts, strict=True):
        k = jnp.clip(i + j, 0, n - 1)
        hs = t["h_star"][k]
        p = t["p_star"][k] + k_max * jnp.maximum(hs - h, 0.0)
        m = inv[0].shape[1]
        lu = jax.vmap(hermite_value)(inv[0][k].reshape(-1, m), inv[1][k].reshape(-1, m),
                                     inv[2][k].reshape(-1, m),
                                     jnp.log(p).ravel()).reshape(h.shape)
        logu = logu + wj * jnp.where(h < hs, lu, jnp.log(jnp.maximum(h, hs)))
    return jnp.exp(logu)


@jax.jit
def _sliding(t, lv0, dlv, k_max, floor, h, speed):
    """(p, A/A0) at (h, speed): four rows around ln v, Catmull–Rom weights (clamped ends).

    Each row's ln p is the table's own interpolant (not the log of its exponential, which
    underflows to 0 far from contact and made the blend NaN), the capped line below h*; its
    A/A0 is erf(p/p_area) at that pressure (the table's closed form, rising toward 1 below h*
    as in :meth:`~.laws.CappedWall.area_at`)."""
    h, speed = jnp.broadcast_arrays(h, speed)
    n = t["x"].shape[0]
    i, wts = _row_weights(t, lv0, dlv, floor, speed)
    logp = jnp.zeros_like(h)
    area = jnp.zeros_like(h)
    m = t["x"].shape[1]
    for j, wj in zip(range(-1, 3), wts, strict=True):
        k = jnp.clip(i + j, 0, n - 1)
        h_star, u_min = t["h_star"][k], t["u_min"][k]
        hs = jnp.maximum(h, h_star)
        lp = jax.vmap(hermite_value)(t["x"][k].reshape(-1, m), t["y"][k].reshape(-1, m),
                                     t["d"][k].reshape(-1, m),
                                     jnp.maximum(hs, u_min).ravel()).reshape(h.shape)
        # below the table (uncapped rows only): its linear wall, positive down to h = 0
        wall = jnp.maximum(t["p_top"][k] + t["wall"][k] * (hs - u_min), t["p_top"][k])
        lp = jnp.where(hs < u_min, jnp.log(wall), lp)
        lp = jnp.where(h < h_star,
                       jnp.log(t["p_star"][k] + k_max * jnp.maximum(h_star - h, 0.0)), lp)
        area = area + wj * _erf_jax(jnp.exp(lp) / t["p_area"][k])
        logp = logp + wj * lp
    return jnp.exp(logp), area


_CACHE: dict[str, SlidingContactTable] = {}

#: Name and code version of the stored sliding table (:mod:`sealehl.table_cache`): bump it when
#: the math of :func:`sliding_row` or :class:`SlidingModulus` changes.
SLIDING_TABLE_TAG = "sliding-contact/1"


def sliding_contact_table(psd: PSD, modulus: Callable, v_min: float, v_max: float,
                          per_decade: int = 4, gamma: float = DEFAULT_GAMMA,
                          form: str = "corrected", key: str = "",
                          store=None) -> SlidingContactTable:
    """Tabulate :func:`sliding_row` at speeds log-spaced from ``v_min`` to ``v_max`` [m/s]
    (``per_decade`` rows per decade, at least two) for the complex plane-strain modulus
    ``modulus(ω)`` [Pa]. Cached per (PSD, ``key`` naming the modulus, speeds, gamma, form) in
    memory, and in ``store`` when one is given with a ``key``: any object with
    ``cached(tag, parts, build) -> dict of arrays`` (:class:`sealehl.table_cache.TableStore`);
    the rows are rebuilt from the stored numbers, equal bit for bit."""
    if not 0.0 < v_min < v_max:
        raise ValueError(f"needs 0 < v_min < v_max, got {v_min}, {v_max}")
    n = max(2, math.ceil(math.log10(v_max / v_min) * per_decade) + 1)
    speeds = np.geomspace(v_min, v_max, n)
    hsh = hashlib.sha1(psd.q.tobytes() + psd.C.tobytes())
    hsh.update(repr((key, v_min, v_max, n, gamma, form)).encode())
    cache_key = hsh.hexdigest()
    hit = _CACHE.get(cache_key) if key else None
    if hit is not None:
        return hit

    def build():
        F = SlidingModulus.of(modulus, psd.q0 * v_min, psd.q1 * v_max)
        rows = [sliding_row(psd, F, float(v), gamma, form) for v in speeds]
        return {"speeds": speeds} | contact_table_arrays(rows)

    if store is not None and key:
        parts = (psd.q, psd.C, key, float(v_min), float(v_max), n, float(gamma), form)
        arrays = store.cached(SLIDING_TABLE_TAG, parts, build)
    else:
        arrays = build()
    table = SlidingContactTable(np.asarray(arrays["speeds"], float),
                                contact_tables_from_arrays(arrays))
    if key:
        if len(_CACHE) > 16:
            _CACHE.clear()
        _CACHE[cache_key] = table
    return table
