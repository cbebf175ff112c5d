"""The paper's "stationary" comparison run of a case, in a child process beside the main run.

:func:`stationary_variant` is the comparison case; :class:`StationaryProcess` runs it in a second
Python process (a second core; a separate interpreter, so user scripts without a ``__main__``
guard are safe) that dies with its parent; the child's entry is
:func:`sealehl.stationary_child.simulate_to_file`.
"""

from __future__ import annotations

import os
from collections.abc import Callable
from pathlib import Path

import xarray as xr

from .case import Case, case_to_toml
from .interrupts import INTERRUPTS
from .io.netcdf import read_dataset

#: The main run's rested state for the child (a pickle in the child's folder; ``.none`` beside
#: it when there will be none).
RESTED = "rested.pkl"


class StationaryProcess:
    """:func:`~sealehl.simulation.simulate` of a case in a child Python process (a context
    manager).

    The case goes to the child as its TOML text (SI values) in ``folder`` (a sub-folder of the
    run's checkpoint folder; a temporary folder when None); the child keeps its progress, its
    log and its own checkpoints there and writes its results as ``results.nc`` (partial ones
    after an interrupt as ``interrupted.nc``). A folder that already holds a checkpoint of the
    child is resumed; one that holds its ``results.nc`` is not run again. If the child dies,
    :meth:`result` is an empty Dataset marked failed with the child's last error line.

    The child dies with its parent (Linux: the parent-death signal; elsewhere it checks its
    parent every half second), so a killed run leaves no process behind.

    With ``handover`` the child waits, after its imports and its build, for the main run's
    rested state (:meth:`hand_over`) instead of mounting and resting the seal itself: the
    two runs share one mount and rest (the same transient film), and the child's motion
    starts from the very state the main run's does. The state stays in the folder, so a
    resumed child that had not got far starts from it again.
    """

    def __init__(self, case: Case, folder: str | Path | None = None, *,
                 handover: bool = False):
        self.case = case
        self._folder = None if folder is None else Path(folder)
        self._handover = handover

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
        self._rested = folder / RESTED
        self._handed = not self._handover or self._rested.is_file()
        self._partial.unlink(missing_ok=True)
        self._rested.with_suffix(".none").unlink(missing_ok=True)
        self._proc = None
        self._log = None
        if self._results.is_file():  # done before the run was stopped (resumed run)
            return self
        # names not from a case file (case_from_dict, --set) are from the working directory:
        # made absolute, as the child reads its case from this folder
        (folder / "case.toml").write_text(case_to_toml(self.case, files_from=Path.cwd()))
        code = ("import sys; from sealehl.stationary_child import simulate_to_file; "
                "simulate_to_file(*sys.argv[1:])")
        self._log = open(folder / "stderr.txt", "a")  # closed in __exit__
        self._proc = subprocess.Popen(
            [sys.executable, "-c", code, str(folder / "case.toml"), str(self._results),
             str(self._progress), str(folder), str(os.getpid()), str(self._rested),
             "wait" if not self._handed else "no-wait"],
            stdout=subprocess.DEVNULL, stderr=self._log,
            # Ctrl-C at the terminal reaches the parent only, which passes it on (interrupt)
            start_new_session=os.name == "posix")
        return self

    def hand_over(self, info) -> None:
        """A hook of the main run: give the child the state of the first step (index 0, the
        mounted and rested seal at t = 0) to start its motion from, so that the mount and the
        rest are computed once (both variants mount and rest on the same transient film,
        :func:`stationary_variant`); ``None`` (the main run ended before t = 0, or without
        handing over) lets a waiting child mount and rest itself. Once per run."""
        if self._handed or self._folder is None:
            return
        if info is not None and getattr(info, "index", None) != 0:
            return
        import pickle

        self._handed = True
        if info is None:
            self._rested.with_suffix(".none").write_text("")
            return
        scratch = self._rested.with_suffix(".tmp")
        with open(scratch, "wb") as f:
            pickle.dump(info.state, f, protocol=pickle.HIGHEST_PROTOCOL)
        os.replace(scratch, self._rested)  # (whole or absent, for the waiting child)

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
            return read_dataset(self._results)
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
                    self._proc.send_signal(INTERRUPTS.signum)  # (the signal the parent got)
                self._proc.wait(timeout if os.name == "posix" else 0)
            except subprocess.TimeoutExpired:
                pass
        for path in (self._results, self._partial):
            if path.is_file():
                try:
                    return read_dataset(path)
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


def stationary_variant(case: Case) -> Case:
    """The paper's "stationary" comparison model of a case: the film sees the rod velocity
    (v_rel = v_rod, the seal's own motion ignored), has no storage term (no dh/dt) and limits
    the pressure at the cavitation pressure (clamp: without a storage term the fluid fraction
    of a film at rest at the cavitation pressure is undetermined). It records the snapshots but
    no animation frames.

    Like for like: the variant is mounted and rested as the main run is (``load.stage_film``:
    the main run's transient mass-conserving film), so both start the motion from the same
    state, the same solid and fluid loads at t = 0; only then does the film lose its storage
    term. The rested film's fluid fraction carries over as it is; the clamp rows then set
    theta = 1 in the first step of the motion (the clamp film is full wherever it is not at
    the cavitation pressure, and without a storage term theta_old enters nothing). Its steps
    follow Newton's rule (``solver.error_tolerance`` unset, see below)."""
    film = case.film.model_copy(update={"transient": False, "relative_velocity": "rod",
                                        "cavitation": "clamp"})
    # the main run's stages: its transient film ("transient": the mass-conserving film with
    # the contact-mean velocity, the main run's own where that is its film), or none; a rigid
    # pad (no [load]) has no stages
    load = case.load
    if load is not None:
        stages = load.stage_film_for(case.film.transient)
        load = load.model_copy(update={"stage_film": "transient" if case.film.transient
                                       or stages == "transient" else "motion"})
    # no animation frames: landing on 30 extra times cost the clamp-cavitation Newton many
    # failed steps (148 s instead of 46 s for the rig); its snapshots are kept for profiles.png
    output = case.output.model_copy(update={"compare_stationary": False, "frames": 0})
    # Newton's rule for its steps: near v = 0 this variant is limited by Newton, not by the
    # error (steps past ~10 us fail; with solver.error_tolerance = 1e-2 the default's motion
    # ran for over 23 min against 42 s, docs/performance.md), and its film has no storage
    # whose error could be controlled
    solver = case.solver.model_copy(update={"error_tolerance": None})
    return case.model_copy(update={"film": film, "load": load, "output": output,
                                   "solver": solver, "title": f"{case.title} (stationary)"})
