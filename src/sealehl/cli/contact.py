"""``sealehl contact``: Persson contact curves of a case's rod surface and rubber."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import typer

from ..outdir import check_output_folder
from . import app

#: The case sections ``sealehl contact`` uses (a file may hold just these).
CONTACT_SECTIONS = ("title", "material", "rod", "contact")


def load_contact_case(path: Path, overrides: list[str] | None = None):
    """The case of ``sealehl contact``: a whole case (validated as ``sealehl run`` does), or a
    file without [geometry] and [lubricant], of which only ``title``, [material], [rod] and
    [contact] are read (other known sections are ignored, unknown ones are errors)."""
    import tomllib

    from pydantic import ValidationError, create_model

    from ..case import (
        Case,
        Section,
        _format_errors,
        apply_overrides,
        load_case,
        resolve_file_fields,
    )
    from ..errors import CaseError, close_match_hint

    try:
        return load_case(path, overrides)
    except CaseError:
        try:
            data = tomllib.loads(Path(path).read_text(encoding="utf-8"))
        except (OSError, ValueError):
            data = None
        if data is None or "geometry" in data or "lubricant" in data:
            raise
    resolve_file_fields(data, Path(path).parent)
    data = apply_overrides(data, overrides)
    for key in data:
        if key not in Case.model_fields:
            raise CaseError(f"{path}: unknown section or key {key!r}."
                            f"{close_match_hint(key, Case.model_fields)}")
    fields = {k: (Case.model_fields[k].annotation, Case.model_fields[k].default)
              for k in CONTACT_SECTIONS}
    model = create_model("ContactCase", __base__=Section, **fields)
    try:
        return model.model_validate({k: v for k, v in data.items() if k in CONTACT_SECTIONS})
    except ValidationError as exc:
        raise CaseError(_format_errors(exc, str(path))) from None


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
    from ..contact.from_case import write_contact_files

    check_output_folder(out, "-o/--out")
    loaded = load_contact_case(case, set_)
    path = write_contact_files(loaded, out, plots=plots)
    typer.echo(f"contact curves written to {path}")
