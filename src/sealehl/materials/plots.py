"""Figures of the material fits: stress-strain curves (like paper Fig. 3), master curve (Fig. 4)."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from ..plots.backend import pyplot as _pyplot
from .drivers import MODES


def plot_hyperelastic_fit(stretch, stress, modes, fits, path: Path) -> Path:
    """Nominal stress vs engineering strain: data (markers) and each fitted law (lines).

    ``fits`` are :class:`~sealehl.materials.hyperelastic_fit.HyperelasticFit`; the first is drawn bold.
    Returns the written path.
    """
    from .analytic import nominal_stress_compressible

    plt = _pyplot()
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fig, ax = plt.subplots(figsize=(6.5, 4.5), constrained_layout=True)
    markers = dict(zip(MODES, "osd"))
    for m in MODES:
        sel = modes == m
        if not np.any(sel):
            continue
        ax.plot(stretch[sel] - 1.0, stress[sel] / 1e6, markers[m], mfc="none", color="k",
                label=f"data, {m}")
        grid = np.linspace(min(stretch[sel].min(), 1.0), stretch[sel].max(), 200)
        for k, fit in enumerate(fits):
            mat = fit.material
            P = nominal_stress_compressible(mat.name, mat.params, m, grid)
            ax.plot(grid - 1.0, P / 1e6, "-" if k == 0 else "--", lw=2.0 if k == 0 else 1.0,
                    color=f"C{k}", label=f"{mat.name} ({m})")
    ax.set_xlabel("engineering strain [-]")
    ax.set_ylabel("nominal stress [MPa]")
    ax.set_title("hyperelastic fit (each law with its D1)")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7)
    fig.savefig(path, dpi=120)
    plt.close(fig)
    return path


def plot_prony_fit(frequency_Hz, storage, loss, fit, path: Path) -> Path:
    """Storage and loss modulus vs frequency (log-log): data and the Prony series."""
    plt = _pyplot()
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fig, ax = plt.subplots(figsize=(6.5, 4.5), constrained_layout=True)
    f = np.geomspace(frequency_Hz.min(), frequency_Hz.max(), 400)
    Sf, Lf = fit.moduli(2.0 * np.pi * f)
    ax.loglog(frequency_Hz, storage, "o", mfc="none", color="C0", label="storage (data)")
    ax.loglog(frequency_Hz, loss, "s", mfc="none", color="C3", label="loss (data)")
    ax.loglog(f, Sf, "-", color="C0", label=f"storage, Prony ({fit.tau.size} terms)")
    ax.loglog(f, Lf, "-", color="C3", label="loss, Prony")
    ax.set_xlabel("frequency [Hz]")
    ax.set_ylabel("modulus [Pa]")
    ax.set_title("Prony fit to the master curve")
    ax.grid(alpha=0.3, which="both")
    ax.legend(fontsize=8)
    fig.savefig(path, dpi=120)
    plt.close(fig)
    return path
