"""The lubricant's side of the seal–rod interface on the film nodes: film residual, fluid
forces on the seal, and the mean seal velocity.

- the film residual (:mod:`sealehl.film.reynolds`) written on the moving seal nodes;
- the fluid forces on the nodes: ``A_i (p_i n_i + tau_i t_i)`` (paper Eq. 1–2, 9), with
  ``A_i`` the nodal areas of paper Eq. 3 (:func:`sealehl.interface.geometry.nodal_areas`,
  ×2πr for axisymmetric seals);
- the mean seal velocity of paper Eq. 15 as one extra unknown ``ubar`` with its own equation
  ``ubar - sum(W_i w_i) / sum(W_i) = 0``, weights ``W_i = A_i (p_solid,i + p_fluid,i^+)``
  ("the seal nodes in contact", weighted by how much they carry). Keeping ubar as an unknown
  makes its coupling one row and one column of the Jacobian instead of a dense block.

Solid (asperity) contact and its friction act on the same nodes through
:class:`sealehl.interface.asperity.RigidContact`.

Everything is a pure JAX function of the local interface variables, ordered per film node as
``(x_i, y_i, p_i, theta_i)`` followed by ``ubar``; the Jacobian is banded (neighbours only) plus
the ubar row and column, and is formed exactly by colored JVPs (:class:`FilmInterface`).
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np
import scipy.sparse as sp

from .._jax import jax, jnp
from ..film import reynolds as rey
from ..film.shear import fluid_shear
from ..solver.jacobians import banded_entries, color_seeds
from .geometry import gap, nodal_areas

#: Per-node local variables (x, y, p, theta).
NODE_VARS = 4
#: Band of the per-node part of the local Jacobian in local-variable index: two nodes each
#: side (the film's upwind-biased Couette gap of a face reads the gaps of the nodes i-1 .. i+2,
#: sealehl.film.reynolds.couette_face_gaps).
BAND = 3 * NODE_VARS - 1

RELATIVE_VELOCITY_MODES = ("contact-mean", "local", "rod")


class InterfaceConstants(NamedTuple):
    """What the interface needs besides the variables (hashable: used as a jit static)."""

    film: rey.FilmParameters
    mode: str  # one of RELATIVE_VELOCITY_MODES
    axisymmetric: bool
    width: float  # out-of-plane length (plane strain)
    y_rod: float  # flat rod surface (plane strain) or rod radius (axisymmetric) [m]
    enabled: bool = True  # film on (False: no fluid forces, p = p_edge)
    gap_floor: float = 1e-9  # the film gap never falls below this [m] (see film_gap)
    # the film gap of the finite-element gap (a rough rod: Persson's mean separation at the
    # asperity pressure: sealehl.contact.laws.MeanSeparation, or SlidingMeanSeparation of a
    # speed-dependent law, with film_gap(h, speed) and open_fraction_of_gap(h, speed));
    # None: the floor of film_gap
    separation: object | None = None


class InterfaceInputs(NamedTuple):
    """Data of one step that are not unknowns."""

    x_old: jnp.ndarray  # film-node positions at the start of the step (n, 2)
    theta_old: jnp.ndarray  # fluid fractions at the start of the step (n,)
    u_rod: float  # rod velocity at the end of the step [m/s]
    dt: float
    # the film gap at the start of the step (n,), kept where it depends on more than the
    # node positions (a sliding-speed-dependent mean separation); None: from x_old
    h_old: jnp.ndarray | None = None
    # the oil outside the x-max edge that can reach it in the step, per unit width [m^2]
    # (film.outlet_supply = "rod": sealehl.models.air_side; unused where the edge is flooded)
    outlet_reservoir: float = 0.0
    # the fraction of the film's x-min edge pressure FilmParameters.p_inlet applied (a sealed
    # pressure ramped in a gland's pressure stage; 1: all of it)
    inlet_level: float = 1.0


def split(v: jnp.ndarray):
    """(xy (n, 2), p, theta, ubar) of a local variable vector (JAX)."""
    nv = v[:-1].reshape(-1, NODE_VARS)
    return nv[:, :2], nv[:, 2], nv[:, 3], v[-1]


def film_gap(h, floor: float):
    """Gap seen by the film: ``floor * softplus(h / floor) + floor`` [m].

    Equal to h + floor for h >> floor (a 1 nm bias on µm films) and to ``floor`` where the
    asperity law lets the nodes reach or pass the rod (full contact). The floor keeps the
    film equations regular in sealed full-contact zones, whose conductance h³/12η is then
    (1e-9/1e-6)³ = 1e-9 times that of a µm film: effectively sealed, not singular.
    """
    return floor * jax.nn.softplus(h / floor) + floor


def sliding_speed(xy, inp: InterfaceInputs, c: InterfaceConstants):
    """Each node's sliding speed over the step [m/s], as the asperity law sees it
    (:func:`sealehl.interface.asperity.sliding_speed_coefficients`)."""
    if c.mode == "rod":
        return jnp.full(xy.shape[0], jnp.abs(inp.u_rod))
    return jnp.abs(inp.u_rod - (xy[:, 0] - inp.x_old[:, 0]) / inp.dt)


def seen_gap(xy, inp: InterfaceInputs, c: InterfaceConstants, speed=None):
    """The gap the film sees at the nodes ``xy`` [m]: the constants' ``separation`` of the
    finite-element gap (a rough rod's mean separation, positive at any pressure; at the nodes'
    sliding ``speed`` for a speed-dependent law) or :func:`film_gap`'s floor."""
    h = gap(xy, c.y_rod)
    if c.separation is None:
        return film_gap(h, c.gap_floor)
    return c.separation.film_gap(h, 0.0 if speed is None else speed)


