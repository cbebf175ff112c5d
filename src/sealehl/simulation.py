"""Run a case: case -> model -> stepper -> recorder -> Dataset (-> writers).

:func:`build_model` is the one place that turns case sections into model objects;
:func:`simulate` steps the model and returns the results; :func:`run` also writes them.
"""

from __future__ import annotations

import contextlib
import os
from collections.abc import Callable, Iterable
from pathlib import Path

import numpy as np
import xarray as xr

from .budget import check_mesh, check_work
from .case import Case, case_to_toml, load_case
from .errors import CaseError, SimulationError
from .motion_from_case import motion_for_case
from .results import Recorder, frame_times, write_results
from .solver.stepping import StepControl, StepInfo, run_steps


def build_model(case: Case):
    """The model object for a case: the rigid-pad film model or the coupled seal model.

    A case whose estimated work exceeds its ``solver`` limits is refused first (CaseError)."""
    check_work(case)
    if case.geometry.kind == "slider":
        return _build_slider(case)
    case.require_seal_sections()
    return _build_seal(case)


def _film_parameters(case: Case, p_ref: float):
    from .film import reynolds as rey

    return rey.FilmParameters(
        eta=case.lubricant.eta,
        p_inlet=case.film.inlet_pressure,
        p_outlet=case.film.outlet_pressure,
        p_cav=case.film.cavitation_pressure,
        p_ref=max(p_ref, abs(case.film.inlet_pressure), abs(case.film.outlet_pressure), 1.0),
        mass_conserving=case.film.cavitation == "mass-conserving",
        transient=case.film.transient,
    )


def _build_slider(case: Case):
    from .film.slider import SliderFilm, gap_profile

    g = case.geometry
    motion = motion_for_case(case.motion)
    x = np.linspace(0.0, g.length, g.nodes)
    h0 = gap_profile(
        x, g.profile, length=g.length, h_inlet=g.h_inlet, h_outlet=g.h_outlet, h_land=g.h_land,
        h_pocket=g.h_pocket, pocket_start=g.pocket_start, pocket_end=g.pocket_end,
        step_position=g.step_position,
    )
    # Pressure scale: the hydrodynamic pressure 6 eta U L / h^2 at the largest speed (only the
    # complementarity rows use it).
    u_ref = max(motion.max_speed, abs(g.approach_velocity) * g.length / float(np.min(h0)), 1e-6)
    p_ref = 6.0 * case.lubricant.eta * u_ref * g.length / float(np.min(h0)) ** 2
    return SliderFilm(
        x, h0, motion, _film_parameters(case, p_ref), width=g.width,
        approach_velocity=g.approach_velocity,
        tolerance=case.solver.tolerance, max_iterations=case.solver.max_iterations,
    )


def mesh_for_case(case: Case):
    """The seal mesh of a case's ``[geometry]`` (gmsh; or a user's .msh file)."""
    from . import geometry as geo

    g = case.geometry
    common = {"contact_element_size": g.contact_element_size, "element_size": g.element_size,
              "growth": g.growth}
    if g.kind == "oring":
        center = g.y_offset + g.diameter / 2.0
        return geo.oring_mesh(g.diameter, contact_half_width=g.contact_half_width,
                              held_angle=g.held_angle, center_height=center,
                              contact_layers=g.contact_layers, **common)
    if g.kind == "rectangle":
        return geo.rectangle_mesh(g.length, g.height, y0=g.y_offset, **common)
    if g.kind == "lip":
        return geo.lip_mesh(g.points, film_segment=g.film_segment, held_segment=g.held_segment,
                            spline=g.spline, **common)
    return geo.read_msh(g.file, scale=g.scale)


