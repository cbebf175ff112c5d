r"""Effective-medium (Bruggeman) flow factors of a rough contact, from Persson's contact area.

The local gap u(x, y) between the rough rod and the rubber is a random field: zero on the real
contact area (fraction A/A0), positive elsewhere. Its local Reynolds conductance is k = u³/12η.
Bruggeman's symmetric effective-medium approximation in two dimensions (D. A. G. Bruggeman,
Ann. Phys. 24 (1935) 636; S. Kirkpatrick, Rev. Mod. Phys. 45 (1973) 574, Eq. 5.5 with d = 2),
used for interfacial flow by Persson (J. Phys.: Condens. Matter 22 (2010) 265004) and Lorenz &
Persson (Eur. Phys. J. E 31 (2010) 159), fixes the effective conductance K by

.. math:: \Big\langle \frac{k - K}{k + K} \Big\rangle = 0
          \;\Longleftrightarrow\;
          -\frac{A}{A_0} + \int_{u>0} P(u)\,\frac{u^3 - \kappa}{u^3 + \kappa}\,du = 0,
          \qquad K = \kappa/12\eta .

At K → 0 the left side tends to 1 − 2A/A0: K vanishes at A/A0 = 1/2, the percolation threshold
of the effective medium (exact for the level sets of a Gaussian field; 0.42 in elastic contact,
Dapp et al., PRL 108 (2012) 244301). The pressure flow factor of the mean gap ū = ⟨u⟩ is
φ_p = κ/ū³.

The same self-consistent inclusion argument gives the shear flow (docs/theory/film.md): in the
frame of the rough rod the smooth seal drags each local channel with flux (Δu/2) u(x, y), and the
effective Couette gap is h_c = ⟨u/(k + K)⟩/⟨1/(k + K)⟩ (the contact patches, k = 0, weighing
1/K). Back in the lab frame the flux is ū u_rod − h_c (u_rod − u_seal)/2, i.e. the shear flow
factor σ φ_s = ū − h_c: 0 for a smooth film, ū/σ = H when the contact is sealed (all the oil
rides in the rod's valleys).

The gap distribution P(u). Persson's theory gives two of its moments at each mean separation ū:
the contact fraction A/A0 (= P's weight at u = 0) and the mean ū itself. sealehl closes P with a
Gaussian of width s truncated at zero: u = max(s(a − ζ), 0), ζ ~ N(0, 1), so that

.. math:: A/A_0 = \Phi(-a), \qquad \bar u = s\,g(a), \quad g(a) = a\Phi(a) + \varphi(a),

and s ≤ σ (the gap fluctuates no more than the undeformed rod: far from contact, where Persson's
A/A0 is an exponentially small tail, s = σ and a follows from ū = σ g(a)). For the rigid
interpenetration of a flat with the rod (s = σ, a = h0/σ) this P is exact; the verification test
compares Bruggeman on it with the 2D Reynolds solution on synthesized rough gaps.
"""

from __future__ import annotations

import math

import numpy as np
from scipy.special import ndtr, ndtri

from .._jax import jnp
from ..contact.laws import ContactTable
from ..contact.table_arrays import contact_table_arrays
from ..contact.tables import HermiteTable
from .flow_factor_model import FlowFactorInputs, FlowFactorModel

__all__ = ["PERSSON_FACTORS_TAG", "SEALED_CONDUCTANCE", "bruggeman_truncated_gaussian",
           "couette_stress_factor", "gap_distribution", "mean_gap", "persson_model",
           "persson_tables"]

#: Conductance left to a sealed contact (A/A0 ≥ 1/2), as a fraction of the smooth film's h³/12η:
#: the pressure of trapped oil must stay determined in the Newton system. Not physics: 1e-6 of a
#: film's conductance moves no measurable oil.
SEALED_CONDUCTANCE = 1e-6



def _gap_grid(a: float) -> np.ndarray:
    """Quadrature points t = u/s of the open gap: fine near t = 0 (contact edges) and over
    a ± 12, where the Gaussian density of t = a − ζ is not negligible."""
    lo = max(1.0, a - 12.0)
    hi = max(a + 12.0, lo + 1.0)
    return np.concatenate([np.linspace(0.0, 1.0, 801)[:-1], np.linspace(lo, hi, 2400)])