def open_fraction(xy, inp: InterfaceInputs, c: InterfaceConstants):
    """1 - A/A0 at the nodes (rough rods with ``c.separation``; None otherwise)."""
    if c.separation is None:
        return None
    speed = sliding_speed(xy, inp, c) if c.separation.speed_dependent else 0.0
    return c.separation.open_fraction_of_gap(gap(xy, c.y_rod), speed)


def kinematics(xy, ubar, inp: InterfaceInputs, c: InterfaceConstants) -> rey.FilmKinematics:
    """Film kinematics from the seal nodes: gap, node velocity and seal surface velocity."""
    x, x_old = xy[:, 0], inp.x_old[:, 0]
    w = (x - x_old) / inp.dt
    if c.mode == "contact-mean":
        u_seal = jnp.full_like(x, ubar)
    elif c.mode == "local":
        u_seal = w
    else:  # "rod": the paper's stationary comparison, v_rel = v_rod on a fixed grid
        u_seal = jnp.zeros_like(x)
        w = jnp.zeros_like(x)
    speed = None
    if c.separation is not None and c.separation.speed_dependent:
        speed = sliding_speed(xy, inp, c)
    # the old gap as the last step saw it (at its own speeds), so the stored oil carries over
    h_old = seen_gap(inp.x_old, inp, c, speed) if inp.h_old is None else inp.h_old
    return rey.FilmKinematics(x=x, h=seen_gap(xy, inp, c, speed), x_old=x_old, h_old=h_old,
                              u_rod=inp.u_rod, u_seal=u_seal, w=w)


def fluid_tractions(p, theta, kin: rey.FilmKinematics, inp: InterfaceInputs,
                    c: InterfaceConstants, f_open=None):
    """(pressure, shear) of the film on the seal nodes [Pa]: the effective pressure and paper
    Eq. 9 with the seal's normal velocity from the gap change over the step.

    On a rough rod without flow factors (``c.separation`` set, ``film.flow_factors`` None) the
    Couette shear is that of the oil on the open part of the nominal area only, a fraction
    f = 1 - A/A0, whose mean gap is ū/f: f θ η Δu / (ū/f) = f² θ η Δu/ū (the load sharing of
    Johnson, Greenwood & Poon, Wear 19 (1972) 91: the asperity contact carries the solid
    friction, the fluid the rest). Without it θ η Δu/ū diverges as Persson's ū → 0 in a sealed
    contact. The flow-factor models carry their own stress factors. ``f_open``: f at the nodes
    (:func:`open_fraction`)."""
    v_normal = (kin.h - kin.h_old) / inp.dt
    tau = fluid_shear(p, theta, kin, c.film, v_normal)
    if f_open is not None and c.film.flow_factors is None:
        f = f_open
        couette = theta * c.film.eta * (kin.u_rod - kin.u_seal) / kin.h
        tau = tau + (f * f - 1.0) * couette
    return rey.effective_pressure(p, c.film), tau


