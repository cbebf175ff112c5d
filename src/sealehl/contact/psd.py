r"""Surface roughness power spectra (PSD) in Persson's convention.

Convention (Persson, J. Chem. Phys. 115 (2001) 3840; used throughout sealehl):

.. math::

    C(\mathbf q) = \frac{1}{(2\pi)^2}\int d^2x\, \langle h(\mathbf x) h(\mathbf 0)\rangle
    e^{-i\mathbf q\cdot\mathbf x},
    \qquad \langle h^2\rangle = \int d^2q\, C(q) = 2\pi\int_0^\infty q\,C(q)\,dq,

    \langle |\nabla h|^2\rangle = 2\pi\int_0^\infty q^3 C(q)\,dq .

The 1D spectrum of a line scan is :math:`C_{1D}(q) = \frac{1}{2\pi}\int dx \langle h(x)h(0)\rangle
e^{-iqx}` with :math:`\langle h^2\rangle = \int_{-\infty}^{\infty} C_{1D}\,dq`. For isotropic
roughness the two are an Abel pair,

.. math::

    C_{1D}(q) = 2\int_q^\infty \frac{C(k)\,k\,dk}{\sqrt{k^2-q^2}}, \qquad
    C(q) = -\frac{1}{\pi}\int_q^\infty \frac{C_{1D}'(k)\,dk}{\sqrt{k^2-q^2}} .

Spectra of measured profiles and height maps, and synthetic surfaces: :mod:`.surfaces`.

SurfaceTopography (and most instrument software) uses :math:`C^{ST}_{iso} = (2\pi)^2 C` and
:math:`C^{ST}_{1D} = 2\pi C_{1D}`; :func:`from_surface_topography_2d` and friends convert.

All wavenumbers are angular [rad/m]; C in m^4, C_1D in m^3. A spectrum is a :class:`PSD`:
sorted wavenumbers ``q`` (q[0] = q0, q[-1] = q1, C = 0 outside) and values ``C`` > 0, read as a
piecewise power law between the points (exact for the self-affine model sampled at its corners).
"""

from __future__ import annotations

import itertools
import math
from dataclasses import dataclass, field

import numpy as np

__all__ = [
    "PSD",
    "from_table",
    "power_law_1d_to_2d_factor",
    "powerlaw_integral",
    "psd_1d_to_2d",
    "psd_2d_to_1d",
    "self_affine",
    "self_affine_moments",
]


# --------------------------------------------------------------------------------------------
# Exact quadrature of piecewise power laws
# --------------------------------------------------------------------------------------------


def powerlaw_integral(x: np.ndarray, f: np.ndarray, cumulative: bool = False) -> np.ndarray:
    r"""Integral of f(x) dx, f read as a power law between neighbouring points.

    On [x_i, x_{i+1}], f = f_i (x/x_i)^a with a = ln(f_{i+1}/f_i)/ln(x_{i+1}/x_i), so

    .. math:: \int_{x_i}^{x_{i+1}} f\,dx = \frac{f_i x_i}{a+1}\left[(x_{i+1}/x_i)^{a+1}-1\right]

    (:math:`f_i x_i \ln(x_{i+1}/x_i)` when a = -1). Exact for a self-affine PSD sampled at its
    corners; second order otherwise. Needs x > 0 increasing and f > 0.
    """
    x = np.asarray(x, float)
    f = np.asarray(f, float)
    r = x[1:] / x[:-1]
    lr = np.log(r)
    a1 = np.log(f[1:] / f[:-1]) / lr + 1.0
    small = np.abs(a1 * lr) < 1e-8
    a1s = np.where(small, 1.0, a1)
    seg = np.where(small, f[:-1] * x[:-1] * lr * (1 + 0.5 * a1 * lr),
                   f[:-1] * x[:-1] * np.expm1(a1s * lr) / a1s)
    if cumulative:
        return np.concatenate([[0.0], np.cumsum(seg)])
    return float(np.sum(seg))


# --------------------------------------------------------------------------------------------
# The PSD object
# --------------------------------------------------------------------------------------------


