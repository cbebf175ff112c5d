"""The static mount of an axisymmetric seal in its gland by interference (docs/gland.md).

The seal is placed in the groove (:func:`~sealehl.models.gland.place_in_gland`) and the rod is
brought from ``delta`` below its radius to its radius: the rod wall's shift
``s_rod(lambda) = -(1 - lambda) delta`` is the load, stepped from lambda = 0 to 1 by
:func:`~sealehl.solver.static.solve_static` (the rod's prescribed radial displacement enters
through Newton's linearised step, as the displaced holder's does). The rod, the groove bottom
and the flanks are frictionless penalty walls (:class:`~sealehl.solid.walls.RigidWalls`, the
smooth rod's C1 hard wall of stiffness 100 E / l_c), each acting on the whole boundary; the rod's
contact pressure is reported on the film zone, and whether the zone holds the whole contact.

With frictionless walls no force but the flanks' has an axial component, so a seal that touches
no flank has a free axial rigid-body motion. One node's axial displacement (the ``anchor``,
nearest the cross-section's centroid) is held; its reaction is the axial force the walls leave
unbalanced, zero to round-off unless the seal is squeezed between both flanks unevenly
(reported as ``anchor_force``).

Reported (:class:`MountedSeal`): the force of each wall on the seal (axial, radial) [N, full
ring], the contact pressure on the rod at the film nodes, the contact set of each wall, and
the hoop force ``2 pi int P_33 dA_0`` [N], which the radial wall forces add up to (axisymmetric
radial equilibrium: the rod's and the groove's radial forces differ by it).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .._jax import jax, jnp
from ..geometry.mesh import Mesh
from ..interface.asperity import hard_wall
from ..materials import small_strain_moduli
from ..materials.hyperelastic import pk1_function
from ..solid.holder import DofMap
from ..solid.model import SolidModel
from ..solid.system import SolidSystem
from ..solid.walls import RigidWalls
from ..solver.static import solve_static
from .gland import Gland, GlandFit, place_in_gland


@dataclass
class MountedSeal:
    """The converged mount. Forces are those of each wall ON the seal, full ring [N]."""

    mesh: Mesh  # the seal as placed (reference configuration)
    fit: GlandFit
    u: np.ndarray  # nodal displacements (N, 2) [m]
    wall_forces: dict[str, tuple[float, float]]  # name -> (F_x, F_r)
    nodal_wall_forces: np.ndarray  # (W, N, 2) [N]
    contact_sets: dict[str, np.ndarray]  # name -> nodes with a positive contact pressure
    rod_x: np.ndarray  # current x of the film nodes [m]
    rod_pressure: np.ndarray  # contact pressure on the rod at the film nodes [Pa]
    anchor: int
    anchor_force: float  # axial reaction at the anchor node [N]
    hoop_force: float  # 2 pi int P_33 dA_0 [N] from the stresses (:func:`hoop_force`)
    load_steps: int
    newton_iterations: int

    @property
    def rod_contact_in_film(self) -> bool:
        """Whether the rod's contact set lies strictly inside the film zone (its end nodes
        open): the film zone then holds the whole contact, as the coupled model needs."""
        film = self.mesh.node_sets["film"]
        inside = np.isin(self.contact_sets["rod"], film[1:-1]).all()
        return bool(inside and len(self.contact_sets["rod"]) > 0)

    @property
    def rod_force(self) -> float:
        """Radial force the seal presses the rod with [N] (positive: inward, on the rod)."""
        return self.wall_forces["rod"][1]

    @property
    def groove_force(self) -> float:
        """Radial force the seal presses the groove bottom with [N] (positive: outward)."""
        return -self.wall_forces["bottom"][1]


class GlandMount:
    """The seal ``mesh`` (as meshed, stress free) mounted in ``gland`` (see module doc).

    ``penalty``: the walls' law p(g) [Pa] (default the C1 hard wall, k = 100 E / l_c,
    onset l_c / 100, l_c the smallest film node spacing); ``fbar``: F-bar elements.
    """

    def __init__(self, mesh: Mesh, material, gland: Gland, *, penalty=None, fbar: bool = True):
        self.gland = gland
        self.mesh, self.fit = place_in_gland(mesh, gland)
        m = self.mesh
        film = np.asarray(m.node_sets["film"])
        l_c = float(np.min(np.diff(m.nodes[film, 0])))
        E = float(small_strain_moduli(material)[2])
        self.penalty = hard_wall(100.0 * E / l_c, 1e-2 * l_c) if penalty is None else penalty
        # every wall on the whole boundary: a rod contact wider than the film zone is still
        # contact (MountedSeal.rod_contact_in_film says whether the film zone holds it)
        self.walls = RigidWalls(m.boundary_edges(), gland.walls(), self.penalty,
                                axisymmetric=True)
        centroid = np.average(m.nodes[m.cells].mean(axis=1), axis=0, weights=m.cell_areas())
        self.anchor = int(np.argmin(np.linalg.norm(m.nodes - centroid, axis=1)))
        self.dofmap = DofMap(m.n_nodes, fixed=[(np.array([self.anchor]), 0)])
        self.solid = SolidModel(m, material, plane="axisymmetric", fbar=fbar)
        self.system = SolidSystem(self.solid, self.dofmap, walls=self.walls)
        self.film = film

    def loads(self, level: float) -> dict:
        """The loads at the mount's level (0: the rod delta below its radius, 1: at it)."""
        return {"wall_shift": self.walls.shifts(rod=-(1.0 - level) * self.fit.interference)}

    def solve(self, *, steps: int = 8, first_step: float | None = None,
              rtol: float = 1e-11) -> MountedSeal:
        """Mount statically (ConvergenceError if the load steps get too small)."""
        z0 = np.zeros(self.dofmap.n_eq)
        st = solve_static(self.system.static_fun(self.loads), z0, steps=steps,
                          first_step=first_step, rtol=rtol)
        return self.result(st[-1].aux, load_steps=len(st),
                           iterations=sum(s.iterations for s in st))

    def result(self, aux, *, load_steps: int = 0, iterations: int = 0) -> MountedSeal:
        """The :class:`MountedSeal` of a converged state's aux (at the full level)."""
        u = np.asarray(aux["u"])
        x = self.mesh.nodes + u
        fw = self.walls.nodal_forces(aux["wall_forces"], self.mesh.n_nodes)
        forces = {name: (float(fw[k, :, 0].sum()), float(fw[k, :, 1].sum()))
                  for k, name in enumerate(self.walls.names)}
        gaps = self.walls.gaps(x, self.walls.shifts())
        pressure = np.asarray(self.penalty(gaps))
        sets = {name: np.flatnonzero(pressure[k] > 0) for k, name in enumerate(self.walls.names)}
        area = self.walls.nodal_areas(x)[0, self.film]
        rod_p = np.where(area > 0, fw[0, self.film, 1] / np.where(area > 0, area, 1.0), 0.0)
        r_full = np.asarray(aux["r_full"]).reshape(-1, 2)
        return MountedSeal(
            mesh=self.mesh, fit=self.fit, u=u, wall_forces=forces, nodal_wall_forces=fw,
            contact_sets=sets, rod_x=x[self.film, 0], rod_pressure=rod_p, anchor=self.anchor,
            anchor_force=float(r_full[self.anchor, 0]), hoop_force=hoop_force(self.solid, u),
            load_steps=load_steps, newton_iterations=iterations)


