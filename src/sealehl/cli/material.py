"""``sealehl material fit`` and ``sealehl material fit-prony``: rubber parameters from test data."""

from __future__ import annotations

import json
import math
from pathlib import Path
from typing import Annotated

import typer

from ..materials.registry import law_names
from ..outdir import check_output_folder
from ._app import app

material_app = typer.Typer(
    help="Fit rubber material laws to test data (hyperelastic, Prony series).",
    no_args_is_help=True,
)
app.add_typer(material_app, name="material")

#: --model's help: the registered laws (the registry imports no JAX), e.g. "a, b or c".
_LAWS_HELP = " or ".join(filter(None, (", ".join(law_names()[:-1]), law_names()[-1])))


def _check_finite(d: dict, command: str) -> None:
    """CaseError (exit 2) when a fit's result holds a NaN or inf: never reported as success."""
    def walk(v, key):
        if isinstance(v, dict):
            for k, x in v.items():
                walk(x, k)
        elif isinstance(v, list | tuple):
            for x in v:
                walk(x, key)
        elif isinstance(v, float) and not math.isfinite(v):
            from ..errors import CaseError

            raise CaseError(f"{command}: the fit gave {key} = {v!r}; the data do not determine "
                            "a usable fit (check their ranges and units)")

    walk(d, "")


@material_app.command("fit")
def fit_command(
    data: Annotated[Path, typer.Argument(help="CSV with columns stretch,stress_Pa,mode")],
    model: Annotated[
        str, typer.Option("--model", help=_LAWS_HELP)
    ] = "mooney-rivlin",
    d1: Annotated[
        str | None,
        typer.Option("--d1", help='compressibility D1 = 2/K, e.g. "0.0257 1/MPa" (not fitted)'),
    ] = None,
    poisson: Annotated[
        float, typer.Option(help="small-strain Poisson ratio that sets D1 when --d1 is not given")
    ] = 0.49,
    weighting: Annotated[str, typer.Option(help="absolute or relative residuals")] = "absolute",
    json_: Annotated[bool, typer.Option("--json", help="print a JSON object (SI units)")] = False,
    out: Annotated[
        Path | None, typer.Option("-o", "--out", help="folder for the plot material_fit.png")
    ] = None,
) -> None:
    """Fit a hyperelastic law to nominal stress-stretch data (uniaxial, biaxial, planar)."""
    from ..errors import CaseError
    from ..materials.fit_data import read_stress_stretch_csv
    from ..materials.hyperelastic_fit import fit_hyperelastic
    from ..units import to_si

    if model not in law_names():
        from ..errors import close_match_hint

        raise CaseError(
            f"--model {model!r}: unknown.{close_match_hint(model, law_names())} "
            f"Allowed: {', '.join(law_names())}"
        )
    if out is not None:
        check_output_folder(out, "-o/--out")
    if not (math.isfinite(poisson) and 0.0 < poisson < 0.5):
        raise CaseError(f"--poisson {poisson!r}: must lie in (0, 0.5), e.g. 0.49")
    lam, P, modes = read_stress_stretch_csv(data, field="material fit DATA")
    D1 = None if d1 is None else to_si(d1, "inverse_pressure", field="--d1")
    if D1 is not None and not (math.isfinite(D1) and D1 > 0.0):
        raise CaseError(f"--d1 {d1!r}: must be a positive finite compressibility, e.g. "
                        "\"0.0257 1/MPa\"")
    result = fit_hyperelastic(lam, P, modes, model=model, D1=D1, poisson=poisson,
                              weighting=weighting)
    d = result.as_dict()
    _check_finite(d, "material fit")
    plot = None
    if out is not None:
        from ..materials.plots import plot_hyperelastic_fit

        others = []
        for m in law_names():
            if m != model:
                try:  # the other laws for comparison: one the data cannot fit is left out
                    others.append(fit_hyperelastic(lam, P, modes, model=m,
                                                   D1=result.material.params["D1"]))
                except CaseError:
                    pass
        plot = plot_hyperelastic_fit(lam, P, modes, [result, *others], Path(out) / "material_fit.png")
    if plot is not None:
        d["plot"] = str(plot)
    if json_:
        typer.echo(json.dumps(d, indent=1))
        return
    typer.echo(f"{model} fit to {data} ({lam.size} points):")
    for k in (*result.material.params,):
        unit = "1/Pa" if k == "D1" else "Pa"
        typer.echo(f"  {k:4s} = {result.material.params[k]: .6g} {unit}")
    typer.echo(f"  D1 from: {result.D1_source}")
    typer.echo(f"  rms error {result.rms_error:.4g} Pa ({100 * result.rms_relative_error:.3g} % of "
               "the largest stress per mode)")
    typer.echo("  Drucker-stable stretch range (incompressible check over 0.1..10):")
    for m, (lo, hi) in result.stability.items():
        typer.echo(f"    {m:8s} {lo:.4g} .. {hi:.4g}")
    if plot is not None:
        typer.echo(f"plot written to {plot}")