def mean_gap(a):
    """g(a) = E[max(a − ζ, 0)] = a Φ(a) + φ(a), ζ ~ N(0, 1): the mean gap in units of s."""
    a = np.asarray(a, float)
    return a * ndtr(a) + np.exp(-0.5 * a * a) / math.sqrt(2 * math.pi)


def bruggeman_truncated_gaussian(a: float) -> tuple[float, float]:
    """(κ, h_c) in units of (s³, s) of the gap max(s(a − ζ), 0): Bruggeman's effective
    conductance (0 at and beyond percolation, a ≤ 0) and the effective Couette gap (0 there)."""
    t = _gap_grid(a)
    w = np.exp(-0.5 * (a - t) ** 2) / math.sqrt(2 * math.pi)  # density of the gap t = a − ζ
    w = w * np.gradient(t)  # trapezoid-like weights on the non-uniform grid
    contact = float(ndtr(-a))
    t3 = t**3

    def f(logk):
        k = math.exp(logk)
        return -contact + float(np.sum(w * (t3 - k) / (t3 + k)))

    if a <= 0.0 or f(-80.0) <= 0.0:
        return 0.0, 0.0
    from scipy.optimize import brentq  # (0.3 s to import: only when a table is built)

    top = math.log(max(float(np.max(t3)), 1.0)) + 5.0
    kappa = math.exp(brentq(f, -80.0, top, xtol=1e-13, rtol=1e-13))
    den = contact / kappa + float(np.sum(w / (t3 + kappa)))
    h_c = float(np.sum(w * t / (t3 + kappa))) / den
    return kappa, h_c


def gap_distribution(ubar: float, area: float, sigma: float) -> tuple[float, float]:
    """(a, s): the truncated Gaussian with mean ``ubar`` and contact fraction ``area`` (Persson's
    A/A0 at ubar), its width capped at the rod's rms ``sigma`` (see the module docstring)."""
    area = min(max(area, 1e-300), 1.0 - 1e-12)
    a = -float(ndtri(area))  # accurate for a tiny contact fraction
    s = ubar / float(mean_gap(a))
    if s > sigma:  # far from contact: the rod's own roughness, a from the mean gap
        from scipy.optimize import brentq

        s = sigma
        a = brentq(lambda x: float(mean_gap(x)) * sigma - ubar, -40.0, ubar / sigma + 40.0,
                   xtol=1e-14)
    return a, s


def couette_stress_factor(a: float, cutoff: float = 0.01) -> float:
    """φ_c = ū ⟨1/max(u, ε)⟩ of the gap max(s(a − ζ), 0) over its open part: the mean Couette
    stress η Δu ⟨1/u⟩ on the seal over the smooth film's η Δu/ū (the contact patches carry the
    asperity friction instead). ⟨1/u⟩ diverges logarithmically at u → 0; the cut-off ε = 0.01 s
    is Patir & Cheng's (1979) ε* = 1/300 of the ±3σ range of their height distribution."""
    t = _gap_grid(a)
    w = np.exp(-0.5 * (a - t) ** 2) / math.sqrt(2 * math.pi) * np.gradient(t)
    return float(mean_gap(a)) * float(np.sum(w / np.maximum(t, cutoff)))


def _factors(H: np.ndarray, area: np.ndarray):
    """φ_p, φ_s and φ_c at H = ū/σ with Persson's contact fraction ``area`` there (σ = 1)."""
    phi_p, phi_s, phi_c = np.empty_like(H), np.empty_like(H), np.empty_like(H)
    for i, (Hi, Ai) in enumerate(zip(H, area, strict=True)):
        a, s = gap_distribution(Hi, Ai, 1.0)
        kappa, h_c = bruggeman_truncated_gaussian(a)
        phi_p[i] = kappa * s**3 / Hi**3
        phi_s[i] = Hi - h_c * s
        phi_c[i] = couette_stress_factor(a)
    return phi_p, phi_s, phi_c


#: Name and code version of the stored flow-factor tables (:mod:`sealehl.table_cache`): bump
#: it when the math of :func:`_factors` or of the knots below changes.
PERSSON_FACTORS_TAG = "persson-flow-factors/1"


def _law_numbers(law):
    """The numbers that fix Persson's A/A0(h) of a contact table (None for another law: its
    factors are then not stored)."""
    if not isinstance(law, ContactTable):
        return None
    return tuple(sorted(contact_table_arrays([law]).items()))


