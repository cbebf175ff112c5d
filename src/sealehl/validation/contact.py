"""Verification of the contact module: spectra, Persson curves against FFT-BEM, rubber friction.

The FFT-BEM reference (``data/persson_bem_reference.csv``) is an exact elastic rough-contact
solution (tamaas 2.9.0, Polonsky–Keer) on periodic self-affine surfaces made by
:func:`sealehl.contact.surfaces.synthesize_surface`; :func:`compute_bem_reference` regenerates it
(``python -m sealehl.validation.contact``, needs the ``test`` extra). The cases here compare
against the stored numbers, so ``sealehl validate`` does not need tamaas;
``tests/verification/test_contact_bem.py`` re-solves a smaller surface with tamaas live.

Persson is evaluated with the spectrum computed back from the very surface that BEM solved
(azimuthal average of its Fourier modes), which removes the sample-to-sample scatter of the
long-wavelength modes from the comparison.
"""

from __future__ import annotations

import math
from importlib import resources
from pathlib import Path

import numpy as np

from ..contact import persson, psd, rubber_friction, surfaces
from . import Check, verification_case

#: Surfaces of the BEM reference: unit box, E* = 1, modes in units of 2π/L.
BEM_SETUP = {"size": 1.0, "hurst": 0.8, "q0_modes": 1, "qr_modes": 8, "q1_modes": 64,
             "rms_height": 1.0, "E_star": 1.0}
#: Target Persson areas (small-load estimate) at which the BEM was solved.
AREA_TARGETS = (0.01, 0.03, 0.1)
BEM_FILE = "persson_bem_reference.csv"


