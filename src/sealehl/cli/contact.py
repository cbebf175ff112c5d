"""``sealehl contact``: Persson contact curves of a case's rod surface and rubber."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import typer

from . import app


@app.command("contact")
def contact_command(
    case: Annotated[Path, typer.Argument(help="case file (TOML) with [material] (or "
                                         "contact.modulus), optional [rod] and [contact]")],
    out: Annotated[Path, typer.Option("-o", "--out", help="output folder")] = Path("out"),
    set_: Annotated[
        list[str] | None,
        typer.Option("--set", help="override, e.g. --set contact.gamma=0.5"),
    ] = None,
    plots: Annotated[bool, typer.Option(help="write psd.png and contact_curves.png")] = True,
) -> None:
    """Write OUT/contact.csv (separation_m, pressure_Pa, area_ratio) and plots."""
    from ..case import load_case
    from ..contact.from_case import write_contact_files

    loaded = load_case(case, set_)
    path = write_contact_files(loaded, out, plots=plots)
    typer.echo(f"contact curves written to {path}")
