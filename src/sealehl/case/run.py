"""The run-control sections: ``[load]``, ``[friction]``, ``[dynamics]``, ``[solver]``,
``[output]`` (how the seal is pressed on, solid friction, time integration, Newton and step
control, what is recorded)."""

from __future__ import annotations

from typing import Annotated, Literal

from pydantic import AfterValidator, Field, model_validator

from .quantities import Force, Length, PositivePressure, PositiveTime, Section, Time, _positive, _si


class Output(Section):
    """What is recorded."""

    snapshots: list[Time] = Field(
        default_factory=list, description="times at which profiles along x are stored"
    )
    plots: bool = True
    frames: int = Field(
        0, ge=0, le=200,
        description="profiles at this many equally spaced times over the run for contact.gif "
        "(0: no animation)",
    )
    compare_stationary: bool = Field(
        False, description="also run the paper's stationary variant (v_rel = v_rod, no dh/dt) "
        "and store it as the group 'stationary' of results.nc, dashed in the figures",
    )
    checkpoint_interval: Time = Field(
        30.0, description="wall-clock time between checkpoints of the run in the output "
        "folder's .checkpoint/ (for sealehl run --resume); 0: none but at an interrupt or a "
        "failed write",
    )


class Solver(Section):
    """Newton and time-step control."""

    dt_initial: PositiveTime = 1e-2
    dt_max: PositiveTime = 2e-2
    dt_min: PositiveTime = 1e-8
    tolerance: float = Field(1e-9, gt=0.0, lt=1e-2, description="relative Newton tolerance")
    max_iterations: int = Field(25, ge=2, le=500)
    max_steps: int = Field(
        200_000, ge=1, le=100_000_000,
        description="most accepted time steps of a run: a run that needs more ends failed; "
        "a case whose end time / dt_max alone exceeds it is refused before it starts")
    max_cells: int = Field(
        100_000, ge=1, le=100_000_000,
        description="most finite elements of a seal mesh (estimated before meshing)")
    linear_solver: Literal["superlu", "pardiso", "auto"] = Field(
        "superlu", description="sparse direct solver of the seal model's Newton: SuperLU, or "
        "MKL pardiso (needs pypardiso; 'auto': pardiso where it imports)")
    reuse_factorization: bool = Field(
        False, description="seal model: keep the Newton factorization across iterations and "
        "steps while its increments contract (a chord iteration: a residual and a "
        "back-substitution per iterate) and refresh it where they do not; the steps then grow "
        "by the Newton-iteration equivalents of a solve")
    error_tolerance: float | None = Field(
        None, gt=0.0, lt=1.0, description="error-controlled time steps (seal model): the "
        "largest relative local error of a step (solid displacements over 1 um, the film "
        "content theta h over itself + 1 um), e.g. 1e-2; unset: the step grows when Newton "
        "converges in a few iterations")

    @model_validator(mode="after")
    def _check_steps(self) -> Solver:
        if not self.dt_min <= self.dt_initial <= self.dt_max:
            raise ValueError(
                f"needs dt_min <= dt_initial <= dt_max, got {self.dt_min}, {self.dt_initial}, "
                f"{self.dt_max} (s)"
            )
        return self


class Load(Section):
    """How the seal is pressed onto the rod (meshed seals)."""

    normal_force: Force | None = Field(
        None, description='holder force pressing the seal on the rod, e.g. "31.1 N"'
    )
    squeeze: Length | None = Field(
        None, description='or: holder moved this far toward the rod, e.g. "0.5 mm"'
    )
    mount_time: PositiveTime = Field(
        0.1, description="duration of the (quasi-static) mounting ramp, for viscoelastic rubber"
    )
    mount_steps: int = Field(12, ge=2, le=1000, description="geometric load steps of the mount")
    mount_film: bool = Field(
        True, description="solve the film while mounting (the oil is squeezed out)"
    )
    rest_time: Time = Field(
        0.0, description="the rig's idle time: the load held with the rod at rest between the "
        "mount and the motion (the squeeze film drains, the rubber relaxes)"
    )
    stage_film: Literal["auto", "motion", "transient"] = Field(
        "auto", description="the film of the mount and the rest: 'motion' (the film of "
        "[film]), 'transient' (the transient mass-conserving film with the contact-mean seal "
        "velocity, whatever [film] says of the motion: how the stationary comparison starts "
        "from the main run's rested state), 'auto' ('motion' for a transient [film], else "
        "'transient': a film without storage term carries nothing at rest)"
    )

    @model_validator(mode="before")
    @classmethod
    def _renamed(cls, data):
        if isinstance(data, dict) and "dwell_time" in data:
            raise ValueError("the key 'dwell_time' was renamed 'rest_time' (the rig's idle "
                             f"time before the motion): write rest_time = {data['dwell_time']!r}")
        return data

    def stage_film_for(self, film_transient: bool) -> str:
        """:attr:`stage_film` resolved for a ``[film]`` with (``film_transient``) or without a
        storage term: "motion" or "transient" ("auto": the motion's film if it has a storage
        term; a film without one carries nothing at rest, so the stages then solve the
        transient film)."""
        if self.stage_film != "auto":
            return self.stage_film
        return "motion" if film_transient else "transient"

    @model_validator(mode="after")
    def _one_load(self) -> Load:
        # (neither: only for a seal in a [gland], checked with the whole case)
        if self.normal_force is not None and self.squeeze is not None:
            raise ValueError('give exactly one of normal_force (e.g. "31.1 N") or squeeze '
                             '(e.g. "0.5 mm")')
        return self


class Friction(Section):
    """Solid (asperity) friction with stick/slip by elastic-slip return mapping: the cone is
    ``coefficient x p_solid`` ("coulomb") or ``shear_strength x A/A0`` ("contact-area", paper
    Eq. 14: a shear stress acting on the real contact area of Persson's theory)."""

    # the laws of sealehl.interface.friction (listed here, not read from its registry: that
    # module loads JAX, which validating a case does not need)
    model: Literal["coulomb", "contact-area", "none"] = "coulomb"
    coefficient: float = Field(0.8, ge=0.0, le=10.0, description="mu (paper: 0.8)")
    shear_strength: PositivePressure | None = Field(
        None, description="tau_contact of paper Eq. 14 [Pa] (model = 'contact-area')"
    )
    tangential_stiffness: Annotated[float, _si("pressure_per_length"),
                                    AfterValidator(_positive)] | None = Field(
        None, description="constant elastic-slip penalty k_t [Pa/m] (instead of elastic_slip)"
    )
    elastic_slip: Length | None = Field(
        None, description="slip before the cone is reached (k_t = mu p / elastic_slip); "
        "default 0.005 x the contact element size"
    )

    @model_validator(mode="after")
    def _one_stiffness(self) -> Friction:
        if self.tangential_stiffness is not None and self.elastic_slip is not None:
            raise ValueError("give friction.tangential_stiffness or friction.elastic_slip, "
                             "not both")
        if (self.model == "contact-area") != (self.shear_strength is not None):
            raise ValueError("friction.shear_strength is required by model = 'contact-area' "
                             f"and only used by it (model = {self.model!r})")
        return self


class Dynamics(Section):
    """Time integration of the seal solid."""

    inertia: bool = Field(True, description="dynamic (WBZ-alpha) or quasi-static")
    rho_inf: float = Field(0.8, ge=0.0, le=1.0, description="spectral radius: 1 = no dissipation")


