"""``sealehl run`` and ``sealehl validate``."""

from __future__ import annotations

import json
import time
from pathlib import Path
from typing import Annotated

import typer

from ..build.motion import end_time
from ..case import load_case
from ..checkpoint import output_folder_of
from ..errors import CaseError, OutputError, RunInterrupted
from ._app import app


@app.command("run")
def run_command(
    case: Annotated[Path | None, typer.Argument(help="case file (TOML); default: bundled case")] = None,
    out: Annotated[str | None, typer.Option("-o", "--out", help="output folder [default: out]")] = None,
    set_: Annotated[
        list[str] | None,
        typer.Option("--set", help="override, e.g. --set lubricant.kinematic_viscosity='100 mm^2/s'"),
    ] = None,
    progress: Annotated[bool, typer.Option(help="show a progress bar")] = True,
    plots: Annotated[bool, typer.Option(help="write PNG plots")] = True,
    resume: Annotated[str | None, typer.Option(
        "--resume", help="continue the unfinished (killed, interrupted, unwritten) run of this "
        "output folder from its checkpoint, and write its outputs there")] = None,
    restart: Annotated[bool, typer.Option(
        "--restart", help="start over in an output folder that holds an unfinished run "
        "(deletes its checkpoint)")] = False,
) -> None:
    """Simulate a case and write results.nc, timeseries.csv and plots to the output folder."""
    from ..simulation import check_resume_arguments, run  # (JAX: imported when a run starts)

    started = time.perf_counter()
    try:
        if out == "":
            raise CaseError("-o/--out '': an empty folder name; give a folder, e.g. -o out")
        if resume is not None:
            check_resume_arguments(resume, case is not None or bool(set_), restart, cli=True)
            folder = output_folder_of(resume)  # (X/.checkpoint: the output folder X)
            if out is not None and Path(out).resolve() != folder.resolve():
                raise CaseError(f"--resume {resume!r}: writes into {folder}/; -o {out} "
                                "names another folder")
            out = folder
            ds = run(resume=resume, progress=progress, plots=plots)
        else:
            out = Path("out") if out is None else Path(out)
            loaded = load_case(case, set_)  # invalid input stops here: nothing is written
            t_end = end_time(loaded)
            late = [t for t in loaded.output.snapshots if t > t_end * (1 + 1e-12)]
            if late:
                typer.echo(f"warning: output.snapshots at {', '.join(f'{t:g}' for t in late)} s "
                           f"come after the end time {t_end:g} s: not recorded",
                           err=True)
            ds = run(loaded, out, progress=progress, plots=plots, restart=restart)
    except RunInterrupted as exc:  # Ctrl-C, SIGTERM: what was computed is written, and the checkpoint
        typer.echo(exc.message, err=True)
        raise typer.Exit(128 + exc.signum) from None
    except OutputError as exc:
        typer.echo(f"error: {exc}", err=True)
        raise typer.Exit(1) from None
    if ds.attrs.get("status") == "failed":
        typer.echo(f"simulation failed: {ds.attrs['failure']}", err=True)
        typer.echo(f"results up to the failure written to {out}/ (marked failed; "
                   f"{_wall(started)})", err=True)
        raise typer.Exit(1)
    if ds.attrs.get("stationary_status") == "failed":
        typer.echo(f"stationary comparison run failed: {ds.attrs['stationary_failure']}",
                   err=True)
        typer.echo(f"results written to {out}/ (the stationary group marked failed)", err=True)
        raise typer.Exit(1)
    typer.echo(f"results written to {out}/ ({_wall(started)}, {ds.sizes.get('time', 0) - 1} "
               "steps)")


def _wall(started: float) -> str:
    """The wall time since ``started`` (time.perf_counter), e.g. "wall time 1 min 23.4 s"."""
    s = time.perf_counter() - started
    return f"wall time {int(s // 60)} min {s % 60:.1f} s" if s >= 60 else f"wall time {s:.1f} s"


@app.command("validate")
def validate_command(
    json_: Annotated[bool, typer.Option("--json", help="print a JSON list")] = False,
    name: Annotated[list[str] | None, typer.Option("--case", help="run only these cases")] = None,
    out: Annotated[Path | None, typer.Option("-o", "--out", help="folder for comparison plots")] = None,
) -> None:
    """Run every verification case against its reference and print a table."""
    from ..validation import run_all  # (JAX: imported when the cases run)

    checks = run_all(name, plot_dir=out)
    if json_:
        typer.echo(json.dumps([c.as_dict() for c in checks], indent=1))
    else:
        from rich.console import Console
        from rich.table import Table

        table = Table(title="sealehl verification")
        for col in ("case", "passed", "value", "reference", "tolerance"):
            table.add_column(col)
        for c in checks:
            tol = f"{c.tolerance:.3g}" + (" rel" if c.relative else "")
            table.add_row(c.name, "yes" if c.passed else "NO", f"{c.value:.6g}",
                          f"{c.reference:.6g}", tol)
        Console().print(table)
    if not all(c.passed for c in checks):
        raise typer.Exit(1)
