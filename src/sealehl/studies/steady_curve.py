"""The Stribeck curve as a Dataset over ``speed``, from the steady points
(:mod:`sealehl.studies.steady`), and its files (``stribeck.nc``, ``stribeck.csv``,
``stribeck.png``).

**Regimes** (:func:`regime_of`), by two measures of the steady state:

- ``full film``: Lambda = h_min / sigma >= 3 (:data:`FULL_FILM_RATIO`), the smallest film at
  least three rms roughnesses of the rod: Hamrock's film parameter and its usual bound (full
  film above 3, partial or mixed from 1 to 3). Above it neither the asperities (a Gaussian
  surface rises above 3 sigma at 0.13 % of its points) nor the roughness's effect on the flow
  (flow factors within a few % of 1) matter, so the smooth soft-EHL law holds (the curve's
  check against Moes uses these points). The solid share of the load is no substitute: on the
  test rig at 10 mm/s with the relaxed rubber modulus the asperities carry 0.6 % of the load
  and the central film is still 32 % above Moes' (Lambda = 1.7: the flow factors of the
  roughness).
- ``boundary``: the asperities carry at least 90 % of the normal force (:data:`BOUNDARY_SHARE`,
  s = N_solid / (N_solid + N_fluid)), the film less than a tenth. Hamrock's Lambda < 1 does not
  mark it on a rubber seal: the oil in the valleys of the rough contact carries load far below
  Lambda = 1 (the test rig at 0.1 mm/s: Lambda = 0.03, the film carries 60 %).
- ``mixed``: in between.

Both ratios are in the Dataset: ``film_ratio`` = h_c / sigma (central film) and
``min_film_ratio`` = h_min / sigma (Lambda), with ``solid_load_share``.
"""

from __future__ import annotations

import os
import re
import shutil
import tempfile
from dataclasses import asdict
from pathlib import Path

import numpy as np
import xarray as xr

from ..case import Case, case_to_toml
from .steady import SteadyCriterion

#: The bounds of the regimes (module docstring): the solid share of the normal force at and
#: above which the contact is in boundary lubrication, and the smallest film over the rod's
#: rms roughness at and above which it is in full film.
BOUNDARY_SHARE = 0.9
FULL_FILM_RATIO = 3.0
#: On a smooth rod (no roughness to compare the film with): full film where the rod's penalty
#: wall carries at most this share of the load.
SMOOTH_FULL_FILM_SHARE = 0.01
#: Per point, the steady values taken from the last step: name -> (units, long name).
POINT_VALUES = {
    "friction_force": ("N", "steady friction force of the rod on the seal (solid + fluid)"),
    "friction_force_solid": ("N", "its solid (asperity) part"),
    "friction_force_fluid": ("N", "its fluid (shear) part"),
    "normal_force_solid": ("N", "normal force carried by the asperities"),
    "normal_force_fluid": ("N", "normal force carried by the film"),
    "min_film_thickness": ("m", "smallest film over the film zone"),
    "central_film_thickness": ("m", "mean film over the central 20 % of the contact"),
    "contact_width": ("m", "width where fluid + solid pressure > 10 % of its max"),
    "flow_rate": ("m^3/s", "lubricant flow through the outlet edge (leakage)"),
    "sliding_distance": ("m", "rod travel until the point was steady (or stopped)"),
}
DERIVED = {
    "friction_coefficient": ("1", "friction force over the normal force"),
    "solid_load_share": ("1", "N_solid / (N_solid + N_fluid)"),
    "film_ratio": ("1", "central film over the rod's rms roughness (lambda)"),
    "min_film_ratio": ("1", "minimum film over the rod's rms roughness"),
    "central_film_moes": ("m", "Moes' isoviscous line-contact central film of the case"),
}


