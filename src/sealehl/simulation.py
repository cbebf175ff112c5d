"""Run a case: case -> model -> stepper -> recorder -> Dataset (-> writers).

:func:`build_model` is the one place that turns case sections into model objects;
:func:`simulate` steps the model and returns the results; :func:`run` also writes them.
"""

from __future__ import annotations

import contextlib
import os
import signal
import threading
from collections.abc import Callable, Iterable
from pathlib import Path

import numpy as np
import xarray as xr

from .budget import check_mesh, check_work
from .case import Case, case_to_toml, load_case
from .checkpoint import FOLDER as CHECKPOINT_FOLDER
from .checkpoint import STATIONARY as STATIONARY_FOLDER
from .checkpoint import Checkpoint, Checkpointer, output_folder_of, read_checkpoint
from .errors import CaseError, OutputError, RunInterrupted, SimulationError
from .motion_from_case import motion_for_case
from .outdir import OutputLock
from .results import (
    Recorder,
    check_output_folder,
    frame_times,
    os_reason,
    remove_stale_temp,
    write_results,
)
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
    """The seal mesh of a case's ``[geometry]`` (gmsh; or a user's .msh file); a CaseError of
    the mesh functions names the case field (``geometry.diameter``, not ``oring_mesh``)."""
    from .case import geometry_error

    try:
        return _mesh_for_case(case)
    except CaseError as exc:
        raise geometry_error(exc, case.geometry.kind) from None


def _mesh_for_case(case: Case):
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


class _Sigint:
    """Ctrl-C (SIGINT) and SIGTERM (sent by ``timeout``, batch schedulers, ``kill``) during a
    run, in the main thread (elsewhere Python's own handling; a signal handled by the program
    already is left to it): KeyboardInterrupt at once while a step is solved (the step is
    dropped), held back while an accepted step is recorded or a checkpoint or the outputs are
    written (raised when that is done, so the records stay whole), and ignored while an
    interrupted run is being saved. :attr:`signum` is the signal that stopped the run.
    One instance per process (:data:`_SIGINT`); entering it again nests."""

    def __init__(self) -> None:
        self._depth = 0
        self._old: dict = {}
        self._hold = 0
        self._ignore = 0
        self._pending = False
        self.signum = signal.SIGINT

    def __enter__(self):
        if self._depth == 0:
            self.signum = signal.SIGINT
            if threading.current_thread() is threading.main_thread():
                for sig, default in ((signal.SIGINT, signal.default_int_handler),
                                     (getattr(signal, "SIGTERM", None), signal.SIG_DFL)):
                    if sig is not None and signal.getsignal(sig) is default:
                        self._old[sig] = signal.signal(sig, self._handle)
        self._depth += 1
        return self

    def __exit__(self, *exc) -> None:
        self._depth -= 1
        if self._depth == 0:
            for sig, old in self._old.items():
                signal.signal(sig, old)
            self._old = {}
            self._pending = False

    def _handle(self, signum, frame) -> None:
        if self._ignore:
            return
        self.signum = signum
        if self._hold:
            self._pending = True
            return
        raise KeyboardInterrupt

    @contextlib.contextmanager
    def held(self):
        """Hold the signal back inside; raise it at the end (unless another exception is
        raised)."""
        self._hold += 1
        try:
            yield
        finally:
            self._hold -= 1
        if not self._hold and self._pending and not self._ignore:
            self._pending = False
            raise KeyboardInterrupt

    @contextlib.contextmanager
    def ignored(self):
        """Ignore the signals inside (the interrupted run is being saved)."""
        self._ignore += 1
        try:
            yield
        finally:
            self._ignore -= 1
            self._pending = False

    def name(self) -> str:
        """The stopping signal's words in messages: "" for Ctrl-C, " by SIGTERM" else."""
        return "" if self.signum == signal.SIGINT else f" by {signal.Signals(self.signum).name}"


_SIGINT = _Sigint()


def _interrupt_message(ds, where: str) -> str:
    how = _SIGINT.name()
    if ds is None or ds.sizes.get("time", 0) == 0:
        return f"interrupted{how} before the first step: nothing computed"
    return (f"interrupted{how} at t = {float(ds['time'].values[-1]):.6g} s after "
            f"{ds.sizes['time'] - 1} steps; {where}")


