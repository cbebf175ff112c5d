"""The transient Reynolds equation on moving nodes: conservative ALE finite volumes.

Paper Eq. 4 in mass-conserving (Jakobsson–Floberg–Olsson) form, per unit width,

.. math::

    \\frac{\\partial (\\theta h)}{\\partial t}
      + \\frac{\\partial}{\\partial x}\\Big(-\\frac{h^3}{12\\eta}\\frac{\\partial p}{\\partial x}
      + \\theta h\\,\\frac{u_{rod} + u_{seal}}{2}\\Big) = 0,
    \\qquad p \\ge p_{cav},\\; \\theta \\le 1,\\; (p - p_{cav})(1 - \\theta) = 0,

is integrated over a control volume around each node that moves with the node (velocity
``w``). The discrete equations (derived in ``docs/theory/film.md``) are, for interior node i,

.. math::

    \\frac{(\\theta h L)_i^{n+1} - (\\theta h L)_i^{n}}{\\Delta t} + F_{i+1/2} - F_{i-1/2} = 0,
    \\quad L_i = \\tfrac12 (x_{i+1} - x_{i-1}),

    F_{i+1/2} = \\bar h\\,(V^+ \\theta_i - V^- \\theta_{i+1})\\big|_{Poiseuille}
              + h_c\\,(c^+ \\theta_i - c^- \\theta_{i+1})\\big|_{Couette},
    \\quad V = -\\frac{k_{i+1/2}}{12\\eta\\,\\bar h}\\frac{p_{i+1} - p_i}{x_{i+1} - x_i},
    \\quad c = \\bar u_e - \\bar w,

with the face's Poiseuille conductance :math:`k_{i+1/2}` (:func:`face_conductance`: h³ exact on
the linear gap between the nodes and the flow factors :math:`\\phi_p(h_i/\\sigma)` of the two
half-cells in series, so that a sealed node blocks its faces; ``conductance = "face-mean"``:
:math:`\\bar h^3 \\phi_p(\\bar h/\\sigma)`), face means :math:`\\bar h = (h_i + h_{i+1})/2`,
the Couette flux's upwind-biased face gap h_c (:func:`couette_face_gap`: a limited second-order reconstruction from the upwind side that,
unlike :math:`\\bar h`, sees a node-to-node zigzag of the gap; ``couette_gap = "central"``: h̄) and
the positive and negative parts :math:`v^\\pm \\ge 0`, :math:`v^+ - v^- = v`
(:func:`positive_split`): each part of the flux carries the fluid fraction of the node it
leaves. In full film (θ = 1) the fluxes are second order; every node's outflow is
proportional to its own θ, so
the mass rows are an M-matrix in θ and **θ ≥ 0 at every node of a converged step** for any
pressures, gaps and node motions (the positivity argument of ``docs/theory/film.md``); the
complementarity is closed by a Fischer–Burmeister function
:math:`\\phi(a, b) = a + b - \\sqrt{a^2 + b^2 + \\epsilon^2}` with
:math:`a = (p - p_{cav})/p_{ref}`, :math:`b = 1 - \\theta`, whose roots have θ < 1. Together
0 ≤ θ < 1 off the edges, whatever the edge and cavitation pressures. Edge nodes carry
Dirichlet pressures and θ = 1.

Everything is a pure JAX function of arrays so that the coupled model gets every Jacobian
block (pressures, fluid fractions, gaps, node positions and velocities) by automatic
differentiation.
"""

from __future__ import annotations

from typing import NamedTuple

from .._jax import jnp
from .flow_factors import FlowFactorModel

#: Cavitation models.
CAVITATION_MODELS = ("mass-conserving", "clamp")
#: Face gaps of the Couette flux (:func:`couette_face_gaps`).
COUETTE_GAPS = ("muscl", "central")
#: Poiseuille conductances of a face (:func:`face_conductance`).
CONDUCTANCES = ("series", "face-mean")
#: Smoothing of the limiter (:func:`smooth_van_albada`), in relative gap change per node:
#: where both differences are well below it the reconstruction is Fromm's (unlimited), above
#: it van Albada's (switched off at an extremum); second order in both.
LIMITER_EPS = 0.01


