"""Fitting rubber laws to test data: hyperelastic constants and non-negative Prony series.

Hyperelastic (paper Fig. 3). For an incompressible isotropic law W(I1, I2) the nominal stress of
the three standard tests with principal stretches (lam1, lam2, lam3), lam3 the free direction, is

    P = [2 W1 (lam1^2 - lam3^2) - 2 W2 (lam1^-2 - lam3^-2)] / lam1,

    uniaxial: lam3 = lam^-1/2  ->  P = 2 (lam - lam^-2) (W1 + W2 / lam)
    biaxial:  lam3 = lam^-2    ->  P = 2 (lam - lam^-5) (W1 + lam^2 W2)
    planar:   lam3 = 1/lam     ->  P = 2 (lam - lam^-3) (W1 + W2)

with W1 = dW/dI1, W2 = dW/dI2. P is linear in the constants (C10, C01, C20, C30), so the fit is
a linear least-squares problem (exact, no start values). D1 cannot be identified from these tests
of a nearly incompressible rubber: it is given, or set from an assumed Poisson ratio.

Drucker stability (ABAQUS's check for incompressible laws): with log strains e1, e2 and
e3 = -e1 - e2, dtau : de = d2w/de_a de_b de_a de_b for w(e1, e2) = W(lam = exp e); the law is
stable at a state if that 2x2 Hessian is positive definite. :func:`drucker_stability` scans the
three test paths (tension and compression) and reports the interval around lam = 1 that is
stable.

Prony (paper Fig. 4). A generalized Maxwell model with relaxation times on a fixed log grid,

    E'(w)  = E_inf + sum_i E_i w^2 tau_i^2 / (1 + w^2 tau_i^2),
    E''(w) = sum_i E_i w tau_i / (1 + w^2 tau_i^2),

is linear in (E_inf, E_i); the moduli are found with non-negative least squares
(``scipy.optimize.nnls``) on relative errors, so every term is physically admissible. The
normalized g_i = E_i / E_0 (E_0 = E_inf + sum E_i) are the same for shear and tension when the
rubber is incompressible.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from functools import cache
from pathlib import Path

import numpy as np

from .._jax import jax, jnp
from ..errors import CaseError
from .analytic import nominal_stress_compressible
from .drivers import MODES, check_mode
from .hyperelastic import LAWS, Hyperelastic, make_hyperelastic

# --------------------------------------------------------------------------------------------
# Incompressible closed forms
# --------------------------------------------------------------------------------------------


def principal_stretches(mode: str, lam) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Incompressible principal stretches (lam1, lam2, lam3) of a test; lam3 is free."""
    check_mode(mode)
    lam = np.asarray(lam, dtype=float)
    if mode == "uniaxial":
        return lam, lam**-0.5, lam**-0.5
    if mode == "biaxial":
        return lam, lam, lam**-2.0
    return lam, np.ones_like(lam), 1.0 / lam


def _basis(name: str, mode: str, lam) -> np.ndarray:
    """Columns of P = sum_k c_k basis_k(lam), one per isochoric constant of the law."""
    l1, l2, l3 = principal_stretches(mode, lam)
    a1 = 2.0 * (l1**2 - l3**2) / l1  # multiplies W1
    a2 = -2.0 * (l1**-2.0 - l3**-2.0) / l1  # multiplies W2
    x = l1**2 + l2**2 + l3**2 - 3.0  # I1 - 3
    cols = {
        "mooney-rivlin": [a1, a2],
        "neo-hooke": [a1],
        "yeoh": [a1, a1 * 2.0 * x, a1 * 3.0 * x**2],
    }[name]
    return np.stack(cols, axis=-1)


def nominal_stress_incompressible(name: str, params: dict, mode: str, lam) -> np.ndarray:
    """Closed-form incompressible nominal stress P(lam) [Pa] of a law (formulas above)."""
    law = LAWS[name]
    c = np.array([params[k] for k in law.params], dtype=float)
    return _basis(name, mode, lam) @ c


# --------------------------------------------------------------------------------------------
# Drucker stability
# --------------------------------------------------------------------------------------------


@cache
def _drucker_kernel(name: str):
    """Jitted smallest eigenvalue of the Drucker matrix along strain pairs, per law."""
    law = LAWS[name]

    def w(e, c):
        l1, l2 = jnp.exp(e[0]), jnp.exp(e[1])
        l3 = 1.0 / (l1 * l2)
        i1 = l1**2 + l2**2 + l3**2
        i2 = l1**-2 + l2**-2 + l3**-2
        return law.iso(i1, i2, *[c[k] for k in range(len(law.params))])

    hess = jax.hessian(w)

    def min_eig(e1, e2, c):
        return jnp.linalg.eigvalsh(hess(jnp.stack([e1, e2]), c))[0]

    return jax.jit(jax.vmap(min_eig, in_axes=(0, 0, None)))


def drucker_min_eigenvalue(hyper: Hyperelastic, mode: str, lam) -> np.ndarray:
    """Smallest eigenvalue [Pa] of the incompressible Drucker matrix d2w/de de along a test
    path at stretches ``lam`` (positive = stable)."""
    c = jnp.asarray([hyper.params[k] for k in LAWS[hyper.name].params])
    e1, e2 = _path_strains(mode, np.atleast_1d(np.asarray(lam, dtype=float)))
    return np.asarray(_drucker_kernel(hyper.name)(jnp.asarray(e1), jnp.asarray(e2), c))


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