def regime_of(solid_share: float, min_film_ratio: float) -> str:
    """``"full film"`` (``min_film_ratio`` >= :data:`FULL_FILM_RATIO`), ``"boundary"``
    (``solid_share`` >= :data:`BOUNDARY_SHARE`) or ``"mixed"``; ``""`` where the share is not a
    number (a failed point). On a smooth rod (no sigma: the ratio is NaN) full film is where
    the rod's wall carries at most :data:`SMOOTH_FULL_FILM_SHARE` of the load."""
    if not np.isfinite(solid_share):
        return ""
    if min_film_ratio >= FULL_FILM_RATIO or (np.isnan(min_film_ratio)
                                             and solid_share <= SMOOTH_FULL_FILM_SHARE):
        return "full film"
    return "boundary" if solid_share >= BOUNDARY_SHARE else "mixed"


def rms_roughness(case: Case) -> float:
    """The rod's rms roughness sigma [m] (NaN for a smooth rod)."""
    from ..build.contact import psd_for_case

    psd = psd_for_case(case)
    return float(psd.rms_height) if psd is not None else float("nan")


def moes_central_films(case: Case, speeds) -> np.ndarray:
    """Moes' isoviscous central film [m] at ``speeds`` for an O-ring cord in plane strain under
    a normal force (R = diameter / 2, w = normal force / width, E' = 2E / (1 - nu^2) of the
    rubber at small strain, a rod sliding under a seal at rest: u_s = v); NaN otherwise."""
    speeds = np.asarray(speeds, float)
    g, load = case.geometry, case.load
    if (g.kind != "oring" or g.plane != "strain" or load is None or load.normal_force is None
            or case.material is None):
        return np.full(speeds.shape, np.nan)
    from ..build.material import material_for_case
    from ..film.ehl_formulas import moes_central_film, reduced_modulus
    from ..materials import small_strain_moduli

    _, _, E, nu = small_strain_moduli(material_for_case(case.material))
    Ep, R, w = reduced_modulus(E, nu), g.diameter / 2, load.normal_force / g.width
    return np.array([moes_central_film(w, R, Ep, case.lubricant.eta, u) for u in speeds])


def speed_exponent(speeds, films) -> float:
    """Least-squares slope of ln h against ln v (NaN for fewer than 2 finite points)."""
    v, h = np.asarray(speeds, float), np.asarray(films, float)
    ok = np.isfinite(h) & (h > 0)
    return float(np.polyfit(np.log(v[ok]), np.log(h[ok]), 1)[0]) if ok.sum() >= 2 else np.nan