class FilmParameters(NamedTuple):
    """Constants of the film equations (SI)."""

    eta: float  # dynamic viscosity [Pa s]
    p_inlet: float  # pressure at the first node (x-min edge) [Pa]
    p_outlet: float  # pressure at the last node (x-max edge) [Pa]
    p_cav: float  # cavitation pressure [Pa]
    p_ref: float  # pressure scale of the complementarity function [Pa]
    mass_conserving: bool = True  # JFO (True) or the clamp p_eff = max(p, p_cav) (False)
    transient: bool = True  # keep the storage term d(theta h L)/dt
    # below this |Couette velocity| [m/s] the upwind split is smoothed (positive_split); 0:
    # exact upwinding (the default: the smoothing adds a numerical diffusion of the fluid
    # fraction of h d/2 per face, which fills a closed cavity from a flooded edge)
    upwind_velocity: float = 0.0
    smoothing: float = 1e-8  # Fischer-Burmeister smoothing: a*b = smoothing**2 / 2 at a root
    # the average Reynolds equation's flow factors (sealehl.film.flow_factors; None: a smooth
    # film) and the combined rms roughness they are scaled with [m]
    flow_factors: FlowFactorModel | None = None
    roughness: float = 0.0
    # the gap that carries the Couette flux at a face (COUETTE_GAPS): "muscl", the upwind-biased
    # second-order reconstruction of couette_face_gaps (sees the node-to-node zigzag of the
    # gap), or "central", the face mean (blind to it: docs/theory/film.md)
    couette_gap: str = "muscl"
    # below this |Couette velocity| [m/s] the face's Couette gap blends smoothly from the
    # upwind side's reconstruction to the mean of both sides' (couette_face_gap): the flux
    # stays smooth in c where c changes sign (both sides are second order, so is the blend)
    couette_gap_velocity: float = 1e-3
    # the Poiseuille conductance of a face (CONDUCTANCES, face_conductance): "series", h^3
    # exact on the linear gap and the nodes' flow factors in series (a sealed node blocks the
    # flow), or "face-mean", the conductance of the face-mean gap (leaks past a sealed node
    # whose neighbour is open: docs/theory/film.md)
    conductance: str = "series"
    # the oil at the x-max edge: "flooded" (theta = 1 there) or "rod" (the air side: the
    # edge node's fluid fraction and the oil outside it in one balance, residual's last row)
    outlet_supply: str = "flooded"


class FilmKinematics(NamedTuple):
    """Where the film nodes are and how the surfaces move, at the new and old time.

    ``u_seal`` is the seal surface velocity used in the Couette entrainment (the local node
    velocity, or the contact mean of paper Eq. 15, or zero for the paper's stationary
    comparison); ``w`` is the velocity of the nodes themselves (the control-volume velocity).
    """

    x: jnp.ndarray  # node positions [m], increasing
    h: jnp.ndarray  # gap at the nodes [m]
    x_old: jnp.ndarray
    h_old: jnp.ndarray
    u_rod: float  # rod surface velocity [m/s]
    u_seal: jnp.ndarray  # seal surface velocity at the nodes [m/s]
    w: jnp.ndarray  # node (control-volume) velocity [m/s]


