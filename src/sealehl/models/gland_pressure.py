"""The sealed pressure on a seal mounted in its gland (static; docs/gland.md, "Sealed pressure").

From the mount (:class:`~sealehl.models.gland_mount.GlandMount`), the seal is moved axially onto
the outlet (atmospheric-side) flank — a rigid translation, which the frictionless rod and
groove bottom do not resist — and the anchor is released: the outlet flank now holds the seal
axially. The sealed pressure p is then ramped onto the **wetted boundary** on the pressure side
(:func:`wetted_edges`): the free surface between the rod contact and the groove contact on the
x-min side, and on into each contact as far as its contact pressure stays below p (pressure
penetration: the oil enters where the seal is not pressed harder than the oil presses) — a
follower pressure (:func:`~sealehl.solid.loads.edge_pressure_force`, current geometry). Which
edges are wetted depends on the contact, so at each pressure level the solve is repeated with
the wetted set of its own solution until the set no longer changes (a fixed point). (Stopping
at the first contact node instead made a free edge beside the contact flip between wetted and
dry: the pressure pushes it onto the rod, and then it is no longer wetted.) The film will take p as its pressure-side edge pressure
(``FilmParameters.p_inlet``) once the coupled run in a gland exists; atmospheric (0) is the
other side.

Exact checks of the discrete load (tested): the axial force of a follower pressure on a chain of
edges telescopes to ``p pi (r_end^2 - r_start^2)`` of its end radii, and the outlet flank's
axial force balances it.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .._jax import jnp
from ..errors import CaseError, ConvergenceError, SimulationError
from ..solid.holder import DofMap
from ..solid.loads import edge_pressure_blocks
from ..solid.system import SolidSystem
from ..solver.linear import SparseLU
from ..solver.newton import ResidualNorm, newton
from .gland_mount import GlandMount, MountedSeal


def boundary_loop(edges: np.ndarray) -> np.ndarray:
    """The boundary edges (M, 2) of one closed loop, ordered so that each edge starts where
    the last one ended (the body on the left, counter-clockwise)."""
    nxt = {int(a): k for k, (a, _) in enumerate(edges)}
    order = [0]
    for _ in range(len(edges) - 1):
        order.append(nxt[int(edges[order[-1], 1])])
    if int(edges[order[-1], 1]) != int(edges[0, 0]) or len(set(order)) != len(edges):
        raise CaseError("gland: the seal's boundary is not one closed loop (a cross-section "
                        "with a hole or in pieces); the sealed pressure needs one piece")
    return edges[np.array(order)]


def wetted_edges(loop: np.ndarray, contact_pressure: np.ndarray, p: float,
                 x: np.ndarray) -> np.ndarray:
    """Bool mask over ``loop``: the edges the sealed pressure ``p`` reaches (pressure
    penetration). From the seal's x-min node that no wall presses (the pressure side), both
    ways round the boundary, up to the first node whose contact pressure (any wall, (N,))
    reaches p: the oil enters a contact wherever the contact pressure is below its own.
    SimulationError if no node is free, or the oil reaches round the seal (it leaks)."""
    free = np.flatnonzero(contact_pressure <= 0)
    if len(free) == 0:
        raise SimulationError("no free boundary on the pressure side: the seal fills the "
                              "groove, and the sealed pressure has nowhere to act")
    seed = int(free[np.argmin(x[free, 0])])
    starts = {int(a): k for k, (a, _) in enumerate(loop)}
    ends = {int(b): k for k, (_, b) in enumerate(loop)}
    wet = np.zeros(len(loop), bool)
    for forward in (True, False):
        node = seed
        for _ in range(len(loop)):
            k = starts[node] if forward else ends[node]
            if wet[k]:
                raise SimulationError(
                    f"the sealed pressure ({p:.4g} Pa) reaches round the whole seal: no "
                    "contact presses it on the rod and the groove as hard, so it leaks")
            wet[k] = True
            node = int(loop[k, 1] if forward else loop[k, 0])
            if contact_pressure[node] >= p:
                break
    return wet


@dataclass
class PressurisedSeal:
    """The seal at the sealed pressure: the :class:`MountedSeal` fields at that state (the
    anchor's reaction 0: released), with the pressure, the wetted edges and their force."""

    mounted: MountedSeal
    pressure: float  # sealed pressure [Pa]
    wetted: np.ndarray  # (K, 2) the wetted edges
    pressure_force: tuple[float, float]  # (axial, radial) force of the pressure on the seal [N]
    wetted_radii: tuple[float, float]  # current radii of the wetted chain's ends [m]
    levels: int
    newton_iterations: int


class GlandPressure:
    """Ramp the sealed ``pressure`` [Pa] onto a seal mounted by ``mount`` (see module doc)."""

    def __init__(self, mount: GlandMount, pressure: float):
        self.mount = mount
        self.pressure = float(pressure)
        m = mount.mesh
        self.loop = boundary_loop(m.boundary_edges())
        self.dofmap = DofMap(m.n_nodes)  # the anchor released: the outlet flank holds the seal
        self.system = SolidSystem(mount.solid, self.dofmap, walls=mount.walls,
                                  pressure_edges=self.loop)

    def on_outlet_flank(self, mounted: MountedSeal) -> np.ndarray:
        """Displacements of the mounted seal translated axially until its nodes nearest the
        outlet flank sit in the flank's penalty onset (the flank then has contact stiffness)."""
        w = self.mount.walls
        k = w.index("outlet_flank")
        x = mounted.mesh.nodes + mounted.u
        gap = w.gaps(x, w.shifts())[k]
        u = mounted.u.copy()
        u[:, 0] += gap.min() + 0.5 * self._onset()
        return u

    def _onset(self) -> float:
        # the hard wall's onset length l = l_c / 100 (the default law), from the film spacing
        film = self.mount.film
        return 1e-2 * float(np.min(np.diff(self.mount.mesh.nodes[film, 0])))

    def _wet(self, u, level: float) -> np.ndarray:
        """The wetted edges at displacements u and that ``level`` of the pressure:
        :func:`wetted_edges` with each node's contact pressure (:func:`contact_pressure`)."""
        x = self.mount.mesh.nodes + u
        pc = contact_pressure(self.mount.walls, self.mount.penalty, x)
        return wetted_edges(self.loop, pc, level * self.pressure, x)

    def loads(self, level: float, wet: np.ndarray) -> dict:
        return {"pressure": level * self.pressure * wet.astype(float),
                "wall_shift": self.mount.walls.shifts()}

    def solve(self, mounted: MountedSeal, *, levels: int = 8, rtol: float = 1e-11,
              max_sweeps: int = 8, min_step: float = 1e-4) -> PressurisedSeal:
        """Ramp the pressure from the mounted state in ``levels`` equal steps (a failed step
        is halved, down to ``min_step`` of the pressure; ConvergenceError below it)."""
        dm = self.dofmap
        u = self.on_outlet_flank(mounted)
        z = dm.restrict(u)
        wet = self._wet(u, 1.0 / levels)
        its = 0
        test = ResidualNorm(rtol=rtol)
        z_prev, level, step = None, 0.0, 1.0 / levels
        while level < 1.0:
            target = min(1.0, level + step)
            z0 = z if z_prev is None else z + (z - z_prev[0]) * (target - level) / z_prev[1]
            out = self._level(target, z0, wet, test, max_sweeps)
            if isinstance(out, str):
                step *= 0.5
                if step < min_step:
                    raise ConvergenceError(
                        f"sealed pressure at {target * self.pressure:.4g} Pa: {out} (the "
                        "frictionless seal can lose its stiffness where a coarse boundary "
                        "mesh meets the groove: docs/gland.md, 'Range')")
                continue
            res, wet, n = out
            its += n
            z_prev, z, level = (z, target - level), res.z, target
        aux = res.aux
        mounted_p = self.mount.result(aux, load_steps=levels, iterations=its)
        mounted_p.anchor_force = 0.0
        x = self.mount.mesh.nodes + np.asarray(aux["u"])
        chain = self.loop[wet]
        nodes, counts = np.unique(chain, return_counts=True)
        ends = tuple(sorted(float(x[i, 1]) for i in nodes[counts == 1]))  # the chain's two ends
        return PressurisedSeal(mounted=mounted_p, pressure=self.pressure, wetted=chain,
                               pressure_force=pressure_force(x[chain], self.pressure),
                               wetted_radii=ends, levels=levels, newton_iterations=its)

    def _level(self, level, z0, wet, test, max_sweeps):
        """(Newton result, wetted edges, iterations) at ``level``, the wetted set made
        consistent with its solution; or why not (a text)."""
        its = 0
        for _ in range(max_sweeps):
            res = newton(lambda v, wt=wet: self.system(v, self.loads(level, wt)), z0,
                         test=test, linear=SparseLU())
            its += res.iterations
            if not res.converged:
                return "Newton did not converge"
            new = self._wet(np.asarray(res.aux["u"]), level)
            if np.array_equal(new, wet):
                return res, wet, its
            wet, z0 = new, res.z
        return f"the wetted boundary did not settle in {max_sweeps} passes"


def contact_pressure(walls, penalty, x: np.ndarray) -> np.ndarray:
    """Contact pressure [Pa] of every node (N,): the largest of the walls' penalty pressures
    p(g) at the current positions x (N, 2) (zero where no wall touches)."""
    g = walls.gaps(x, walls.shifts())
    return np.asarray(penalty(g)).max(axis=0)


def pressure_force(x_edges: np.ndarray, p: float) -> tuple[float, float]:
    """(axial, radial) force [N] of the follower pressure p [Pa] on the edges at positions
    x_edges (K, 2, 2), full ring: the sum of the solid's own edge loads
    (:func:`~sealehl.solid.loads.edge_pressure_blocks`, axisymmetric)."""
    f, _ = edge_pressure_blocks(jnp.asarray(x_edges), p, axisymmetric=True)
    f = np.asarray(f)
    return float(f[:, 0::2].sum()), float(f[:, 1::2].sum())


__all__ = ["GlandPressure", "PressurisedSeal", "boundary_loop", "contact_pressure", "pressure_force",
           "wetted_edges"]
