"""The numerics that drive the models: one Newton, one integrator family, one step controller.

- :mod:`~sealehl.solver.newton` — Newton's method with two convergence tests (residual norm;
  scaled increment / scaled residual rows) and a backtracking line search
- :mod:`~sealehl.solver.linear` — its linear solvers: SuperLU, MKL pardiso (optional), dense LU
- :mod:`~sealehl.solver.jacobians` — banded Jacobians from colored JVPs
- :mod:`~sealehl.solver.integrators` — generalized-alpha (Chung-Hulbert; the WBZ special case)
- :mod:`~sealehl.solver.stepping` — the step controller and the step rules of the stages
  (motion, rest, mount, static load); :mod:`~sealehl.solver.static` — static load stepping
"""