def persson_tables(inputs: FlowFactorInputs, per_decade: int = 40, H_range=(1e-4, 1e3)
                   ) -> dict[str, np.ndarray]:
    """The knots H = ū/σ and the factors φ_p (with the sealed conductance), φ_s and φ_c of
    :func:`persson_model` there, as arrays."""
    sigma = inputs.sigma
    law = inputs.contact

    def area(H):
        return np.asarray(law.area_at(np.asarray(H, float) * sigma), float)

    points = round(per_decade * np.log10(H_range[1] / H_range[0])) + 1
    H = np.geomspace(*H_range, points)
    A = area(H)
    if A[0] > 0.5 > A[-1]:  # the percolation point as a knot: the kink of phi_p is there
        from scipy.optimize import brentq

        Hc = brentq(lambda x: float(area(np.array([x]))[0]) - 0.5, H[0], H[-1], xtol=1e-12)
        H = np.union1d(H, [Hc])
        A = area(H)
    phi_p, phi_s, phi_c = _factors(H, A)
    phi_p = SEALED_CONDUCTANCE + (1.0 - SEALED_CONDUCTANCE) * phi_p
    return {"H": H, "phi_p": phi_p, "phi_s": phi_s, "phi_c": phi_c}


def persson_model(inputs: FlowFactorInputs, per_decade: int = 40, H_range=(1e-4, 1e3)
                  ) -> FlowFactorModel:
    """The effective-medium model of a rod spectrum and contact law: φ_p and φ_s tabulated at
    ``per_decade`` log-spaced H = ū/σ per decade in ``H_range`` (and the percolation point),
    each a monotone C¹ interpolant (``HermiteTable``); held at the end values outside the
    range (below it the contact is sealed: φ_p there is the sealed conductance). The tables
    (:func:`persson_tables`) are kept in ``inputs.store`` when it is given (any object with
    ``cached(tag, parts, build) -> dict of arrays``) and the law is a contact table; the model
    is rebuilt from the stored numbers, equal bit for bit."""
    sigma = inputs.sigma
    law = inputs.contact
    if law is None or not hasattr(law, "area_at"):
        raise ValueError("the effective-medium flow factors need Persson's contact area A/A0(h)")
    key = (id(law), float(sigma), per_decade, tuple(H_range))
    hit = _MODELS.get(key)
    if hit is not None and hit[0] is law:  # the contact tables are cached objects themselves
        return hit[1]

    def build():
        return persson_tables(inputs, per_decade, H_range)

    store = getattr(inputs, "store", None)
    numbers = _law_numbers(law) if store is not None else None
    if numbers is None:
        arrays = build()
    else:
        parts = (float(sigma), int(per_decade), tuple(float(x) for x in H_range), numbers)
        arrays = store.cached(PERSSON_FACTORS_TAG, parts, build)
    H, phi_p, phi_s, phi_c = (np.asarray(arrays[k], float) for k in ("H", "phi_p", "phi_s",
                                                                      "phi_c"))
    # phi_p rises with H (monotone); phi_s is tabulated as H - phi_s = h_c/sigma, rising too
    p_table = HermiteTable.monotone(H, phi_p, np.gradient(phi_p, H))
    c = H - phi_s
    c_table = HermiteTable.monotone(H, c, np.gradient(c, H))
    s_table = HermiteTable.monotone(H, phi_c, np.gradient(phi_c, H))
    lo, hi = float(H[0]), float(H[-1])

    def stress(Hq):
        # below the range (a sealed contact, A/A0 > 0.99) the Couette stress eta du phi_c / h
        # is held at its value at H = lo (phi_c ∝ H) instead of phi_c, which would let it grow
        # as 1/h while Persson's mean separation h -> 0 (docs/theory/film.md)
        phi = s_table(jnp.clip(Hq, lo, hi))
        return jnp.where(Hq < lo, phi * Hq / lo, phi), jnp.ones_like(Hq)

    def pressure(Hq):
        return p_table(jnp.clip(Hq, lo, hi))

    def shear(Hq):
        return Hq - c_table(jnp.clip(Hq, lo, hi)) - jnp.maximum(Hq - hi, 0.0)

    model = FlowFactorModel("persson", pressure, shear,
                            "effective medium (Bruggeman) on Persson's contact area", stress)
    object.__setattr__(model, "_tables", (H, phi_p, phi_s, phi_c))  # for plots and tests
    if len(_MODELS) > 16:
        _MODELS.clear()
    _MODELS[key] = (law, model)
    return model


_MODELS: dict = {}