@dataclass(frozen=True, eq=False)
class PSD:
    """An isotropic 2D roughness spectrum C(q) in Persson's convention.

    Attributes
    ----------
    q
        Angular wavenumbers [rad/m], increasing, q[0] = q0 (long cut-off), q[-1] = q1 (short).
    C
        C(q) [m^4] at ``q``, positive; zero outside [q0, q1]; power law between the points.
    source
        Where it came from (for outputs and plots), e.g. ``"ground-steel (assumed)"``.
    """

    q: np.ndarray
    C: np.ndarray
    source: str = ""
    meta: dict = field(default_factory=dict, compare=False)

    def __post_init__(self) -> None:
        q = np.asarray(self.q, float)
        C = np.asarray(self.C, float)
        if q.ndim != 1 or q.shape != C.shape or q.size < 2:
            raise ValueError(f"PSD needs two 1D arrays of equal length >= 2, got {q.shape}, {C.shape}")
        if not (np.all(np.isfinite(q)) and np.all(q > 0) and np.all(np.diff(q) > 0)):
            raise ValueError("PSD wavenumbers q must be finite, positive and strictly increasing")
        if not (np.all(np.isfinite(C)) and np.all(C > 0)):
            raise ValueError("PSD values C must be finite and positive")
        object.__setattr__(self, "q", q)
        object.__setattr__(self, "C", C)

    @property
    def q0(self) -> float:
        return float(self.q[0])

    @property
    def q1(self) -> float:
        return float(self.q[-1])

    def __call__(self, q: np.ndarray | float) -> np.ndarray:
        """C at arbitrary q: log-log interpolation inside [q0, q1], zero outside."""
        qa = np.asarray(q, float)
        inside = (qa >= self.q0) & (qa <= self.q1)
        lq = np.log(np.clip(qa, self.q0, self.q1))
        val = np.exp(np.interp(lq, np.log(self.q), np.log(self.C)))
        return np.where(inside, val, 0.0)

    def moment(self, n: int) -> float:
        r""":math:`m_n = 2\pi\int_{q_0}^{q_1} q^{n+1} C(q)\,dq` (m_0 = <h²>, m_2 = <|∇h|²>)."""
        return 2.0 * math.pi * powerlaw_integral(self.q, self.q ** (n + 1) * self.C)

    @property
    def rms_height(self) -> float:
        """sqrt(<h²>) [m]."""
        return math.sqrt(self.moment(0))

    @property
    def rms_slope(self) -> float:
        """sqrt(<|∇h|²>) [-] (2D gradient)."""
        return math.sqrt(self.moment(2))

    @property
    def rms_curvature(self) -> float:
        """sqrt(<(∇²h)²>) [1/m]."""
        return math.sqrt(self.moment(4))

    def refined(self, points_per_decade: int = 40) -> PSD:
        """The same spectrum resampled on a log grid (original points kept)."""
        n = max(2, math.ceil(np.log10(self.q1 / self.q0) * points_per_decade) + 1)
        q = np.union1d(np.geomspace(self.q0, self.q1, n), self.q)
        return PSD(q, self(q), self.source, dict(self.meta))

    def one_dimensional(self, q: np.ndarray | None = None) -> tuple[np.ndarray, np.ndarray]:
        """(q, C_1D) of a line scan across this isotropic surface (see :func:`psd_2d_to_1d`)."""
        q = self.q if q is None else np.asarray(q, float)
        return q, psd_2d_to_1d(self, q)


# --------------------------------------------------------------------------------------------
# Models and tables
# --------------------------------------------------------------------------------------------


