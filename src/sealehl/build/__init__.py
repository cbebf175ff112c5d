"""The case -> objects translator, the only one: :func:`build_model` turns a case into a model.

- :func:`build_model` — the rigid-pad film model (:mod:`.slider`) or the coupled seal model
  (:mod:`.seal`, with its mesh from :func:`mesh_for_case`)
- :func:`step_control` — the time-step rules of ``[solver]``
- :func:`check_inputs` — the checks of :func:`build_model` that read the user's files or refuse
  a size, without building the model
- :mod:`.motion` (``[motion]`` and its end time), :mod:`.material` (``[material]``),
  :mod:`.contact` (``[rod]``, ``[contact]``), :mod:`.film` (``[lubricant]``, ``[film]``),
  :mod:`.budget` (the work a case asks for, refused before anything is meshed or stepped)

The film and seal models load JAX, so :mod:`.slider`, :mod:`.seal` and :mod:`.contact` are
imported when a model is built (start-up time of the CLI).
"""

from __future__ import annotations

from ..case import Case, geometry_error, require_sections
from ..errors import CaseError
from ..geometry import Mesh
from .budget import check_mesh, check_work
from .motion import motion_for_case

__all__ = ["build_model", "check_inputs", "mesh_for_case", "step_control"]


def check_gland_run(case: Case) -> None:
    """A seal in a ``[gland]`` runs coupled (:func:`sealehl.build.gland.build_gland_seal`)
    with a sealed pressure; without one it is mounted statically only (``sealehl mount``)."""
    if case.gland is not None and not case.gland.pressure > 0:
        raise CaseError("gland.pressure = 0 Pa: the coupled run of a seal in a gland needs a "
                        "sealed pressure (it holds the seal on the outlet flank of the "
                        "frictionless groove), e.g. gland.pressure = \"1 MPa\"; mount it "
                        "statically with `sealehl mount CASE` (Python: "
                        "sealehl.mount_case(case))")


def check_solver_options(case: Case) -> None:
    """Error control (``solver.error_tolerance``) needs the seal model's error estimates, and
    reused factorizations (``solver.reuse_factorization``) its Newton."""
    tol = case.solver.error_tolerance
    if tol is not None and case.geometry.kind == "slider":
        raise CaseError(f"solver.error_tolerance = {tol:g}: error-controlled steps need the "
                        "seal model's error estimates; the rigid pad (geometry.kind = "
                        "'slider') steps by Newton's iteration count: remove the key")
    if case.solver.reuse_factorization and case.geometry.kind == "slider":
        raise CaseError("solver.reuse_factorization = true: reused factorizations are the "
                        "seal model's; the rigid pad (geometry.kind = 'slider') factorizes "
                        "each Newton iterate of its small film system: set it false or "
                        "remove the key")


def check_film_options(case: Case) -> None:
    """A starved air side (``film.outlet_supply = "rod"``) needs the seal model's
    mass-conserving transient film (its fluid fraction at the edge is the supply) and no
    stationary comparison (that film has no fluid fraction to starve)."""
    if case.film.outlet_supply != "rod":
        return
    need = {"geometry.kind": (case.geometry.kind != "slider", "a meshed seal, not 'slider'"),
            "film.cavitation": (case.film.cavitation == "mass-conserving", "'mass-conserving'"),
            "film.transient": (case.film.transient, "true"),
            "film.enabled": (case.film.enabled, "true"),
            "output.compare_stationary": (not case.output.compare_stationary, "false")}
    for key, (ok, allowed) in need.items():
        if not ok:
            section, name = key.split(".")
            value = getattr(getattr(case, section), name)
            value = str(value).lower() if isinstance(value, bool) else repr(value)
            raise CaseError(f"{key} = {value}: film.outlet_supply = 'rod' (the air side "
                            f"starved to the oil the rod carried out) needs {key} = {allowed}")


def step_control(case: Case):
    """The motion's step rules (:class:`~sealehl.solver.stepping.StepControl`) of a case's
    ``[solver]``: step limits, the step budget and the error tolerance."""
    from ..solver.stepping import StepControl

    c = case.solver
    return StepControl(c.dt_initial, c.dt_max, c.dt_min, max_steps=c.max_steps,
                       error_tolerance=c.error_tolerance)


def check_inputs(case: Case) -> None:
    """The checks of :func:`build_model` that read the user's files or refuse a size — the work
    estimate, the motion table, the mesh, the rod's spectrum — without building the model
    (CaseError; :func:`~sealehl.simulation.run` calls it before it touches the output folder
    and starts the stationary run, then builds the model while that run starts)."""
    check_gland_run(case)
    check_work(case, motion_for_case(case.motion).end_time)  # (reads the motion table)
    check_solver_options(case)
    check_film_options(case)
    if case.geometry.kind == "slider" and case.geometry.profile == "table":
        from .slider import gap_table_for_case

        gap_table_for_case(case)  # (reads geometry.gap_file)
    if case.geometry.kind != "slider":
        from .contact import contact_table_for_case  # (JAX: lazy)

        require_sections(case, "run")
        check_linear_solver(case)
        check_mesh(mesh_for_case(case), case)
        contact_table_for_case(case)  # (cached: the model's build reuses it)


def build_model(case: Case):
    """The model object for a case: the rigid-pad film model or the coupled seal model.

    A case whose estimated work exceeds its ``solver`` limits is refused first (CaseError)."""
    check_gland_run(case)
    motion = motion_for_case(case.motion)
    check_work(case, motion.end_time)
    check_solver_options(case)
    check_film_options(case)
    if case.geometry.kind == "slider":
        from .slider import build_slider  # (JAX: lazy)

        return build_slider(case, motion)
    require_sections(case, "run")
    check_linear_solver(case)
    mesh = mesh_for_case(case)
    check_mesh(mesh, case)
    if case.gland is not None:
        from .gland_seal import build_gland_seal  # (JAX: lazy)

        return build_gland_seal(_with_load(case), mesh, motion)
    from .seal import build_seal  # (JAX: lazy)

    return build_seal(case, mesh, motion)


def _with_load(case: Case) -> Case:
    """A gland case with its ``[load]`` (optional there: only the mount's steps and time)."""
    if case.load is not None:
        return case
    from ..case.run import Load

    return case.model_copy(update={"load": Load()})


def check_linear_solver(case: Case) -> None:
    """CaseError if ``solver.linear_solver = "pardiso"`` cannot be had here (no pypardiso);
    the solver module (JAX) is imported only for that question, off the checks' start-up."""
    if case.solver.linear_solver != "pardiso":
        return
    from ..solver.linear import pardiso_available

    if not pardiso_available():
        raise CaseError("solver.linear_solver = 'pardiso' needs pypardiso (Intel MKL), which does "
                        "not import here: pip install pypardiso (or sealehl[pardiso]), or use "
                        "'superlu' or 'auto' (pardiso where it imports, else SuperLU)")


def mesh_for_case(case: Case) -> Mesh:
    """The seal mesh of a case's ``[geometry]``: its kind's mesher (gmsh; or a user's .msh
    file); a CaseError of the mesh functions names the case field (``geometry.diameter``, not
    ``oring_mesh``)."""
    function, arguments = case.geometry.mesher()
    try:
        return function(**arguments)
    except CaseError as exc:
        raise geometry_error(exc, case.geometry.kind) from None
