"""The seal as a finite-element solid: Q1 plane strain / axisymmetric, F-bar, holder.

The contact forces on the film nodes come from a contact object the caller passes
(:mod:`sealehl.interface`). See docs/solid.md. Typical use::

    from sealehl.interface import RigidContact, RigidRod, default_hard_wall

    model = SolidModel(mesh, material, plane="strain", width=0.04, density=1200.0)
    dofmap = DofMap(mesh.n_nodes, holder=Holder(mesh.node_sets["held"], "force"))
    contact = RigidContact(mesh.node_sets["film"], RigidRod(), default_hard_wall(E, 14e-6),
                           width=0.04)
    system = SolidSystem(model, dofmap, contact=contact)
    steps = sealehl.solver.static.solve_static(system.static_fun(lambda lam: {"normal_force": lam * 31.1}), z0)
"""

from .assembly import SparsePattern, scatter_vector
from .holder import DofMap, Holder
from .model import SolidModel
from .system import NodalContact, SolidSystem

__all__ = [
    "DofMap",
    "Holder",
    "NodalContact",
    "SolidModel",
    "SolidSystem",
    "SparsePattern",
    "scatter_vector",
]
