"""Figures of ``sealehl contact``: the rod spectrum (like paper Fig. 8), the Persson curves
(like Fig. 9) and the rubber friction coefficient. Each function draws into a new matplotlib
figure and returns it (no file I/O)."""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

if TYPE_CHECKING:  # (annotations only: the contact laws import JAX)
    from ..contact.laws import ContactTable
    from ..contact.psd import PSD


def _figure(**kw):
    from matplotlib.figure import Figure

    return Figure(**kw)


def psd_figure(psd: PSD):
    """Log-log C(q) (2D, Persson convention) and C_1D(q) of a line scan across the surface."""
    fig = _figure(figsize=(6.4, 4.2), layout="constrained")
    ax = fig.add_subplot()
    fine = psd.refined(40)
    q1d = np.geomspace(psd.q0 / 10, psd.q1, 200)[:-1]
    _, c1 = fine.one_dimensional(q1d)
    ax.loglog(fine.q, fine.C, "-", lw=2, label=r"$C_{2D}(q)$ [m$^4$]")
    ok = c1 > 0
    ax.loglog(q1d[ok], c1[ok], "--", lw=2, label=r"$C_{1D}(q)$ [m$^3$]")
    ax.set_xlabel(r"wavenumber $q$ [rad/m]")
    ax.set_ylabel("power spectral density")
    ax.set_title(f"rod roughness: {psd.source}\n"
                 f"rms height {psd.rms_height * 1e6:.3g} µm, rms slope {psd.rms_slope:.3g}",
                 fontsize=9)
    ax.grid(True, which="both", alpha=0.3)
    ax.legend()
    return fig


def contact_curves_figure(table: ContactTable, title: str = ""):
    """Solid pressure p_solid(h) (log scale) and real area A/A0(h) against mean separation."""
    fig = _figure(figsize=(6.4, 4.2), layout="constrained")
    ax = fig.add_subplot()
    u = table.separation
    h_max = float(np.interp(np.log(1e-5), np.log(table.area[::-1]), u[::-1]))  # A/A0 = 1e-5
    h = np.linspace(0.0, h_max, 400)
    p = np.asarray(table.pressure_at(h))
    a = np.asarray(table.area_at(h))
    ax.semilogy(h * 1e6, p / 1e6, "C0-", lw=2, label=r"$p_{solid}$")
    ax.set_xlabel(r"mean separation $h$ [µm]")
    ax.set_ylabel(r"solid contact pressure $p_{solid}$ [MPa]", color="C0")
    ax.set_ylim(max(p.min() / 1e6, 1e-6 * p.max() / 1e6), None)
    ax2 = ax.twinx()
    ax2.semilogy(h * 1e6, a, "C3--", lw=2, label=r"$A/A_0$")
    ax2.set_ylabel(r"real contact area ratio $A/A_0$", color="C3")
    ax2.set_ylim(max(a.min(), 1e-6), 1.2)
    ax.grid(True, which="both", alpha=0.3)
    ax.set_title(title or f"Persson ({table.form}, γ = {table.gamma}), E* = "
                 f"{table.E_star / 1e6:.3g} MPa", fontsize=9)
    return fig


def rubber_friction_figure(velocity: np.ndarray, mu: np.ndarray, pressure: float,
                           title: str = ""):
    """Persson's hysteretic friction coefficient μ(v) on a log velocity axis."""
    fig = _figure(figsize=(6.4, 4.2), layout="constrained")
    ax = fig.add_subplot()
    ax.semilogx(velocity, mu, "C2-", lw=2)
    ax.set_xlabel(r"sliding speed $v$ [m/s]")
    ax.set_ylabel(r"viscoelastic friction coefficient $\mu$")
    ax.set_title(title or f"Persson rubber friction at σ0 = {pressure / 1e6:.3g} MPa "
                 "(no flash heating)", fontsize=9)
    ax.grid(True, which="both", alpha=0.3)
    return fig
