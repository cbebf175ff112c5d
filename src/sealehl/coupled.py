"""The coupled transient EHL seal model: solid + asperity contact + film, one Newton per step.

Unknowns (one vector, one sparse Jacobian, one Newton iteration for everything):

    Z = [ z (solid equations: free nodal DOFs + the holder DOF) | (p_i, theta_i) per film node | ubar ]

Residual rows:

- solid:  M a_{n+1-alpha_m} + f_int(u) - f_contact(u) - f_fluid(u, p, theta, ubar) + N e_holder
  (WBZ-alpha time integration: inertia at n+1-alpha_m, every force at n+1; quasi-static: M = 0);
- film:   the mass balance and complementarity rows of :mod:`sealehl.film.reynolds` on the
  moving film nodes (backward Euler);
- ubar:   the mean seal velocity of paper Eq. 15 (:mod:`sealehl.interface`).

The solid blocks (elements, contact with Coulomb stick/slip) come from
:class:`sealehl.solid.system.SolidSystem`; the film and fluid-force blocks from
:class:`sealehl.interface.FilmInterface`; all derivatives are exact (AD). Derivation in
``docs/theory/coupled.md``.

A run has stages: :meth:`SealModel.initial_state` mounts the seal (quasi-static, the holder force
ramped geometrically to the normal load, rod at rest, no film); :meth:`SealModel.step` then
advances the motion protocol.
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace
from typing import Any

import numpy as np

from ._jax import jax, jnp
from .errors import ConvergenceError
from .film import reynolds as rey
from .interface import FilmInterface, InterfaceConstants, InterfaceInputs, gap, pack
from .protocol import MotionProtocol
from .solid.assembly import SparsePattern
from .solid.holder import DofMap, Holder
from .solid.model import SolidModel
from .solid.rigid_contact import Coulomb, RigidContact, RigidRod
from .solid.system import SolidSystem
from .solver.newton import newton


def wbz_coefficients(rho_inf: float) -> tuple[float, float, float]:
    """(alpha_m, beta, gamma) of the Wood–Bossak–Zienkiewicz alpha method.

    Generalized-alpha with alpha_f = 0: alpha_m = (rho - 1)/(rho + 1), gamma = 1/2 - alpha_m,
    beta = (1 - alpha_m)^2 / 4. Second order, unconditionally stable; rho_inf = 1 is the
    trapezoidal rule (no numerical dissipation), smaller values damp high frequencies.
    """
    if not 0.0 <= rho_inf <= 1.0:
        raise ValueError(f"rho_inf = {rho_inf!r} must be in [0, 1]")
    am = (rho_inf - 1.0) / (rho_inf + 1.0)
    return am, 0.25 * (1.0 - am) ** 2, 0.5 - am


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


class SealModel:
    """The seal on the rod with its film; see the module docstring.

    Parameters
    ----------
    mesh, material
        The cross-section (with "held" and "film" node sets) and the rubber law.
    plane, width, density
        ``"strain"`` (with the out-of-plane ``width``) or ``"axisymmetric"``; rubber density.
    solid_pressure, area_ratio
        Asperity law p_solid(h) [Pa] and A/A0(h) (JAX-differentiable callables).
    friction
        :class:`Coulomb` (stick/slip) or None (frictionless).
    film
        Film constants (:class:`sealehl.film.reynolds.FilmParameters`).
    film_enabled, relative_velocity
        Solve the film; which seal velocity enters the Couette term (interface modes).
    normal_force, squeeze
        Holder load pressing the seal onto the rod [N], or (instead) how far the holder is moved
        toward the rod [m] (displacement control).
    motion
        Rod velocity history.
    rho_inf
        Spectral radius of the WBZ-alpha method, or None for quasi-static motion.
    rod_offset
        The rod surface sits this far below the lowest film node before mounting [m] (so the
        first contact pressure is small); default from the asperity law.
    """

    def __init__(
        self,
        mesh,
        material,
        *,
        plane: str = "strain",
        width: float | None = None,
        density: float = 1250.0,
        solid_pressure,
        area_ratio=None,
        friction: Coulomb | None,
        film: rey.FilmParameters,
        film_enabled: bool = True,
        relative_velocity: str = "contact-mean",
        normal_force: float | None = None,
        squeeze: float | None = None,
        motion: MotionProtocol,
        rho_inf: float | None = 0.8,
        mount_steps: int = 12,
        mount_time: float = 0.1,
        mount_film: bool = True,
        dwell_time: float = 0.0,
        rod_offset: float | None = None,
        tolerance: float = 1e-8,
        max_iterations: int = 25,
        length_scale: float | None = None,
    ) -> None:
        self.mesh = mesh
        self.film_nodes = np.asarray(mesh.node_sets["film"])
        self.n = len(self.film_nodes)
        if (normal_force is None) == (squeeze is None):
            raise ValueError("give exactly one of normal_force or squeeze")
        self.normal_force = float(normal_force) if normal_force is not None else 0.0
        self.squeeze = float(squeeze) if squeeze is not None else None
        self.motion = motion
        self.rho_inf = rho_inf
        self.mount_steps = int(mount_steps)
        self.mount_time = float(mount_time)
        self.dwell_time = float(dwell_time)
        self.tolerance = float(tolerance)
        self.max_iterations = int(max_iterations)
        self.solid_pressure = solid_pressure
        self.area_ratio = area_ratio
        axisym = plane == "axisymmetric"
        self.solid = SolidModel(mesh, material, plane=plane, width=None if axisym else width,
                                density=density)
        X = np.asarray(mesh.nodes)
        y_low = float(X[self.film_nodes, 1].min())
        if rod_offset is None:
            rod_offset = _offset_for_pressure(solid_pressure, 1e-4 * _small_strain_E(material))
        self.y_rod = y_low - rod_offset
        rod = RigidRod(y0=self.y_rod)
        self.contact = RigidContact(self.film_nodes, rod, solid_pressure, friction=friction,
                                    area_law=area_ratio,
                                    axisymmetric=axisym, width=1.0 if width is None else width)
        mode = "force" if self.squeeze is None else "displacement"
        self.dofmap = DofMap(mesh.n_nodes, holder=Holder(mesh.node_sets["held"], mode=mode))
        self.system = SolidSystem(self.solid, self.dofmap, contact=self.contact)
        self.n_eq = self.dofmap.n_eq
        self.n_total = self.n_eq + 2 * self.n + 1
        consts = InterfaceConstants(film=film, mode=relative_velocity, axisymmetric=axisym,
                                    width=1.0 if width is None else float(width),
                                    y_rod=self.y_rod, enabled=film_enabled)
        self.film_params = film
        self.interface = FilmInterface(consts, solid_pressure, self.n)
        self.mount_interface = FilmInterface(consts._replace(enabled=False), solid_pressure,
                                             self.n)
        self._mass = self.system.mass() if rho_inf is not None else None
        self._mount_film = self.interface if mount_film else self.mount_interface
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
                              if length_scale is None else float(length_scale))
        self._X_film = X[self.film_nodes]
        self.verbose = False
        # force scale of the residual rows: the load, or for a squeeze the force that strains the
        # film zone by squeeze/diameter
        extent = float(np.ptp(X[self.film_nodes, 0]))
        height = float(np.ptp(X[:, 1]))
        self._force_scale = (abs(self.normal_force) if self.squeeze is None else
                             _small_strain_E(material) * extent * (1.0 if width is None else width)
                             * self.squeeze / height)
        self._force_scale = max(self._force_scale, 1e-6)

    # ------------------------------------------------------------------ assembly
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
        z = Z[: self.n_eq]
        fl = Z[self.n_eq: -1].reshape(self.n, 2)
        r_s, k_s, aux = self.system.evaluate(z, loads, old.material, dt, old.contact)
        if inertia is not None:
            c0, am, a_new = inertia(z)
            r_s = r_s + self._mass @ ((1.0 - am) * a_new + am * old.a)
            k_s = k_s + ((1.0 - am) * c0) * self._mass.data  # same pattern as the stiffness
        u = np.asarray(aux["u"])
        xy = self._X_film + u[self.film_nodes]
        v = pack(xy, fl[:, 0], fl[:, 1], Z[-1])
        inp = InterfaceInputs(x_old=jnp.asarray(old.x_film), theta_old=jnp.asarray(old.theta),
                              u_rod=float(u_rod), dt=float(dt))
        r_loc, j_loc = interface.jacobian_values(v, inp)
        r = np.concatenate([r_s, np.zeros(2 * self.n + 1)])
        g = self._gidx
        ok = g >= 0
        np.add.at(r, g[ok], r_loc[ok])
        J = self._pattern.csr(self._pattern.assemble_numpy([k_s, j_loc]))
        return r, J, (aux, v, inp)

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

    def _newton(self, fun, Z0, scale, u_rod=0.0):
        try:
            res = newton(fun, Z0, increment_scale=scale,
                         residual_scale=self._residual_scale(u_rod), tolerance=self.tolerance,
                         max_iterations=self.max_iterations, verbose=self.verbose)
        except ConvergenceError as exc:
            raise ConvergenceError(f"coupled {exc}") from None
        return res.z, res.aux, res.iterations

    # ------------------------------------------------------------------ stages
    def initial_state(self) -> SealState:
        """Mount the seal: the holder force ramped geometrically from 1e-4 to 1 of the load (or
        the squeeze linearly) over ``mount_time``, quasi-statically, rod at rest, with the film
        (``mount_film``: oil is squeezed out as the seal is pressed on) or without; then the
        optional dwell."""
        n = self.n
        film = self.film_params
        p0 = np.interp(np.arange(n), [0, n - 1], [film.p_inlet, film.p_outlet])
        state = SealState(
            z=np.zeros(self.n_eq), v=np.zeros(self.n_eq), a=np.zeros(self.n_eq),
            material=self.solid.init_state(), contact=self.contact.init_state(),
            p=p0, theta=np.ones(n), ubar=0.0, x_film=self._X_film.copy(),
        )
        # load levels in (0, 1]: geometric for a force (the contact stiffens fast), linear for
        # a squeeze
        levels = list(np.logspace(-4, 0, self.mount_steps) if self.squeeze is None
                      else np.linspace(0.0, 1.0, self.mount_steps + 1)[1:])
        done = 0.0
        scale = self._increment_scale(0.0)
        while levels:
            force = levels[0]
            dt = self.mount_time * (force - done)
            loads = self._loads(force, 0.0)

            def fun(Z, st=state, dt=dt, loads=loads):
                return self._system(Z, st, dt, loads, self._mount_film, 0.0, None)

            Z0 = self.unknowns(state, ubar=0.0)
            try:
                Z, aux, _its = self._newton(fun, Z0, scale)
            except ConvergenceError as exc:
                if len(levels) > 40 or force - done < 1e-9:
                    load = ("holder force" if self.squeeze is None else "squeeze")
                    raise ConvergenceError(
                        f"mounting failed at {100 * force:.3g} % of the {load} (the last level "
                        f"reached: {100 * done:.3g} %): {exc}") from None
                levels.insert(0, 0.5 * (done + force) if done > 0 else 0.1 * force)
                continue
            levels.pop(0)
            done = force
            state = self._accept(state, Z, aux, 0.0, dt, None, self._mount_film)
        state = replace(state, v=np.zeros(self.n_eq), a=np.zeros(self.n_eq), time=0.0, dt=0.0)
        return self._dwell(state) if self.dwell_time > 0 else state

    def _dwell(self, state: SealState) -> SealState:
        """Hold the load with the rod at rest for ``dwell_time`` (quasi-static): the squeeze film
        drains and viscoelastic rubber relaxes. Steps double while Newton converges easily."""
        t, dt = 0.0, min(self.mount_time / self.mount_steps, self.dwell_time)
        loads = self._loads(1.0, 0.0)
        while t < self.dwell_time * (1 - 1e-12):
            dt = min(dt, self.dwell_time - t)

            def fun(Z, st=state, dt=dt):
                return self._system(Z, st, dt, loads, self._mount_film, 0.0, None)

            Z0 = self.unknowns(state)
            try:
                Z, aux, its = self._newton(fun, Z0, self._increment_scale(0.0))
            except ConvergenceError as exc:
                if dt < 1e-9 * self.dwell_time:
                    raise ConvergenceError(
                        f"the rest before the motion (load.dwell_time) failed at {t:.6g} s of "
                        f"{self.dwell_time:.6g} s: {exc}") from None
                dt *= 0.25
                continue
            state = self._accept(state, Z, aux, 0.0, dt, None, self._mount_film)
            t += dt
            if its <= 6:
                dt *= 2.0
        return replace(state, v=np.zeros(self.n_eq), a=np.zeros(self.n_eq), time=0.0, dt=0.0)

    def step(self, state: SealState, t_old: float, t_new: float) -> tuple[SealState, int]:
        """Advance the motion from t_old to t_new (raises ConvergenceError on failure)."""
        dt = t_new - t_old
        # the rod's mean velocity over the step: the film (backward Euler) and ubar (the nodes'
        # mean velocity over the step, Delta x / Delta t) then see the same time level, so a
        # seal sticking to an accelerating rod has v_rel = 0, not the lag a dt / 2
        u_rod = (self.motion.displacement(t_new) - self.motion.displacement(t_old)) / dt
        loads = self._loads(1.0, self.motion.displacement(t_new))
        inertia = None
        if self.rho_inf is not None:
            am, beta, _gamma = wbz_coefficients(self.rho_inf)
            c0 = 1.0 / (beta * dt * dt)

            def inertia(z, s=state):
                a_new = c0 * (z - s.z - dt * s.v) - (0.5 - beta) / beta * s.a
                return c0, am, a_new

        def fun(Z):
            return self._system(Z, state, dt, loads, self.interface, u_rod, inertia)

        # predictor: extrapolate the last step's velocity, so that nodes sticking to the rod
        # start the iteration where the rod takes them (a stick predictor, as FE contact codes
        # start from the previous contact status)
        z_pred = state.z + dt * state.v + (0.5 * dt * dt * state.a if inertia is not None else 0.0)
        Z0 = self.unknowns(state, z=z_pred)
        Z, aux, its = self._newton(fun, Z0, self._increment_scale(u_rod), u_rod)
        new = self._accept(state, Z, aux, t_new, dt, inertia, self.interface)
        return new, its

    def _accept(self, old: SealState, Z, aux, t, dt, inertia, interface) -> SealState:
        solid_aux, v_loc, inp = aux
        z = Z[: self.n_eq]
        fl = Z[self.n_eq: -1].reshape(self.n, 2)
        if inertia is not None:
            am, _beta, gamma = wbz_coefficients(self.rho_inf)
            _, _, a_new = inertia(z)
            v_new = old.v + dt * ((1.0 - gamma) * old.a + gamma * a_new)
            # the inertia force of the y equations: solid + fluid - this = the holder load
            f_inertia_y = float((self._mass @ ((1.0 - am) * a_new + am * old.a))[self._y_eqs].sum())
        else:
            a_new = np.zeros_like(z)
            v_new = (z - old.z) / dt if dt > 0 else np.zeros_like(z)
            f_inertia_y = 0.0
        u = np.asarray(solid_aux["u"])
        x_film = self._X_film + u[self.film_nodes]
        prof = interface.profiles(v_loc, inp)
        fc = np.asarray(solid_aux["contact_force"])
        pc = np.asarray(solid_aux["contact_pressure"])
        A = prof["area"]
        u_rod = float(inp.u_rod)  # mean rod velocity over the step (0 when mounting)
        ubar = float(Z[-1])
        f_fluid_x = float(np.sum(A * prof["fluid_shear"]))
        f_fluid_y = float(np.sum(A * prof["fluid_pressure"]))
        outputs = {
            "rod_velocity": self.motion.velocity(t),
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
            "holder_displacement": float(u[self.dofmap.holder.nodes[0], 1]),
        }
        h = prof["film_thickness"]
        profiles = {
            "x": prof["x"],
            "film_thickness": h,
            "fluid_pressure": prof["fluid_pressure"],
            "solid_pressure": pc,
            "fluid_shear": prof["fluid_shear"],
            "solid_shear": fc[:, 0] / A,
            # at the asperity gap (the film gap h has the film floor added)
            "contact_area_ratio": (np.asarray(self.area_ratio(gap(jnp.asarray(x_film),
                                                                  self.y_rod)))
                                   if self.area_ratio is not None else np.zeros_like(h)),
            "fluid_fraction": fl[:, 1],
        }
        return SealState(
            z=z, v=v_new, a=a_new, material=solid_aux["state"],
            contact=solid_aux.get("contact_state", old.contact), p=fl[:, 0], theta=fl[:, 1],
            ubar=ubar, x_film=x_film, time=t, dt=dt, outputs=outputs, profiles=profiles, u=u,
        )

    def fields(self, state: SealState) -> dict[str, np.ndarray]:
        """Nodal displacement and velocity (N, 2), the mean Cauchy stress per cell (E, 3, 3)
        and the film profiles, with the mesh they live on, for the VTU writer. (Viscoelastic
        rubber: the stress of the long-term law at the current deformation.)"""
        F = np.asarray(self.solid.deformation_gradients(jnp.asarray(state.u)))
        law = getattr(self.solid.material, "base", self.solid.material)
        sigma = np.asarray(jax.vmap(jax.vmap(law.cauchy))(jnp.asarray(F))).mean(axis=1)
        v = np.asarray(self.dofmap.expand(jnp.asarray(state.v), jnp.zeros(2 * self.mesh.n_nodes)))
        film = {k: state.profiles[k] for k in ("fluid_pressure", "solid_pressure", "film_thickness")}
        return {"u": state.u, "velocity": v, "stress": sigma, "film": film, "mesh": self.mesh}

    # ------------------------------------------------------------------ recorder protocol
    def outputs(self, state: SealState, t: float) -> dict[str, float]:
        return dict(state.outputs)

    def profiles(self, state: SealState, t: float) -> dict[str, np.ndarray]:
        return dict(state.profiles)


def _small_strain_E(material) -> float:
    """Young's modulus at small strain of the rubber law (for the scales of the unknowns)."""
    from .materials import small_strain_moduli

    return float(small_strain_moduli(material)[2])


def _offset_for_pressure(law, p_target: float) -> float:
    """Separation h where the (decreasing) law p(h) equals p_target (negative: a penetration,
    for walls that push only when penetrated)."""
    from .contact.persson import separation_where

    if float(law(jnp.asarray(1e-12))) > p_target:
        return separation_where(lambda h: float(law(jnp.asarray(h))) > p_target, 1e-12, 1e-2)
    # a wall with no force across an open gap (smooth rod): start with a small penetration
    lo, hi = -1e-3, 0.0
    for _ in range(100):
        mid = 0.5 * (lo + hi)
        lo, hi = (lo, mid) if float(law(jnp.asarray(mid))) > p_target else (mid, hi)
    return lo