def _build_seal(case: Case):
    from .contact import CappedWall, NoContact
    from .contact.from_case import contact_table_for_case
    from .coupled import SealModel
    from .materials import from_case as material_from_case
    from .materials import small_strain_moduli
    from .solid.rigid_contact import Coulomb, smooth_wall

    g = case.geometry
    mesh = mesh_for_case(case)
    check_mesh(mesh, case)
    material = material_from_case(case.material)
    E = small_strain_moduli(material)[2]
    l_c = g.contact_element_size
    table = contact_table_for_case(case)
    wall_stiffness = 100.0 * E / l_c  # the penalty scale of FE contact codes (docs/solid.md)
    if isinstance(table, NoContact):
        # smooth rod: a C-infinity penalty wall with the same stiffness, whose exponential tail
        # keeps the force-driven mount regular at first touch (the C1 hard wall has no
        # stiffness at zero gap, and Newton diverged there)
        solid_pressure, area_ratio = smooth_wall(wall_stiffness, 1e-3 * l_c), None
    else:
        law = CappedWall.of(table, wall_stiffness)
        solid_pressure, area_ratio = law.pressure_at, law.area_at
    fr = case.friction
    friction = None
    if fr.model == "contact-area" and area_ratio is None:
        raise CaseError("friction.model = 'contact-area' needs a rough rod (A/A0 of Persson's "
                        "theory); rod.roughness = 'smooth' has no real contact area")
    if (fr.model == "coulomb" and fr.coefficient > 0.0) or fr.model == "contact-area":
        # ABAQUS's default penalty friction: the cone is reached after an elastic slip of
        # 0.005 x the contact element size, on every node whatever its pressure
        slip = None if fr.tangential_stiffness is not None else (
            fr.elastic_slip if fr.elastic_slip is not None else 5e-3 * l_c)
        friction = Coulomb(fr.coefficient, k_t=fr.tangential_stiffness, smoothing=8,
                           elastic_slip=slip, shear_strength=fr.shear_strength)
    film_x = mesh.nodes[mesh.node_sets["film"], 0]
    axisym = g.plane == "axisymmetric"
    extent = (film_x.max() - film_x.min()) * (2 * np.pi * g.y_offset if axisym else g.width)
    if case.load.normal_force is not None:
        p_ref = case.load.normal_force / extent  # the mean contact pressure over the film zone
    else:
        p_ref = E * case.load.squeeze / float(np.ptp(mesh.nodes[:, 1]))
    return SealModel(
        mesh, material, plane=g.plane, width=None if axisym else g.width,
        density=case.material.density, solid_pressure=solid_pressure, area_ratio=area_ratio,
        friction=friction,
        # a smoother complementarity (ab = 5e-7) keeps the coupled Newton quadratic where the
        # film ruptures at the contact edges (docs/theory/coupled.md)
        film=_film_parameters(case, p_ref)._replace(smoothing=1e-3),
        film_enabled=case.film.enabled,
        relative_velocity=case.film.relative_velocity, normal_force=case.load.normal_force,
        squeeze=case.load.squeeze,
        motion=motion_for_case(case.motion),
        rho_inf=case.dynamics.rho_inf if case.dynamics.inertia else None,
        mount_steps=case.load.mount_steps, mount_time=case.load.mount_time,
        # a film without storage term at rest is singular with mass-conserving cavitation
        # (p = p_cav everywhere and the fluid fraction undetermined): mount it dry then
        mount_film=(case.load.mount_film and case.film.enabled
                    and (case.film.transient or case.film.cavitation == "clamp")),
        dwell_time=case.load.dwell_time,
        tolerance=case.solver.tolerance, max_iterations=case.solver.max_iterations,
    )


class _ProgressBar:
    """A rich progress bar of simulated time, step size and Newton iterations: a hook taking
    each :class:`StepInfo` (None stops it). ``follow`` adds a row for a run in another process:
    a callable returning its latest ``(time, dt, iterations)`` or None, read at each update."""

    def __init__(self, t_end: float, follow: Callable[[], tuple | None] | None = None) -> None:
        from rich.progress import BarColumn, Progress, TextColumn, TimeElapsedColumn

        self._bar = Progress(
            TextColumn("[bold]{task.description}"), BarColumn(),
            TextColumn("t = {task.completed:.4g} s"), TextColumn("dt = {task.fields[dt]:.2e} s"),
            TextColumn("Newton {task.fields[its]}"), TimeElapsedColumn(), transient=False,
        )
        self._task = self._bar.add_task("sealehl", total=t_end, dt=0.0, its=0)
        self._follow = follow
        self._other = (self._bar.add_task("stationary", total=t_end, dt=0.0, its=0)
                       if follow is not None else None)
        self._bar.start()

    def __call__(self, info: StepInfo | None) -> None:
        if info is None:
            self.stop()
            return
        self._bar.update(self._task, completed=info.time, dt=info.dt, its=info.iterations)
        self.refresh()

    def refresh(self) -> None:
        """Update the followed run's row."""
        latest = self._follow() if self._follow is not None else None
        if latest is not None:
            t, dt, its = latest
            self._bar.update(self._other, completed=t, dt=dt, its=its)

    def stop(self) -> None:
        self.refresh()
        self._bar.stop()


