"""Run a case: case -> model -> stepper -> recorder -> Dataset (-> writers).

:func:`~sealehl.build.build_model` turns case sections into model objects; :func:`simulate`
steps the model and returns the results; :func:`run` also writes them (with the stationary
comparison in a child process, :mod:`sealehl.stationary`; checkpoints, :mod:`sealehl.checkpoint`;
Ctrl-C and SIGTERM, :mod:`sealehl.interrupts`; the writers, :mod:`sealehl.io`; the progress
bar, :mod:`sealehl.progress`); :func:`resume` continues an unfinished run.
"""

from __future__ import annotations

import contextlib
import json
import shutil
from collections.abc import Callable, Iterable
from pathlib import Path

import xarray as xr

from .build import build_model, check_inputs, step_control
from .build.motion import end_time
from .case import Case, case_to_toml, load_case
from .checkpoint import FILE as CHECKPOINT_FILE
from .checkpoint import FOLDER as CHECKPOINT_FOLDER
from .checkpoint import STATIONARY as STATIONARY_FOLDER
from .checkpoint import STEPPING, Checkpoint, Checkpointer, output_folder_of, read_checkpoint
from .cycles import stroke_cycles
from .errors import CaseError, OutputError, RunInterrupted, SimulationError
from .interrupts import INTERRUPTS, interrupt_message, interrupted_error
from .io.netcdf import check_output_folder
from .io.results_folder import write_results
from .io.vtu import VTUSeries, stress_cell_data
from .outdir import OutputLock, os_reason, remove_stale_temp
from .progress import ProgressBar
from .protocol.motion import Stroke
from .results import Recorder, frame_times
from .solver.stepping import StepInfo, run_steps
from .stationary import StationaryProcess, stationary_variant


