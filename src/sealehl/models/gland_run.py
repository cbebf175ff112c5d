"""The coupled run of an axisymmetric rod seal in its gland: mount, sealed pressure, strokes
(docs/gland.md, "The coupled run").

:class:`GlandSealModel` is the coupled :class:`~sealehl.models.seal.SealModel` (solid + the
rod's rough contact and friction + the film, one Newton) with the groove in place of the
holder: the groove bottom and the flanks are the frictionless penalty walls of
:class:`~sealehl.solid.walls.RigidWalls` on the whole boundary (and the rod too, as a wall, on
the boundary outside the film zone); the rod under the film zone stays the film-side
:class:`~sealehl.interface.asperity.RigidContact` (asperity law, friction, film). The rod is
fixed at its radius (the film's ``y_rod``); the seal's reference is its placement in the groove
(:func:`~sealehl.models.gland.place_in_gland`: the free ring on the groove bottom, as in the
static mount), so its film nodes start ``delta`` below the rod.

Stages (:meth:`GlandSealModel.initial_state`):

1. the mount: the static mount of :class:`~sealehl.models.gland_mount.GlandMount` (solid only,
   the rod a hard wall too, the levels of ``mount.steps``), then one quasi-static step of
   ``mount.time`` with the rod's own contact (asperity law; friction starting from zero at the
   mounted positions) with the film dry (at rest and p = p_cav everywhere a flooded film is
   degenerate); the axial rigid mode held by a spring on the anchor node's axial displacement
   (residual ``k u_x,anchor``), whose force is the axial force the walls leave unbalanced
   (the static mount's anchor, in a form that keeps the unknowns of the later stages);
2. the seal moved rigidly onto the outlet flank (half-way into its penalty onset), the spring
   released, and the sealed pressure ``p`` ramped in ``pressure_steps`` levels: on the wetted
   pressure-side boundary outside the film zone (a follower pressure, pressure penetration as
   in :mod:`sealehl.models.gland_pressure`, the walk stopping where it reaches the film zone,
   which carries the pressure from there on as the film pressure) and as the film's x-min edge
   pressure (``InterfaceInputs.inlet_level``), each level solved until its wetted set settles,
   on the stages' film (the motion's, full: the clamp, theta = 1; at rest the mass-conserving
   complementarity is degenerate where p = p_cav = p_outlet);
3. the rest (:func:`sealehl.models.stages.rest`) and the motion (``SealModel.step``) at the
   full pressure, on the wetted set of the end of stage 2.
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from typing import Any

import numpy as np

from .._jax import jnp
from ..errors import ConvergenceError
from ..geometry.mesh import Mesh
from ..interface.asperity import hard_wall
from ..interface.fluid import film_gap
from ..protocol import Load
from ..solid.holder import DofMap
from ..solid.system import SolidSystem
from ..solid.walls import RigidWalls
from . import stages
from .gland import Gland, place_in_gland
from .gland_mount import GlandMount, MountedSeal
from .gland_pressure import boundary_loop, contact_pressure, wetted_edges
from .seal import SealModel, SealState
from .seal_scales import small_strain_E

#: The smallest gap the film sees in a gland [m] (:func:`~sealehl.interface.fluid.film_gap`'s
#: floor on Persson's mean separation): the seal's contact pressure there (MPa) takes the
#: separation to 1e-14 m, whose conductance h^3 leaves the film pressure undetermined.
SEPARATION_FLOOR = 1e-9


@dataclass(frozen=True)
class FlooredSeparation:
    """A mean-separation law (``film_gap(h, speed)``, ``open_fraction_of_gap``) whose gap the
    film sees with a floor: ``film_gap(s, floor) = floor softplus(s / floor) + floor``, s + floor
    for s >> floor, 1.7 floor in a sealed contact (as for a smooth rod)."""

    law: Any
    floor: float = SEPARATION_FLOOR

    @property
    def speed_dependent(self) -> bool:
        return self.law.speed_dependent

    def film_gap(self, h, speed):
        return film_gap(self.law.film_gap(h, speed), self.floor)

    def open_fraction_of_gap(self, h, speed):
        return self.law.open_fraction_of_gap(h, speed)


class _AtInletLevel:
    """The film interface with its x-min edge pressure at ``level`` x ``p_inlet``."""

    def __init__(self, interface, level: float) -> None:
        self._interface, self._level = interface, float(level)

    def residual(self, v, inp):
        return self._interface.residual(v, inp._replace(inlet_level=self._level))

    def jacobian_values(self, v, inp):
        return self._interface.jacobian_values(v, inp._replace(inlet_level=self._level))


class GlandSealModel(SealModel):
    """The seal ``mesh`` (as meshed, stress free) in ``gland``, sealing ``pressure`` [Pa] on
    the x-min side, on the rod of the ``setup`` (see the module docstring). ``penalty``: the
    groove walls' law (default the static mount's C1 hard wall, k = 100 E / l_c)."""

    def __init__(self, mesh: Mesh, material, gland: Gland, setup, motion, *, pressure: float,
                 pressure_steps: int = 8, mount=None, rest=None, numerics=None, penalty=None):
        if not pressure > 0:
            raise ValueError(f"pressure = {pressure!r} Pa: the coupled run in a gland needs a "
                             "positive sealed pressure (it holds the seal on the outlet flank)")
        placed, fit = place_in_gland(mesh, gland)
        E = small_strain_E(material)
        self.gland, self.fit = gland, fit
        self.pressure, self.pressure_steps = float(pressure), int(pressure_steps)
        nodes = placed.nodes
        film = np.asarray(placed.node_sets["film"])
        self.l_c = float(np.min(np.diff(nodes[film, 0])))
        self.penalty = hard_wall(100.0 * E / self.l_c, 1e-2 * self.l_c) if penalty is None \
            else penalty
        self.loop = boundary_loop(placed.boundary_edges())
        mask = np.ones((len(self.loop), 4), bool)
        mask[:, 0] = ~np.isin(self.loop, film).all(axis=1)  # the rod wall off the film zone
        self.walls = RigidWalls(self.loop, gland.walls(), self.penalty, mask=mask,
                                axisymmetric=True)
        centroid = np.average(nodes[placed.cells].mean(axis=1), axis=0,
                              weights=placed.cell_areas())
        self.anchor = int(np.argmin(np.linalg.norm(nodes - centroid, axis=1)))
        # the stage: the anchor's spring on (the mount), the pressure's level, the wetted edges
        self.anchored, self.pressure_level = True, 0.0
        self.wet = np.zeros(len(self.loop), bool)
        # the static mount (solid only, the rod a wall too) and the seal it starts from
        self.static = GlandMount(mesh, getattr(material, "base", material), gland,
                                 penalty=self.penalty)
        self.static_mount: MountedSeal | None = None
        # the rod at its radius: the film nodes' lowest point is delta below it, as placed
        # the stages' film: the seal at rest in the oil, full of it (the clamp: theta = 1, the
        # load p_eff = max(p, p_cav)); the mass-conserving film's complementarity stalled Newton
        # at the air-side nodes, where p = p_cav = p_outlet at rest (docs/gland.md)
        stage = (setup.film if setup.stage_film is None else setup.stage_film)._replace(
            mass_conserving=False)
        setup = replace(setup, rod_offset=-fit.interference, stage_film=stage,
                        film_gap=(None if setup.film_gap is None
                                  else FlooredSeparation(setup.film_gap)))
        super().__init__(placed, material, setup,
                         Load(squeeze=fit.interference), motion, mount=mount, rest=rest,
                         numerics=numerics)
        # the force scale of the residual rows: the squeeze's on the whole circumference
        self._force_scale *= 2.0 * np.pi * gland.rod_radius
        # the anchor's spring: about an element's axial stiffness (any positive value holds
        # the mode; its force, the unbalanced axial force, is zero to round-off)
        self._anchor_eq = int(self.dofmap.node_eqs(np.array([self.anchor]))[0, 0])
        self._anchor_k = E * 2.0 * np.pi * float(nodes[self.anchor, 1]) * fit.height
        self.mounted_state: SealState | None = None  # the end of stage 1 and of stage 2
        self.sealed_state: SealState | None = None

    # ------------------------------------------------------------------ assembly
    def _solid_system(self) -> tuple[DofMap, SolidSystem]:
        dofmap = DofMap(self.mesh.n_nodes)  # no supports: the walls and the rod hold the seal
        return dofmap, SolidSystem(self.solid, dofmap, contact=self.contact, walls=self.walls,
                                   pressure_edges=self.loop)

    def _loads(self, level: float, s_rod: float) -> dict:
        return {"wall_shift": self.walls.shifts(),
                "s_rod": s_rod,
                "pressure": self.pressure_level * self.pressure * self.wet.astype(float),
                "anchor": self._anchor_k if self.anchored else 0.0,
                "inlet_level": self.pressure_level}

    def _system(self, Z, old, dt, loads, interface, u_rod, inertia):
        loads = dict(loads)
        k, level = loads.pop("anchor"), loads.pop("inlet_level")
        r, jac, aux = super()._system(Z, old, dt, loads, _AtInletLevel(interface, level),
                                      u_rod, inertia)
        if not k:
            return r, jac, aux
        e = self._anchor_eq
        r = r.copy()
        r[e] += k * Z[e]

        def jacobian():
            J = jac()
            J.data[J.indptr[e] + np.flatnonzero(J.indices[J.indptr[e]:J.indptr[e + 1]] == e)] += k
            return J

        return r, jacobian, aux

    # ------------------------------------------------------------------ stages
    def unmounted_state(self) -> SealState:
        st = super().unmounted_state()
        return replace(st, p=np.zeros(self.n))  # the sealed pressure comes after the mount

    def initial_state(self) -> SealState:
        """Mount (anchored), onto the outlet flank, the sealed pressure, then the rest."""
        self.anchored, self.pressure_level = True, 0.0
        self.wet = np.zeros(len(self.loop), bool)
        st = self.mounted(self.unmounted_state())
        self.mounted_state = st
        st = self.pressurise(self.on_outlet_flank(st))
        self.sealed_state = st
        return stages.rest(self, st) if self.rest.duration > 0 else st

    def mounted(self, state: SealState) -> SealState:
        """Stage 1: the static mount (:class:`~sealehl.models.gland_mount.GlandMount`, its
        levels ``mount.steps``), then one quasi-static step of ``mount.time`` with the rod's
        own contact (asperity law, friction from zero: the stick state starts at the mounted
        positions) and the mount's film, anchored."""
        self.static_mount = m = self.static.solve(steps=int(self.mount.steps))
        u = m.u
        contact = {k: jnp.asarray(u[self.film_nodes, 0]) if k == "slip" else v
                   for k, v in state.contact.items()}
        start = replace(state, z=self.dofmap.restrict(u), u=u, contact=contact,
                        x_film=self._X_film + u[self.film_nodes])
        film, self._mount_film = self._mount_film, self.mount_interface
        try:  # (dry: a flooded film at rest at p = p_cav everywhere is degenerate)
            new, _ = self.hold(start, 1.0, float(self.mount.time), ubar=0.0)
        finally:
            self._mount_film = film
        return replace(new, v=np.zeros(self.n_eq), a=np.zeros(self.n_eq), time=0.0, dt=0.0)

    def on_outlet_flank(self, state: SealState) -> SealState:
        """The state translated axially until the nodes nearest the outlet flank sit half-way
        into its penalty onset (a rigid translation; the rod's stick state moves with it)."""
        x = self.mesh.nodes + state.u
        gap = self.walls.gaps(x, self.walls.shifts())[self.walls.index("outlet_flank")]
        shift = float(gap.min()) + 0.5 * 1e-2 * self.l_c
        u = state.u.copy()
        u[:, 0] += shift
        contact = {k: v + shift if k == "slip" else v for k, v in state.contact.items()}
        profiles = dict(state.profiles)
        if "x" in profiles:
            profiles["x"] = np.asarray(profiles["x"]) + shift
        return replace(state, z=self.dofmap.restrict(u), u=u, contact=contact,
                       x_film=state.x_film + np.array([shift, 0.0]), profiles=profiles)

    def wetted(self, state: SealState, level: float) -> np.ndarray:
        """The wetted edges of :attr:`loop` at ``level`` of the pressure (pressure penetration,
        :func:`~sealehl.models.gland_pressure.wetted_edges`), the walk stopping at the film
        zone: from there on the film carries the sealed pressure."""
        x = self.mesh.nodes + state.u
        pc = contact_pressure(self.walls, self.penalty, x)
        # the film zone: the film's own pressure (dry stages: the rod's asperity pressure)
        pc[self.film_nodes] = (np.inf if self._mount_film is not self.mount_interface
                               else state.profiles["solid_pressure"])
        return wetted_edges(self.loop, pc, level * self.pressure, x)

    def pressurise(self, state: SealState, *, max_sweeps: int = 8,
                   min_step: float = 1e-4) -> SealState:
        """Stage 2: the anchor released, the sealed pressure ramped (a failed level halved,
        down to ``min_step`` of the pressure; ConvergenceError below it)."""
        self.anchored = False
        dt_level = float(self.mount.time) / int(self.mount.steps)
        level, step = 0.0, 1.0 / self.pressure_steps
        self.wet = self.wetted(state, step)
        while level < 1.0:
            target = min(1.0, level + step)
            out = self._level(state, target, dt_level, max_sweeps)
            if isinstance(out, str):
                step *= 0.5
                if step < min_step:
                    self.pressure_level = level
                    raise ConvergenceError(
                        f"sealed pressure at {target * self.pressure:.4g} Pa: {out} (the "
                        "frictionless groove can lose its stiffness where a coarse boundary "
                        "mesh meets it: docs/gland.md, 'Range')")
                continue
            state, level = out, target
        return replace(state, v=np.zeros(self.n_eq), a=np.zeros(self.n_eq), time=0.0, dt=0.0)

    def _level(self, state, level, dt, max_sweeps):
        """The state at ``level`` of the pressure with a wetted set consistent with it, or why
        not (a text)."""
        self.pressure_level = level
        for _ in range(max_sweeps):
            try:
                new, _ = self.hold(state, 1.0, dt)
            except ConvergenceError:
                return "Newton did not converge"
            wet = self.wetted(new, level)
            if np.array_equal(wet, self.wet):
                return new
            self.wet = wet
        return f"the wetted boundary did not settle in {max_sweeps} passes"

    # ------------------------------------------------------------------ reports
    def wall_forces(self, state: SealState) -> dict[str, tuple[float, float]]:
        """Force (F_x, F_r) [N] of each wall on the seal at ``state`` (full ring): the groove
        walls and the rod's wall off the film zone (the rod under the film: the outputs'
        ``normal_force_solid`` and ``normal_force_fluid``)."""
        x = self.mesh.nodes + state.u
        _, _, per_wall = self.walls.blocks(jnp.asarray(x[self.loop]),
                                           jnp.asarray(self.walls.shifts()))
        fw = self.walls.nodal_forces(per_wall, self.mesh.n_nodes)
        return {name: (float(fw[k, :, 0].sum()), float(fw[k, :, 1].sum()))
                for k, name in enumerate(self.walls.names)}

    def anchor_force(self, state: SealState) -> float:
        """The anchor spring's axial force on the seal [N] at a state of the mount (stage 1)."""
        return -self._anchor_k * float(state.z[self._anchor_eq])


__all__ = ["GlandSealModel"]
