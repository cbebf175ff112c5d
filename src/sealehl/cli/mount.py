"""``sealehl mount``: an axisymmetric seal mounted in its gland by interference, then sealing
``gland.pressure`` (static; docs/gland.md).

:func:`write_mount_files` writes, for the mounted state (prefix ``mount``) and, with a sealed
pressure, the sealed state (prefix ``sealed``): ``<prefix>_forces.csv`` (the force of each wall
on the seal) and ``<prefix>_pressure.csv`` (the contact pressure on the rod along the film
zone).
"""

from __future__ import annotations

import os
import shutil
import tempfile
from pathlib import Path
from typing import Annotated

import typer

from ..outdir import check_output_folder
from ._app import app


def _write_state(folder: Path, prefix: str, state, pressure_force=None) -> None:
    import numpy as np

    rows = [f"{name},{fx:.12e},{fr:.12e}" for name, (fx, fr) in state.wall_forces.items()]
    if pressure_force is not None:
        rows.append(f"pressure,{pressure_force[0]:.12e},{pressure_force[1]:.12e}")
    rows.append(f"anchor,{state.anchor_force:.12e},0")
    rows.append(f"hoop,0,{state.hoop_force:.12e}")
    (folder / f"{prefix}_forces.csv").write_text(
        "wall,axial_force_N,radial_force_N\n" + "\n".join(rows) + "\n", encoding="utf-8")
    np.savetxt(folder / f"{prefix}_pressure.csv",
               np.column_stack([state.rod_x, state.rod_pressure]), delimiter=",",
               fmt="%.9e", header="x_m,rod_contact_pressure_Pa", comments="")


def write_mount_files(mounted, sealed, out_dir: str | Path) -> Path:
    """Write ``mount_forces.csv`` (wall, axial_force_N, radial_force_N: the force of each wall
    on the seal, full ring; the anchor's axial reaction; the hoop force) and
    ``mount_pressure.csv`` (x_m, rod_contact_pressure_Pa at the film nodes) of the mounted
    state, and the same as ``sealed_*.csv`` (with the sealed pressure's own force as the row
    ``pressure``) of the sealed state when ``sealed`` is given; all moved into ``out_dir`` at
    the end. Returns ``out_dir``."""
    out_dir = Path(out_dir)
    out_dir.parent.mkdir(parents=True, exist_ok=True)
    tmp = Path(tempfile.mkdtemp(prefix=".mount-", dir=out_dir.parent))
    try:
        _write_state(tmp, "mount", mounted)
        if sealed is not None:
            _write_state(tmp, "sealed", sealed.mounted, sealed.pressure_force)
        out_dir.mkdir(parents=True, exist_ok=True)
        for f in sorted(tmp.iterdir()):
            os.replace(f, out_dir / f.name)
    finally:
        shutil.rmtree(tmp, ignore_errors=True)
    return out_dir


def _report(title: str, state) -> None:
    typer.echo(title)
    for name, (fx, fr) in state.wall_forces.items():
        typer.echo(f"  {name:13s} axial {fx:12.5g} N   radial {fr:12.5g} N")
    typer.echo(f"  peak contact pressure on the rod {state.rod_pressure.max() / 1e6:.4g} MPa")
    if not state.rod_contact_in_film:
        typer.echo("warning: the rod contact reaches the end of the film zone: widen it "
                   "(geometry.contact_half_width or the film segment)", err=True)


@app.command("mount")
def mount_command(
    case: Annotated[Path, typer.Argument(help="case file (TOML) with an axisymmetric "
                                         "[geometry], [material] and [gland]")],
    out: Annotated[Path, typer.Option("-o", "--out", help="output folder")] = Path("out"),
    set_: Annotated[
        list[str] | None,
        typer.Option("--set", help="override, e.g. --set gland.depth=\"4.2 mm\""),
    ] = None,
) -> None:
    """Mount the seal in its gland (static, by interference), then ramp gland.pressure:
    OUT/mount_forces.csv, OUT/mount_pressure.csv (and sealed_*.csv)."""
    from ..build.gland import mount_case
    from ..case import load_case

    check_output_folder(out, "-o/--out")
    mounted, sealed = mount_case(load_case(case, set_))
    path = write_mount_files(mounted, sealed, out)
    fit = mounted.fit
    typer.echo(f"interference {fit.interference * 1e3:.4g} mm ({fit.squeeze_ratio:.1%} of the "
               f"seal's height {fit.height * 1e3:.4g} mm), groove fill {fit.fill:.1%}")
    _report("mounted: force of each wall on the seal (full ring)", mounted)
    if sealed is not None:
        _report(f"sealing {sealed.pressure / 1e6:.4g} MPa (pressure side x-min):",
                sealed.mounted)
    typer.echo(f"written to {path}")