def fischer_burmeister(a, b, eps: float = 1e-14):
    """:math:`\\phi(a, b) = a + b - \\sqrt{a^2 + b^2 + \\epsilon^2}`: for ε = 0 zero iff
    a ≥ 0, b ≥ 0, ab = 0.

    With ε > 0 the roots satisfy a, b > 0 and ab = ε²/2 (smoothed complementarity): the
    function is smooth at the cavitation boundary (a = b = 0), where the unregularised form
    (Woloszynski et al., Tribol. Lett. 58 (2015) 18) makes Newton chatter. The rigid-pad film
    uses ε = 1e-8 (:class:`FilmParameters` default); the coupled seal model ε = 1e-3:
    p - p_cav ~ 1e-6 p_ref in a cavity, 1 - θ ~ 5e-7 / ((p - p_cav)/p_ref) in full film.
    The roots bound θ < 1 only; θ ≥ 0 follows from the mass rows (:func:`face_fluxes`),
    whatever ε: on the root curve a cavity sits at p - p_cav = ε² p_ref / (2 (1 - θ)), and the
    Poiseuille flow this drives out of a cavity is carried by the cavity's own θ.
    """
    return a + b - jnp.sqrt(a * a + b * b + eps * eps)


def control_lengths(x):
    """Control-volume lengths: half cells at the edges, :math:`(x_{i+1}-x_{i-1})/2` inside."""
    dx = jnp.diff(x)
    return jnp.concatenate([dx[:1] / 2, (dx[:-1] + dx[1:]) / 2, dx[-1:] / 2])


def positive_split(v, d):
    """(v+, v-) with v+ - v- = v and v+, v- >= 0: the smoothed positive and negative parts
    :math:`v^\\pm = (\\sqrt{v^2 + d^2} \\pm v)/2` (d > 0; exact upwinding for |v| >> d, a
    numerical diffusion of d/2 per unit fluid-fraction jump for |v| <~ d) or, for d = 0, the
    exact ``max(±v, 0)``."""
    if d == 0.0:
        return jnp.maximum(v, 0.0), jnp.maximum(-v, 0.0)
    r = jnp.sqrt(v * v + d * d)
    return 0.5 * (r + v), 0.5 * (r - v)


def smooth_van_albada(a, b, eps: float = LIMITER_EPS):
    """Limited slope from the backward and forward differences a, b (van Albada, van Leer &
    Roberts, Astron. Astrophys. 108 (1982) 76, in its smooth form):

    .. math:: L = \\frac{a + b}{2}\\,\\frac{2ab + \\epsilon^2}{a^2 + b^2 + \\epsilon^2}.

    L = a for a = b (linear data is not limited, whatever ε), L = 0 for a = −b (a node-to-node
    zigzag), L → (a + b)/2 (Fromm's slope) for |a|, |b| << ε, L ≈ 0 where a and b have
    opposite signs and one is small against the other (an extremum), |L| ≤ max(|a|, |b|);
    smooth everywhere (ε > 0)."""
    return 0.5 * (a + b) * (2.0 * a * b + eps * eps) / (a * a + b * b + eps * eps)


def couette_face_gaps(h, scheme: str = "muscl"):
    """(h_L, h_R), shape (n-1,): the gap that carries the Couette flux through each face when
    the flow leaves the left node (h_L) or the right node (h_R) [m].

    ``"central"``: both the face mean (h_i + h_{i+1})/2. ``"muscl"``: the limited linear
    reconstruction from the upwind node (``docs/theory/film.md``, "The gap of the Couette
    flux"),

    .. math:: h_L = h_i \\big(1 + \\tfrac12 L(T(1 - h_{i-1}/h_i),\\; T(h_{i+1}/h_i - 1))\\big),
              \\quad T = \\tanh,

    and mirrored for h_R (:func:`smooth_van_albada` on the differences relative to the
    upwind node's gap, compressed by tanh so that |L| ≤ 1: h_i/2 ≤ h_L ≤ 3h_i/2, positive;
    tanh x = x + O(x³) keeps second order): second order where the gap is smooth,
    first-order upwind (h_L = h_i) on a node-to-node zigzag, which the face mean cannot see,
    smooth in h, insensitive to a neighbour's gap much smaller or larger than h_i. The two
    edge faces have no second upwind node on their outer side: there the face mean stands in
    (h_L of the first face, h_R of the last).
    """
    h_f = 0.5 * (h[1:] + h[:-1])
    if scheme == "central" or h.shape[0] < 3:
        return h_f, h_f
    mid = h[1:-1]
    # relative differences at the nodes 1 .. n-2, compressed to (-1, 1)
    back, fore = jnp.tanh((mid - h[:-2]) / mid), jnp.tanh((h[2:] - mid) / mid)
    half = 0.5 * mid * smooth_van_albada(back, fore)
    h_left = jnp.concatenate([h_f[:1], mid + half])
    h_right = jnp.concatenate([mid - half, h_f[-1:]])
    return h_left, h_right