# --------------------------------------------------------------------------------------------
# Hyperelastic fit
# --------------------------------------------------------------------------------------------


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
        "mooney-rivlin", "neo-hooke" or "yeoh".
    D1
        Compressibility [1/Pa]. Given: the compressible law (lateral stretch solved for zero
        lateral stress) is fitted by Gauss-Newton from the incompressible solution. None: the
        incompressible closed forms are fitted (linear least squares) and D1 is set from
        ``poisson`` and the fitted shear modulus, K = 2 G (1 + nu) / (3 (1 - 2 nu)), D1 = 2/K.
    weighting
        "absolute" (least squares on stress) or "relative" (on stress / |data|, the ABAQUS
        default; points with zero stress are skipped).
    """
    if model not in LAWS:
        make_hyperelastic(model)  # raises the named error
    lam = np.asarray(stretch, dtype=float)
    P = np.asarray(stress, dtype=float)
    modes = np.broadcast_to(np.asarray(mode), lam.shape)
    if lam.size < len(LAWS[model].params):
        raise CaseError(
            f"fit {model!r}: needs at least {len(LAWS[model].params)} data points, got {lam.size}"
        )
    _check_fit_data(lam, P)
    A = np.zeros((lam.size, len(LAWS[model].params)))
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
    params = dict(zip(LAWS[model].params, c.tolist()))
    G = LAWS[model].shear(params)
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

    names = LAWS[model].params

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


# --------------------------------------------------------------------------------------------
# Prony fit
# --------------------------------------------------------------------------------------------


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


# --------------------------------------------------------------------------------------------
# CSV readers (data files: the only file I/O of this package, used by the CLI)
# --------------------------------------------------------------------------------------------


#: Most relaxation times per decade of :func:`fit_prony`, most terms, most matrix entries.
MAX_PER_DECADE = 10.0
MAX_PRONY_TERMS = 1000
MAX_PRONY_MATRIX = 5e7

#: Accepted ranges of the data files' columns (beyond them the data are not rubber test data
#: in SI units, and the fits overflow).
STRETCH_RANGE = (0.01, 100.0)
MAX_STRESS = 1e10  # [Pa]
FREQUENCY_RANGE = (1e-30, 1e30)  # [Hz]
MODULUS_RANGE = (1e-3, 1e13)  # [Pa]


def _check_range(table, values, column: str, lo: float, hi: float, unit: str = "") -> None:
    bad = np.flatnonzero((values < lo) | (values > hi))
    if bad.size:
        raise CaseError(
            f"{table.where(table.lines[bad[0]])}, column {column!r}: {float(values[bad[0]])!r}; "
            f"allowed {lo:g} .. {hi:g}{unit}"
        )


def read_stress_stretch_csv(path: str | Path, field: str = "data file"
                            ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Read ``stretch,stress_Pa,mode`` (nominal stress; mode uniaxial|biaxial|planar).

    Read by :func:`sealehl.tables.read_rows` (UTF-8, a header naming the columns); stretches
    in :data:`STRETCH_RANGE`, |stress| <= :data:`MAX_STRESS` Pa.
    """
    from ..tables import read_rows, require_rows

    table = read_rows(path, field, columns=("stretch", "stress_Pa", "mode"), header="required")
    require_rows(table, 1)
    data = table.numbers(("stretch", "stress_Pa"), positive=("stretch",))
    lam, P = data[:, 0], data[:, 1]
    _check_range(table, lam, "stretch", *STRETCH_RANGE, " (a stretch, not a strain)")
    _check_range(table, P, "stress_Pa", -MAX_STRESS, MAX_STRESS, " Pa")
    modes = []
    for lineno, m in zip(table.lines, table.text("mode"), strict=True):
        if m.lower() not in MODES:
            from ..errors import close_match_hint

            raise CaseError(
                f"{table.where(lineno)}, column 'mode': {m!r} is not a test mode."
                f"{close_match_hint(m.lower(), MODES)} Allowed: {', '.join(MODES)}"
            )
        modes.append(m.lower())
    return lam, P, np.array(modes)


def read_dma_csv(path: str | Path, field: str = "data file"
                 ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Read ``frequency_Hz,storage_Pa,loss_Pa`` (a master curve, all values positive).

    Read by :func:`sealehl.tables.read_rows`; frequencies in :data:`FREQUENCY_RANGE`, moduli in
    :data:`MODULUS_RANGE`.
    """
    from ..tables import read_rows, require_rows

    names = ("frequency_Hz", "storage_Pa", "loss_Pa")
    table = read_rows(path, field, columns=names, header="required")
    require_rows(table, 1)
    data = table.numbers(names, positive=names)
    _check_range(table, data[:, 0], "frequency_Hz", *FREQUENCY_RANGE, " Hz")
    for k in (1, 2):
        _check_range(table, data[:, k], names[k], *MODULUS_RANGE, " Pa")
    return data[:, 0], data[:, 1], data[:, 2]
