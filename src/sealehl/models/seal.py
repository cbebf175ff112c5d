"""The coupled transient EHL seal model: solid + asperity contact + film, one Newton per step.

Unknowns (one vector, one sparse Jacobian, one Newton iteration for everything):

    Z = [ z (solid equations: free nodal DOFs + the holder DOF) | (p_i, theta_i) per film node | ubar ]

Residual rows:

- solid:  M a_{n+1-alpha_m} + f_int(u) - f_contact(u) - f_fluid(u, p, theta, ubar) + N e_holder
  (WBZ-alpha time integration, :mod:`sealehl.solver.integrators`: inertia at n+1-alpha_m,
  every force at n+1; quasi-static: M = 0);
- film:   the mass balance and complementarity rows of :mod:`sealehl.film.reynolds` (moving nodes);
- ubar:   the mean seal velocity of paper Eq. 15 (:mod:`sealehl.interface`).

Solid blocks (elements, contact with Coulomb stick/slip): :class:`sealehl.solid.system.SolidSystem`;
film and fluid-force blocks: :class:`sealehl.interface.FilmInterface`; all exact (AD). Newton:
:func:`sealehl.solver.newton.newton` (scaled-increment test, the linear solver of
:class:`~sealehl.models.setup.Numerics`). Derivation in ``docs/theory/coupled.md``. Stages
(:mod:`sealehl.models.stages`): :meth:`SealModel.initial_state` mounts the seal and rests it;
:meth:`SealModel.step` advances the motion. Outputs: :mod:`sealehl.models.seal_outputs`.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np

from .._jax import jnp
from ..errors import ConvergenceError
from ..interface import (
    FilmInterface,
    InterfaceConstants,
    InterfaceInputs,
    RigidContact,
    RigidRod,
    pack,
)
from ..interface.asperity import sliding_speed_coefficients
from ..protocol import Load, MotionProtocol, Mount, Rest
from ..solid.assembly import SparsePattern
from ..solid.holder import DofMap, Holder
from ..solid.model import SolidModel
from ..solid.system import SolidSystem
from ..solver.integrators import GeneralizedAlpha
from ..solver.linear import linear_solver
from ..solver.newton import FactorReuse, ScaledIncrement, newton
from . import seal_errors, seal_outputs, stages
from .air_side import AirSideLayer
from .seal_scales import offset_for_pressure, small_strain_E
from .setup import Numerics, SealSetup


@dataclass
class SealState:
    """Everything the next step needs, plus the converged outputs of this one."""

    z: np.ndarray
    v: np.ndarray
    a: np.ndarray
    material: Any
    contact: dict
    p: np.ndarray
    theta: np.ndarray
    ubar: float
    x_film: np.ndarray  # film-node positions (n, 2)
    time: float = 0.0
    dt: float = 0.0
    outputs: dict = field(default_factory=dict)
    profiles: dict = field(default_factory=dict)
    u: np.ndarray | None = None  # full nodal displacements (N, 2)
    content_rate: np.ndarray | None = None  # d(theta h)/dt of the film nodes over the step
    air_side: np.ndarray | None = None  # the oil outside the x-max edge (AirSideLayer)


class SealModel:
    """The seal on the rod with its film; see the module docstring.

    Parameters
    ----------
    mesh, material
        The cross-section (with "held" and "film" node sets) and the rubber law.
    setup
        The seal's physics (:class:`~sealehl.models.setup.SealSetup`).
    load, motion
        The holder load (:class:`~sealehl.protocol.Load`) and the rod velocity history.
    mount, rest
        The stages before the motion (:class:`~sealehl.protocol.Mount`,
        :class:`~sealehl.protocol.Rest`).
    numerics
        Newton and the linear solver (:class:`~sealehl.models.setup.Numerics`).
    """

    def __init__(self, mesh, material, setup: SealSetup, load: Load, motion: MotionProtocol,
                 *, mount: Mount | None = None, rest: Rest | None = None,
                 numerics: Numerics | None = None) -> None:
        mount = Mount() if mount is None else mount
        rest = Rest() if rest is None else rest
        numerics = Numerics() if numerics is None else numerics
        self.mesh = mesh
        self.setup, self.load, self.motion = setup, load, motion
        self.mount, self.rest, self.numerics = mount, rest, numerics
        self.film_nodes = np.asarray(mesh.node_sets["film"])
        self.n = len(self.film_nodes)
        self.normal_force = float(load.normal_force) if load.normal_force is not None else 0.0
        self.squeeze = float(load.squeeze) if load.squeeze is not None else None
        self.rho_inf = setup.rho_inf
        self.integrator = GeneralizedAlpha.wbz(setup.rho_inf) if setup.rho_inf is not None else None
        self.tolerance = float(numerics.tolerance)
        self.max_iterations = int(numerics.max_iterations)
        self.linear = linear_solver(numerics.linear_solver)
        # factorizations kept across iterations and steps (None: each iterate factorized)
        self.reuse = FactorReuse() if numerics.reuse_factorization else None
        self.solid_pressure = solid_pressure = setup.solid_pressure
        self.area_ratio = setup.area_ratio
        width = setup.width
        axisym = setup.plane == "axisymmetric"
        self.solid = SolidModel(mesh, material, plane=setup.plane,
                                width=None if axisym else width, density=setup.density)
        X = np.asarray(mesh.nodes)
        y_low = float(X[self.film_nodes, 1].min())
        rod_offset = setup.rod_offset
        if rod_offset is None:
            rod_offset = offset_for_pressure(solid_pressure, 1e-4 * small_strain_E(material))
        self.y_rod = y_low - rod_offset
        self.contact = RigidContact(self.film_nodes, RigidRod(y0=self.y_rod), solid_pressure,
                                    friction=setup.friction, area_law=setup.area_ratio,
                                    axisymmetric=axisym, width=1.0 if width is None else width)
        self.dofmap, self.system = self._solid_system()
        self.n_eq = self.dofmap.n_eq
        self.n_total = self.n_eq + 2 * self.n + 1
        film = setup.film
        consts = InterfaceConstants(film=film, mode=setup.relative_velocity, axisymmetric=axisym,
                                    width=1.0 if width is None else float(width),
                                    y_rod=self.y_rod, enabled=setup.film_enabled,
                                    separation=setup.film_gap)
        self.film_params = film
        self.interface = FilmInterface(consts, solid_pressure, self.n)
        self.film_width = self.interface.film_width  # (the plane width or the rod circumference)
        self.air_side = (AirSideLayer(motion, X[self.film_nodes[-1], 0])
                         if setup.film.outlet_supply == "rod" else None)
        self.mount_interface = FilmInterface(consts._replace(enabled=False), solid_pressure,
                                             self.n)
        self._mass = self.system.mass() if self.rho_inf is not None else None
        # the film of the stages: the motion's, or its own (the stationary comparison mounts
        # and rests on the main run's transient film); same unknowns, so the same pattern
        stage = consts
        if setup.stage_film is not None or setup.stage_relative_velocity is not None:
            stage = consts._replace(
                film=film if setup.stage_film is None else setup.stage_film,
                mode=setup.stage_relative_velocity or setup.relative_velocity)
        self.stage_interface = (self.interface if stage == consts
                                else FilmInterface(stage, solid_pressure, self.n))
        self._mount_film = self.stage_interface if mount.film else self.mount_interface
        # local interface variable k -> global unknown (or -1 when constrained)
        eq_xy = self.dofmap.node_eqs(self.film_nodes)  # (n, 2)
        film_eq = self.n_eq + np.arange(2 * self.n).reshape(self.n, 2)
        self._gidx = np.concatenate(
            [np.column_stack([eq_xy, film_eq]).ravel(), [self.n_total - 1]]).astype(np.int64)
        eq_y = self.dofmap.node_eqs(np.arange(mesh.n_nodes))[:, 1]
        self._y_eqs = np.unique(eq_y[eq_y >= 0])  # every equation of a y force, once
        self._pattern = self._coupled_pattern()
        if self._mass is not None and self._mass.nnz != self.system.pattern.nnz:
            raise RuntimeError("the mass matrix must share the stiffness pattern")
        self._length_scale = (float(np.min(np.diff(X[self.film_nodes, 0])))
                              if numerics.length_scale is None else float(numerics.length_scale))
        self._X_film = X[self.film_nodes]
        self._error_scale = seal_errors.displacement_scales(self)
        self.verbose = False
        # force scale of the residual rows: the load, or for a squeeze the force that strains the
        # film zone by squeeze/diameter
        extent = float(np.ptp(X[self.film_nodes, 0]))
        height = float(np.ptp(X[:, 1]))
        self._force_scale = (abs(self.normal_force) if self.squeeze is None else
                             small_strain_E(material) * extent * (1.0 if width is None else width)
                             * self.squeeze / height)
        self._force_scale = max(self._force_scale, 1e-6)

    # ------------------------------------------------------------------ assembly
    def _solid_system(self) -> tuple[DofMap, SolidSystem]:
        """The supports and the solid system: the holder on the "held" nodes, the rod contact
        (a gland's model, :mod:`sealehl.models.gland_run`, has its walls instead)."""
        mode = "force" if self.squeeze is None else "displacement"
        dofmap = DofMap(self.mesh.n_nodes, holder=Holder(self.mesh.node_sets["held"], mode=mode))
        return dofmap, SolidSystem(self.solid, dofmap, contact=self.contact)

    def _loads(self, level: float, s_rod: float) -> dict:
        """Loads at a fraction ``level`` of the mounting load, rod displaced by ``s_rod``."""
        if self.squeeze is None:
            return {"normal_force": level * self.normal_force, "s_rod": s_rod}
        return {"holder_displacement": -level * self.squeeze, "s_rod": s_rod}

    def _increment_scale(self, u_rod: float) -> np.ndarray:
        s = np.empty(self.n_total)
        s[: self.n_eq] = self._length_scale
        s[self.n_eq: -1] = np.tile([self.film_params.p_ref, 1.0], self.n)
        s[-1] = abs(u_rod) + 1e-3
        return s

    def _coupled_pattern(self) -> SparsePattern:
        """The fixed sparsity of the coupled Jacobian: the solid's pattern (elements, contact,
        and the mass, which shares it) and the interface entries mapped to global unknowns
        (entries of constrained variables dropped)."""
        ps = self.system.pattern
        s_rows = np.repeat(np.arange(self.n_eq), np.diff(ps.indptr))
        g = self._gidx
        lr, lc = self.interface.entries
        gr = np.where(lr >= 0, g[np.maximum(lr, 0)], -1)
        gc = np.where(lc >= 0, g[np.maximum(lc, 0)], -1)
        return SparsePattern(self.n_total, [(s_rows[:, None], ps.indices[:, None]),
                                            (gr[:, None], gc[:, None])])

    def _system(self, Z, old: SealState, dt, loads, interface, u_rod, inertia):
        """(r, J, aux) of the coupled system at Z, J deferred: a callable that assembles it
        (the residual alone is ~1/6 of the cost; Newton asks for J only where it factorizes)."""
        z = Z[: self.n_eq]
        fl = Z[self.n_eq: -1].reshape(self.n, 2)
        args = (z, loads, old.material, dt, old.contact)
        r_s, _, aux = self.system.evaluate(*args, tangent=False, new_state=False)
        if inertia is not None:
            c0, am, a_new = inertia(z)
            r_s = r_s + self.integrator.inertia(self._mass, a_new, old.a)
        u = np.asarray(aux["u"])
        xy = self._X_film + u[self.film_nodes]
        v = pack(xy, fl[:, 0], fl[:, 1], Z[-1])
        h_old = None
        sep = self.setup.film_gap
        if sep is not None and sep.speed_dependent and "film_thickness" in old.profiles:
            h_old = jnp.asarray(old.profiles["film_thickness"])  # the gap at its own speeds
        inp = InterfaceInputs(x_old=jnp.asarray(old.x_film), theta_old=jnp.asarray(old.theta),
                              u_rod=float(u_rod), dt=float(dt), h_old=h_old,
                              outlet_reservoir=self._outlet_reservoir(old, u_rod * dt))
        r_loc = interface.residual(v, inp)
        r = np.concatenate([r_s, np.zeros(2 * self.n + 1)])
        g = self._gidx
        ok = g >= 0
        np.add.at(r, g[ok], r_loc[ok])

        def jacobian():
            _, k_s, _ = self.system.evaluate(*args, new_state=False)
            if inertia is not None:
                k_s = k_s + ((1.0 - am) * c0) * self._mass.data  # the stiffness's pattern
            _, j_loc = interface.jacobian_values(v, inp)
            return self._pattern.csr(self._pattern.assemble_numpy([k_s, j_loc]))

        return r, jacobian, (aux, v, inp)

    def _outlet_reservoir(self, old: SealState, travel: float) -> float:
        """The oil outside that can reach the x-max edge in a step of rod travel ``travel``."""
        s = self.motion.displacement(old.time)  # (stages before the motion: time 0)
        return 0.0 if self.air_side is None else self.air_side.reservoir(old.air_side, s, s + travel)

    def unknowns(self, state: SealState, z=None, ubar=None) -> np.ndarray:
        """The Newton unknowns Z of a state (optionally with other solid unknowns or ubar)."""
        return np.concatenate([state.z if z is None else z,
                               np.column_stack([state.p, state.theta]).ravel(),
                               [state.ubar if ubar is None else ubar]])

    def _residual_scale(self, u_rod: float) -> np.ndarray:
        """Row scales: force rows by the load, film mass rows by the Couette flux of a 1 µm film
        per node spacing, complementarity rows 1, the ubar row by the velocity scale."""
        v_ref = abs(u_rod) + 1e-3
        s = np.empty(self.n_total)
        s[: self.n_eq] = self._force_scale
        s[self.n_eq: -1] = np.tile([v_ref * 1e-6 / self._length_scale, 1.0], self.n)
        s[-1] = v_ref
        return s

    def _newton(self, fun, Z0, scale, u_rod=0.0, reuse=None):
        test = ScaledIncrement(increment_scale=scale, residual_scale=self._residual_scale(u_rod),
                               tolerance=self.tolerance)
        try:
            res = newton(fun, Z0, test=test, linear=self.linear, reuse=reuse,
                         max_iterations=self.max_iterations, raise_on_failure=True,
                         verbose=self.verbose)
        except ConvergenceError as exc:
            raise ConvergenceError(f"coupled {exc}") from None
        return res.z, res.aux, res.effort  # (the iterations, chord ones at a fraction)

    # ------------------------------------------------------------------ stages
    def unmounted_state(self) -> SealState:
        """The seal as meshed, above the rod at rest: no load, the film at the linear
        inlet-to-outlet pressure, full of oil."""
        n = self.n
        film = self.film_params
        p0 = np.interp(np.arange(n), [0, n - 1], [film.p_inlet, film.p_outlet])
        return SealState(
            z=np.zeros(self.n_eq), v=np.zeros(self.n_eq), a=np.zeros(self.n_eq),
            material=self.solid.init_state(), contact=self.contact.init_state(),
            p=p0, theta=np.ones(n), ubar=0.0, x_film=self._X_film.copy(),
            air_side=None if self.air_side is None else self.air_side.initial(),
        )

    def hold(self, state: SealState, level: float, dt: float,
             ubar: float | None = None) -> tuple[SealState, int]:
        """A quasi-static step of ``dt`` at ``level`` of the load with the rod at rest (the
        mount's film, or none): the mount and rest stages. ``ubar``: the start of the mean seal
        velocity (default: the state's)."""
        loads = self._loads(level, 0.0)

        def fun(Z):
            return self._system(Z, state, dt, loads, self._mount_film, 0.0, None)

        Z, aux, its = self._newton(fun, self.unknowns(state, ubar=ubar),
                                   self._increment_scale(0.0))
        return self._accept(state, Z, aux, 0.0, dt, None, self._mount_film), its

    def initial_state(self) -> SealState:
        """Mount the seal, then rest it (:func:`sealehl.models.stages.mount_and_rest`)."""
        return stages.mount_and_rest(self, self.unmounted_state())

    def step(self, state: SealState, t_old: float, t_new: float) -> tuple[SealState, int]:
        """Advance the motion from t_old to t_new (raises ConvergenceError on failure)."""
        dt = t_new - t_old
        # the rod's mean velocity over the step: the film (backward Euler) and ubar (the nodes'
        # mean velocity over the step, Delta x / Delta t) then see the same time level, so a
        # seal sticking to an accelerating rod has v_rel = 0, not the lag a dt / 2
        u_rod = (self.motion.displacement(t_new) - self.motion.displacement(t_old)) / dt
        loads = self._loads(1.0, self.motion.displacement(t_new))
        if self.contact.speed_dependent:
            # each node's slip rate over the step, implicit (a speed-dependent asperity law)
            loads["sliding_speed"] = sliding_speed_coefficients(
                self.setup.relative_velocity, u_rod, state.x_film[:, 0], dt)
        inertia = None
        if self.integrator is not None:
            ga = self.integrator
            c0 = 1.0 / (ga.beta * dt * dt)

            def inertia(z, s=state):
                return c0, ga.alpha_m, ga.acceleration(z, s.z, s.v, s.a, dt)

        def fun(Z):
            return self._system(Z, state, dt, loads, self.interface, u_rod, inertia)

        # predictor: extrapolate the last step's velocity, so that nodes sticking to the rod
        # start the iteration where the rod takes them (a stick predictor, as FE contact codes
        # start from the previous contact status)
        z_pred = state.z + dt * state.v + (0.5 * dt * dt * state.a if inertia is not None else 0.0)
        Z0 = self.unknowns(state, z=z_pred)
        # factorizations reused in the motion only (the mount's Jacobians change too fast)
        Z, aux, its = self._newton(fun, Z0, self._increment_scale(u_rod), u_rod, self.reuse)
        new = self._accept(state, Z, aux, t_new, dt, inertia, self.interface)
        return new, its

    def local_errors(self, old: SealState, new: SealState) -> list[tuple[float, int]]:
        """The relative local errors of a step (error control,
        :func:`sealehl.models.seal_errors.local_errors`)."""
        return seal_errors.local_errors(self, old, new)

    def _accept(self, old: SealState, Z, aux, t, dt, inertia, interface) -> SealState:
        solid_aux, v_loc, inp = aux
        z = Z[: self.n_eq]
        fl = Z[self.n_eq: -1].reshape(self.n, 2)
        if inertia is not None:
            _, _, a_new = inertia(z)
            v_new = self.integrator.velocity(a_new, old.v, old.a, dt)
            # the inertia force of the y equations: solid + fluid - this = the holder load
            f_inertia_y = float(self.integrator.inertia(self._mass, a_new, old.a)[self._y_eqs]
                                .sum())
        else:
            a_new = np.zeros_like(z)
            v_new = (z - old.z) / dt if dt > 0 else np.zeros_like(z)
            f_inertia_y = 0.0
        u = np.asarray(solid_aux["u"])
        # (the material's new state: of the converged iterate only, the Newton loop skips it)
        material = self.solid.advance_state(solid_aux["u"], old.material, jnp.float64(dt))
        x_film = self._X_film + u[self.film_nodes]
        film = interface.profiles(v_loc, inp)
        outputs, profiles = seal_outputs.step_outputs(self, film, solid_aux, inp, fl,
                                                      float(Z[-1]), t, f_inertia_y, x_film, u)
        layer = old.air_side
        if layer is not None:  # the step's outflow at the x-max edge onto the rod or meniscus
            s = self.motion.displacement(old.time)
            w = dt / self.film_width
            layer = self.air_side.update(layer, s, s + inp.u_rod * dt, outputs["flow_rate"] * w,
                                         film["outlet_drag"] * w)
            outputs["air_side_oil"] = self.air_side.total(layer) * self.film_width
        rate = None
        if dt > 0 and "film_thickness" in old.profiles and "film_thickness" in profiles:
            rate = (fl[:, 1] * profiles["film_thickness"]
                    - old.theta * old.profiles["film_thickness"]) / dt
        return SealState(
            z=z, v=v_new, a=a_new, material=material,
            contact=solid_aux.get("contact_state", old.contact), p=fl[:, 0], theta=fl[:, 1],
            ubar=float(Z[-1]), x_film=x_film, time=t, dt=dt, outputs=outputs,
            profiles=profiles, u=u, content_rate=rate, air_side=layer,
        )

    # ------------------------------------------------------------------ recorder protocol
    def fields(self, state: SealState) -> dict[str, np.ndarray]:
        """The VTU fields of a state (:func:`sealehl.models.seal_outputs.vtu_fields`)."""
        return seal_outputs.vtu_fields(self, state)

    def outputs(self, state: SealState, t: float) -> dict[str, float]:
        return dict(state.outputs)

    def profiles(self, state: SealState, t: float) -> dict[str, np.ndarray]:
        return dict(state.profiles)