def local_residual(v: jnp.ndarray, inp: InterfaceInputs, c: InterfaceConstants,
                   solid_pressure) -> jnp.ndarray:
    """Local interface residual (4n + 1,) of the local variables v (4n + 1,).

    ``solid_pressure(h)`` is the asperity pressure law (only used for the ubar weights).

    Per node: ``-f_x, -f_y`` (minus the fluid force on the node, the sign of a residual
    ``f_int - f_ext``), the film mass balance and the complementarity row; last: the ubar row.
    """
    xy, p, theta, ubar = split(v)
    n = p.shape[0]
    kin = kinematics(xy, ubar, inp, c)
    A = nodal_areas(xy, c.axisymmetric, c.width)
    if c.enabled:
        film = rey.residual(p, theta, inp.theta_old, kin, c.film, inp.dt,
                            inp.outlet_reservoir, inp.inlet_level * c.film.p_inlet).reshape(n, 2)
        p_eff, tau = fluid_tractions(p, theta, kin, inp, c, open_fraction(xy, inp, c))
        force = jnp.stack([A * tau, A * p_eff], axis=1)
    else:
        edge = jnp.where(jnp.arange(n) == 0, inp.inlet_level * c.film.p_inlet, c.film.p_outlet)
        interior = (jnp.arange(n) > 0) & (jnp.arange(n) < n - 1)
        film = jnp.stack([(p - jnp.where(interior, 0.0, edge)) / c.film.p_ref, theta - 1.0], 1)
        p_eff = jnp.zeros_like(p)
        force = jnp.zeros((n, 2))
    # weights: what each node carries; the 1e-9 p_ref floor makes ubar the plain area mean
    # where nothing carries load yet (a smooth rod's first touch), instead of 0/0
    weights = A * (solid_pressure(gap(xy, c.y_rod)) + jnp.maximum(p_eff - c.film.p_cav, 0.0)
                   + 1e-9 * c.film.p_ref)
    w_node = (xy[:, 0] - inp.x_old[:, 0]) / inp.dt
    r_ubar = ubar - jnp.sum(weights * w_node) / jnp.sum(weights)
    rows = jnp.concatenate([-force, film], axis=1).reshape(-1)
    return jnp.concatenate([rows, r_ubar[None]])


