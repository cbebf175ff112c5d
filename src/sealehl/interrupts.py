"""Ctrl-C and SIGTERM during a run: the steps so far are kept whole and saved, not lost.

:data:`INTERRUPTS` is the one handler of a process; :func:`~sealehl.simulation.simulate` and
:func:`~sealehl.simulation.run` enter it around the stepping and the writing, and the stationary
comparison's child process (:mod:`sealehl.stationary`) around its own run.
"""

from __future__ import annotations

import contextlib
import signal
import threading

from .errors import RunInterrupted


class Interrupts:
    """Ctrl-C (SIGINT) and SIGTERM (sent by ``timeout``, batch schedulers, ``kill``) during a
    run, in the main thread (elsewhere Python's own handling; a signal handled by the program
    already is left to it): KeyboardInterrupt at once while a step is solved (the step is
    dropped), held back while an accepted step is recorded or a checkpoint or the outputs are
    written (raised when that is done, so the records stay whole), and ignored while an
    interrupted run is being saved. :attr:`signum` is the signal that stopped the run.
    One instance per process (:data:`INTERRUPTS`); entering it again nests."""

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


INTERRUPTS = Interrupts()


def interrupt_message(ds, where: str) -> str:
    how = INTERRUPTS.name()
    if ds is None or ds.sizes.get("time", 0) == 0:
        return f"interrupted{how} before the first step: nothing computed"
    return (f"interrupted{how} at t = {float(ds['time'].values[-1]):.6g} s after "
            f"{ds.sizes['time'] - 1} steps; {where}")


def interrupted_error(message: str, ds=None, out=None) -> RunInterrupted:
    """RunInterrupted with the stopping signal's number (``signum``: SIGINT or SIGTERM)."""
    return RunInterrupted(message, ds, out, int(INTERRUPTS.signum))
