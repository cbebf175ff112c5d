r"""Spectra of measured roughness, and synthetic rough surfaces (Persson's convention, :mod:`.psd`).

- :func:`psd_from_profile` — the 1D spectrum of a line scan (Hann-windowed periodogram)
- :func:`psd_from_topography` — the azimuthally averaged 2D spectrum of a periodic height map
- :func:`synthesize_surface` — a periodic Gaussian random surface with a given spectrum
"""

from __future__ import annotations

import math

import numpy as np

from .psd import PSD

__all__ = ["psd_from_profile", "psd_from_topography", "synthesize_surface"]


def _log_bins(q: np.ndarray, values: np.ndarray, qmin: float, qmax: float, per_decade: int,
              min_count: int = 1) -> tuple[np.ndarray, np.ndarray]:
    edges = np.geomspace(qmin, qmax, max(2, int(np.log10(qmax / qmin) * per_decade) + 1))
    idx = np.digitize(q, edges) - 1
    ok = (idx >= 0) & (idx < len(edges) - 1)
    count = np.bincount(idx[ok], minlength=len(edges) - 1)
    s = np.bincount(idx[ok], weights=values[ok], minlength=len(edges) - 1)
    sq = np.bincount(idx[ok], weights=q[ok], minlength=len(edges) - 1)
    good = count >= min_count
    return sq[good] / count[good], s[good] / count[good]


def psd_from_profile(
    x: np.ndarray, z: np.ndarray, per_decade: int = 10, window: str = "hann"
) -> tuple[np.ndarray, np.ndarray]:
    r"""1D spectrum (q, C_1D) [rad/m, m^3] of a line scan z(x) (uniform x), Persson convention.

    :math:`C_{1D}(q_k) = \frac{\Delta x}{2\pi N}|\mathrm{DFT}(w z)_k|^2 / \langle w^2\rangle`
    (so that :math:`\sum_k C_{1D}(q_k)\,2\pi/L = \langle z^2\rangle` over ± q_k)
    after removing the mean and tilt; a Hann window tames leakage from the non-periodic ends.
    Averaged in logarithmic bins.
    """
    x = np.asarray(x, float)
    z = np.asarray(z, float)
    n = z.size
    if n < 16:
        raise ValueError(f"a profile needs at least 16 points, got {n}")
    dx = (x[-1] - x[0]) / (n - 1)
    if not dx > 0 or np.max(np.abs(np.diff(x) - dx)) > 1e-6 * dx:
        raise ValueError("profile x must be uniformly spaced and increasing")
    z = z - np.polyval(np.polyfit(x, z, 1), x)
    w = np.hanning(n) if window == "hann" else np.ones(n)
    Z = np.fft.rfft(z * w)
    c = dx / (2 * math.pi * n) * np.abs(Z) ** 2 / np.mean(w**2)
    q = 2 * math.pi * np.fft.rfftfreq(n, dx)
    L = n * dx
    return _log_bins(q[1:], c[1:], 2 * math.pi / L, q[-1] * 1.0001, per_decade)


def psd_from_topography(
    h: np.ndarray, size: float, per_decade: int = 10, min_count: int = 1
) -> tuple[np.ndarray, np.ndarray]:
    r"""Azimuthally averaged 2D spectrum (q, C) of a periodic n×n height map of side ``size``.

    :math:`C(\mathbf q) = (L/2\pi)^2 |h_{\mathbf q}|^2` with :math:`h_{\mathbf q} =
    \mathrm{DFT}(h)/n^2`, so that :math:`\sum_{\mathbf q}(2\pi/L)^2 C = \langle h^2\rangle`.
    """
    h = np.asarray(h, float)
    n = h.shape[0]
    if h.ndim != 2 or h.shape[1] != n:
        raise ValueError(f"need a square height map, got shape {h.shape}")
    hq = np.fft.fft2(h - h.mean()) / n**2
    c = (size / (2 * math.pi)) ** 2 * np.abs(hq) ** 2
    k = 2 * math.pi * np.fft.fftfreq(n, size / n)
    Q = np.hypot(k[:, None], k[None, :])
    m = Q > 0
    return _log_bins(Q[m], c[m], 2 * math.pi / size, Q.max() * 1.0001, per_decade, min_count)


def synthesize_surface(psd: PSD, n: int, size: float, seed: int = 0) -> np.ndarray:
    r"""A periodic Gaussian random surface (n×n, side ``size`` [m]) with spectrum ``psd``.

    Fourier amplitudes :math:`|h_{\mathbf q}| = (2\pi/L)\sqrt{C(q)}` with random phases (white
    noise filtered in Fourier space), so :math:`\langle h^2\rangle = \sum (2\pi/L)^2 C(q)
    \approx 2\pi\int qC\,dq`. Wavenumbers outside [q0, q1] (and the mean) are zero.
    """
    rng = np.random.default_rng(seed)
    k = 2 * math.pi * np.fft.fftfreq(n, size / n)
    Q = np.hypot(k[:, None], k[None, :])
    W = np.fft.fft2(rng.standard_normal((n, n)))
    amp = n * (2 * math.pi / size) * np.sqrt(psd(Q))
    return np.ascontiguousarray(np.real(np.fft.ifft2(W * amp)))
