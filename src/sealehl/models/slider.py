"""The rigid-pad model: the film on a prescribed gap over the moving rod (verification, design).

The pad is fixed in x; its gap profile h0(x) is a linear taper, a pocket or a step, and it may
approach the rod at a constant speed (a squeeze film). The rod moves along +x with a
prescribed velocity history. Unknowns per node: pressure and fluid fraction; the film
equations are :mod:`sealehl.film.reynolds`, Newton :func:`sealehl.solver.newton.newton` with the
scaled-increment test.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import partial

import numpy as np

from .._jax import jax, jnp
from ..errors import SimulationError
from ..film import reynolds as rey
from ..protocol import MotionProtocol
from ..solver.jacobians import color_seeds, decompress_banded, residual_and_jvps
from ..solver.newton import ScaledIncrement, newton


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
) -> np.ndarray:
    """Gap h0(x) [m] of a rigid pad, inlet edge at x = 0.

    At a jump (pocket or step edge) exactly on a node the mean of both sides is used.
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
    raise ValueError(f"unknown gap profile {profile!r}")


@partial(jax.jit, static_argnames="params")
def _residual_and_jvps(z, theta_old, kin, dt, seeds, params):
    """Film residual of interleaved (p, theta) unknowns and its colored JVPs (one compile per
    problem size and parameter set)."""

    def fun(zz):
        zz = zz.reshape(-1, 2)
        return rey.residual(zz[:, 0], zz[:, 1], theta_old, kin, params, dt)

    return residual_and_jvps(fun, z, seeds)


@dataclass
class SliderState:
    """Film state at one time."""

    p: np.ndarray
    theta: np.ndarray
    q_inlet: float = 0.0  # per unit width, relative to the edge [m^2/s]
    q_outlet: float = 0.0


class SliderFilm:
    """Film-only model of a rigid pad: steps the transient Reynolds equation in time.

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
    """

    def __init__(
        self,
        x: np.ndarray,
        h0: np.ndarray,
        motion: MotionProtocol,
        params: rey.FilmParameters,
        *,
        width: float = 1.0,
        approach_velocity: float = 0.0,
        tolerance: float = 1e-10,
        max_iterations: int = 30,
    ) -> None:
        self.x = np.asarray(x, dtype=float)
        self.h0 = np.asarray(h0, dtype=float)
        self.motion = motion
        self.params = params
        self.width = float(width)
        self.approach_velocity = float(approach_velocity)
        self.tolerance = tolerance
        self.max_iterations = max_iterations
        n = len(self.x)
        zeros = jnp.zeros(n)

        def kinematics(t_new, t_old, u_rod):
            return rey.FilmKinematics(
                x=jnp.asarray(self.x),
                h=jnp.asarray(self.gap(t_new)),
                x_old=jnp.asarray(self.x),
                h_old=jnp.asarray(self.gap(t_old)),
                u_rod=u_rod,
                u_seal=zeros,
                w=zeros,
            )

        self._kinematics = kinematics

        self._seeds = jnp.asarray(color_seeds(2 * n, 3, 3))

    def gap(self, t: float) -> np.ndarray:
        """Gap at the nodes at time t [m]."""
        h = self.h0 - self.approach_velocity * t
        if np.any(h <= 0.0):
            raise SimulationError(f"the pad touches the rod at t = {t:.6g} s (gap <= 0)")
        return h

    def initial_state(self) -> SliderState:
        n = len(self.x)
        p = np.interp(self.x, [self.x[0], self.x[-1]], [self.params.p_inlet, self.params.p_outlet])
        return SliderState(p=np.maximum(p, self.params.p_cav), theta=np.ones(n))

    def step(self, state: SliderState, t_old: float, t_new: float) -> tuple[SliderState, int]:
        dt = t_new - t_old
        kin = self._kinematics(t_new, t_old, self.motion.velocity(t_new))
        theta_old = jnp.asarray(state.theta)

        def fun_and_jac(z):
            r, jvps = _residual_and_jvps(jnp.asarray(z), theta_old, kin, dt, self._seeds,
                                         self.params)
            return np.asarray(r), decompress_banded(jvps, 3, 3)

        z0 = np.stack([state.p, state.theta], axis=1).reshape(-1)
        scale = np.stack([np.full_like(state.p, self.params.p_ref), np.ones_like(state.p)], 1)
        test = ScaledIncrement(increment_scale=scale.reshape(-1), tolerance=self.tolerance)
        result = newton(fun_and_jac, z0, test=test, max_iterations=self.max_iterations,
                        raise_on_failure=True)
        zz = result.z.reshape(-1, 2)
        p, theta = zz[:, 0], zz[:, 1]
        q_in, q_out = rey.edge_flow_rates(
            jnp.asarray(p), jnp.asarray(theta), theta_old, kin, self.params, dt
        )
        return SliderState(p, theta, float(q_in), float(q_out)), result.iterations

    # ---------------------------------------------------------------- outputs
    def outputs(self, state: SliderState, t: float) -> dict[str, float]:
        """Scalar results at time t (DESIGN.md §7 names)."""
        prof = self.profiles(state, t)
        areas = np.asarray(rey.nodal_areas(jnp.asarray(self.x), self.width))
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
                rey.stored_volume_per_node(jnp.asarray(state.theta), jnp.asarray(self.gap(t)),
                                           jnp.asarray(self.x))))) * self.width,
        }

    def profiles(self, state: SliderState, t: float) -> dict[str, np.ndarray]:
        """Profiles along the film nodes at time t."""
        h = self.gap(t)
        kin = self._kinematics(t, t, self.motion.velocity(t))
        p, theta = jnp.asarray(state.p), jnp.asarray(state.theta)
        v_n = np.full_like(h, -self.approach_velocity)
        return {
            "x": self.x,
            "film_thickness": h,
            "fluid_pressure": np.asarray(rey.effective_pressure(p, self.params)),
            "fluid_shear": np.asarray(rey.fluid_shear(p, theta, kin, self.params, jnp.asarray(v_n))),
            "fluid_fraction": np.asarray(theta),
        }
