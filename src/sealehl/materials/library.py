"""Bundled material sets. NBR 70: the paper's Mooney-Rivlin plus an ASSUMED Prony series.

Mooney-Rivlin (paper, fitted to the stress-strain data of Fig. 3): C10 = -0.0416 MPa,
C01 = 1.62 MPa, D1 = 0.0257 1/MPa, i.e. G_inf = 2 (C10 + C01) = 3.157 MPa, K = 2/D1 = 77.8 MPa.
These are taken as the long-term (relaxed) response (see :mod:`.viscoelastic`).

The paper shows its DMA master curve (Fig. 4) only as a picture, so the Prony series here is an
assumption, built from a Cole-Cole transition in the shear modulus,

    G*(w) = G_inf + (G_g - G_inf) (i w tau0)^a / (1 + (i w tau0)^a),

with the reasoning (all at the rig's 20 degC):

* **Relaxation strength** G_g / G_inf = 100: rubbery NBR 70 has E ~ 5-10 MPa, glassy polymers
  E_g ~ 1-3 GPa; G_g = 316 MPa gives E_g ~ 0.95 GPa (incompressible).
* **Position**: the glass transition of medium-acrylonitrile NBR lies at Tg ~ -25..-20 degC
  (taken -23 degC), where the structural relaxation time is ~100 s (the usual DSC convention).
  The universal WLF constants (C1 = 17.44, C2 = 51.6 K, referenced to Tg) shift that by
  log10 a_T = -17.44 * 43 / (51.6 + 43) = -7.93 to 20 degC, so tau0 = 100 s * a_T = 1.18 us,
  i.e. the loss peak near 1/(2 pi tau0) ~ 1.3e5 Hz.
* **Breadth** a = 0.6: a broad, filled-rubber transition (loss slope 0.6 per decade below the
  peak); it gives tan(delta) ~ 0.06 at 1 Hz, 0.22 at 10 Hz, 0.59 at 100 Hz, and
  G'(100 Hz) / G_inf ~ 1.8: typical of NBR measured at room temperature.

The series has relaxation times two per decade from 1e-10 s to 1e3 s with non-negative
moduli from :func:`sealehl.materials.prony_fit.fit_prony` (relaxed modulus fixed to G_inf);
it reproduces the Cole-Cole curve within 0.2 % (storage) and 0.7 % (loss) over 1e-2..1e8 Hz.
The table below is that fit rounded to 5 digits (a test re-derives it).

Caveat: the instantaneous (glassy) shear modulus G0 = 316 MPa exceeds the paper's bulk modulus
K = 77.8 MPa (real NBR: K ~ 2 GPa), so the instantaneous Poisson ratio is negative. In the
seal's time steps (>= 1e-4 s) the fast terms are relaxed within a step (their factor
(1 - exp(-dt/tau))/(dt/tau) -> tau/dt) and the effective shear stiffness stays below K; for
faster transients use a smaller D1.
"""

from __future__ import annotations

import numpy as np

from .hyperelastic import make_hyperelastic
from .viscoelastic import Viscoelastic, make_viscoelastic

#: The paper's Mooney-Rivlin constants in SI (C10, C01 in Pa; D1 in 1/Pa).
NBR70_MOONEY_RIVLIN = {"C10": -0.0416e6, "C01": 1.62e6, "D1": 0.0257e-6}

#: The assumed master-curve model: relaxation strength, breadth, tau0 [s].
NBR70_MASTER_CURVE = {
    "strength": 100.0,
    "a": 0.6,
    "tau0": 100.0 * 10.0 ** (-17.44 * 43.0 / (51.6 + 43.0)),
    "Tg_C": -23.0,
    "T_C": 20.0,
}

#: Relaxation times [s] of the bundled series (two per decade).
NBR70_TAU = np.logspace(-10.0, 3.0, 27)

#: Normalized Prony moduli g_i (ABAQUS convention) at NBR70_TAU; 0 where nnls gave no term.
NBR70_G = np.array([
    3.22288e-03, 0.0, 7.35372e-03, 7.83482e-03, 2.25124e-02, 3.96200e-02, 8.78629e-02,
    1.67953e-01, 2.48321e-01, 1.98403e-01, 1.05824e-01, 5.15135e-02, 2.50353e-02, 1.23234e-02,
    6.11524e-03, 3.04701e-03, 1.52545e-03, 7.61111e-04, 3.83420e-04, 1.90082e-04, 9.70611e-05,
    4.70219e-05, 2.50153e-05, 1.12319e-05, 6.82960e-06, 2.24492e-06, 2.46339e-06,
])


def nbr70_long_term_shear_modulus() -> float:
    """G_inf = 2 (C10 + C01) of the paper's Mooney-Rivlin [Pa]."""
    return 2.0 * (NBR70_MOONEY_RIVLIN["C10"] + NBR70_MOONEY_RIVLIN["C01"])


def nbr70_master_curve(frequency_Hz) -> np.ndarray:
    """The ASSUMED complex shear modulus G*(f) [Pa] of NBR 70 at 20 degC (Cole-Cole, above)."""
    p = NBR70_MASTER_CURVE
    G_inf = nbr70_long_term_shear_modulus()
    z = (1j * 2.0 * np.pi * np.asarray(frequency_Hz, dtype=float) * p["tau0"]) ** p["a"]
    return G_inf + (p["strength"] - 1.0) * G_inf * z / (1.0 + z)


def nbr70_prony() -> tuple[np.ndarray, np.ndarray]:
    """(g, tau [s]) of the bundled NBR 70 Prony series (zero terms dropped)."""
    keep = NBR70_G > 0.0
    return NBR70_G[keep].copy(), NBR70_TAU[keep].copy()


def nbr70() -> Viscoelastic:
    """NBR 70: the paper's Mooney-Rivlin (long-term) with the assumed Prony series."""
    base = make_hyperelastic("mooney-rivlin", **NBR70_MOONEY_RIVLIN)
    g, tau = nbr70_prony()
    return make_viscoelastic(base, g, tau, name="nbr70")


#: Prony sets selectable in case files by name (``prony = "nbr70"``).
PRONY_SETS = {"nbr70": nbr70_prony}