def couette_face_gap(h, c, params: FilmParameters):
    """The gap that carries the Couette flux through each face [m], shape (n-1,): for
    ``"muscl"`` the upwind side's reconstruction (:func:`couette_face_gaps`), blended smoothly
    in the Couette velocity c [m/s] of the face,

    .. math:: h_c = \\tfrac12 (h_L + h_R) + \\tfrac12 s (h_L - h_R),
              \\quad s = c / \\sqrt{c^2 + d^2},

    d = ``params.couette_gap_velocity``: h_L for c >> d, h_R for c << -d (d = 0: the exact
    switch, the face mean at c = 0). A convex combination
    of two positive second-order face values (positive, second order for any c), and smooth
    in c where c changes sign (an exact switch would put a kink of size h_L - h_R into the
    full-film flux there). ``"central"``: the face mean."""
    h_l, h_r = couette_face_gaps(h, params.couette_gap)
    if params.couette_gap == "central":
        return h_l
    d = params.couette_gap_velocity
    s = jnp.sign(c) if d == 0.0 else c / jnp.sqrt(c * c + d * d)
    return 0.5 * (h_l + h_r) + 0.5 * s * (h_l - h_r)


def face_conductance(h, params: FilmParameters):
    """The Poiseuille conductance k of each face [m³] (flux = −k/(12η) ∂p/∂x), with the
    average Reynolds equation's pressure flow factor φ_p where ``params.flow_factors`` is set.

    ``"series"``: the face's resistance ∫ dx / (h³ φ_p) with the smooth film's part exact on
    the linear gap between the nodes, and the flow factor's as the nodes' halves in series,

    .. math:: k = \\frac{2 h_i^2 h_j^2}{h_i + h_j}\\;\\frac{2 \\phi_i \\phi_j}{\\phi_i + \\phi_j},
              \\quad \\phi_i = \\phi_p(h_i / \\sigma);

    ``"face-mean"``: k = h̄³ φ_p(h̄/σ) at the face mean h̄. Both are second order on a smooth
    gap (the first is exact for h³ on a linear gap). Where φ_p falls by orders of magnitude from
    node to node (a sealed node beside an open one, on a rough rod at rest) the face mean takes
    the open side's conductance, so oil leaks past every sealed node by an amount set by the
    mesh; in series the sealed side limits the flow, as it does in the gap
    (docs/theory/film.md, "The conductance of a face").
    """
    h = jnp.asarray(h)
    ff = params.flow_factors
    if params.conductance == "face-mean":
        h_f = 0.5 * (h[1:] + h[:-1])
        return h_f**3 * (1.0 if ff is None else ff.pressure(h_f / params.roughness))
    h_i, h_j = h[:-1], h[1:]
    k = 2.0 * (h_i * h_j) ** 2 / (h_i + h_j)
    if ff is None:
        return k
    phi = ff.pressure(h / params.roughness)
    return k * 2.0 * phi[:-1] * phi[1:] / (phi[:-1] + phi[1:])


