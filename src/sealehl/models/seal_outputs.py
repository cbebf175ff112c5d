"""Post-processing of the coupled seal model: the outputs and profiles of a converged step, and
the VTU fields of a state.

Output names and units: :mod:`sealehl.output_variables` (the ``"seal"`` provider).
"""

from __future__ import annotations

import numpy as np

from .._jax import jax, jnp
from ..interface import gap


def step_outputs(model, prof: dict, solid_aux: dict, inp, fl: np.ndarray, ubar: float,
                 t: float, f_inertia_y: float, x_film: np.ndarray,
                 u: np.ndarray) -> tuple[dict, dict]:
    """(outputs, profiles) of a converged step of ``model`` (a
    :class:`~sealehl.models.seal.SealModel`) at time ``t``: ``prof`` the interface profiles,
    ``solid_aux`` the solid's converged aux, ``fl`` the (p, theta) per film node, ``ubar`` the
    mean seal velocity, ``f_inertia_y`` the inertia force of the y equations, ``x_film`` the
    film-node positions and ``u`` the nodal displacements."""
    fc = np.asarray(solid_aux["contact_force"])
    pc = np.asarray(solid_aux["contact_pressure"])
    A = prof["area"]
    u_rod = float(inp.u_rod)  # mean rod velocity over the step (0 when mounting)
    f_fluid_x = float(np.sum(A * prof["fluid_shear"]))
    f_fluid_y = float(np.sum(A * prof["fluid_pressure"]))
    outputs = {
        "rod_velocity": model.motion.velocity(t),
        "seal_velocity": ubar,
        "relative_velocity": u_rod - ubar,
        "friction_force": float(fc[:, 0].sum()) + f_fluid_x,
        "friction_force_solid": float(fc[:, 0].sum()),
        "friction_force_fluid": f_fluid_x,
        "normal_force_solid": float(fc[:, 1].sum()),
        "normal_force_fluid": f_fluid_y,
        "inertia_force_normal": f_inertia_y,
        "min_film_thickness": float(np.min(prof["film_thickness"])),
        "flow_rate": prof["flow_rate"],
        "flow_rate_inlet": prof["flow_rate_inlet"],
        "stored_volume": prof["stored_volume"],
        "min_fluid_fraction": float(np.min(fl[:, 1])),
        "max_fluid_fraction": float(np.max(fl[:, 1])),
    }
    if model.dofmap.holder is not None:  # (a seal in a gland has none)
        outputs["holder_displacement"] = float(u[model.dofmap.holder.nodes[0], 1])
    h = prof["film_thickness"]
    profiles = {
        "x": prof["x"],
        "film_thickness": h,
        "fluid_pressure": prof["fluid_pressure"],
        "solid_pressure": pc,
        "fluid_shear": prof["fluid_shear"],
        "solid_shear": fc[:, 0] / A,
        # at the asperity gap (the film gap h has the film floor added)
        "contact_area_ratio": (np.asarray(model.area_ratio(gap(jnp.asarray(x_film),
                                                               model.y_rod)))
                               if model.area_ratio is not None else np.zeros_like(h)),
        "fluid_fraction": fl[:, 1],
    }
    return outputs, profiles


def vtu_fields(model, state) -> dict[str, np.ndarray]:
    """Nodal displacement and velocity (N, 2), the mean Cauchy stress per cell (E, 3, 3)
    and the film profiles, with the mesh they live on, for the VTU writer. (Viscoelastic
    rubber: the stress of the long-term law at the current deformation.)"""
    F = np.asarray(model.solid.deformation_gradients(jnp.asarray(state.u)))
    law = getattr(model.solid.material, "base", model.solid.material)
    sigma = np.asarray(jax.vmap(jax.vmap(law.cauchy))(jnp.asarray(F))).mean(axis=1)
    v = np.asarray(model.dofmap.expand(jnp.asarray(state.v), jnp.zeros(2 * model.mesh.n_nodes)))
    film = {k: state.profiles[k] for k in ("fluid_pressure", "solid_pressure", "film_thickness")}
    return {"u": state.u, "velocity": v, "stress": sigma, "film": film, "mesh": model.mesh}