@material_app.command("fit-prony")
def fit_prony_command(
    data: Annotated[Path, typer.Argument(help="CSV with columns frequency_Hz,storage_Pa,loss_Pa")],
    per_decade: Annotated[float, typer.Option(help="relaxation times per decade")] = 1.0,
    wlf: Annotated[
        str | None,
        typer.Option(help="WLF constants C1,C2,T_ref_degC of the master curve, e.g. 17.44,51.6,20"),
    ] = None,
    temperature: Annotated[
        float | None, typer.Option(help="shift the fitted times to this temperature [degC]")
    ] = None,
    json_: Annotated[bool, typer.Option("--json", help="print a JSON object (SI units)")] = False,
    out: Annotated[
        Path | None, typer.Option("-o", "--out", help="folder for the plot prony_fit.png")
    ] = None,
) -> None:
    """Fit a non-negative Prony series to a DMA master curve (storage and loss modulus)."""
    from ..errors import CaseError
    from ..materials.fit_data import read_dma_csv
    from ..materials.prony_fit import MAX_PER_DECADE, fit_prony
    from ..materials.viscoelastic import wlf_shift

    if not (math.isfinite(per_decade) and 0.0 < per_decade <= MAX_PER_DECADE):
        raise CaseError(f"--per-decade {per_decade!r}: must lie in 0 < per-decade <= "
                        f"{MAX_PER_DECADE:g} (e.g. 1 or 2)")
    if (wlf is None) != (temperature is None):
        raise CaseError("--wlf C1,C2,T_ref and --temperature T go together; give both or neither")
    shift = None
    if wlf is not None:
        try:
            C1, C2, T_ref = (float(x) for x in wlf.split(","))
        except ValueError:
            raise CaseError(
                f"--wlf {wlf!r}: expected three numbers C1,C2,T_ref_degC, e.g. 17.44,51.6,20"
            ) from None
        if not all(math.isfinite(x) for x in (C1, C2, T_ref, temperature)):
            raise CaseError(f"--wlf {wlf!r} --temperature {temperature!r}: C1, C2, T_ref and "
                            "the temperature must be finite numbers, e.g. 17.44,51.6,20")
        if not -273.15 <= temperature <= 1000.0 or not -273.15 <= T_ref <= 1000.0:
            raise CaseError(f"--wlf {wlf!r} --temperature {temperature!r}: temperatures are in "
                            "degC and must lie in -273.15 .. 1000")
        try:
            shift = wlf_shift(temperature, T_ref, C1, C2)
        except OverflowError:
            shift = math.inf
        if not (math.isfinite(shift) and shift > 0.0):
            raise CaseError(f"--wlf {wlf!r} --temperature {temperature!r}: the shift factor a_T "
                            f"= {shift!r} is not a positive finite number")
    if out is not None:
        check_output_folder(out, "-o/--out")
    f, Es, El = read_dma_csv(data, field="material fit-prony DATA")
    result = fit_prony(f, Es, El, per_decade=per_decade)
    d = result.as_dict()
    if wlf is not None:
        d["wlf"] = {"C1": C1, "C2_K": C2, "T_ref_C": T_ref, "temperature_C": temperature,
                    "a_T": shift, "tau_at_temperature_s": (result.tau * shift).tolist()}
        if not all(math.isfinite(t) for t in d["wlf"]["tau_at_temperature_s"]):
            raise CaseError(f"--wlf {wlf!r} --temperature {temperature!r}: the shifted "
                            f"relaxation times overflow (a_T = {shift:.3g})")
    _check_finite(d, "material fit-prony")
    plot = None
    if out is not None:
        from ..materials.plots import plot_prony_fit

        plot = plot_prony_fit(f, Es, El, result, Path(out) / "prony_fit.png")
        d["plot"] = str(plot)
    if json_:
        typer.echo(json.dumps(d, indent=1))
        return
    typer.echo(f"Prony fit to {data} ({f.size} frequencies, {result.tau.size} terms):")
    typer.echo(f"  E_inf = {result.E_inf:.6g} Pa, E_0 = {result.E0:.6g} Pa, "
               f"rms relative error {100 * result.rms_relative_error:.3g} %")
    typer.echo("       g_i        tau_i [s]")
    for g, t in zip(result.g, result.tau):
        typer.echo(f"  {g:10.4e}  {t:10.4e}")
    if shift is not None:
        typer.echo(f"  WLF shift to {temperature} degC: a_T = {shift:.4g} (multiply tau_i)")
    if plot is not None:
        typer.echo(f"plot written to {plot}")