def _interrupted(message: str, ds=None, out=None) -> RunInterrupted:
    """RunInterrupted with the stopping signal's number (``signum``: SIGINT or SIGTERM)."""
    return RunInterrupted(message, ds, out, int(_SIGINT.signum))


def simulate(
    case: Case | str | Path | None = None,
    *,
    overrides: list[str] | None = None,
    progress: bool = False,
    hooks: Iterable[Callable[[StepInfo], None]] = (),
    fields: list | None = None,
    checkpoint: str | Path | Checkpointer | None = None,
    resume: str | Path | Checkpoint | None = None,
    _model=None,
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
    checkpoint
        A folder for checkpoints of the run (``sealehl.checkpoint``): one every
        ``output.checkpoint_interval`` seconds of wall-clock time and one when the run is
        interrupted.
    resume
        A checkpoint folder (or an output folder holding ``.checkpoint/``): continue that run
        (its case; give no ``case``). The result is the Dataset of the whole run, the same as
        an uninterrupted run's.

    If the run fails, the Dataset holds every step computed so far and has
    ``attrs["status"] == "failed"`` with the reason in ``attrs["failure"]``; no exception is
    raised for a failed simulation (invalid input still raises :class:`CaseError`). Ctrl-C
    raises :class:`~sealehl.errors.RunInterrupted` (a KeyboardInterrupt) holding the steps so
    far (``attrs["status"] == "interrupted"``), after writing a checkpoint if asked to; so
    does SIGTERM (``signum`` 15).
    """
    ckpt = None
    if resume is not None:
        if case is not None or overrides:
            raise CaseError("resume: the case comes from the checkpoint; give no case or "
                            "overrides with it")
        ckpt = resume if isinstance(resume, Checkpoint) else read_checkpoint(resume)
        case = ckpt.case()
    if not isinstance(case, Case):
        case = load_case(case, overrides)
    saver = checkpoint
    if checkpoint is not None and not isinstance(checkpoint, Checkpointer):
        saver = Checkpointer(checkpoint, case_to_toml(case, files_from=Path.cwd()),
                             case.output.checkpoint_interval)
    finished = ckpt is not None and ckpt.finished  # only the outputs were left to write
    # (_model: the case's model, built already by run, which checks the input before the run)
    model = None if finished else _model if _model is not None else build_model(case)
    frames = frame_times(case.end_time, case.output.frames)
    recorder = Recorder(model, case.output.snapshots, frames)
    start = None
    if ckpt is not None:
        recorder.restore(ckpt.recorder)
        if fields is not None:
            fields.extend(ckpt.fields)
        start = None if finished else (ckpt.state, ckpt.stepper)
    # the records (kept whole in a checkpoint), then the observers
    data = [recorder]
    if fields is not None and hasattr(model, "fields"):
        data.append(lambda info: fields.append((info.time, model.fields(info.state)))
                    if recorder.is_snapshot(info) else None)
    consumers = list(hooks)
    bar = _ProgressBar(case.end_time) if progress else None
    if bar:
        consumers.append(bar)
    if saver is not None:
        saver.recorder, saver.fields = recorder, fields
        if start is not None:
            saver.position = start
    control = StepControl(case.solver.dt_initial, case.solver.dt_max, case.solver.dt_min,
                          max_steps=case.solver.max_steps)
    failure = ckpt.failure if finished else None
    interrupted = False
    with _SIGINT:
        try:
            if not finished:
                for info in run_steps(model, case.end_time, control, model.motion.kinks,
                                      case.output.snapshots, start=start):
                    with _SIGINT.held():
                        for consumer in data:
                            consumer(info)
                        recorder.check_finite()  # a NaN or inf ends the run as failed
                        if saver is not None:
                            saver.advance(info.state, info.stepper)
                        for consumer in consumers:
                            consumer(info)
        except SimulationError as exc:
            failure = str(exc)
        except KeyboardInterrupt:
            interrupted = True
        finally:
            if bar:
                bar(None)
        if saver is not None:
            saver.status = ("interrupted" if interrupted else "failed" if failure
                            else "completed")
            saver.failure = failure
    ds = recorder.dataset(
        {"case": case_to_toml(case), "case_title": case.title, "assumed_defaults": ""}
    )
    if failure:
        ds.attrs["status"] = "failed"
        ds.attrs["failure"] = failure
    if interrupted:
        ds.attrs["status"] = "interrupted"
        where = "no checkpoint"
        if saver is not None:
            with _SIGINT, _SIGINT.ignored():
                path = saver.save()
            where = f"checkpoint in {saver.folder}" if path else "no checkpoint"
        raise _interrupted(_interrupt_message(ds if recorder.times else None, where), ds)
    return ds


def run(
    case: Case | str | Path | None = None,
    out_dir: str | Path = "out",
    *,
    overrides: list[str] | None = None,
    progress: bool = False,
    plots: bool | None = None,
    hooks: Iterable[Callable[[StepInfo], None]] = (),
    resume: str | Path | None = None,
    restart: bool = False,
) -> xr.Dataset:
    """Simulate a case and write ``results.nc``, ``timeseries.csv`` and plots to ``out_dir``.

    With ``output.compare_stationary`` the :func:`stationary_variant` is run too and written as
    the group "stationary" of ``results.nc`` (dashed in the figures); its status is
    ``ds.attrs["stationary_status"]`` (and ``"stationary_failure"``).

    Every input check (the case, its size limits, its input files, the mesh) comes first, then
    the output folder is checked (it can be created and written, the NetCDF backend works):
    a :class:`CaseError` from either changes nothing in ``out_dir``. The run then holds a lock
    on the folder (``out_dir/.sealehl.lock``; a second run into it is refused with a
    CaseError). While the run goes on, its checkpoint is kept in ``out_dir/.checkpoint/``
    (every ``output.checkpoint_interval`` seconds) and removed once the outputs are written.
    A folder holding the checkpoint of an unfinished run is refused (CaseError) unless
    ``restart=True``, which deletes it. ``resume=DIR`` continues the unfinished run of the
    output folder ``DIR`` from its checkpoint (give no case) and writes its outputs there
    (:func:`resume`); input files that changed since the run started are refused.

    Ctrl-C or SIGTERM writes the steps so far (``status = "interrupted"``) and the checkpoint, then raises
    :class:`~sealehl.errors.RunInterrupted` (a KeyboardInterrupt). Outputs that cannot be
    written at the end raise :class:`~sealehl.errors.OutputError`, the run kept in its
    checkpoint. ``hooks`` receive every accepted :class:`StepInfo` (as for :func:`simulate`).

    Returns the Dataset; check ``ds.attrs["status"]`` (``"completed"`` or ``"failed"``).
    """
    ckpt = None
    if resume is not None:
        if case is not None or overrides:
            raise CaseError(f"resume {str(resume)!r}: the case comes from the checkpoint; give "
                            "no case or overrides with it")
        if restart:
            raise CaseError(f"resume {str(resume)!r}: restart starts the run over; give one "
                            "of them")
        if isinstance(resume, str) and not resume:
            raise CaseError("resume '': an empty folder name; give the output folder")
        out_dir = output_folder_of(resume)  # (the checkpoint folder itself: its output folder)
        ckpt = read_checkpoint(out_dir)  # (also refuses input files that changed)
        case = ckpt.case()
    elif not isinstance(case, Case):
        case = load_case(case, overrides)
    # every input check before the folder is touched and the stationary run started
    model = None if ckpt is not None and ckpt.finished else build_model(case)
    out = check_output_folder(out_dir)  # CaseError naming the folder; leaves nothing behind
    with OutputLock(out):  # (CaseError: in use by another run)
        return _run_locked(case, out, ckpt, model, restart=restart, progress=progress,
                           plots=plots, hooks=hooks)


def _unfinished_run(out: Path, folder: Path, restart: bool) -> None:
    """Before a new run into ``out``: refuse a folder that holds an unfinished run's
    checkpoint (unless ``restart``); remove what is left of an earlier run's checkpoint."""
    import json
    import shutil

    from .checkpoint import FILE, STEPPING

    if (folder / FILE).is_file() and not restart:
        try:
            info = json.loads((folder / "checkpoint.json").read_text())
        except (OSError, ValueError):
            info = {}
        status, t = info.get("status", "unknown"), info.get("time")
        at = f"t = {t:.6g} s, " if isinstance(t, (int, float)) else ""
        what = (f"stopped at {at}status {status}" if status in STEPPING or status == "unknown"
                else f"status {status}, its outputs not written")
        raise CaseError(f"output folder {str(out)!r} holds an unfinished run ({what}): continue "
                        f"it with: sealehl run --resume {out}, or start over with --restart "
                        "(deletes its checkpoint; Python: sealehl.run(..., restart=True))")
    # (restart, or only leftovers of a run killed before its first step: a new run)
    shutil.rmtree(folder, ignore_errors=True)


def _run_locked(case: Case, out: Path, ckpt, model, *, restart: bool, progress: bool,
                plots: bool | None, hooks) -> xr.Dataset:
    """:func:`run` once the input is checked and the output folder locked."""
    from .checkpoint import FILE

    folder = out / CHECKPOINT_FOLDER
    if ckpt is None:
        _unfinished_run(out, folder, restart)
    elif not (folder / FILE).is_file():  # (resumed by another run meanwhile)
        raise CaseError(f"resume {str(out)!r}: no checkpoint there any more; another run "
                        "finished it meanwhile")
    remove_stale_temp(out)  # temporary folders of writers killed before they removed theirs
    saver = Checkpointer(folder, case_to_toml(case, files_from=Path.cwd()),
                         case.output.checkpoint_interval,
                         inputs=getattr(ckpt, "inputs", None) or None)
    fields: list = []
    ds = stationary = None
    with _SIGINT:
        # the stationary variant runs in a second process meanwhile (a second core; a separate
        # interpreter, so user scripts without a __main__ guard are safe)
        background = (_Background(stationary_variant(case), folder / STATIONARY_FOLDER)
                      if case.output.compare_stationary else contextlib.nullcontext())
        try:
            with background as job:
                # a row for each run (the child reports its steps through a file)
                bar = (_ProgressBar(case.end_time, follow=job.progress if job else None)
                       if progress else None)
                try:
                    ds = simulate(None if ckpt else case, hooks=[*hooks, bar] if bar else hooks,
                                  fields=fields, checkpoint=saver, resume=ckpt, _model=model)
                    if job:
                        stationary = job.result(wait=bar.refresh if bar else None)
                except KeyboardInterrupt as exc:
                    with _SIGINT.ignored():
                        if isinstance(exc, RunInterrupted):
                            ds = exc.dataset
                        elif ds is not None:  # done stepping, waiting for the stationary run
                            ds.attrs["status"] = "interrupted"
                            saver.save()  # (its status: completed, or failed)
                        if job:
                            stationary = job.interrupt()
                        if bar:
                            bar.stop()
                            bar = None
                        _save_interrupted(ds, stationary, out, saver, fields,
                                          case.output.plots if plots is None else plots)
                finally:
                    if bar:
                        bar.stop()
        except CaseError:
            if ckpt is None:
                saver.discard()  # nothing was run
            raise
        _add_stationary_status(ds, stationary)
        try:
            with _SIGINT.held():
                _write(ds, out, fields, stationary, case.output.plots if plots is None else plots)
        except KeyboardInterrupt:  # (held back until the outputs were complete)
            saver.discard()
            raise _interrupted(f"interrupted after the results were written to {out}/ "
                                 "(complete)", ds, out) from None
        except Exception as exc:  # noqa: BLE001  (a full disk, a folder gone read-only, ...)
            with _SIGINT.ignored():
                raise _output_error(exc, out, saver) from None
        saver.discard()
    return ds


def resume(out_dir: str | Path, *, progress: bool = False, plots: bool | None = None):
    """Continue the unfinished run of an output folder from its checkpoint
    (``out_dir/.checkpoint/``, left by a kill, Ctrl-C or a failed write) and write its outputs
    there: the same results as an uninterrupted run. ``run(resume=out_dir)``."""
    return run(resume=out_dir, progress=progress, plots=plots)


def _add_stationary_status(ds, stationary) -> None:
    if ds is not None and stationary is not None:
        ds.attrs["stationary_status"] = stationary.attrs["status"]
        if stationary.attrs["status"] in ("failed", "interrupted") and (
                "failure" in stationary.attrs):
            ds.attrs["stationary_failure"] = stationary.attrs["failure"]


def _write(ds, out: Path, fields: list, stationary, plots: bool) -> None:
    extra = None
    if fields:

        def extra(folder):
            from .vtu import VTUSeries, stress_cell_data

            series = VTUSeries(folder / "vtu", fields[0][1]["mesh"])
            for t, f in fields:
                series.write(t, f["u"], velocity=f["velocity"], film_data=f["film"],
                             cell_data=stress_cell_data(f["stress"]))

    write_results(ds, out, plots=plots, extra=extra, stationary=stationary)


def _output_error(exc: Exception, out: Path, saver: Checkpointer) -> OutputError:
    """The error of outputs that could not be written, after saving the run's checkpoint."""
    reason = os_reason(exc)
    try:
        kept = saver.save() is not None
    except Exception:  # noqa: BLE001  (the disk is full for it too: an earlier one may be there)
        kept = (saver.folder / "checkpoint.pkl").is_file()
    if kept:
        return OutputError(f"cannot write the results to {out}/ ({reason}); the run is kept in "
                           f"{saver.folder}/: write them with: sealehl run --resume {out}")
    return OutputError(f"cannot write the results to {out}/ ({reason}); no checkpoint could "
                       "be kept either: the run is lost")


def _save_interrupted(ds, stationary, out: Path, saver: Checkpointer, fields: list,
                      plots: bool) -> None:
    """After Ctrl-C: write the steps so far (marked interrupted) and raise RunInterrupted."""
    kept = (saver.folder / "checkpoint.pkl").is_file()
    if ds is None or ds.sizes.get("time", 0) == 0:
        if not kept:
            saver.discard()
        raise _interrupted(_interrupt_message(None, ""), None, out)
    ds.attrs["status"] = "interrupted"
    _add_stationary_status(ds, stationary)
    how = f"continue with: sealehl run --resume {out}" if kept else "no checkpoint to resume"
    try:
        _write(ds, out, fields, stationary, plots)
    except Exception as exc:  # noqa: BLE001  (as in run: the checkpoint is kept)
        reason = os_reason(exc)
        raise _interrupted(_interrupt_message(
            ds, f"the results could not be written to {out}/ ({reason}); {how}"), ds, out) from None
    raise _interrupted(_interrupt_message(
        ds, f"results so far written to {out}/ (marked interrupted); {how}"), ds, out)


class _Background:
    """:func:`simulate` of a case in a child Python process (a context manager).

    The case goes to the child as its TOML text (SI values) in ``folder`` (a sub-folder of the
    run's checkpoint folder; a temporary folder when None); the child keeps its progress, its
    log and its own checkpoints there and writes its results as ``results.nc`` (partial ones
    after an interrupt as ``interrupted.nc``). A folder that already holds a checkpoint of the
    child is resumed; one that holds its ``results.nc`` is not run again. If the child dies,
    :meth:`result` is an empty Dataset marked failed with the child's last error line.

    The child dies with its parent (Linux: the parent-death signal; elsewhere it checks its
    parent every half second), so a killed run leaves no process behind.
    """

    def __init__(self, case: Case, folder: str | Path | None = None):
        self.case = case
        self._folder = None if folder is None else Path(folder)

    def __enter__(self):
        import subprocess
        import sys
        import tempfile

        self._tmp = None
        if self._folder is None:
            self._tmp = tempfile.TemporaryDirectory(prefix="sealehl-")
            self._folder = Path(self._tmp.name)
        folder = self._folder
        folder.mkdir(parents=True, exist_ok=True)
        self._results = folder / "results.nc"
        self._partial = folder / "interrupted.nc"
        self._progress = folder / "progress.txt"
        self._partial.unlink(missing_ok=True)
        self._proc = None
        self._log = None
        if self._results.is_file():  # done before the run was stopped (resumed run)
            return self
        # names not from a case file (case_from_dict, --set) are from the working directory:
        # made absolute, as the child reads its case from this folder
        (folder / "case.toml").write_text(case_to_toml(self.case, files_from=Path.cwd()))
        code = ("import sys; from sealehl.simulation import _simulate_to_file; "
                "_simulate_to_file(*sys.argv[1:])")
        self._log = open(folder / "stderr.txt", "a")  # closed in __exit__
        self._proc = subprocess.Popen(
            [sys.executable, "-c", code, str(folder / "case.toml"), str(self._results),
             str(self._progress), str(folder), str(os.getpid())],
            stdout=subprocess.DEVNULL, stderr=self._log,
            # Ctrl-C at the terminal reaches the parent only, which passes it on (interrupt)
            start_new_session=os.name == "posix")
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

        while self._proc is not None and self._proc.poll() is None:
            if wait is not None:
                wait()
            time.sleep(0.2)
        if self._results.is_file() and (self._proc is None or self._proc.returncode == 0):
            return xr.load_dataset(self._results, engine="h5netcdf")
        err = (self._folder / "stderr.txt").read_text()
        lines = [line for line in err.strip().splitlines() if line.strip()]
        reason = lines[-1] if lines else f"exit code {self._proc.returncode}"
        return xr.Dataset(attrs={"status": "failed", "failure": f"child process: {reason}"})

    def interrupt(self, timeout: float = 60.0) -> xr.Dataset | None:
        """Pass Ctrl-C (or SIGTERM) on to the child and return what it computed (None if nothing): its
        results if it had finished, else its steps so far (status "interrupted")."""
        import subprocess

        if self._proc is not None and self._proc.poll() is None:
            try:
                if os.name == "posix":  # (elsewhere no SIGINT: it is stopped, its checkpoint kept)
                    self._proc.send_signal(_SIGINT.signum)  # (the signal the parent got)
                self._proc.wait(timeout if os.name == "posix" else 0)
            except subprocess.TimeoutExpired:
                pass
        for path in (self._results, self._partial):
            if path.is_file():
                try:
                    return xr.load_dataset(path, engine="h5netcdf")
                except (OSError, ValueError):
                    return None
        return None

    def __exit__(self, *exc) -> None:
        if self._proc is not None and self._proc.poll() is None:
            self._proc.kill()
            self._proc.wait()
        if self._log is not None:
            self._log.close()
        if self._tmp is not None:
            self._tmp.cleanup()


def _die_with_parent(parent: int) -> None:
    """Make this (child) process end when its parent does, however the parent ends."""
    import sys

    if sys.platform.startswith("linux"):
        try:
            import ctypes

            libc = ctypes.CDLL(None, use_errno=True)
            libc.prctl(1, signal.SIGKILL, 0, 0, 0)  # PR_SET_PDEATHSIG
        except (OSError, AttributeError):
            pass

    def watch() -> None:  # (also where prctl is missing; and a parent gone before prctl)
        import time

        while True:
            if os.getppid() != parent:
                os._exit(1)
            time.sleep(0.5)

    if os.getppid() != parent:
        os._exit(1)
    threading.Thread(target=watch, name="sealehl-parent-watch", daemon=True).start()


def _write_netcdf(ds: xr.Dataset, path: Path) -> None:
    """``ds.to_netcdf`` into ``path`` by a rename: complete or absent."""
    tmp = path.with_name(f".{path.name}.{os.getpid()}.tmp")
    try:
        ds.to_netcdf(tmp, engine="h5netcdf")
        os.replace(tmp, path)
    finally:
        tmp.unlink(missing_ok=True)


def _simulate_to_file(case_path: str, nc_path: str, progress_path: str | None = None,
                      checkpoint: str | None = None, parent: str | None = None) -> None:
    """Child-process entry of :class:`_Background`: simulate a case file into NetCDF, writing
    each accepted step's ``time dt iterations`` to ``progress_path`` (replaced each time).
    With ``checkpoint`` (a folder), checkpoints go there and a checkpoint found there is
    resumed; after Ctrl-C (SIGTERM) the steps so far go to ``interrupted.nc`` beside ``nc_path``
    (exit code 130; 143). With ``parent`` (its process id), the process ends when its parent does."""
    import sys

    if parent is not None:
        _die_with_parent(int(parent))
    hooks = []
    if progress_path is not None:
        target = Path(progress_path)
        scratch = target.with_suffix(".tmp")

        def report(info: StepInfo) -> None:
            scratch.write_text(f"{float(info.time)!r} {float(info.dt)!r} {int(info.iterations)}")
            os.replace(scratch, target)

        hooks.append(report)
    from .checkpoint import FILE

    again = checkpoint is not None and (Path(checkpoint) / FILE).is_file()
    with _SIGINT:
        try:
            ds = simulate(None if again else case_path, hooks=hooks, checkpoint=checkpoint,
                          resume=checkpoint if again else None)
        except RunInterrupted as exc:
            with _SIGINT.ignored():
                if exc.dataset is not None:
                    _write_netcdf(exc.dataset, Path(nc_path).with_name("interrupted.nc"))
            sys.exit(128 + exc.signum)
        with _SIGINT.ignored():  # (done: a late Ctrl-C does not lose the results)
            _write_netcdf(ds, Path(nc_path))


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
