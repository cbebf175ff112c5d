"""``sealehl sweep``: a parameter sweep of a case on a Dask cluster (:mod:`sealehl.studies`)."""

from __future__ import annotations

import time
from pathlib import Path
from typing import Annotated

import typer

from ._app import app


@app.command("sweep")
def sweep_command(
    sweep_file: Annotated[Path, typer.Argument(
        help="sweep file (TOML): a base case, overrides, the swept keys (docs/sweeps.md)")],
    out: Annotated[str, typer.Option("-o", "--out", help="output folder")] = "out",
    scheduler: Annotated[str | None, typer.Option(
        "--scheduler", help="address of a running Dask scheduler, e.g. tcp://10.0.0.5:8786 "
        "[default: a local cluster]")] = None,
    workers: Annotated[int | None, typer.Option(
        "--workers", help="worker processes of the local cluster [default: one per core]")] = None,
    progress: Annotated[bool, typer.Option(help="show a progress bar over the points")] = True,
) -> None:
    """Run every point of a sweep on Dask workers; write OUT/sweep.nc and OUT/points/."""
    from ..studies.engine import outcomes_summary
    from ..studies.sweep import SWEEP_FILE, sweep  # (Dask and JAX: when a sweep runs)

    started = time.perf_counter()
    outcomes: list = []
    try:
        sweep(sweep_file, out, scheduler=scheduler, workers=workers, progress=progress,
              outcomes=outcomes)
    except KeyboardInterrupt:
        typer.echo(f"interrupted: the points finished so far are kept in {out}/points/; run the "
                   "same command again to compute the others", err=True)
        raise typer.Exit(130) from None
    wall = time.perf_counter() - started
    typer.echo(f"sweep written to {Path(out) / SWEEP_FILE} ({outcomes_summary(outcomes)}; "
               f"wall time {wall:.1f} s)")
    bad = [o for o in outcomes if o.status != "completed"]
    for o in bad:
        typer.echo(f"point {o.key} {o.status}: {o.message}", err=True)
    if bad:
        raise typer.Exit(1)
