"""The typer application of the ``sealehl`` command and its global ``--debug`` option.

The command modules (:mod:`sealehl.cli.run`, :mod:`sealehl.cli.contact`,
:mod:`sealehl.cli.material`) register their commands on :data:`app`; :func:`sealehl.cli.main`
runs it.
"""

from __future__ import annotations

import os

import typer

app = typer.Typer(
    name="sealehl",
    help="Transient EHL simulation of translational hydraulic seals.",
    no_args_is_help=True,
    add_completion=False,
    pretty_exceptions_enable=False,
)

#: Set by the global ``--debug`` option (or SEALEHL_DEBUG=1): an unexpected error shows its
#: traceback instead of the one-line "internal error" message.
_DEBUG = {"on": False}


@app.callback()
def _options(
    debug: bool = typer.Option(
        False, "--debug", envvar="SEALEHL_DEBUG",
        help="Show the full traceback of an unexpected (internal) error.",
    ),
) -> None:
    """Transient EHL simulation of translational hydraulic seals."""
    _DEBUG["on"] = debug


def debug_on() -> bool:
    """Whether ``--debug`` (or SEALEHL_DEBUG=1) asks for the traceback of an internal error."""
    return _DEBUG["on"] or os.environ.get("SEALEHL_DEBUG", "").strip().lower() in (
        "1", "true", "yes", "on")
