"""Fitting hyperelastic constants to nominal stress-stretch data (paper Fig. 3).

For an incompressible isotropic law W(I1, I2) the nominal stress of the three standard tests with
principal stretches (lam1, lam2, lam3), lam3 the free direction, is

    P = [2 W1 (lam1^2 - lam3^2) - 2 W2 (lam1^-2 - lam3^-2)] / lam1,

    uniaxial: lam3 = lam^-1/2  ->  P = 2 (lam - lam^-2) (W1 + W2 / lam)
    biaxial:  lam3 = lam^-2    ->  P = 2 (lam - lam^-5) (W1 + lam^2 W2)
    planar:   lam3 = 1/lam     ->  P = 2 (lam - lam^-3) (W1 + W2)

with W1 = dW/dI1, W2 = dW/dI2. P is linear in the law's constants (the registry entry's
``fit_basis`` gives one column per constant), so the fit is a linear least-squares problem
(exact, no start values). D1 cannot be identified from these tests of a nearly incompressible
rubber: it is given (then the compressible law is refined by Gauss-Newton), or set from an
assumed Poisson ratio. The fitted law's Drucker-stable range comes from :mod:`.drucker`.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ..errors import CaseError
from .analytic import nominal_stress_compressible
from .drivers import principal_stretches
from .drucker import drucker_stability
from .hyperelastic import Hyperelastic, make_hyperelastic
from .registry import law as registered_law

#: Accepted stretches and largest |stress| [Pa] of the data (beyond them the data are not
#: rubber test data in SI units, and the fits overflow).
STRETCH_RANGE = (0.01, 100.0)
MAX_STRESS = 1e10  # [Pa]


def _basis(name: str, mode: str, lam) -> np.ndarray:
    """Columns of P = sum_k c_k basis_k(lam), one per isochoric constant of the law."""
    l1, l2, l3 = principal_stretches(mode, lam)
    a1 = 2.0 * (l1**2 - l3**2) / l1  # multiplies W1
    a2 = -2.0 * (l1**-2.0 - l3**-2.0) / l1  # multiplies W2
    I1 = l1**2 + l2**2 + l3**2
    I2 = l1**-2.0 + l2**-2.0 + l3**-2.0  # incompressible: I2 = sum of lam^-2
    return np.stack(registered_law(name).fit_basis(I1, I2, a1, a2), axis=-1)


def nominal_stress_incompressible(name: str, params: dict, mode: str, lam) -> np.ndarray:
    """Closed-form incompressible nominal stress P(lam) [Pa] of a law (formulas above)."""
    law = registered_law(name)
    c = np.array([params[k] for k in law.iso_parameters], dtype=float)
    return _basis(name, mode, lam) @ c


@dataclass(frozen=True)
class HyperelasticFit:
    """Result of :func:`fit_hyperelastic` (SI)."""

    material: Hyperelastic
    rms_error: float  # [Pa], the fitted law vs data (the form that was fitted)
    rms_relative_error: float  # rms of (fit - data) / max |data| of each mode
    rms_error_compressible: float  # [Pa], the compressible law with the chosen D1 vs data
    stability: dict[str, tuple[float, float]] = field(hash=False)
    D1_source: str = "given"

    def as_dict(self) -> dict:
        return {
            "model": self.material.name,
            **self.material.params,
            "rms_error_Pa": self.rms_error,
            "rms_relative_error": self.rms_relative_error,
            "rms_error_compressible_Pa": self.rms_error_compressible,
            "D1_source": self.D1_source,
            "small_strain_shear_modulus_Pa": self.material.small_strain_shear_modulus,
            "bulk_modulus_Pa": self.material.bulk_modulus,
            "drucker_stable_stretch": {m: list(v) for m, v in self.stability.items()},
        }


def fit_hyperelastic(
    stretch,
    stress,
    mode,
    model: str = "mooney-rivlin",
    D1: float | None = None,
    poisson: float = 0.49,
    weighting: str = "absolute",
) -> HyperelasticFit:
    """Least-squares fit of a law's constants to nominal stress-stretch data (any mix of modes).

    Parameters
    ----------
    stretch, stress, mode
        Arrays of equal length: stretch [-], nominal stress [Pa], and mode per point
        ("uniaxial", "biaxial", "planar"; a single string applies to all points).
    model
        a registered law (:func:`sealehl.materials.registry.law_names`).
    D1
        Compressibility [1/Pa]. Given: the compressible law (lateral stretch solved for zero
        lateral stress) is fitted by Gauss-Newton from the incompressible solution. None: the
        incompressible closed forms are fitted (linear least squares) and D1 is set from
        ``poisson`` and the fitted shear modulus, K = 2 G (1 + nu) / (3 (1 - 2 nu)), D1 = 2/K.
    weighting
        "absolute" (least squares on stress) or "relative" (on stress / |data|, the ABAQUS
        default; points with zero stress are skipped).
    """
    law = registered_law(model)  # an unknown name raises the named error
    lam = np.asarray(stretch, dtype=float)
    P = np.asarray(stress, dtype=float)
    modes = np.broadcast_to(np.asarray(mode), lam.shape)
    if lam.size < len(law.iso_parameters):
        raise CaseError(
            f"fit {model!r}: needs at least {len(law.iso_parameters)} data points, got {lam.size}"
        )
    _check_fit_data(lam, P)
    A = np.zeros((lam.size, len(law.iso_parameters)))
    for m in set(modes.tolist()):
        sel = modes == m
        A[sel] = _basis(model, m, lam[sel])
    if weighting == "relative":
        keep = np.abs(P) > 0.0
        w = np.zeros_like(P)
        w[keep] = 1.0 / np.abs(P[keep])
    elif weighting == "absolute":
        w = np.ones_like(P)
    else:
        raise CaseError(f"fit weighting {weighting!r}: allowed 'absolute' or 'relative'")
    try:
        c, *_ = np.linalg.lstsq(A * w[:, None], P * w, rcond=None)
    except np.linalg.LinAlgError as exc:
        raise CaseError(f"fit {model!r}: the least-squares problem cannot be solved ({exc}); "
                        "check the stretch and stress columns") from None
    compressible = D1 is not None
    if compressible:
        if not (np.isfinite(D1) and D1 > 0.0):
            raise CaseError(f"fit: D1 = {D1!r} 1/Pa must be a positive finite number")
        if not (np.all(np.isfinite(c)) and np.max(np.abs(c)) > 0.0):
            raise CaseError(f"fit {model!r}: the data do not determine the constants "
                            f"(incompressible fit {c.tolist()})")
        c = _refine_compressible(model, lam, P, modes, w, c, float(D1))
    if not np.all(np.isfinite(c)):
        raise CaseError(f"fit {model!r}: the fit gave non-finite constants {c.tolist()}; the "
                        "data do not determine a usable law")
    params = dict(zip(law.iso_parameters, c.tolist()))
    G = law.small_strain_shear_modulus(**params)
    if not G > 0.0:
        raise CaseError(
            f"fit {model!r}: the fitted small-strain shear modulus {G:.4g} Pa is not positive "
            f"({params}); the data do not determine a usable {model} law"
        )
    source = "given (compressible fit)"
    if D1 is None:
        if not 0.0 < poisson < 0.5:
            raise CaseError(f"fit: poisson = {poisson!r} must lie in (0, 0.5)")
        K = 2.0 * G * (1.0 + poisson) / (3.0 * (1.0 - 2.0 * poisson))
        D1 = 2.0 / K
        source = f"poisson={poisson}"
    hyper = make_hyperelastic(model, **params, D1=D1)
    comp = _compressible_stress(model, hyper.params, lam, modes) - P
    resid = comp if compressible else A @ c - P
    rel = np.zeros_like(P)
    for m in set(modes.tolist()):
        sel = modes == m
        rel[sel] = resid[sel] / max(float(np.max(np.abs(P[sel]))), 1e-300)
    errors = [float(np.sqrt(np.mean(r**2))) for r in (resid, rel, comp)]
    if not all(np.isfinite(errors)):
        raise CaseError(f"fit {model!r}: the fitted law does not give finite stresses at the "
                        f"data (rms errors {errors}); the data do not determine a usable law")
    return HyperelasticFit(
        material=hyper,
        rms_error=errors[0],
        rms_relative_error=errors[1],
        rms_error_compressible=errors[2],
        stability=drucker_stability(hyper),
        D1_source=source,
    )


def _check_fit_data(lam: np.ndarray, P: np.ndarray) -> None:
    if lam.shape != P.shape or lam.ndim != 1:
        raise CaseError(f"fit: stretch and stress need equal 1D shapes, got {lam.shape}, "
                        f"{P.shape}")
    lo, hi = STRETCH_RANGE
    if not (np.all(np.isfinite(lam)) and np.all((lam >= lo) & (lam <= hi))):
        raise CaseError(f"fit: stretches must lie in {lo:g} .. {hi:g}, got {float(lam.min())!r} .. "
                        f"{float(lam.max())!r}")
    if not (np.all(np.isfinite(P)) and np.all(np.abs(P) <= MAX_STRESS)):
        raise CaseError(f"fit: stresses must be finite with |stress| <= {MAX_STRESS:g} Pa, got "
                        f"{float(P.min())!r} .. {float(P.max())!r}")


def _refine_compressible(model, lam, P, modes, w, c0, D1) -> np.ndarray:
    """Gauss-Newton (scipy least_squares) on the compressible law with D1 fixed, from c0."""
    from scipy.optimize import least_squares

    names = registered_law(model).iso_parameters

    def r(c):
        params = {**dict(zip(names, c)), "D1": D1}
        return (_compressible_stress(model, params, lam, modes) - P) * w

    scale = np.maximum(np.abs(c0), 1e-3 * np.max(np.abs(c0)))
    sol = least_squares(r, c0, x_scale=scale, diff_step=1e-7, xtol=1e-13, ftol=1e-13, gtol=1e-13)
    return sol.x


def _compressible_stress(model, params, lam, modes) -> np.ndarray:
    out = np.zeros_like(lam)
    for m in set(modes.tolist()):
        sel = modes == m
        out[sel] = nominal_stress_compressible(model, params, m, lam[sel])
    return out
