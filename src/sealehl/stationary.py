"""The paper's "stationary" comparison run of a case, in a child process beside the main run.

:func:`stationary_variant` is the comparison case; :class:`StationaryProcess` runs it in a second
Python process (a second core; a separate interpreter, so user scripts without a ``__main__``
guard are safe) that dies with its parent, and :func:`simulate_to_file` is the child's entry.
"""

from __future__ import annotations

import os
import signal
import threading
from collections.abc import Callable
from pathlib import Path

import xarray as xr

from .case import Case, case_to_toml
from .errors import RunInterrupted
from .interrupts import INTERRUPTS
from .solver.stepping import StepInfo


class StationaryProcess:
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
        code = ("import sys; from sealehl.stationary import simulate_to_file; "
                "simulate_to_file(*sys.argv[1:])")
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
                    self._proc.send_signal(INTERRUPTS.signum)  # (the signal the parent got)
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


def simulate_to_file(case_path: str, nc_path: str, progress_path: str | None = None,
                      checkpoint: str | None = None, parent: str | None = None) -> None:
    """Child-process entry of :class:`StationaryProcess`: simulate a case file into NetCDF, writing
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
    from .simulation import simulate  # (the child runs the same code as the parent)

    again = checkpoint is not None and (Path(checkpoint) / FILE).is_file()
    with INTERRUPTS:
        try:
            ds = simulate(None if again else case_path, hooks=hooks, checkpoint=checkpoint,
                          resume=checkpoint if again else None)
        except RunInterrupted as exc:
            with INTERRUPTS.ignored():
                if exc.dataset is not None:
                    _write_netcdf(exc.dataset, Path(nc_path).with_name("interrupted.nc"))
            sys.exit(128 + exc.signum)
        with INTERRUPTS.ignored():  # (done: a late Ctrl-C does not lose the results)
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