def curve_dataset(case: Case, speeds, results, criterion: SteadyCriterion) -> xr.Dataset:
    """The curve: ``results`` holds per speed (status, point Dataset or None, message) (the
    engine's outcomes); the steady values of :data:`POINT_VALUES` and :data:`DERIVED`, the
    ``regime``, ``steady``, ``steps``, ``status`` and ``message`` over ``speed``."""
    from ..results import CITATIONS

    speeds = np.asarray(speeds, float)
    n = len(speeds)
    vals = {k: np.full(n, np.nan) for k in POINT_VALUES}
    steady, steps = np.zeros(n, np.int8), np.zeros(n, np.int64)
    status, message = [""] * n, [""] * n
    for i, (st, ds, msg) in enumerate(results):
        status[i], message[i] = str(st), str(msg or "")
        if ds is not None and ds.attrs.get("status") == "failed":
            status[i], message[i] = "failed", str(ds.attrs.get("failure", msg or ""))
        if ds is None or status[i] != "completed" or ds.sizes.get("time", 0) == 0:
            continue
        for k in POINT_VALUES:
            if k in ds:
                vals[k][i] = float(ds[k].values[-1])
        steady[i], steps[i] = int(ds.attrs.get("steady", 0)), ds.sizes["time"] - 1
    normal = vals["normal_force_solid"] + vals["normal_force_fluid"]
    sigma = rms_roughness(case)
    with np.errstate(invalid="ignore", divide="ignore"):
        share = vals["normal_force_solid"] / normal
        derived = {"friction_coefficient": vals["friction_force"] / normal,
                   "solid_load_share": share,
                   "film_ratio": vals["central_film_thickness"] / sigma,
                   "min_film_ratio": vals["min_film_thickness"] / sigma,
                   "central_film_moes": moes_central_films(case, speeds)}
    data = {}
    for table, source in ((POINT_VALUES, vals), (DERIVED, derived)):
        for k, (units, long_name) in table.items():
            data[k] = ("speed", source[k], {"units": units, "long_name": long_name})
    regimes = [regime_of(s, r) for s, r in zip(share, derived["min_film_ratio"],
                                                strict=True)]
    data.update(
        regime=("speed", np.array(regimes, dtype=object),
                {"long_name": f"full film: h_min / sigma >= {FULL_FILM_RATIO}; boundary: "
                              f"solid share of the load >= {BOUNDARY_SHARE}; else mixed"}),
        steady=("speed", steady, {"units": "1", "long_name": "1 if the point met the "
                                  "steady-state criterion"}),
        steps=("speed", steps, {"units": "1", "long_name": "time steps of the point's run"}),
        status=("speed", np.array(status, dtype=object), {"long_name": "completed, failed "
                                                          "or error"}),
        message=("speed", np.array(message, dtype=object), {"long_name": "why it failed"}),
    )
    ds = xr.Dataset(data, coords={"speed": ("speed", speeds, {
        "units": "m/s", "long_name": "rod speed (constant, the seal at rest)"})})
    full = (np.array(regimes) == "full film") & (steady == 1)
    ds.attrs.update({
        "title": f"Stribeck curve: {case.title}", "case": case_to_toml(case),
        "rms_roughness": sigma, "boundary_share": BOUNDARY_SHARE,
        "full_film_ratio": FULL_FILM_RATIO,
        "full_film_speed_exponent": speed_exponent(speeds[full],
                                                   vals["central_film_thickness"][full]),
        "moes_speed_exponent": speed_exponent(speeds[full], derived["central_film_moes"][full]),
        "citations": "\n".join(CITATIONS),
        **{f"steady_{k}": float(v) for k, v in asdict(criterion).items()}})
    from .._version import __version__

    ds.attrs["sealehl_version"] = __version__
    return ds


def write_curve(ds: xr.Dataset, out_dir: str | Path, plots: bool = True) -> list[Path]:
    """Write ``stribeck.nc``, ``stribeck.csv`` and (``plots``) ``stribeck.png`` into
    ``out_dir``, each complete or absent (built in a temporary folder, then renamed)."""
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    tmp = Path(tempfile.mkdtemp(prefix=".stribeck-", dir=out))
    try:
        ds.to_netcdf(tmp / "stribeck.nc", engine="h5netcdf")
        write_curve_csv(ds, tmp / "stribeck.csv")
        if plots:
            from ..plots.stribeck import stribeck_figure

            stribeck_figure(ds).savefig(tmp / "stribeck.png", dpi=120)
        written = []
        for f in sorted(tmp.iterdir()):
            os.replace(f, out / f.name)
            written.append(out / f.name)
        return written
    finally:
        shutil.rmtree(tmp, ignore_errors=True)


def write_curve_csv(ds: xr.Dataset, path: Path) -> None:
    """One row per speed, columns ``name_unit`` (``speed_m_per_s``, ``friction_force_N``,
    ...; text columns ``regime``, ``status``, ``message`` without a unit)."""
    import csv

    names = ["speed"] + [k for k in ds.data_vars if ds[k].dims == ("speed",)]

    def column(name):
        units = ds[name].attrs.get("units")
        if units is None:
            return name
        return f"{name}_{re.sub(r'[^0-9A-Za-z_]', '', units.replace('/', '_per_'))}"

    with open(path, "w", newline="") as f:
        writer = csv.writer(f)
        writer.writerow([column(k) for k in names])
        for i in range(ds.sizes["speed"]):
            row = []
            for k in names:
                x = ds[k].values[i]
                row.append(f"{x:.10g}" if isinstance(x, (float, np.floating)) else str(x))
            writer.writerow(row)
