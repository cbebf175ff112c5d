"""``sealehl mount``: the static mount of an axisymmetric seal in its gland, by interference.

:func:`write_mount_files` writes ``mount_forces.csv`` (the force of each wall on the seal) and
``mount_pressure.csv`` (the contact pressure on the rod along the film zone) of a
:class:`~sealehl.models.gland_mount.MountedSeal` (docs/gland.md).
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


def write_mount_files(mounted, out_dir: str | Path) -> Path:
    """Write ``mount_forces.csv`` (wall, axial_force_N, radial_force_N: the force of each wall
    and of the anchor on the seal, full ring; and the hoop force) and ``mount_pressure.csv``
    (x_m, rod_contact_pressure_Pa at the film nodes) to ``out_dir`` (moved in at the end);
    return the forces' path."""
    import numpy as np  # (the CLI imports its physics in the commands: a fast --help)

    out_dir = Path(out_dir)
    out_dir.parent.mkdir(parents=True, exist_ok=True)
    tmp = Path(tempfile.mkdtemp(prefix=".mount-", dir=out_dir.parent))
    try:
        rows = [f"{name},{fx:.12e},{fr:.12e}" for name, (fx, fr) in mounted.wall_forces.items()]
        rows.append(f"anchor,{mounted.anchor_force:.12e},0")
        rows.append(f"hoop,0,{mounted.hoop_force:.12e}")
        (tmp / "mount_forces.csv").write_text(
            "wall,axial_force_N,radial_force_N\n" + "\n".join(rows) + "\n", encoding="utf-8")
        np.savetxt(tmp / "mount_pressure.csv",
                   np.column_stack([mounted.rod_x, mounted.rod_pressure]), delimiter=",",
                   fmt="%.9e", header="x_m,rod_contact_pressure_Pa", comments="")
        out_dir.mkdir(parents=True, exist_ok=True)
        for f in sorted(tmp.iterdir()):
            os.replace(f, out_dir / f.name)
    finally:
        shutil.rmtree(tmp, ignore_errors=True)
    return out_dir / "mount_forces.csv"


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
    """Mount the seal in its gland (static, by interference): OUT/mount_forces.csv and
    OUT/mount_pressure.csv."""
    from ..build.gland import mount_case
    from ..case import load_case

    check_output_folder(out, "-o/--out")
    mounted = mount_case(load_case(case, set_))
    path = write_mount_files(mounted, out)
    fit = mounted.fit
    typer.echo(f"interference {fit.interference * 1e3:.4g} mm ({fit.squeeze_ratio:.1%} of the "
               f"seal's height {fit.height * 1e3:.4g} mm), groove fill {fit.fill:.1%}")
    for name, (fx, fr) in mounted.wall_forces.items():
        typer.echo(f"  {name:13s} axial {fx:12.5g} N   radial {fr:12.5g} N")
    typer.echo(f"  peak contact pressure on the rod {mounted.rod_pressure.max() / 1e6:.4g} MPa")
    if not mounted.rod_contact_in_film:
        typer.echo("warning: the rod contact reaches the end of the film zone: widen it "
                   "(geometry.contact_half_width or the film segment)", err=True)
    typer.echo(f"written to {path.parent}")
