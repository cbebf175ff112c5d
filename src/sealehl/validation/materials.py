"""Verification of the rubber material library against closed forms and exact solutions."""

from __future__ import annotations

import numpy as np

from . import Check, verification_case

PAPER = {"C10": -0.0416e6, "C01": 1.62e6, "D1": 0.0257e-6}


def _paper_law():
    from ..materials import make_hyperelastic

    return make_hyperelastic("mooney-rivlin", **PAPER)


def _two_term():
    """A two-term Prony series on the paper's law (g = 0.3, 0.25; tau = 0.05, 0.5 s)."""
    from ..materials import make_viscoelastic

    return make_viscoelastic(_paper_law(), [0.3, 0.25], [0.05, 0.5])


@verification_case("material-closed-form-stress")
def closed_form_stress() -> list[Check]:
    """AD nominal stress of the compressible Mooney-Rivlin = closed form, lateral stress zero."""
    from .._jax import jnp
    from ..materials.analytic import lateral_stretch, principal_kirchhoff
    from ..materials.drivers import deformation

    law = _paper_law()
    out = []
    for mode, lam in (("uniaxial", 2.0), ("biaxial", 1.5), ("planar", 1.8)):
        t = float(lateral_stretch(law.name, law.params, mode, [lam])[0])
        F = deformation(mode, jnp.asarray(lam), jnp.asarray(t))
        tau = principal_kirchhoff(law.name, law.params, *np.diag(np.asarray(F)))
        out.append(Check(
            f"material-closed-form-stress[{mode}]", float(law.pk1(F)[0, 0]),
            float(tau[0][()] / lam), 1e-10, relative=True,
            description=f"paper Mooney-Rivlin, {mode} stretch {lam}: AD P11 vs closed form [Pa]",
        ))
    return out


@verification_case("material-prony-dynamic-moduli")
def prony_dynamic_moduli() -> list[Check]:
    """Small sinusoidal shear at 1 Hz reproduces the Prony G'(w), G''(w) (300 steps/period)."""
    from ..materials.drivers import simple_shear_history

    vis = _two_term()
    omega = 2 * np.pi
    t = np.linspace(0.0, 3.0, 901)
    S12 = simple_shear_history(vis, 1e-4 * np.sin(omega * t), t) / 1e-4
    cols = [np.sin(omega * t), np.cos(omega * t)] + [np.exp(-t / tau) for tau in vis.tau]
    coef, *_ = np.linalg.lstsq(np.stack(cols, axis=1)[1:], S12[1:], rcond=None)
    Gs, Gl = vis.storage_loss_moduli(omega)
    return [
        Check("material-prony-dynamic-moduli[storage]", float(coef[0]), float(Gs), 2e-4,
              relative=True, description="G'(1 Hz) from the time-stepped update vs Prony [Pa]"),
        Check("material-prony-dynamic-moduli[loss]", float(coef[1]), float(Gl), 2e-4,
              relative=True, description="G''(1 Hz) from the time-stepped update vs Prony [Pa]"),
    ]


@verification_case("material-relaxation")
def relaxation() -> Check:
    """Ramp-and-hold shear: stress = exact Prony convolution of the relaxation modulus."""
    from scipy.integrate import quad

    from ..materials.drivers import simple_shear_history

    vis = _two_term()
    t_r, g0 = 0.01, 1e-4
    t = np.concatenate([np.linspace(0.0, t_r, 11), t_r + np.geomspace(1e-3, 2.0, 40)])
    S12 = simple_shear_history(vis, g0 * np.minimum(t / t_r, 1.0), t)
    k = int(np.searchsorted(t, 0.3))
    ref = g0 / t_r * quad(lambda s: float(vis.relaxation_modulus(t[k] - s)), 0.0, t_r,
                          epsabs=0, epsrel=1e-12)[0]
    return Check("material-relaxation", float(S12[k]), ref, 1e-7, relative=True,
                 description=f"shear stress at t = {t[k]:.3g} s after a 10 ms ramp [Pa]")


