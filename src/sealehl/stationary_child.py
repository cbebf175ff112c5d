"""The child process of the stationary comparison run: its entry point :func:`simulate_to_file`.

:class:`sealehl.stationary.StationaryProcess` starts ``python -c`` with this module's
:func:`simulate_to_file` (the child runs the same :func:`~sealehl.simulation.simulate` as the
parent); nothing imports it in the parent process.
"""

from __future__ import annotations

import os
import signal
import threading
from pathlib import Path

from .checkpoint import FILE
from .errors import RunInterrupted
from .interrupts import INTERRUPTS
from .io.netcdf import write_dataset
from .simulation import simulate
from .solver.stepping import StepInfo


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


def rested_state(path: str | Path, wait: bool):
    """``initial_state(model)`` for :func:`~sealehl.simulation.simulate`: the main run's rested
    state from ``path`` (waiting for it, or for the marker that there will be none, with
    ``wait``), or the model's own mount and rest where there is none or it does not fit."""
    import pickle
    import time

    import numpy as np

    path = Path(path)
    none = path.with_suffix(".none")

    def initial(model):
        while wait and not path.is_file() and not none.is_file():
            time.sleep(0.05)
        if path.is_file():
            with open(path, "rb") as f:
                state = pickle.load(f)
            n_eq, n = getattr(model, "n_eq", None), getattr(model, "n", None)
            if n_eq is None or (np.shape(state.z) == (n_eq,) and np.shape(state.p) == (n,)):
                return state
        return model.initial_state()

    return initial


def simulate_to_file(case_path: str, nc_path: str, progress_path: str | None = None,
                      checkpoint: str | None = None, parent: str | None = None,
                      rested: str | None = None, wait: str = "no-wait") -> None:
    """Child-process entry of :class:`~sealehl.stationary.StationaryProcess`: simulate a case
    file into NetCDF, writing each accepted step's ``time dt iterations`` to ``progress_path``
    (replaced each time).
    With ``checkpoint`` (a folder), checkpoints go there and a checkpoint found there is
    resumed; after Ctrl-C (SIGTERM) the steps so far go to ``interrupted.nc`` beside ``nc_path``
    (exit code 130; 143). With ``parent`` (its process id), the process ends when its parent does.
    With ``rested`` (a path) the motion starts from the main run's rested state there
    (:func:`rested_state`; ``wait = "wait"``: waiting for it)."""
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
    again = checkpoint is not None and (Path(checkpoint) / FILE).is_file()
    with INTERRUPTS:
        try:
            initial = None if rested is None else rested_state(rested, wait == "wait")
            ds = simulate(None if again else case_path, hooks=hooks, checkpoint=checkpoint,
                          resume=checkpoint if again else None, initial_state=initial)
        except RunInterrupted as exc:
            with INTERRUPTS.ignored():
                if exc.dataset is not None:
                    write_dataset(exc.dataset, Path(nc_path).with_name("interrupted.nc"))
            sys.exit(128 + exc.signum)
        with INTERRUPTS.ignored():  # (done: a late Ctrl-C does not lose the results)
            write_dataset(ds, Path(nc_path))