def self_affine_moments(
    C0: float, hurst: float, q0: float, q_roll_off: float, q1: float
) -> tuple[float, float]:
    r"""Closed-form <h²> and <|∇h|²> of the self-affine model with roll-off.

    With C = C0 for q0 ≤ q < q_r and C0 (q/q_r)^{-2(1+H)} for q_r ≤ q ≤ q1:

    .. math::

        \langle h^2\rangle = 2\pi C_0\left[\frac{q_r^2-q_0^2}{2}
            + \frac{q_r^2}{2H}\left(1-(q_1/q_r)^{-2H}\right)\right],

        \langle|\nabla h|^2\rangle = 2\pi C_0\left[\frac{q_r^4-q_0^4}{4}
            + \frac{q_r^4}{2-2H}\left((q_1/q_r)^{2-2H}-1\right)\right]

    (the last term is :math:`q_r^4\ln(q_1/q_r)` at H = 1).
    """
    H = hurst
    qr = q_roll_off
    h2 = 2 * math.pi * C0 * ((qr**2 - q0**2) / 2 + qr**2 / (2 * H) * (1 - (q1 / qr) ** (-2 * H)))
    if abs(1 - H) < 1e-12:
        tail = qr**4 * math.log(q1 / qr)
    else:
        tail = qr**4 / (2 - 2 * H) * ((q1 / qr) ** (2 - 2 * H) - 1)
    g2 = 2 * math.pi * C0 * ((qr**4 - q0**4) / 4 + tail)
    return h2, g2


def self_affine(
    hurst: float,
    q0: float,
    q_roll_off: float,
    q1: float,
    rms_height: float | None = None,
    C0: float | None = None,
    source: str = "self-affine",
) -> PSD:
    r"""Self-affine PSD with a roll-off (Persson's standard model).

    C(q) = C0 for q0 ≤ q < q_r, C0 (q/q_r)^{-2(1+H)} for q_r ≤ q ≤ q1, zero outside. Give either
    ``C0`` [m^4] or ``rms_height`` [m] (C0 then follows from :func:`self_affine_moments`).
    q_roll_off = q0 means no roll-off.
    """
    if not 0.0 < hurst <= 1.0:
        raise ValueError(f"hurst must be in (0, 1], got {hurst}")
    if not 0.0 < q0 <= q_roll_off < q1:
        raise ValueError(
            f"needs 0 < q0 <= q_roll_off < q1, got q0 = {q0}, q_roll_off = {q_roll_off}, q1 = {q1} (1/m)"
        )
    if (rms_height is None) == (C0 is None):
        raise ValueError("give exactly one of rms_height or C0")
    if C0 is None:
        if not rms_height > 0:
            raise ValueError(f"rms_height must be positive, got {rms_height}")
        h2_unit, _ = self_affine_moments(1.0, hurst, q0, q_roll_off, q1)
        C0 = rms_height**2 / h2_unit
    elif not C0 > 0:
        raise ValueError(f"C0 must be positive, got {C0}")
    pts = [q0, q_roll_off, q1] if q_roll_off > q0 else [q0, q1]
    q = np.array(pts, float)
    C = np.where(q < q_roll_off, C0, C0 * (q / q_roll_off) ** (-2 * (1 + hurst)))
    meta = {"hurst": hurst, "C0": C0, "q0": q0, "q_roll_off": q_roll_off, "q1": q1}
    return PSD(q, C, source, meta)


def from_table(q: np.ndarray, C: np.ndarray, source: str = "table") -> PSD:
    """A PSD from tabulated (q [rad/m], C [m^4], Persson convention) values; sorted, checked."""
    q = np.asarray(q, float)
    C = np.asarray(C, float)
    order = np.argsort(q)
    q, C = q[order], C[order]
    if np.any(np.diff(q) <= 0):
        raise ValueError("PSD table has repeated wavenumbers")
    return PSD(q, C, source)


# --------------------------------------------------------------------------------------------
# 1D <-> 2D for isotropic roughness
# --------------------------------------------------------------------------------------------


def power_law_1d_to_2d_factor(hurst: float) -> float:
    r"""For a power law C_1D ∝ q^{-1-2H}: :math:`C(q) = \frac{\Gamma(1+H)}{\sqrt\pi\,\Gamma(H+1/2)}
    \frac{C_{1D}(q)}{q}` (from the Abel pair; the common shortcut 1/π is 0.54× this at H = 0.8)."""
    return math.gamma(1 + hurst) / (math.sqrt(math.pi) * math.gamma(hurst + 0.5))


_T_NODES, _T_WEIGHTS = np.polynomial.legendre.leggauss(64)
_T16_NODES, _T16_WEIGHTS = np.polynomial.legendre.leggauss(16)