def hoop_force(solid: SolidModel, u: np.ndarray) -> float:
    """``2 pi int sigma_thth dA = 2 pi int P_33 dA_0`` [N] of an axisymmetric solid at
    displacements u, by the elements' quadrature from the stresses at their points
    (``dA_0 = dV / (2 pi R)``). Radial equilibrium makes the radial boundary forces add up
    to it: exactly (to round-off) for plain Q1, where it is the nodal sum of the radial internal
    forces; with F-bar up to the F-bar term of that sum."""
    pk1 = pk1_function(solid.material)[0]
    F = np.asarray(solid.deformation_gradients(jnp.asarray(u))).reshape(-1, 3, 3)
    P33 = np.asarray(jax.vmap(lambda f: pk1(f, None, 0.0)[0])(jnp.asarray(F)))[:, 2, 2]
    g = solid.geometry
    return float(np.sum(P33 * np.ravel(g.dV) / np.ravel(g.R)))


def mount_in_gland(mesh: Mesh, material, gland: Gland, **solve_options) -> MountedSeal:
    """Place the seal ``mesh`` in ``gland`` and mount it statically (:class:`GlandMount`)."""
    return GlandMount(mesh, material, gland).solve(**solve_options)


__all__ = ["GlandMount", "MountedSeal", "hoop_force", "mount_in_gland"]