class FilmInterface:
    """The fluid side of the interface for one model: constants + asperity law, jitted once."""

    def __init__(self, constants: InterfaceConstants, solid_pressure, n_nodes: int):
        self.c = constants
        self.solid_pressure = solid_pressure
        self.n = int(n_nodes)
        m = NODE_VARS * self.n
        self._seeds = jnp.asarray(color_seeds(m, BAND, BAND))

        def res(v, inp):
            return local_residual(v, inp, constants, solid_pressure)

        def parts(v, inp, seeds):
            vn, ub = v[:-1], v[-1:]
            r = res(v, inp)
            f_nodes = lambda x: res(jnp.concatenate([x, ub]), inp)[:-1]
            jvps = jax.vmap(lambda s: jax.jvp(f_nodes, (vn,), (s,))[1])(seeds)
            col = jax.jvp(lambda b: res(jnp.concatenate([vn, b]), inp)[:-1], (ub,),
                          (jnp.ones(1),))[1]
            row = jax.grad(lambda vv: res(vv, inp)[-1])(v)
            return r, jvps, col, row

        self._residual = jax.jit(res)
        self._parts = jax.jit(parts)
        #: the film's width normal to x [m]: the plane width, or the rod's circumference
        #: 2 pi y_rod (the film lives on the rod: its volumes and flow rates use that one)
        self.film_width = (2.0 * np.pi * constants.y_rod if constants.axisymmetric
                           else constants.width)
        # (rows, cols) of the Jacobian values that jacobian_values returns: the banded node
        # block (-1 where a colored product has no entry), the ubar column, the ubar row
        band_rows, band_cols = banded_entries(m, BAND, BAND)
        self.entries = (np.concatenate([band_rows, np.arange(m), np.full(m + 1, m)]),
                        np.concatenate([band_cols, np.full(m, m), np.arange(m + 1)]))

    def residual(self, v, inp: InterfaceInputs) -> np.ndarray:
        """:func:`local_residual` (4n + 1,)."""
        return np.asarray(self._residual(jnp.asarray(v), inp))

    def jacobian_values(self, v, inp: InterfaceInputs) -> tuple[np.ndarray, np.ndarray]:
        """(r, values): the residual and the exact Jacobian's values at :attr:`entries`."""
        r, jvps, col, row = self._parts(jnp.asarray(v), inp, self._seeds)
        return np.asarray(r), np.concatenate([np.asarray(jvps).ravel(), np.asarray(col),
                                              np.asarray(row)])

    def jacobian(self, v, inp: InterfaceInputs) -> tuple[np.ndarray, sp.csr_matrix]:
        """(r, J): the residual and its exact sparse Jacobian (banded node block + ubar border)."""
        r, vals = self.jacobian_values(v, inp)
        rows, cols = self.entries
        ok = rows >= 0
        m = NODE_VARS * self.n + 1
        return r, sp.csr_matrix((vals[ok], (rows[ok], cols[ok])), shape=(m, m))

    def profiles(self, v, inp: InterfaceInputs) -> dict[str, np.ndarray]:
        """Film quantities along the nodes (see :func:`profiles`)."""
        return profiles(v, inp, self.c)


def pack(xy, p, theta, ubar) -> np.ndarray:
    """Local variable vector from node positions (n, 2), p, theta (n,) and ubar."""
    return np.concatenate([np.column_stack([xy, p, theta]).ravel(), [ubar]])


def unpack(v):
    """(xy (n, 2), p, theta, ubar) from a local variable vector."""
    xy, p, theta, ubar = split(np.asarray(v))
    return xy, p, theta, float(ubar)


def profiles(v, inp: InterfaceInputs, c: InterfaceConstants) -> dict[str, np.ndarray]:
    """Film quantities along the nodes for output (SI)."""
    xy, _p, theta, _ubar = unpack(v)
    h, A, p_eff, tau, q_in, q_out, drag = (np.asarray(a) for a in _profile_arrays(
        jnp.asarray(v), inp, c))
    # volumes and flow rates on the rod's circumference (or the width): the film lives on the
    # rod, so the stored volume changes by exactly the edge flows (A = L 2 pi r is the seal's
    # surface, which the pressure loads)
    width = 2.0 * np.pi * c.y_rod if c.axisymmetric else c.width
    return {"x": xy[:, 0], "film_thickness": h, "fluid_pressure": p_eff,
            "fluid_shear": tau, "fluid_fraction": theta, "area": A,
            "flow_rate_inlet": float(q_in) * width, "flow_rate": float(q_out) * width,
            "outlet_drag": float(drag) * width,  # (onto the rod, of the x-max edge's outflow)
            "stored_volume": float(np.sum(theta * h * rey.control_lengths(xy[:, 0]))) * width}


@jax.jit(static_argnums=2)
def _profile_arrays(v, inp: InterfaceInputs, c: InterfaceConstants):
    """(h, A, p_eff, tau, q_in, q_out, drag) per unit width of the local variables (compiled
    once per model: evaluated op by op these took ~50 ms a step)."""
    xy, p, theta, ubar = split(v)
    kin = kinematics(xy, ubar, inp, c)
    A = nodal_areas(xy, c.axisymmetric, c.width)
    if not c.enabled:
        zero = jnp.zeros_like(p)
        return kin.h, A, zero, zero, jnp.zeros(()), jnp.zeros(()), jnp.zeros(())
    p_eff, tau = fluid_tractions(p, theta, kin, inp, c, open_fraction(xy, inp, c))
    q_in, q_out = rey.edge_flow_rates(p, theta, inp.theta_old, kin, c.film, inp.dt)
    return kin.h, A, p_eff, tau, q_in, q_out, rey.outlet_drag(theta, kin)
