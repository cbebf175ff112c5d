"""``sealehl stribeck``: steady friction against rod speed (:mod:`sealehl.studies.stribeck`)."""

from __future__ import annotations

import time
from pathlib import Path
from typing import Annotated

import typer

from ._app import app


@app.command("stribeck")
def stribeck_command(
    case: Annotated[Path | None, typer.Argument(
        help="case file (TOML) of a meshed seal; default: the bundled test rig")] = None,
    speeds: Annotated[str, typer.Option(
        "--speeds", help="LOW:HIGH (a log range, m/s or with units, e.g. '0.1 mm/s:1 m/s') "
        "or a list V1,V2,...")] = "1e-4:1",
    points: Annotated[int, typer.Option(
        "--points", help="speeds of a LOW:HIGH range (at least 2)")] = 20,
    out: Annotated[str, typer.Option("-o", "--out", help="output folder")] = "out",
    set_: Annotated[list[str] | None, typer.Option(
        "--set", help="override, e.g. --set lubricant.kinematic_viscosity='46 mm^2/s'")] = None,
    scheduler: Annotated[str | None, typer.Option(
        "--scheduler", help="address of a running Dask scheduler, e.g. tcp://10.0.0.5:8786 "
        "[default: a local cluster]")] = None,
    workers: Annotated[int | None, typer.Option(
        "--workers", help="worker processes of the local cluster (default: one per core); "
        "0: one point after another in this process")] = None,
    progress: Annotated[bool, typer.Option(help="show a progress bar over the points")] = True,
    plots: Annotated[bool, typer.Option(help="write stribeck.png")] = True,
) -> None:
    """Run the case at each speed to a steady state; write OUT/stribeck.nc, stribeck.csv,
    stribeck.png and OUT/points/."""
    from ..errors import CaseError
    from ..studies.stribeck import parse_speeds, stribeck  # (Dask and JAX: when it runs)

    started = time.perf_counter()
    if out == "":
        raise CaseError("-o/--out '': an empty folder name; give a folder, e.g. -o out")
    v = parse_speeds(speeds, points)  # (invalid input stops here: nothing is written)
    try:
        ds = stribeck(case, v, overrides=set_, out_dir=out, scheduler=scheduler,
                      workers=workers, progress=progress, plots=plots)
    except KeyboardInterrupt:
        typer.echo(f"interrupted: the points finished so far are kept in {out}/points/; run the "
                   "same command again to compute the others", err=True)
        raise typer.Exit(130) from None
    status = [str(s) for s in ds["status"].values]
    steady = ds["steady"].values
    done = sum(s == "completed" for s in status)
    wall = time.perf_counter() - started
    typer.echo(f"Stribeck curve written to {Path(out) / 'stribeck.nc'} ({len(status)} speeds: "
               f"{done} completed, {int(steady.sum())} steady; wall time {wall:.1f} s)")
    for v_i, s, msg in zip(ds["speed"].values, status, ds["message"].values, strict=True):
        if s != "completed":
            typer.echo(f"speed {v_i:.4g} m/s {s}: {msg}", err=True)
    unsteady = [f"{v_i:.4g}" for v_i, s, st in zip(ds["speed"].values, status, steady,
                                                   strict=True) if s == "completed" and not st]
    if unsteady:
        typer.echo(f"not steady within the sliding distance allowed: {', '.join(unsteady)} m/s "
                   "(marked steady = 0)", err=True)
    if done < len(status):
        raise typer.Exit(1)
