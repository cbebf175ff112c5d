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


class BareNumberWarning(UserWarning):
    """A bare number in a case file that is most likely not meant in SI units (e.g. a length
    of 5, which is 5 m)."""


def close_match_hint(name: str, candidates: Iterable[str]) -> str:
    """Return ``" Did you mean 'x'?"`` for the closest candidate, or ``""``."""
    matches = difflib.get_close_matches(name, list(candidates), n=1, cutoff=0.6)
    return f" Did you mean '{matches[0]}'?" if matches else ""