def simulate(
    case: Case | str | Path | None = None,
    *,
    overrides: list[str] | None = None,
    progress: bool = False,
    hooks: Iterable[Callable[[StepInfo], None]] = (),
    fields: list | None = None,
) -> xr.Dataset:
    """Run a case and return its results Dataset (DESIGN.md §7 variable names, SI units).

    Parameters
    ----------
    case
        A :class:`Case`, a path to a case file, or None for the bundled default case.
    overrides
        ``section.key=value`` strings (only when ``case`` is a path or None).
    progress
        Show a progress bar on the terminal.
    hooks
        Extra callables receiving every accepted :class:`StepInfo`.
    fields
        A list that receives ``(time, model.fields(state))`` at the snapshot times, for models
        with a mesh (the VTU writer's input).

    If the run fails, the Dataset holds every step computed so far and has
    ``attrs["status"] == "failed"`` with the reason in ``attrs["failure"]``; no exception is
    raised for a failed simulation (invalid input still raises :class:`CaseError`).
    """
    if not isinstance(case, Case):
        case = load_case(case, overrides)
    model = build_model(case)
    frames = frame_times(case.end_time, case.output.frames)
    recorder = Recorder(model, case.output.snapshots, frames)
    consumers = [recorder, *hooks]
    if fields is not None and hasattr(model, "fields"):
        consumers.append(lambda info: fields.append((info.time, model.fields(info.state)))
                         if recorder.is_snapshot(info) else None)
    bar = _ProgressBar(case.end_time) if progress else None
    if bar:
        consumers.append(bar)
    control = StepControl(case.solver.dt_initial, case.solver.dt_max, case.solver.dt_min,
                          max_steps=case.solver.max_steps)
    failure = None
    try:
        for info in run_steps(model, case.end_time, control, model.motion.kinks,
                              case.output.snapshots):
            for consumer in consumers:
                consumer(info)
    except SimulationError as exc:
        failure = str(exc)
    finally:
        if bar:
            bar(None)
    ds = recorder.dataset(
        {"case": case_to_toml(case), "case_title": case.title, "assumed_defaults": ""}
    )
    if failure:
        ds.attrs["status"] = "failed"
        ds.attrs["failure"] = failure
    return ds


def run(
    case: Case | str | Path | None = None,
    out_dir: str | Path = "out",
    *,
    overrides: list[str] | None = None,
    progress: bool = False,
    plots: bool | None = None,
) -> xr.Dataset:
    """Simulate a case and write ``results.nc``, ``timeseries.csv`` and plots to ``out_dir``.

    With ``output.compare_stationary`` the :func:`stationary_variant` is run too and written as
    the group "stationary" of ``results.nc`` (dashed in the figures); its status is
    ``ds.attrs["stationary_status"]`` (and ``"stationary_failure"``).

    Returns the Dataset; check ``ds.attrs["status"]`` (``"completed"`` or ``"failed"``).
    """
    if not isinstance(case, Case):
        case = load_case(case, overrides)
    fields: list = []
    stationary = None
    # the stationary variant runs in a second process meanwhile (a second core; a separate
    # interpreter, so user scripts without a __main__ guard are safe)
    background = (_Background(stationary_variant(case)) if case.output.compare_stationary
                  else contextlib.nullcontext())
    with background as job:
        # a row for each run (the child reports its steps through a file)
        bar = (_ProgressBar(case.end_time, follow=job.progress if job else None)
               if progress else None)
        try:
            ds = simulate(case, hooks=[bar] if bar else (), fields=fields)
            if job:
                stationary = job.result(wait=bar.refresh if bar else None)
        finally:
            if bar:
                bar.stop()
    if stationary is not None:
        ds.attrs["stationary_status"] = stationary.attrs["status"]
        if stationary.attrs["status"] == "failed":
            ds.attrs["stationary_failure"] = stationary.attrs["failure"]
    extra = None
    if fields:

        def extra(folder):
            from .vtu import VTUSeries, stress_cell_data

            series = VTUSeries(folder / "vtu", fields[0][1]["mesh"])
            for t, f in fields:
                series.write(t, f["u"], velocity=f["velocity"], film_data=f["film"],
                             cell_data=stress_cell_data(f["stress"]))

    write_results(ds, out_dir, plots=case.output.plots if plots is None else plots, extra=extra,
                  stationary=stationary)
    return ds


