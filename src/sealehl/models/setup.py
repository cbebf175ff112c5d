"""The parameters of the coupled seal model, grouped: the seal's physics and the numerics.

:class:`SealSetup` — what the seal is (plane, rubber density, the rod's asperity law, friction,
film, inertia); :class:`Numerics` — how its equations are solved (Newton tolerance and
iterations, the length scale of the unknowns, the linear solver). The load and the stages of a
run are :mod:`sealehl.protocol.stages`.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

from ..film.reynolds import FilmParameters
from ..solver.linear import BACKENDS


@dataclass(frozen=True)
class SealSetup:
    """The seal on the rod with its film.

    plane, width, density
        ``"strain"`` (with the out-of-plane ``width`` [m]) or ``"axisymmetric"``; rubber
        density [kg/m^3].
    solid_pressure, area_ratio
        Asperity law p_solid(h) [Pa] and A/A0(h) (JAX-differentiable callables).
    friction
        The solid friction law (:mod:`sealehl.interface`, e.g. Coulomb stick/slip) or None
        (frictionless).
    film, film_enabled, relative_velocity
        Film constants; solve the film; which seal velocity enters the Couette term.
    rho_inf
        Spectral radius of the WBZ-alpha method, or None for quasi-static motion.
    rod_offset
        The rod surface sits this far below the lowest film node before mounting [m] (so the
        first contact pressure is small); default from the asperity law.
    film_gap
        The gap the film sees as a function of the finite-element gap (a rough rod: Persson's
        mean separation at the asperity pressure, :class:`sealehl.contact.laws.MeanSeparation`);
        None: the gap itself with a 1 nm floor (:func:`sealehl.interface.fluid.film_gap`).
    stage_film, stage_relative_velocity
        The film constants and seal velocity of the stages before the motion (mount, rest)
        where they differ from the motion's (None: ``film``, ``relative_velocity``): the
        paper's stationary comparison mounts and rests on the transient mass-conserving film
        of the main run and switches to its stationary film for the motion.
    """

    solid_pressure: Callable
    film: FilmParameters
    friction: object | None = None
    area_ratio: Callable | None = None
    plane: str = "strain"
    width: float | None = None
    density: float = 1250.0
    film_enabled: bool = True
    relative_velocity: str = "contact-mean"
    rho_inf: float | None = 0.8
    rod_offset: float | None = None
    stage_film: FilmParameters | None = None
    stage_relative_velocity: str | None = None
    film_gap: Callable | None = None


@dataclass(frozen=True)
class Numerics:
    """Newton's ``tolerance`` (scaled increment / scaled residual rows) and
    ``max_iterations``; ``length_scale`` of the solid unknowns [m] (default: the smallest film
    node spacing); ``linear_solver``: "superlu", "pardiso" or "auto";
    ``reuse_factorization``: keep factorizations across iterations and steps
    (:class:`~sealehl.solver.newton.FactorReuse`)."""

    tolerance: float = 1e-8
    max_iterations: int = 25
    length_scale: float | None = None
    linear_solver: str = "superlu"
    reuse_factorization: bool = False

    def __post_init__(self) -> None:
        if self.linear_solver not in BACKENDS:
            raise ValueError(f"linear_solver = {self.linear_solver!r}; allowed: "
                             f"{', '.join(BACKENDS)}")