def psd_2d_to_1d(psd: PSD, q: np.ndarray) -> np.ndarray:
    r""":math:`C_{1D}(q) = 2\int_q^{q_1} C(k)k\,dk/\sqrt{k^2-q^2}` (k = q cosh t: the
    square-root singularity goes away), for the isotropic spectrum ``psd``."""
    q = np.asarray(q, float)
    out = np.zeros_like(q)
    for i, qi in enumerate(q):
        lo = max(qi, psd.q0)
        if lo >= psd.q1:
            continue
        t0 = math.acosh(lo / qi) if lo > qi else 0.0
        t1 = math.acosh(psd.q1 / qi)
        # split at the PSD's corners so each piece is smooth
        corners = [c for c in psd.q if lo < c < psd.q1]
        ts = [t0] + [math.acosh(c / qi) for c in corners] + [t1]
        total = 0.0
        for a, b in itertools.pairwise(ts):
            t = 0.5 * (b - a) * _T_NODES + 0.5 * (b + a)
            k = qi * np.cosh(t)
            total += 0.5 * (b - a) * np.sum(_T_WEIGHTS * psd(k) * k)
        out[i] = 2.0 * total
    return out


def psd_1d_to_2d(q: np.ndarray, C1d: np.ndarray, source: str = "1D -> 2D") -> PSD:
    r"""Isotropic 2D PSD from a 1D spectrum by the inverse Abel transform.

    .. math:: C(q) = -\frac{1}{\pi}\int_q^\infty \frac{C_{1D}'(k)\,dk}{\sqrt{k^2-q^2}}
              = -\frac{1}{\pi}\int_0^\infty C_{1D}'(q\cosh t)\,dt .

    C_1D is read as a piecewise power law; beyond the last point it is continued with the slope
    of the last decade (a measured spectrum is not cut off sharply), so C near q1 is not biased
    by a truncation spike. Values that come out non-positive (noisy input) are dropped.
    """
    q = np.asarray(q, float)
    C1d = np.asarray(C1d, float)
    if q.ndim != 1 or q.shape != C1d.shape or q.size < 3:
        raise ValueError(f"need 1D q and C_1D of equal length >= 3, got {q.shape}, {C1d.shape}")
    if not (np.all(q > 0) and np.all(np.diff(q) > 0) and np.all(C1d > 0)):
        raise ValueError("need increasing positive q and positive C_1D values")
    lq, lc = np.log(q), np.log(C1d)
    # tail slope from the last decade
    sel = lq >= lq[-1] - math.log(10.0)
    if sel.sum() >= 2:
        slope = np.polyfit(lq[sel], lc[sel], 1)[0]
    else:
        slope = (lc[-1] - lc[-2]) / (lq[-1] - lq[-2])
    slope = min(slope, -1.05)  # keep the tail integrable

    def dC1d(k: np.ndarray) -> np.ndarray:
        lk = np.log(k)
        inside = lk <= lq[-1]
        idx = np.clip(np.searchsorted(lq, lk) - 1, 0, len(lq) - 2)
        a = (lc[idx + 1] - lc[idx]) / (lq[idx + 1] - lq[idx])
        val_in = np.exp(lc[idx] + a * (lk - lq[idx]))
        val_out = np.exp(lc[-1] + slope * (lk - lq[-1]))
        return np.where(inside, a * val_in / k, slope * val_out / k)

    t_max = math.acosh(1e4)
    out = np.empty_like(q)
    for i, qi in enumerate(q):
        # integrate in t, on pieces split at the data points (kinks of the power law)
        ts = [0.0] + [math.acosh(c / qi) for c in q[i + 1:]] + [math.acosh(q[-1] / qi) + t_max]
        ts = sorted(set(ts))
        total = 0.0
        for a, b in itertools.pairwise(ts):
            t = 0.5 * (b - a) * _T16_NODES + 0.5 * (b + a)
            total += 0.5 * (b - a) * np.sum(_T16_WEIGHTS * dC1d(qi * np.cosh(t)))
        out[i] = -total / math.pi
    keep = out > 0
    return PSD(q[keep], out[keep], source)
