"""The rigid-pad model: the film on a prescribed gap over the moving rod (verification, design).

The pad is fixed in x; its gap profile h0(x) is a linear taper, a pocket, a step or a table, and
it either approaches the rod at a constant speed (a squeeze film) or is pressed onto it by a
constant normal force (load control: its rigid normal offset s is one more unknown, closed by
the load balance Σ A_i p_i = W). The rod moves along +x with a prescribed velocity history.
Unknowns per node: pressure and fluid fraction; the film equations are
:mod:`sealehl.film.reynolds`, Newton :func:`sealehl.solver.newton.newton` with the
scaled-increment test. The steady film (``FilmParameters.transient = False``) that Newton
cannot reach from the last state is reached by pseudo-transient continuation
(:meth:`SliderFilm.continuation`, ``docs/theory/film.md``).
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import partial

import numpy as np
import scipy.sparse as sp

from .._jax import jax, jnp
from ..errors import ConvergenceError, SimulationError
from ..film import reynolds as rey
from ..film.shear import fluid_shear, nodal_areas
from ..protocol import MotionProtocol
from ..solver.jacobians import color_seeds, decompress_banded
from ..solver.newton import LineSearch, ScaledIncrement, newton

#: Load control's line search: the film's, but a trial whose gap reaches the rod (a NaN
#: residual) ranks below every other and is halved.
_LOADED_SEARCH = LineSearch(max_halvings=7, nan_is_worst=True)


def gap_profile(
    x: np.ndarray,
    profile: str,
    *,
    length: float,
    h_inlet: float | None = None,
    h_outlet: float | None = None,
    h_land: float | None = None,
    h_pocket: float | None = None,
    pocket_start: float | None = None,
    pocket_end: float | None = None,
    step_position: float | None = None,
    table: tuple[np.ndarray, np.ndarray] | None = None,
) -> np.ndarray:
    """Gap h0(x) [m] of a rigid pad, inlet edge at x = 0.

    At a jump (pocket or step edge) exactly on a node the mean of both sides is used; a
    ``"table"`` profile is ``table = (x_table, h_table)`` (x from 0), linear in between.
    """
    x = np.asarray(x, dtype=float)
    if profile == "taper":
        return h_inlet + (h_outlet - h_inlet) * x / length
    if profile == "step":
        return np.where(
            np.isclose(x, step_position, rtol=0, atol=1e-12 * length),
            0.5 * (h_inlet + h_outlet),
            np.where(x < step_position, h_inlet, h_outlet),
        )
    if profile == "pocket":
        inside = (x > pocket_start) & (x < pocket_end)
        edge = np.isclose(x, pocket_start, rtol=0, atol=1e-12 * length) | np.isclose(
            x, pocket_end, rtol=0, atol=1e-12 * length
        )
        h = np.where(inside, h_pocket, h_land)
        return np.where(edge, 0.5 * (h_land + h_pocket), h)
    if profile == "table":
        return np.interp(x, np.asarray(table[0], float), np.asarray(table[1], float))
    raise ValueError(f"unknown gap profile {profile!r}")


def _film_residual(zz, theta_old, kin, dt, params, load):
    """Film rows of the unknowns ``zz`` (interleaved p, θ, then the pad offset s when
    ``load`` = (W per width, nodal lengths, row scale) is given): the gap is kin.h + s."""
    n = theta_old.shape[0]
    z2 = zz[: 2 * n].reshape(-1, 2)
    if load is not None:
        kin = kin._replace(h=kin.h + zz[2 * n])
    return rey.residual(z2[:, 0], z2[:, 1], theta_old, kin, params, dt)


def _load_row(zz, n, params, load):
    """(Σ L_i p_eff,i − W/width) / scale: the pad's load balance per unit width."""
    w, lengths, scale = load
    p = zz[: 2 * n].reshape(-1, 2)[:, 0]
    return (jnp.sum(lengths * rey.effective_pressure(p, params)) - w) / scale