def face_fluxes(p, theta, kin: FilmKinematics, params: FilmParameters):
    """Volume flux per unit width through each face, relative to the moving face [m²/s].

    Returns (F, poiseuille, couette) with shape (n-1,), faces between consecutive nodes; with
    flow factors (``params.flow_factors``) both parts are the average Reynolds equation's.

    Each part is the full-film flux of its velocity (V = flux/h̄ of a filled gap) carried by
    the fluid fraction of the node it leaves: ``h̄ (V+ θ_i - V- θ_{i+1})`` with V± the positive
    and negative parts (:func:`positive_split`); the Couette part's gap is the upwind side's
    reconstruction h_c (:func:`couette_face_gap`, by ``params.couette_gap``),
    ``h_c (c+ θ_i - c- θ_{i+1})``. Every node's outflow is then proportional to its own θ, which
    makes the fluid fractions of a step nonnegative (an M-matrix in θ,
    ``docs/theory/film.md``); in full film (θ = 1 on both sides) the fluxes are second order.
    Both splits are exact by default (``upwind_velocity`` =
    0): the flux is continuous and its derivative jumps by h̄ (θ_i − θ_{i+1}) times the
    velocity's derivative where a velocity changes sign, which is zero in full film and, for
    the Poiseuille part, at any solution (all interior nodes share one complementarity curve
    θ(p), so p_i = p_{i+1} means θ_i = θ_{i+1}). ``upwind_velocity`` = d > 0 smooths the Couette
    split for |c| <~ d at the price of a numerical diffusion h̄ d/2 (θ_i − θ_{i+1}).
    """
    dx = jnp.diff(kin.x)
    h_f = 0.5 * (kin.h[1:] + kin.h[:-1])
    poiseuille = -face_conductance(kin.h, params) / (12.0 * params.eta) * jnp.diff(p) / dx
    u_seal_f = 0.5 * (kin.u_seal[1:] + kin.u_seal[:-1])
    c = 0.5 * (kin.u_rod + u_seal_f) - 0.5 * (kin.w[1:] + kin.w[:-1])
    h_c = couette_face_gap(kin.h, c, params)
    couette = h_c * c
    if params.flow_factors is not None:
        # the full-film (theta = 1) Couette flux of the average Reynolds equation (its
        # pressure factor is in the conductance); its parts are linear in the fluid fraction,
        # which the splits below then carry. The shear flow factor's term is a Couette-like
        # flux of the gap: it takes the Couette part's gap.
        sliding = kin.u_rod - u_seal_f
        _, couette = params.flow_factors.fluxes(0.0, couette, h_c, 1.0, sliding,
                                                params.roughness)
    theta_i, theta_j = theta[:-1], theta[1:]
    c_pos, c_neg = positive_split(couette / h_c, params.upwind_velocity)
    v_pos, v_neg = positive_split(poiseuille / h_f, 0.0)
    couette = h_c * (c_pos * theta_i - c_neg * theta_j)
    poiseuille = h_f * (v_pos * theta_i - v_neg * theta_j)
    return poiseuille + couette, poiseuille, couette


def stored_volume_per_node(theta, h, x):
    """Lubricant volume per unit width held by each node's control volume [m²]."""
    return theta * h * control_lengths(x)


def effective_pressure(p, params: FilmParameters):
    """Pressure that loads the surfaces: p itself (JFO) or max(p, p_cav) (clamp)."""
    if params.mass_conserving:
        return p
    return jnp.maximum(p, params.p_cav)