@verification_case("material-viscoelastic-dt-order")
def dt_order() -> Check:
    """Observed time-step order of the exponential recurrence at large strain (expected 2)."""
    from .._jax import jax, jnp

    vis = _two_term()
    base = vis.base
    T = 1.0

    def lam_of(t):
        return 1.0 + 0.6 * np.sin(np.pi * min(t, T) / (2 * T)) ** 2

    def F_of(lam):
        return jnp.diag(jnp.stack([lam, lam**-0.5, lam**-0.5]))

    step = jax.jit(vis.pk2_update)

    def run(n):
        state = jax.tree_util.tree_map(lambda a: a[0], vis.init_state(1))
        for k in range(1, 2 * n + 1):
            S, state = step(F_of(jnp.asarray(lam_of(k * T / n))), state, T / n)
        return float(S[0, 0])

    # exact: S = S_inf(F) + sum beta_i int exp(-(t - s)/tau_i) dS_iso/ds ds (Gauss-Legendre)
    def S_iso(lam):
        F = F_of(lam)
        return base.pk2_iso(F.T @ F)

    x, w = np.polynomial.legendre.leggauss(200)
    s, ws = 0.5 * T * (x + 1.0), 0.5 * T * w
    lam = 1.0 + 0.6 * np.sin(np.pi * s / (2 * T)) ** 2
    dlam = 0.6 * np.pi / T * np.sin(np.pi * s / (2 * T)) * np.cos(np.pi * s / (2 * T))
    rate = jax.jit(jax.vmap(lambda a, b: jax.jvp(S_iso, (a,), (b,))[1]))
    dS = np.asarray(rate(jnp.asarray(lam), jnp.asarray(dlam)))[:, 0, 0]
    ref = float(base.pk2(F_of(jnp.asarray(1.6)))[0, 0]) + sum(
        beta * np.sum(ws * np.exp(-(2 * T - s) / tau) * dS) for beta, tau in zip(vis.beta, vis.tau)
    )
    e = [abs(run(n) - ref) for n in (16, 32, 64)]
    order = float(np.log2(e[1] / e[2]))
    return Check("material-viscoelastic-dt-order", order, 2.0, 0.2,
                 description="observed order, stretch 1 -> 1.6 then hold, 32 vs 64 steps")


@verification_case("material-fit-recovery")
def fit_recovery() -> list[Check]:
    """Compressible Mooney-Rivlin fit to exact synthetic 3-mode data returns the constants."""
    from ..materials.analytic import nominal_stress_compressible
    from ..materials.hyperelastic_fit import fit_hyperelastic

    lam, P, modes = [], [], []
    for m, l in (("uniaxial", np.linspace(0.7, 2.0, 14)), ("biaxial", np.linspace(1.05, 1.5, 8)),
                 ("planar", np.linspace(1.05, 1.8, 8))):
        lam.append(l)
        P.append(nominal_stress_compressible("mooney-rivlin", PAPER, m, l))
        modes += [m] * l.size
    fit = fit_hyperelastic(np.concatenate(lam), np.concatenate(P), np.array(modes),
                           D1=PAPER["D1"])
    G = 2 * (PAPER["C10"] + PAPER["C01"])
    return [
        Check(f"material-fit-recovery[{k}]", fit.material.params[k], PAPER[k], 1e-8 * G,
              description=f"fitted {k} vs generating value [Pa] (tolerance 1e-8 G)")
        for k in ("C10", "C01")
    ]


@verification_case("material-drucker-limit")
def drucker_limit() -> Check:
    """Equibiaxial Drucker limit of the paper's law: AD bisection vs a finite-difference root."""
    from scipy.optimize import brentq

    from ..materials.drucker import drucker_stability

    def fd_min_eig(lam, h=1e-4):
        def w(e):
            ls = np.exp([e[0], e[1], -e[0] - e[1]])
            return PAPER["C10"] * (np.sum(ls**2) - 3) + PAPER["C01"] * (np.sum(ls**-2.0) - 3)

        x = np.log([lam, lam])
        H = np.empty((2, 2))
        for i in range(2):
            for j in range(2):
                di, dj = np.eye(2)[i] * h, np.eye(2)[j] * h
                H[i, j] = (w(x + di + dj) - w(x + di - dj) - w(x - di + dj) + w(x - di - dj)) / (
                    4 * h * h)
        return np.linalg.eigvalsh(H)[0]

    hi = drucker_stability(_paper_law())["biaxial"][1]
    ref = brentq(fd_min_eig, 1.5, 4.0, xtol=1e-12)
    return Check("material-drucker-limit", hi, ref, 1e-5, relative=True,
                 description="largest Drucker-stable equibiaxial stretch of the paper's "
                 "Mooney-Rivlin (C10 < 0)")


@verification_case("material-prony-fit")
def prony_fit() -> Check:
    """nnls Prony fit of a master curve made from a known on-grid series returns its moduli."""
    from ..materials.prony_fit import fit_prony, prony_moduli

    tau = np.logspace(-6, 2, 9)
    E = np.array([5, 20, 40, 30, 10, 4, 2, 1, 0.5]) * 1e6
    f = np.logspace(-3, 6, 60)
    Es, El = prony_moduli(5e6, E, tau, 2 * np.pi * f)
    fit = fit_prony(f, Es, El, tau=tau)
    err = float(np.max(np.abs(fit.E / E - 1.0)))
    return Check("material-prony-fit", err, 0.0, 1e-8,
                 description="max relative error of the recovered Prony moduli")
