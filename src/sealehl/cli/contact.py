"""``sealehl contact``: Persson contact curves of a case's rod surface and rubber.

:func:`write_contact_files` writes them (``contact.csv`` and the figures) from the objects that
:mod:`sealehl.build.contact` builds of the case's ``[material]``, ``[rod]`` and ``[contact]``.
"""

from __future__ import annotations

import os
import shutil
import tempfile
from pathlib import Path
from typing import Annotated

import typer

from ..errors import CaseError
from ..outdir import check_output_folder
from ._app import app

#: Nominal pressure of the rubber-friction plot [Pa] (seal contact pressures are ~1 MPa).
FRICTION_PLOT_PRESSURE = 1e6


def _has_prony(case) -> bool:
    return case.material is not None and getattr(case.material, "prony", "none") != "none"


def write_contact_files(case, out_dir: str | Path, base_dir: str | Path | None = None,
                        plots: bool = True) -> Path:
    """Write ``contact.csv`` (separation_m, pressure_Pa, area_ratio) and, with ``plots``,
    ``psd.png``, ``contact_curves.png`` and (for a material with a Prony series)
    ``rubber_friction.png`` (μ(v) at 1 MPa) to ``out_dir``; return the CSV path.

    Everything is built in a temporary folder beside ``out_dir`` and moved in at the end, so a
    failure leaves nothing half-written. A smooth rod (no contact) is a :class:`CaseError`.
    """
    import numpy as np  # (the CLI imports its physics in the commands: a fast --help)

    from ..build.contact import (
        contact_modulus_for_case,
        contact_table_for_case,
        friction_curve_for_case,
        psd_for_case,
    )
    from ..contact.laws import NoContact

    table = contact_table_for_case(case, base_dir)
    if isinstance(table, NoContact):
        raise CaseError(
            "contact: this case has no asperity contact (rod.roughness = 'smooth' or "
            "contact.model = 'none'): there are no contact curves to write"
        )
    psd = psd_for_case(case, base_dir)
    _, how = contact_modulus_for_case(case)
    out_dir = Path(out_dir)
    out_dir.parent.mkdir(parents=True, exist_ok=True)
    tmp = Path(tempfile.mkdtemp(prefix=".contact-", dir=out_dir.parent))
    try:
        data = np.column_stack([table.separation, table.pressure, table.area])
        np.savetxt(tmp / "contact.csv", data, delimiter=",", fmt="%.9e",
                   header="separation_m,pressure_Pa,area_ratio", comments="")
        if plots:
            from ..plots.contact import contact_curves_figure, psd_figure

            psd_figure(psd).savefig(tmp / "psd.png", dpi=120)
            contact_curves_figure(
                table, f"Persson ({table.form}, γ = {table.gamma}); E* = "
                f"{table.E_star / 1e6:.3g} MPa: {how}"
            ).savefig(tmp / "contact_curves.png", dpi=120)
            if _has_prony(case):
                from ..plots.contact import rubber_friction_figure

                v = np.logspace(-6, 1, 29)
                mu = friction_curve_for_case(case, v, FRICTION_PLOT_PRESSURE, base_dir)
                rubber_friction_figure(v, mu, FRICTION_PLOT_PRESSURE).savefig(
                    tmp / "rubber_friction.png", dpi=120)
        out_dir.mkdir(parents=True, exist_ok=True)
        for f in sorted(tmp.iterdir()):
            os.replace(f, out_dir / f.name)
    finally:
        shutil.rmtree(tmp, ignore_errors=True)
    return out_dir / "contact.csv"


@app.command("contact")
def contact_command(
    case: Annotated[Path, typer.Argument(help="case file (TOML) with [material] (or "
                                         "contact.modulus), optional [rod] and [contact]; "
                                         "[geometry] and [lubricant] are not needed")],
    out: Annotated[Path, typer.Option("-o", "--out", help="output folder")] = Path("out"),
    set_: Annotated[
        list[str] | None,
        typer.Option("--set", help="override, e.g. --set contact.gamma=0.5"),
    ] = None,
    plots: Annotated[bool, typer.Option(help="write psd.png and contact_curves.png")] = True,
) -> None:
    """Write OUT/contact.csv (separation_m, pressure_Pa, area_ratio) and plots."""
    from ..case import load_case

    check_output_folder(out, "-o/--out")
    loaded = load_case(case, set_, needs="contact")
    path = write_contact_files(loaded, out, plots=plots)
    typer.echo(f"contact curves written to {path}")
