"""The film's tractions on the seal (paper Eq. 9): the shear stress and the nodal areas that
carry it, from a film state of :mod:`sealehl.film.reynolds`."""

from __future__ import annotations

from .._jax import jnp
from .reynolds import FilmKinematics, FilmParameters, control_lengths, effective_pressure


def pressure_gradient(p, x):
    """Nodal pressure gradient: central inside, one-sided at the edges [Pa/m]."""
    g_face = jnp.diff(p) / jnp.diff(x)
    inner = (p[2:] - p[:-2]) / (x[2:] - x[:-2])
    return jnp.concatenate([g_face[:1], inner, g_face[-1:]])


def fluid_shear(p, theta, kin: FilmKinematics, params: FilmParameters, v_normal=None):
    """Shear stress of the film on the seal surface along +x (paper Eq. 9) [Pa].

    .. math:: \\tau = \\theta\\,\\eta\\frac{u_{rod} - u_{seal}}{h} - \\frac{h}{2}\\frac{\\partial p}{\\partial x}
              - \\eta \\frac{\\partial v_y}{\\partial x}

    The Couette part is weighted with the fluid fraction θ (only the filled part of a
    cavitated gap carries shear); ``v_normal`` is the seal surface velocity normal to the rod
    (its x-derivative gives the last term; omitted when None). With flow factors whose model
    has stress factors, the Couette and Poiseuille parts are multiplied by φ_c(H) and φ_fp(H)
    (the mean shear stress of Patir & Cheng, J. Lubr. Technol. 101 (1979) 220; H = h/σ).
    """
    p_eff = effective_pressure(p, params)
    if params.flow_factors is None:
        tau = (theta * params.eta * (kin.u_rod - kin.u_seal) / kin.h
               - 0.5 * kin.h * pressure_gradient(p_eff, kin.x))
    else:
        couette, poiseuille = params.flow_factors.shear_stress(
            theta * params.eta * (kin.u_rod - kin.u_seal) / kin.h,
            -0.5 * kin.h * pressure_gradient(p_eff, kin.x), kin.h, params.roughness)
        tau = couette + poiseuille
    if v_normal is not None:
        tau = tau - params.eta * pressure_gradient(v_normal, kin.x)
    return tau


def nodal_areas(x, width):
    """Area carried by each node, :math:`A_i = \\tfrac12 w (x_{i+1} - x_{i-1})` (paper Eq. 3)."""
    return width * control_lengths(x)
