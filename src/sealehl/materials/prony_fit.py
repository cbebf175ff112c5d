"""Fitting a non-negative Prony series to a DMA master curve (paper Fig. 4).

A generalized Maxwell model with relaxation times on a fixed log grid,

    E'(w)  = E_inf + sum_i E_i w^2 tau_i^2 / (1 + w^2 tau_i^2),
    E''(w) = sum_i E_i w tau_i / (1 + w^2 tau_i^2),

is linear in (E_inf, E_i); the moduli are found with non-negative least squares
(``scipy.optimize.nnls``) on relative errors, so every term is physically admissible. The
normalized g_i = E_i / E_0 (E_0 = E_inf + sum E_i) are the same for shear and tension when the
rubber is incompressible.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ..errors import CaseError

#: Most relaxation times per decade of :func:`fit_prony`, most terms, most matrix entries.
MAX_PER_DECADE = 10.0
MAX_PRONY_TERMS = 1000
MAX_PRONY_MATRIX = 5e7

#: Accepted frequencies and moduli of the data (beyond them the data are not a master curve in
#: SI units, and the fit overflows).
FREQUENCY_RANGE = (1e-30, 1e30)  # [Hz]
MODULUS_RANGE = (1e-3, 1e13)  # [Pa]


@dataclass(frozen=True)
class PronyFit:
    """Result of :func:`fit_prony`: E_inf [Pa], term moduli E_i [Pa], tau_i [s], g_i [-]."""

    E_inf: float
    E: np.ndarray = field(hash=False)
    tau: np.ndarray = field(hash=False)
    rms_relative_error: float = 0.0

    @property
    def E0(self) -> float:
        """Instantaneous (glassy) modulus E_inf + sum E_i [Pa]."""
        return float(self.E_inf + np.sum(self.E))

    @property
    def g(self) -> np.ndarray:
        """Normalized moduli g_i = E_i / E0 (ABAQUS convention)."""
        return self.E / self.E0

    def moduli(self, omega) -> tuple[np.ndarray, np.ndarray]:
        """(storage, loss) [Pa] of the fitted series at angular frequencies ``omega`` [rad/s]."""
        return prony_moduli(self.E_inf, self.E, self.tau, omega)

    def as_dict(self) -> dict:
        return {
            "E_inf_Pa": self.E_inf,
            "E0_Pa": self.E0,
            "g": self.g.tolist(),
            "tau_s": self.tau.tolist(),
            "E_i_Pa": self.E.tolist(),
            "rms_relative_error": self.rms_relative_error,
        }


def prony_moduli(E_inf: float, E, tau, omega) -> tuple[np.ndarray, np.ndarray]:
    """Storage and loss moduli of a generalized Maxwell (Prony) series (formulas above)."""
    wt = np.asarray(omega, dtype=float)[..., None] * np.asarray(tau)
    d = 1.0 + wt**2
    return E_inf + np.sum(E * wt**2 / d, axis=-1), np.sum(E * wt / d, axis=-1)


def fit_prony(
    frequency_Hz,
    storage,
    loss,
    per_decade: float = 1.0,
    tau=None,
    weighting: str = "relative",
    E_inf: float | None = None,
) -> PronyFit:
    """Non-negative Prony fit of a master curve E'(f), E''(f).

    Relaxation times are fixed on a log grid, ``per_decade`` per decade, spanning
    1/(2 pi f_max) .. 1/(2 pi f_min) widened by one decade each side (or given as ``tau``);
    E_inf and E_i >= 0 come from ``scipy.optimize.nnls`` on relative residuals of E' and E''
    (``weighting="relative"``) or on absolute ones. Terms with zero modulus are dropped.
    ``E_inf`` given [Pa] fixes the relaxed modulus (e.g. to a static hyperelastic fit).
    """
    from scipy.optimize import nnls

    f = np.asarray(frequency_Hz, dtype=float)
    Es = np.asarray(storage, dtype=float)
    El = np.asarray(loss, dtype=float)
    if not (f.ndim == 1 and f.size >= 1 and f.shape == Es.shape == El.shape):
        raise CaseError(f"prony fit: frequency, storage and loss need equal 1D shapes, got "
                        f"{f.shape}, {Es.shape}, {El.shape}")
    for values, what, (lo_, hi_) in ((f, "frequencies [Hz]", FREQUENCY_RANGE),
                                     (Es, "storage moduli [Pa]", MODULUS_RANGE),
                                     (El, "loss moduli [Pa]", (0.0, MODULUS_RANGE[1]))):
        if not (np.all(np.isfinite(values)) and np.all((values >= lo_) & (values <= hi_))):
            raise CaseError(f"prony fit: {what} must lie in {lo_:g} .. {hi_:g}, got "
                            f"{float(values.min())!r} .. {float(values.max())!r}")
    w = 2.0 * np.pi * f
    if tau is None:
        if not (np.isfinite(per_decade) and 0.0 < per_decade <= MAX_PER_DECADE):
            raise CaseError(f"prony fit: per_decade = {per_decade!r}; allowed 0 < per_decade "
                            f"<= {MAX_PER_DECADE:g}")
        lo = np.log10(1.0 / (2.0 * np.pi * f.max())) - 1.0
        hi = np.log10(1.0 / (2.0 * np.pi * f.min())) + 1.0
        n = max(int(np.ceil((hi - lo) * per_decade)) + 1, 1)
        tau = np.logspace(lo, hi, n)
    tau = np.asarray(tau, dtype=float)
    if tau.size > MAX_PRONY_TERMS or 2 * f.size * (tau.size + 1) > MAX_PRONY_MATRIX:
        raise CaseError(
            f"prony fit: {tau.size} relaxation times for {f.size} frequencies is too large a "
            f"problem (at most {MAX_PRONY_TERMS} terms and {MAX_PRONY_MATRIX:g} matrix entries); "
            "lower per_decade or thin the data"
        )
    wt = w[:, None] * tau[None, :]
    d = 1.0 + wt**2
    A = np.vstack([
        np.hstack([np.ones((w.size, 1)), wt**2 / d]),
        np.hstack([np.zeros((w.size, 1)), wt / d]),
    ])
    b = np.concatenate([Es, El])
    if weighting == "relative":
        scale = np.abs(b)
        scale[scale == 0.0] = 1.0
    elif weighting == "absolute":
        scale = np.full_like(b, np.max(np.abs(b)))
    else:
        raise CaseError(f"prony fit weighting {weighting!r}: allowed 'relative' or 'absolute'")
    if E_inf is None:
        x, _ = nnls(A / scale[:, None], b / scale, maxiter=50 * A.shape[1])
    else:
        rhs = b - float(E_inf) * A[:, 0]
        xi, _ = nnls(A[:, 1:] / scale[:, None], rhs / scale, maxiter=50 * A.shape[1])
        x = np.concatenate([[float(E_inf)], xi])
    keep = x[1:] > 1e-12 * max(x.sum(), 1e-300)
    fit = PronyFit(E_inf=float(x[0]), E=x[1:][keep], tau=tau[keep])
    Sf, Lf = fit.moduli(w)
    err = np.concatenate([(Sf - Es) / np.abs(Es), (Lf - El) / np.where(El != 0, np.abs(El), 1.0)])
    rms = float(np.sqrt(np.mean(err**2)))
    if not (np.isfinite(rms) and np.all(np.isfinite(x)) and fit.E0 > 0.0):
        raise CaseError(f"prony fit: no usable series (E_0 = {fit.E0!r} Pa, rms relative error "
                        f"{rms!r}); check the data")
    return PronyFit(fit.E_inf, fit.E, fit.tau, rms_relative_error=rms)