class _Background:
    """:func:`simulate` of a case in a child Python process (a context manager).

    The case goes to the child as its TOML text (SI values), the results come back as a NetCDF
    file in a temporary folder. If the child dies, :meth:`result` is an empty Dataset marked
    failed with the child's last error line.
    """

    def __init__(self, case: Case):
        self.case = case

    def __enter__(self):
        import subprocess
        import sys
        import tempfile

        self._tmp = tempfile.TemporaryDirectory(prefix="sealehl-")
        folder = Path(self._tmp.name)
        # names not from a case file (case_from_dict, --set) are from the working directory:
        # made absolute, as the child reads its case from this temporary folder
        (folder / "case.toml").write_text(case_to_toml(self.case, files_from=Path.cwd()))
        code = ("import sys; from sealehl.simulation import _simulate_to_file; "
                "_simulate_to_file(*sys.argv[1:])")
        self._log = open(folder / "stderr.txt", "w")  # closed in __exit__
        self._progress = folder / "progress.txt"
        self._proc = subprocess.Popen(
            [sys.executable, "-c", code, str(folder / "case.toml"), str(folder / "results.nc"),
             str(self._progress)],
            stdout=subprocess.DEVNULL, stderr=self._log)
        return self

    def progress(self) -> tuple[float, float, int] | None:
        """The child's last accepted step (time, dt, Newton iterations), or None before one."""
        try:
            t, dt, its = self._progress.read_text().split()
            return float(t), float(dt), int(its)
        except (OSError, ValueError):  # not written yet, or caught mid-write
            return None

    def result(self, wait: Callable[[], None] | None = None) -> xr.Dataset:
        """Wait for the child (calling ``wait`` every 0.2 s meanwhile) and read its results."""
        import time

        while self._proc.poll() is None:
            if wait is not None:
                wait()
            time.sleep(0.2)
        err = (Path(self._tmp.name) / "stderr.txt").read_text()
        path = Path(self._tmp.name) / "results.nc"
        if self._proc.returncode == 0 and path.exists():
            return xr.load_dataset(path, engine="h5netcdf")
        lines = [line for line in err.strip().splitlines() if line.strip()]
        reason = lines[-1] if lines else f"exit code {self._proc.returncode}"
        return xr.Dataset(attrs={"status": "failed", "failure": f"child process: {reason}"})

    def __exit__(self, *exc) -> None:
        if self._proc.poll() is None:
            self._proc.kill()
            self._proc.wait()
        self._log.close()
        self._tmp.cleanup()


def _simulate_to_file(case_path: str, nc_path: str, progress_path: str | None = None) -> None:
    """Child-process entry of :class:`_Background`: simulate a case file into NetCDF, writing
    each accepted step's ``time dt iterations`` to ``progress_path`` (replaced each time)."""
    hooks = []
    if progress_path is not None:
        target = Path(progress_path)
        scratch = target.with_suffix(".tmp")

        def report(info: StepInfo) -> None:
            scratch.write_text(f"{float(info.time)!r} {float(info.dt)!r} {int(info.iterations)}")
            os.replace(scratch, target)

        hooks.append(report)
    simulate(case_path, hooks=hooks).to_netcdf(nc_path, engine="h5netcdf")


def stationary_variant(case: Case) -> Case:
    """The paper's "stationary" comparison model of a case: the film sees the rod velocity
    (v_rel = v_rod, the seal's own motion ignored), has no storage term (no dh/dt) and limits
    the pressure at the cavitation pressure (clamp: without a storage term the fluid fraction
    of a film at rest at the cavitation pressure is undetermined). It records the snapshots but
    no animation frames."""
    film = case.film.model_copy(update={"transient": False, "relative_velocity": "rod",
                                        "cavitation": "clamp"})
    # no animation frames: landing on 30 extra times cost the clamp-cavitation Newton many
    # failed steps (148 s instead of 46 s for the rig); its snapshots are kept for profiles.png
    output = case.output.model_copy(update={"compare_stationary": False, "frames": 0})
    return case.model_copy(update={"film": film, "output": output,
                                   "title": f"{case.title} (stationary)"})
