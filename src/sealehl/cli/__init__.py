"""The ``sealehl`` command line: a thin typer layer over the Python API.

Each command module registers its commands on :data:`app` (:mod:`sealehl.cli._app`, which the
command modules import; never this package); physics is imported inside the command functions,
so ``sealehl --help`` stays fast and importing this package does no work.
Exit codes: 0 success, 1 the simulation failed (results kept and marked), 2 invalid input,
130 interrupted (Ctrl-C).
"""

from __future__ import annotations

import sys
import warnings

import typer

from ..errors import BareNumberWarning, CaseError, SimulationError

# the commands register themselves on `app` when their modules are imported
from . import contact, material, mount, run, stribeck, sweep  # noqa: F401  (and validate, fit, fit-prony)
from ._app import app, debug_on

__all__ = ["app", "main"]


def _case_of(argv: list[str]) -> str:
    """The case (or input file) a command line names, for the internal-error message."""
    words = [a for a in argv if not a.startswith("-")]
    commands = {"run", "validate", "contact", "material", "fit", "fit-prony", "stribeck", "sweep",
                "mount"}
    rest = [a for a in words if a not in commands]
    if words and words[0] == "validate":
        return "the verification cases"
    if rest:
        return rest[0]
    return "the bundled default case" if words[:1] == ["run"] else "none"


def _internal_error(exc: BaseException) -> None:
    """The last resort: one line naming the error and the case, exit code 1."""
    message = " / ".join(str(exc).split("\n")).strip()
    if len(message) > 300:
        message = message[:297] + "..."
    typer.echo(
        f"internal error: {type(exc).__name__}: {message} (case: {_case_of(sys.argv[1:])}); "
        "please report it with the case file; "
        "rerun with --debug (sealehl --debug ...) for the traceback", err=True)
    sys.exit(1)


def main() -> None:
    """Console entry point: maps sealehl errors to exit codes without tracebacks."""
    default_show = warnings.showwarning

    def show(message, category, *args, **kwargs):  # sealehl's own warnings as one line
        if issubclass(category, BareNumberWarning):
            typer.echo(f"warning: {message}", err=True)
        else:
            default_show(message, category, *args, **kwargs)

    warnings.showwarning = show
    try:
        code = app(standalone_mode=False)  # click returns the exit code of typer.Exit here
        if isinstance(code, int) and code != 0:
            sys.exit(code)
    except CaseError as exc:
        typer.echo(f"error: {exc}", err=True)
        sys.exit(2)
    except SimulationError as exc:
        typer.echo(f"simulation failed: {exc}", err=True)
        sys.exit(1)
    except typer.Exit as exc:
        sys.exit(exc.exit_code)
    except (typer.Abort, KeyboardInterrupt):  # a run's Ctrl-C is handled (and saved) in run
        typer.echo("interrupted", err=True)
        sys.exit(130)
    except Exception as exc:  # usage errors of typer's click (vendored or not): duck-typed
        if hasattr(exc, "show") and hasattr(exc, "exit_code"):
            exc.show()
            sys.exit(2)
        if debug_on():
            raise
        _internal_error(exc)