@partial(jax.jit, static_argnames=("params", "loaded"))
def _residual_and_jvps(z, theta_old, kin, dt, seeds, params, load, loaded):
    """Residual and Jacobian data (one compile per problem size and parameter set): the film
    rows' colored JVPs (banded) and, under load control, the s column (one more JVP) and the
    load row (its gradient)."""
    lp = load if loaded else None

    def fun(zz):
        return _film_residual(zz, theta_old, kin, dt, params, lp)

    r = fun(z)
    jvps = jax.vmap(lambda s: jax.jvp(fun, (z,), (s,))[1])(seeds)
    if not loaded:
        return r, jvps, None
    n = theta_old.shape[0]
    row = jax.grad(lambda zz: _load_row(zz, n, params, lp))(z)
    return jnp.append(r, _load_row(z, n, params, lp)), jvps, row


@dataclass
class SliderState:
    """Film state at one time."""

    p: np.ndarray
    theta: np.ndarray
    q_inlet: float = 0.0  # per unit width, relative to the edge [m^2/s]
    q_outlet: float = 0.0
    offset: float = 0.0  # rigid normal offset of the pad from h0 (load control) [m]


class SliderFilm:
    """Film-only model of a rigid pad: steps the Reynolds equation in time.

    Parameters
    ----------
    x
        Node positions [m], increasing, x[0] = 0 the inlet edge.
    h0
        Gap at t = 0 at the nodes [m].
    motion
        Rod velocity history.
    params
        Film constants.
    width
        Out-of-plane length [m] (forces and flow rates are multiplied by it).
    approach_velocity
        Speed at which the pad closes the gap uniformly [m/s].
    normal_force
        Load control: the constant force [N] (on ``width``) pressing the pad onto the rod; its
        normal offset s (gap h0 + s) is then an unknown with Σ A_i p_i = normal_force. Not
        with ``approach_velocity``.
    """

    #: Pseudo-transient continuation: most pseudo steps, growth of the pseudo step after an
    #: easy one (at most 4 Newton iterations), and the largest pseudo step in transit times.
    PSEUDO_STEPS, PSEUDO_GROWTH, PSEUDO_MAX = 400, 3.0, 1e8

    def __init__(
        self,
        x: np.ndarray,
        h0: np.ndarray,
        motion: MotionProtocol,
        params: rey.FilmParameters,
        *,
        width: float = 1.0,
        approach_velocity: float = 0.0,
        normal_force: float | None = None,
        tolerance: float = 1e-10,
        max_iterations: int = 30,
    ) -> None:
        self.x = np.asarray(x, dtype=float)
        self.h0 = np.asarray(h0, dtype=float)
        self.motion = motion
        self.params = params
        self.width = float(width)
        self.film_width = self.width
        self.approach_velocity = float(approach_velocity)
        if normal_force is not None and self.approach_velocity != 0.0:
            raise ValueError("a pad is either load-controlled (normal_force) or moved at "
                             "approach_velocity, not both")
        self.normal_force = None if normal_force is None else float(normal_force)
        self.tolerance = tolerance
        self.max_iterations = max_iterations
        self.continuation_steps = 0  # pseudo steps taken so far (all steps together)
        n = len(self.x)
        self._lengths = np.asarray(rey.control_lengths(jnp.asarray(self.x)))
        self._seeds = color_seeds(2 * n, 3, 3)
        if self.normal_force is not None:
            w = self.normal_force / self.width
            scale = max(abs(w), self.params.p_ref * 1e-12 * self.x[-1])
            self._load = (w, jnp.asarray(self._lengths), scale)
            self._seeds = np.vstack([np.hstack([self._seeds, np.zeros((len(self._seeds), 1))]),
                                     np.eye(1, 2 * n + 1, 2 * n)])
        else:
            self._load = None
        self._seeds = jnp.asarray(self._seeds)

    def gap(self, t: float, offset: float = 0.0) -> np.ndarray:
        """Gap at the nodes at time t [m] (``offset``: the pad's normal offset, load control)."""
        h = self.h0 - self.approach_velocity * t + offset
        if np.any(h <= 0.0):
            raise SimulationError(f"the pad touches the rod at t = {t:.6g} s (gap <= 0)")
        return h

    def _kinematics(self, t_new, t_old, offset_old):
        zeros = jnp.zeros(len(self.x))
        return rey.FilmKinematics(
            x=jnp.asarray(self.x),
            h=jnp.asarray(self.h0 - self.approach_velocity * t_new),  # (+ s inside, loaded)
            x_old=jnp.asarray(self.x),
            h_old=jnp.asarray(self.gap(t_old, offset_old)),
            u_rod=self.motion.velocity(t_new), u_seal=zeros, w=zeros,
        )

    def initial_state(self) -> SliderState:
        n = len(self.x)
        p = np.interp(self.x, [self.x[0], self.x[-1]], [self.params.p_inlet, self.params.p_outlet])
        return SliderState(p=np.maximum(p, self.params.p_cav), theta=np.ones(n))

    def transit_time(self, t: float) -> float:
        """Time for the film to exchange its oil [s]: L over the larger of the Couette speed
        |u|/2 and the Poiseuille speed h² p_ref/(12 η L) (the pseudo-time unit)."""
        length, h = self.x[-1] - self.x[0], float(np.min(self.h0))
        speed = max(0.5 * abs(self.motion.velocity(t)),
                    h * h * self.params.p_ref / (12.0 * self.params.eta * length))
        return length / speed

    def step(self, state: SliderState, t_old: float, t_new: float) -> tuple[SliderState, int]:
        """Advance to ``t_new``: (new state, Newton iterations). The steady film falls back to
        :meth:`continuation` when Newton fails from ``state``."""
        try:
            return self._solve(state, t_old, t_new, t_new - t_old, self.params)
        except ConvergenceError:
            if self.params.transient:
                raise
        if self._load is not None and self.motion.velocity(t_new) == 0.0:
            # no storage term and no sliding: nothing in the steady film carries a load (a
            # parallel or tapered pad at rest has p = p_edge), so there is no steady state to
            # continue to; say so at once instead of shrinking the step to dt_min
            raise SimulationError(
                f"the steady film at t = {t_new:.6g} s carries no load: the rod is at rest and "
                "the stationary film (film.transient = false) has no squeeze term, so "
                "geometry.normal_force cannot be balanced; use film.transient = true (the "
                "squeeze film) or a motion that slides")
        return self.continuation(state, t_new)

    def continuation(self, state: SliderState, t: float) -> tuple[SliderState, int]:
        """The steady film at time t by pseudo-transient continuation (Kelley & Keyes, SIAM
        J. Numer. Anal. 35 (1998) 508): backward-Euler pseudo steps of the mass-conserving
        equation with the storage term d(θ h L)/dτ on the frozen gap of time t, the pseudo
        step growing by :attr:`PSEUDO_GROWTH` after each easy step (cut by 4 on a failure),
        from 0.1 transit times; whenever a pseudo step changes p/p_ref and θ by less than 1e-3
        (or reaches :attr:`PSEUDO_MAX` transit times) the steady Newton is tried from there,
        and its solution is returned (iterations: all pseudo and steady ones)."""
        pseudo = self.params._replace(transient=True)
        unit = self.transit_time(t)
        tau, total = 0.1 * unit, 0
        for _ in range(self.PSEUDO_STEPS):
            try:
                new, its = self._solve(state, t, t, tau, pseudo)
            except ConvergenceError:
                tau *= 0.25
                if tau < 1e-9 * unit:
                    break
                continue
            total += its
            self.continuation_steps += 1
            change = max(float(np.max(np.abs(new.theta - state.theta))),
                         float(np.max(np.abs(new.p - state.p))) / self.params.p_ref)
            state = new
            if its <= 4:
                tau = min(tau * self.PSEUDO_GROWTH, self.PSEUDO_MAX * unit)
            if change < 1e-3 or tau >= self.PSEUDO_MAX * unit:
                try:
                    steady, its = self._solve(state, t, t, 1.0, self.params)
                    return steady, total + its
                except ConvergenceError:
                    total += self.max_iterations
        raise ConvergenceError(f"the steady film at t = {t:.6g} s: Newton fails and "
                               "pseudo-transient continuation did not reach it")

    def _solve(self, state: SliderState, t_old: float, t_new: float, dt: float,
               params: rey.FilmParameters) -> tuple[SliderState, int]:
        """One backward-Euler step of length ``dt`` (any dt for the steady film) to t_new."""
        n = len(self.x)
        kin = self._kinematics(t_new, t_old, state.offset)
        theta_old = jnp.asarray(state.theta)
        loaded = self._load is not None
        h_min = float(np.min(kin.h))

        def fun_and_jac(z):
            r, jvps, row = _residual_and_jvps(jnp.asarray(z), theta_old, kin, dt,
                                                 self._seeds, params, self._load, loaded)
            jvps = np.asarray(jvps)
            if not loaded:
                return np.asarray(r), decompress_banded(jvps, 3, 3)
            band = decompress_banded(jvps[:-1, : 2 * n], 3, 3)
            col = sp.csr_matrix(jvps[-1, : 2 * n, None])
            last = sp.csr_matrix(np.asarray(row)[None, :])
            r = np.asarray(r)
            if not h_min + z[2 * n] > 0.0:  # a trial through the rod: not a state (NaN)
                r = np.full_like(r, np.nan)
            return r, sp.vstack([sp.hstack([band, col]), last]).tocsr()

        z0 = np.stack([state.p, state.theta], axis=1).reshape(-1)
        scale = np.stack([np.full_like(state.p, params.p_ref), np.ones_like(state.p)], 1)
        scale = scale.reshape(-1)
        if loaded:
            z0 = np.append(z0, state.offset)
            scale = np.append(scale, float(np.min(self.h0)))
        test = ScaledIncrement(increment_scale=scale, tolerance=self.tolerance)
        result = newton(fun_and_jac, z0, test=test, max_iterations=self.max_iterations,
                        raise_on_failure=True, line_search=_LOADED_SEARCH if loaded else None)
        offset = float(result.z[2 * n]) if loaded else 0.0
        if loaded:
            self.gap(t_new, offset)  # the pad touching the rod is an error, not a state
        zz = result.z[: 2 * n].reshape(-1, 2)
        p, theta = zz[:, 0], zz[:, 1]
        kin = kin._replace(h=jnp.asarray(self.gap(t_new, offset)))
        q_in, q_out = rey.edge_flow_rates(jnp.asarray(p), jnp.asarray(theta), theta_old, kin,
                                          params, dt)
        return SliderState(p, theta, float(q_in), float(q_out), offset), result.iterations

    # ---------------------------------------------------------------- outputs
    def outputs(self, state: SliderState, t: float) -> dict[str, float]:
        """Scalar results at time t (DESIGN.md §7 names)."""
        prof = self.profiles(state, t)
        areas = np.asarray(nodal_areas(jnp.asarray(self.x), self.width))
        u = self.motion.velocity(t)
        friction = float(np.sum(areas * prof["fluid_shear"]))
        normal = float(np.sum(areas * prof["fluid_pressure"]))
        return {
            "rod_velocity": u,
            "seal_velocity": 0.0,
            "relative_velocity": u,
            "friction_force": friction,
            "friction_force_fluid": friction,
            "normal_force_fluid": normal,
            "min_film_thickness": float(np.min(prof["film_thickness"])),
            "flow_rate": state.q_outlet * self.width,
            "flow_rate_inlet": state.q_inlet * self.width,
            "stored_volume": float(np.sum(np.asarray(
                rey.stored_volume_per_node(jnp.asarray(state.theta),
                                           jnp.asarray(prof["film_thickness"]),
                                           jnp.asarray(self.x))))) * self.width,
        }

    def profiles(self, state: SliderState, t: float) -> dict[str, np.ndarray]:
        """Profiles along the film nodes at time t."""
        h = self.gap(t, state.offset)
        kin = self._kinematics(t, t, state.offset)._replace(h=jnp.asarray(h))
        p, theta = jnp.asarray(state.p), jnp.asarray(state.theta)
        v_n = np.full_like(h, -self.approach_velocity)  # uniform (a rigid pad): no shear term
        return {
            "x": self.x,
            "film_thickness": h,
            "fluid_pressure": np.asarray(rey.effective_pressure(p, self.params)),
            "fluid_shear": np.asarray(fluid_shear(p, theta, kin, self.params, jnp.asarray(v_n))),
            "fluid_fraction": np.asarray(theta),
        }
