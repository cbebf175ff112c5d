"""The local error estimates of the coupled seal model's time steps (error control).

With ``solver.error_tolerance`` set, the stepper (:class:`sealehl.solver.stepping.TimeSteps`)
asks the model after each converged step for its relative local errors and rejects a step whose
largest one exceeds the tolerance. Two estimates (docs/theory/coupled.md, "Error-controlled
steps"):

- the solid, with inertia: the alpha method's displacement error ``|C| dt^2 (a_{n+1} - a_n)``
  (~dt^3) at the film nodes and the holder: normal displacements (and the holder's) over
  :data:`ERROR_LENGTH`, tangential ones over the film's node spacing. The bulk's DOFs are not
  measured: their unresolved ringing, which the method damps by rho_inf a step, would otherwise
  hold the steps at a fraction of a millisecond (measured on the default case);
- the film with storage: backward Euler's error of the film content theta h,
  ``dt/2 (rate_{n+1} - rate_n)`` (~dt^2), over the content plus :data:`ERROR_LENGTH`.
"""

from __future__ import annotations

import numpy as np

from ..solver.integrators import backward_euler_local_error

#: the length against which the film nodes' normal displacement errors are measured, and the
#: floor under the film content in the film's relative error [m]
ERROR_LENGTH = 1e-6


def displacement_scales(model) -> np.ndarray:
    """Per solid equation of a :class:`~sealehl.models.seal.SealModel`, the length its local
    error is measured against (inf: not measured)."""
    eqs = model.dofmap.node_eqs(model.film_nodes)
    scale = np.full(model.n_eq, np.inf)
    scale[eqs[:, 1][eqs[:, 1] >= 0]] = ERROR_LENGTH
    scale[eqs[:, 0][eqs[:, 0] >= 0]] = model._length_scale
    if model.dofmap.holder_eq >= 0:
        scale[model.dofmap.holder_eq] = ERROR_LENGTH
    return scale


def local_errors(model, old, new) -> list[tuple[float, int]]:
    """``[(relative error, k), ...]`` of a seal model's step from the
    :class:`~sealehl.models.seal.SealState` ``old`` to ``new`` (each error ~ dt^k)."""
    out = []
    dt = new.dt
    if model.integrator is not None:
        e = model.integrator.local_error(new.a, old.a, dt)
        out.append((float(np.max(np.abs(e) / model._error_scale)), 3))
    rate_old = getattr(old, "content_rate", None)  # (None in a checkpoint of an older run)
    if (model.film_params.transient and model.setup.film_enabled and rate_old is not None
            and new.content_rate is not None):
        e = backward_euler_local_error(new.content_rate, rate_old, dt)
        c = np.abs(new.theta * new.profiles["film_thickness"])
        out.append((float(np.max(np.abs(e) / (c + ERROR_LENGTH))), 2))
    return out
