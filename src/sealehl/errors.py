"""sealehl's exception hierarchy.

Every error a user can cause by input is a :class:`CaseError` (the CLI maps it to exit code 2);
a simulation that cannot go on raises :class:`SimulationError` (exit code 1, results kept).
"""

from __future__ import annotations

import difflib
from collections.abc import Iterable


class SealehlError(Exception):
    """Base class of all sealehl errors."""


class CaseError(SealehlError, ValueError):
    """Invalid input: a case file, an override, a data file or an API argument.

    The message names the field, the value received and what is allowed.
    """


class SimulationError(SealehlError, RuntimeError):
    """A simulation failed (e.g. Newton did not converge at the smallest time step)."""


class ConvergenceError(SimulationError):
    """Newton's method did not converge."""


class OutputError(SimulationError):
    """The results of a run could not be written (a full disk, a folder gone read-only); the
    run is kept in its checkpoint and ``sealehl run --resume`` writes it again (exit code 1)."""


class RunInterrupted(KeyboardInterrupt):
    """A run stopped by Ctrl-C (SIGINT) or SIGTERM. ``dataset`` holds the steps computed so
    far (``attrs["status"] == "interrupted"``, None when no step was done); ``out_dir`` is where
    :func:`sealehl.run` wrote them and its checkpoint (None for :func:`sealehl.simulate`
    without one); ``message`` says so in one line; ``signum`` is the signal (2: SIGINT, 15:
    SIGTERM; ``sealehl run`` exits with 128 + signum)."""

    def __init__(self, message: str, dataset=None, out_dir=None, signum: int = 2) -> None:
        super().__init__(message)
        self.message = message
        self.dataset = dataset
        self.out_dir = out_dir
        self.signum = signum


class BareNumberWarning(UserWarning):
    """A bare number in a case file that is most likely not meant in SI units (e.g. a length
    of 5, which is 5 m)."""


def close_match_hint(name: str, candidates: Iterable[str]) -> str:
    """Return ``" Did you mean 'x'?"`` for the closest candidate, or ``""``."""
    matches = difflib.get_close_matches(name, list(candidates), n=1, cutoff=0.6)
    return f" Did you mean '{matches[0]}'?" if matches else ""