def bem_model_psd(n: int, q1_modes: int | None = None) -> psd.PSD:
    """The self-affine model spectrum of the BEM surfaces (q1 = ``q1_modes``·2π/L)."""
    s = BEM_SETUP
    qL = 2 * math.pi / s["size"]
    q1m = q1_modes if q1_modes is not None else s["q1_modes"] * n // 512
    qrm = min(s["qr_modes"], q1m // 4)
    return psd.self_affine(s["hurst"], s["q0_modes"] * qL, qrm * qL, q1m * qL,
                           rms_height=s["rms_height"])


def realized_psd(h: np.ndarray, size: float, q0: float, q1: float) -> psd.PSD:
    """The spectrum of one surface, binned 10 per decade inside [q0, q1] (end bins extended)."""
    qb, cb = surfaces.psd_from_topography(h, size, per_decade=10)
    keep = (qb > q0 * 1.001) & (qb < q1 * 0.999) & (cb > 0)
    q = np.r_[q0, qb[keep], q1]
    C = np.r_[cb[keep][0], cb[keep], cb[keep][-1]]
    return psd.from_table(q, C, source="realized surface")


def bem_pressures(model: psd.PSD, E_star: float) -> np.ndarray:
    """Pressures where the small-load Persson area is AREA_TARGETS: p = a E* ḡ/√(8/π)."""
    return np.array(AREA_TARGETS) * E_star * model.rms_slope / math.sqrt(8 / math.pi)


def bem_solve(h: np.ndarray, size: float, pressures: np.ndarray, E_star: float
              ) -> tuple[np.ndarray, np.ndarray]:
    """(mean gap, contact area fraction) of a rigid periodic surface ``h`` pressed on an elastic
    half-space (E* = E/(1 − ν²)) at each nominal pressure, by tamaas' Polonsky–Keer solver."""
    import tamaas as tm

    tm.set_log_level(tm.LogLevel.error)
    n = h.shape[0]
    model = tm.ModelFactory.createModel(tm.model_type.basic_2d, [size, size], [n, n])
    model.E = E_star
    model.nu = 0.0
    solver = tm.PolonskyKeerRey(model, np.ascontiguousarray(h), 1e-10)
    gaps, areas = [], []
    for p in pressures:
        solver.solve(float(p))
        gap = np.array(model.displacement) - h
        gaps.append(float(gap.mean()))
        areas.append(float((np.array(model.traction) > 0).mean()))
    return np.array(gaps), np.array(areas)


def compute_bem_reference(n: int = 512, seeds: tuple[int, ...] = (0, 1)) -> list[dict]:
    """Solve the BEM reference rows (needs tamaas): seed, n, pressure, gap, area."""
    s = BEM_SETUP
    model = bem_model_psd(n)
    rows = []
    for seed in seeds:
        h = surfaces.synthesize_surface(model, n, s["size"], seed)
        p = bem_pressures(model, s["E_star"])
        gaps, areas = bem_solve(h, s["size"], p, s["E_star"])
        rows += [{"seed": seed, "n": n, "pressure": pi, "mean_gap": g, "area": a}
                 for pi, g, a in zip(p, gaps, areas, strict=True)]
    return rows


def load_bem_reference() -> list[dict]:
    """The stored BEM rows (see the file header for how they were made)."""
    path = Path(str(resources.files("sealehl") / "data" / BEM_FILE))
    rows = []
    for line in path.read_text(encoding="utf-8").splitlines():
        if not line or line.startswith(("#", "seed")):
            continue
        a = line.split(",")
        rows.append({"seed": int(a[0]), "n": int(a[1]), "pressure": float(a[2]),
                     "mean_gap": float(a[3]), "area": float(a[4])})
    return rows


def persson_vs_bem(rows: list[dict], gamma: float = persson.DEFAULT_GAMMA,
                   form: str = "corrected") -> list[dict]:
    """Add Persson's separation and area (from each surface's own spectrum) to BEM rows."""
    s = BEM_SETUP
    out = []
    spectra: dict[tuple[int, int], psd.PSD] = {}
    for r in rows:
        key = (r["seed"], r["n"])
        if key not in spectra:
            model = bem_model_psd(r["n"])
            h = surfaces.synthesize_surface(model, r["n"], s["size"], r["seed"])
            spectra[key] = realized_psd(h, s["size"], model.q0, model.q1)
        real = spectra[key]
        u = float(persson.mean_separation(real, r["pressure"], s["E_star"], gamma, form)[0])
        a = float(persson.area_ratio(real, r["pressure"], s["E_star"]))
        out.append({**r, "persson_gap": u, "persson_area": a})
    return out


# --------------------------------------------------------------------------------------------
# Verification cases
# --------------------------------------------------------------------------------------------

GROUND = {"hurst": 0.8, "q0": 1e4, "q_roll_off": 1e5, "q1": 1e8, "rms_height": 0.25e-6}


@verification_case("contact: self-affine spectrum moments")
def spectrum_moments() -> list[Check]:
    """<h²> and <|∇h|²> by quadrature of a finely resampled model vs the closed forms."""
    model = psd.self_affine(**GROUND)
    fine = psd.PSD(np.geomspace(model.q0, model.q1, 4001), model(np.geomspace(model.q0, model.q1,
                                                                              4001)))
    h2, g2 = psd.self_affine_moments(model.meta["C0"], 0.8, 1e4, 1e5, 1e8)
    q = fine.q
    trap = lambda f: float(np.sum(0.5 * (f[1:] + f[:-1]) * np.diff(q)))
    return [
        Check("contact: <h^2> = 2 pi int q C dq", 2 * math.pi * trap(q * fine.C), h2, 1e-4,
              relative=True, description="trapezoid on 4001 log points vs closed form"),
        Check("contact: <|grad h|^2> = 2 pi int q^3 C dq", 2 * math.pi * trap(q**3 * fine.C), g2,
              1e-4, relative=True, description="trapezoid on 4001 log points vs closed form"),
    ]


@verification_case("contact: small-load area and exponential asymptote")
def persson_limits() -> list[Check]:
    """A/A0 → √(8/π) p/(E* ḡ) as p → 0, and −du/d ln p → u0 = √π γ ∫ q² C w dq."""
    model = psd.self_affine(**GROUND)
    E = 10e6
    t = persson.contact_table(model, E)
    p_small = t.pressure[-1]
    a_lin = math.sqrt(8 / math.pi) * p_small / (E * model.rms_slope)
    slope = -(t.separation[-1] - t.separation[-2]) / math.log(t.pressure[-1] / t.pressure[-2])
    return [
        Check("contact: A/A0 = sqrt(8/pi) p/(E* g) at small load", float(t.area[-1]), a_lin, 1e-6,
              relative=True, description=f"p = {p_small:.3g} Pa, E* = 10 MPa"),
        Check("contact: p ~ exp(-u/u0) at large separation", slope, t.u0, 1e-3, relative=True,
              description="last table interval vs u0 = sqrt(pi) gamma int q^2 C w dq"),
    ]


@verification_case("contact: synthesized surface spectrum")
def synthesized_spectrum() -> Check:
    """A 512² surface from :func:`synthesize_surface`: its spectrum, computed back, vs the model.

    Per Fourier mode the ratio C_est/C_model is exponentially distributed with mean 1 (a
    Gaussian surface), so its mean over a bin of N modes scatters by 1/√N. Bins of ≥ 200 modes
    (scatter ≤ 0.07) must lie within 0.25 (3.5 σ) of 1.
    """
    n, size = 512, 1.0
    model = bem_model_psd(n)
    h = surfaces.synthesize_surface(model, n, size, seed=3)
    hq = np.fft.fft2(h) / n**2
    k = 2 * math.pi * np.fft.fftfreq(n, size / n)
    Q = np.hypot(k[:, None], k[None, :])
    inside = (Q >= model.q0) & (Q <= model.q1)
    ratio = (size / (2 * math.pi)) ** 2 * np.abs(hq[inside]) ** 2 / model(Q[inside])
    q_bin, r_bin = surfaces._log_bins(Q[inside], ratio, model.q0, model.q1 * 1.0001, 10,
                                 min_count=200)
    dev = np.abs(r_bin - 1.0)
    return Check("contact: spectrum of a synthesized surface", float(dev.max()), 0.0, 0.25,
                 description=f"max |C_est/C_model - 1| over {len(dev)} bins of >= 200 modes "
                             f"(q = {q_bin[0]:.3g}..{q_bin[-1]:.3g} 1/m)")


@verification_case("contact: Persson separation vs FFT-BEM")
def separation_vs_bem() -> list[Check]:
    """Mean separation, γ-corrected Persson vs exact BEM, at A/A0 ≈ 0.01–0.1 (two surfaces)."""
    rows = persson_vs_bem(load_bem_reference())
    err = np.array([r["persson_gap"] / r["mean_gap"] - 1.0 for r in rows])
    paper = persson_vs_bem(load_bem_reference(), form="paper")
    err_paper = np.array([r["persson_gap"] / r["mean_gap"] - 1.0 for r in paper])
    return [
        Check("contact: Persson (corrected) separation vs BEM", float(np.abs(err).max()), 0.0,
              0.15, description=f"max |u_P/u_BEM - 1| over {len(rows)} loads; errors "
                                f"{', '.join(f'{e:+.3f}' for e in err)}"),
        Check("contact: paper Eq. 12 separation falls short of BEM", float(err_paper.max()),
              -0.15, 0.0, passed=bool(np.all(err_paper < -0.15)),
              description="max u_P/u_BEM - 1 must stay below -0.15: the constant-gamma form "
                          "is 28-53 % low on these surfaces (DESIGN.md §6 saw 28-65 %), the "
                          "reason the corrected form is the default"),
    ]


@verification_case("contact: Persson area deficit vs FFT-BEM")
def area_vs_bem() -> Check:
    """Persson's A/A0 is known to fall 25–35 % below exact BEM at small contact."""
    rows = persson_vs_bem(load_bem_reference())
    ratio = np.array([r["persson_area"] / r["area"] for r in rows])
    return Check("contact: Persson A/A0 / BEM A/A0 (mean)", float(ratio.mean()), 0.7, 0.1,
                 description=f"ratios {', '.join(f'{x:.3f}' for x in ratio)}; expected "
                             "0.6-0.8 (BEM with 8 points per shortest wavelength)")


def friction_peak_prediction(tau: float) -> float:
    """a* = q v τ maximising ∫_0^{π/2} cos φ Im E(q v cos φ) dφ for one Maxwell term
    (full contact, narrow band): a* ≈ 1.27, the loss peak ωτ = 1 reached near cos φ ≈ 0.8."""
    from scipy.optimize import minimize_scalar

    phi, w = np.polynomial.legendre.leggauss(200)
    phi = 0.25 * math.pi * (phi + 1)
    w = 0.25 * math.pi * w

    def f(loga):
        x = 10**loga * np.cos(phi)
        return -np.sum(w * np.cos(phi) * x / (1 + x * x))

    return 10 ** minimize_scalar(f, bounds=(-1, 1.5), method="bounded").x / tau


def friction_peak_velocity(tau: float = 1e-3, q_c: float = 1e5) -> tuple[float, float]:
    """(v at the μ maximum, predicted v*) for a narrow-band spectrum around q_c, 1 Maxwell term."""
    from scipy.optimize import minimize_scalar

    narrow = psd.self_affine(0.8, q_c, q_c * 1.0001, q_c * 1.01, rms_height=1e-9)
    E = rubber_friction.prony_modulus(3e6, [300e6], [tau])

    def neg_mu(logv):
        return -float(rubber_friction.friction_coefficient(narrow, [10**logv], 10e6, E)[0])

    v_peak = 10 ** minimize_scalar(neg_mu, bounds=(-4, 2), method="bounded",
                                   options={"xatol": 1e-4}).x
    q_mean = q_c * 1.005
    return v_peak, friction_peak_prediction(tau) / q_mean


@verification_case("contact: rubber friction peak at the loss peak")
def friction_peak() -> Check:
    v_peak, v_star = friction_peak_velocity()
    return Check("contact: mu(v) maximum at q v matching the loss peak", v_peak, v_star, 0.02,
                 relative=True, description="narrow-band spectrum, full contact, one Maxwell "
                                            "term (tau = 1 ms): v_peak vs the quadrature optimum")


def _write_reference(path: Path, rows: list[dict]) -> None:
    import tamaas

    s = BEM_SETUP
    head = (
        f"# FFT-BEM reference for Persson's contact curves (sealehl.validation.contact).\n"
        f"# tamaas {tamaas.__version__} PolonskyKeerRey, tolerance 1e-10; rigid periodic surface"
        f" from synthesize_surface(seed) on an elastic half-space E* = {s['E_star']}.\n"
        f"# Surface: unit box, self-affine H = {s['hurst']}, q0 = {s['q0_modes']}, q_r = "
        f"{s['qr_modes']}, q1 = {s['q1_modes']} (x 2 pi/L), rms height {s['rms_height']};\n"
        f"# mean_gap = mean(displacement - height), area = fraction of points in contact.\n"
        "seed,n,pressure,mean_gap,area\n"
    )
    body = "".join(f"{r['seed']},{r['n']},{r['pressure']:.9e},{r['mean_gap']:.9e},"
                   f"{r['area']:.9e}\n" for r in rows)
    path.write_text(head + body, encoding="utf-8")


if __name__ == "__main__":  # regenerate the stored BEM reference
    target = Path(str(resources.files("sealehl") / "data" / BEM_FILE))
    _write_reference(target, compute_bem_reference())
    print(f"wrote {target}")