def simulate(
    case: Case | str | Path | None = None,
    *,
    overrides: list[str] | None = None,
    progress: bool = False,
    hooks: Iterable[Callable[[StepInfo], None]] = (),
    fields: list | None = None,
    checkpoint: str | Path | Checkpointer | None = None,
    resume: str | Path | Checkpoint | None = None,
    initial_state: Callable | None = None,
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
    initial_state
        ``initial_state(model)`` gives the state at t = 0 in place of the model's own mount
        and rest (:func:`~sealehl.solver.stepping.run_steps`; the stationary comparison takes
        the main run's rested state this way).

    If the run fails, the Dataset holds every step computed so far and has
    ``attrs["status"] == "failed"`` with the reason in ``attrs["failure"]``; no exception is
    raised for a failed simulation (invalid input still raises :class:`CaseError`). Ctrl-C
    raises :class:`~sealehl.errors.RunInterrupted` (a KeyboardInterrupt) holding the steps so
    far (``attrs["status"] == "interrupted"``), after writing a checkpoint if asked to; so
    does SIGTERM (``signum`` 15).
    """
    ckpt = None
    if resume is not None:
        given = "a Checkpoint" if isinstance(resume, Checkpoint) else resume
        check_resume_arguments(given, case is not None or bool(overrides), restart=False)
        ckpt = resume if isinstance(resume, Checkpoint) else read_checkpoint(resume)
        case = ckpt.case()
    if not isinstance(case, Case):
        case = load_case(case, overrides)
    saver = checkpoint
    if checkpoint is not None and not isinstance(checkpoint, Checkpointer):
        saver = Checkpointer(checkpoint, case_to_toml(case, files_from=Path.cwd()),
                             case.output.checkpoint_interval)
    finished = ckpt is not None and ckpt.finished  # only the outputs were left to write
    model = None if finished else build_model(case)
    t_end = model.motion.end_time if model is not None else end_time(case)
    frames = frame_times(t_end, case.output.frames)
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
    bar = ProgressBar(t_end) if progress else None
    if bar:
        consumers.append(bar)
    if saver is not None:
        saver.recorder, saver.fields = recorder, fields
        if start is not None:
            saver.position = start
    control = step_control(case)
    failure = ckpt.failure if finished else None
    interrupted = False
    with INTERRUPTS:
        try:
            if not finished:
                for info in run_steps(model, t_end, control, model.motion.kinks,
                                      case.output.snapshots, start=start,
                                      initial=initial_state):
                    with INTERRUPTS.held():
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
    protocol = model.motion if model is not None else case.motion.protocol()
    if isinstance(protocol, Stroke):  # the strokes and cycles recorded whole
        ds = stroke_cycles(ds, protocol, recorder.film_width)
    if failure:
        ds.attrs["status"] = "failed"
        ds.attrs["failure"] = failure
    if interrupted:
        ds.attrs["status"] = "interrupted"
        where = "no checkpoint"
        if saver is not None:
            with INTERRUPTS, INTERRUPTS.ignored():
                path = saver.save()
            where = f"checkpoint in {saver.folder}" if path else "no checkpoint"
        raise interrupted_error(interrupt_message(ds if recorder.times else None, where), ds)
    return ds



def check_resume_arguments(resume: str | Path, with_case: bool, restart: bool, *,
                           cli: bool = False) -> None:
    """CaseError unless a resume of ``resume`` comes alone: no case or overrides
    (``with_case``), no restart, a folder name; worded for the API or (``cli``) the options of
    ``sealehl run``."""
    name, case, again = (("--resume", "case file or --set", "--restart") if cli
                         else ("resume", "case or overrides", "restart"))
    if isinstance(resume, str) and not resume:
        raise CaseError(f"{name} '': an empty folder name; give the output folder")
    if with_case:
        raise CaseError(f"{name} {str(resume)!r}: the case comes from the checkpoint; give no "
                        f"{case} with it")
    if restart:
        raise CaseError(f"{name} {str(resume)!r}: {again} starts the run over; give one of them")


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
        check_resume_arguments(resume, case is not None or bool(overrides), restart)
        out_dir = output_folder_of(resume)  # (the checkpoint folder itself: its output folder)
        ckpt = read_checkpoint(out_dir)  # (also refuses input files that changed)
        case = ckpt.case()
    elif not isinstance(case, Case):
        case = load_case(case, overrides)
    # the input checks before the folder is touched and the stationary run started; the
    # model is built once that run is under way (a CaseError of the build then removes what
    # the run created: its checkpoint folder, and the folder if the run made it)
    if ckpt is None or not ckpt.finished:
        check_inputs(case)
    out = check_output_folder(out_dir)  # CaseError naming the folder; leaves nothing behind
    with OutputLock(out):  # (CaseError: in use by another run)
        return _run_locked(case, out, ckpt, restart=restart, progress=progress,
                           plots=plots, hooks=hooks)


def _unfinished_run(out: Path, folder: Path, restart: bool) -> None:
    """Before a new run into ``out``: refuse a folder that holds an unfinished run's
    checkpoint (unless ``restart``); remove what is left of an earlier run's checkpoint."""
    if (folder / CHECKPOINT_FILE).is_file() and not restart:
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


def _run_locked(case: Case, out: Path, ckpt, *, restart: bool, progress: bool,
                plots: bool | None, hooks) -> xr.Dataset:
    """:func:`run` once the input is checked and the output folder locked."""
    folder = out / CHECKPOINT_FOLDER
    if ckpt is None:
        _unfinished_run(out, folder, restart)
    elif not (folder / CHECKPOINT_FILE).is_file():  # (resumed by another run meanwhile)
        raise CaseError(f"resume {str(out)!r}: no checkpoint there any more; another run "
                        "finished it meanwhile")
    remove_stale_temp(out)  # temporary folders of writers killed before they removed theirs
    saver = Checkpointer(folder, case_to_toml(case, files_from=Path.cwd()),
                         case.output.checkpoint_interval,
                         inputs=getattr(ckpt, "inputs", None) or None)
    fields: list = []
    ds = stationary = None
    with INTERRUPTS:
        # the stationary variant runs in a second process meanwhile (a second core; a separate
        # interpreter, so user scripts without a __main__ guard are safe)
        # (a fresh run hands its rested state to it: the mount and rest computed once)
        background = (StationaryProcess(stationary_variant(case), folder / STATIONARY_FOLDER,
                                        handover=ckpt is None)
                      if case.output.compare_stationary else contextlib.nullcontext())
        try:
            with background as job:
                # a row for each run (the child reports its steps through a file)
                bar = (ProgressBar(end_time(case), follow=job.progress if job else None)
                       if progress else None)
                run_hooks = [*hooks, bar] if bar else list(hooks)
                if job:
                    run_hooks.append(job.hand_over)
                try:
                    ds = simulate(None if ckpt else case, hooks=run_hooks,
                                  fields=fields, checkpoint=saver, resume=ckpt)
                    if job:
                        job.hand_over(None)  # (a run that failed before t = 0: the child mounts)
                    if job:
                        stationary = job.result(wait=bar.refresh if bar else None)
                except KeyboardInterrupt as exc:
                    with INTERRUPTS.ignored():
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
            with INTERRUPTS.held():
                _write(ds, out, fields, stationary, case.output.plots if plots is None else plots)
        except KeyboardInterrupt:  # (held back until the outputs were complete)
            saver.discard()
            raise interrupted_error(f"interrupted after the results were written to {out}/ "
                                 "(complete)", ds, out) from None
        except Exception as exc:  # noqa: BLE001  (a full disk, a folder gone read-only, ...)
            with INTERRUPTS.ignored():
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
        kept = (saver.folder / CHECKPOINT_FILE).is_file()
    if kept:
        return OutputError(f"cannot write the results to {out}/ ({reason}); the run is kept in "
                           f"{saver.folder}/: write them with: sealehl run --resume {out}")
    return OutputError(f"cannot write the results to {out}/ ({reason}); no checkpoint could "
                       "be kept either: the run is lost")


def _save_interrupted(ds, stationary, out: Path, saver: Checkpointer, fields: list,
                      plots: bool) -> None:
    """After Ctrl-C: write the steps so far (marked interrupted) and raise RunInterrupted."""
    kept = (saver.folder / CHECKPOINT_FILE).is_file()
    if ds is None or ds.sizes.get("time", 0) == 0:
        if not kept:
            saver.discard()
        raise interrupted_error(interrupt_message(None, ""), None, out)
    ds.attrs["status"] = "interrupted"
    _add_stationary_status(ds, stationary)
    how = f"continue with: sealehl run --resume {out}" if kept else "no checkpoint to resume"
    try:
        _write(ds, out, fields, stationary, plots)
    except Exception as exc:  # noqa: BLE001  (as in run: the checkpoint is kept)
        reason = os_reason(exc)
        raise interrupted_error(interrupt_message(
            ds, f"the results could not be written to {out}/ ({reason}); {how}"), ds, out) from None
    raise interrupted_error(interrupt_message(
        ds, f"results so far written to {out}/ (marked interrupted); {how}"), ds, out)