def residual(p, theta, theta_old, kin: FilmKinematics, params: FilmParameters, dt: float,
             reservoir=0.0, p_inlet=None):
    """Film residual (2n,): mass balances then complementarity rows, interleaved per node.

    Row 2i is the mass balance of node i (scaled to [m/s]: divided by the control length),
    row 2i+1 its complementarity (mass-conserving) or θ_i - 1 = 0 (clamp). Edge nodes get
    (p - p_edge)/p_ref and θ - 1 (flooded); with ``params.outlet_supply = "rod"`` the x-max
    edge's θ row is the complementarity of its fill and the oil outside it
    (:func:`outlet_meniscus`, ``reservoir`` the oil outside at the start of the step).
    ``p_inlet``: the x-min edge pressure where it differs from ``params.p_inlet`` (a sealed
    pressure being ramped).
    """
    F, _, _ = face_fluxes(p, theta, kin, params)
    div = jnp.concatenate([F[:1], F[1:] - F[:-1], -F[-1:]])  # outflow - inflow per node
    rate = storage_rate(theta, theta_old, kin, params, dt)
    mass = (div + rate) / control_lengths(kin.x)
    n = p.shape[0]
    interior = jnp.arange(n)
    is_edge = (interior == 0) | (interior == n - 1)
    p_edge = jnp.where(interior == 0, params.p_inlet if p_inlet is None else p_inlet,
                       params.p_outlet)
    mass_rows = jnp.where(is_edge, (p - p_edge) / params.p_ref * _velocity_scale(kin), mass)
    if params.mass_conserving:
        comp = fischer_burmeister((p - params.p_cav) / params.p_ref, 1.0 - theta,
                                  params.smoothing)
    else:
        comp = theta - 1.0
    comp_rows = jnp.where(is_edge, theta - 1.0, comp)
    if params.outlet_supply == "rod":
        menisc = outlet_meniscus(F[-1] - rate[-1], theta, kin, dt, reservoir)  # (q_out)
        fill = kin.h[-1] * control_lengths(kin.x)[-1]
        comp_rows = comp_rows.at[-1].set(
            fischer_burmeister(1.0 - theta[-1], menisc / fill, params.smoothing))
    return jnp.stack([mass_rows, comp_rows], axis=1).reshape(-1)


def outlet_drag(theta, kin: FilmKinematics):
    """The oil the rod drags out of the x-max edge node onto itself [m²/s]: the edge's Couette
    flux θ h c⁺ (c the Couette velocity relative to the node, its positive part)."""
    c = 0.5 * (kin.u_rod + kin.u_seal[-1]) - kin.w[-1]
    return theta[-1] * kin.h[-1] * jnp.maximum(c, 0.0)


def outlet_meniscus(q_out, theta, kin: FilmKinematics, dt: float, reservoir):
    """The oil outside the x-max edge at the end of the step, off the rod (the meniscus) [m²]:

    .. math:: M = R + (q_{out} - D)\\,\\Delta t,

    R the oil outside at the start of the step that can reach the edge (the meniscus and the
    layer the entering rod brings, :mod:`sealehl.models.air_side`), q_out the edge's outflow
    (:func:`edge_flow_rates`) and D the part of it the rod drags away (:func:`outlet_drag`).
    The edge node is full (θ = 1) while M > 0, and only partly filled (θ < 1) when the
    meniscus is empty (M = 0): the complementarity 1 − θ ≥ 0, M ≥ 0, (1 − θ) M = 0, whose
    Fischer–Burmeister row (M scaled by the edge volume h L) replaces θ − 1 at that edge. Fully
    implicit: the film never takes more than is there."""
    return reservoir + (q_out - outlet_drag(theta, kin)) * dt


def storage_rate(theta, theta_old, kin: FilmKinematics, params: FilmParameters, dt: float):
    """Rate of change of the oil held by each node's moving control volume [m²/s] (zero for
    the stationary variant)."""
    if not params.transient:
        return jnp.zeros_like(theta)
    stored = stored_volume_per_node(theta, kin.h, kin.x)
    return (stored - stored_volume_per_node(theta_old, kin.h_old, kin.x_old)) / dt


def _velocity_scale(kin: FilmKinematics):
    """A velocity that gives the Dirichlet rows the size of the mass rows (for the norm only)."""
    return jnp.abs(kin.u_rod) + 1e-3


def edge_flow_rates(p, theta, theta_old, kin: FilmKinematics, params: FilmParameters, dt: float):
    """Flow rates per unit width through the x-min and x-max edges [m²/s], positive along +x.

    Each is the flux of the edge node's half control volume, so that
    ``q_inlet - q_outlet = d/dt (total stored volume)`` holds exactly (discrete conservation).
    The edges move with their nodes; the rates are relative to them.
    """
    F, _, _ = face_fluxes(p, theta, kin, params)
    rate = storage_rate(theta, theta_old, kin, params, dt)
    q_in = F[0] + rate[0]
    q_out = F[-1] - rate[-1]
    return q_in, q_out
