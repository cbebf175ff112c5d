"""Stribeck curves: steady friction against rod speed (``sealehl stribeck``, issue 16).

:func:`stribeck` runs a case at each speed of a log range to its steady state
(:mod:`sealehl.studies.steady`: each point the case's own model at a constant speed, judged by
:class:`~sealehl.studies.steady.SteadyCriterion`) on the study engine
(:mod:`sealehl.studies.engine`: Dask workers, or one after another in this process), and
gathers the steady values into one Dataset with ``speed`` as its dimension
(:func:`~sealehl.studies.steady_curve.curve_dataset`, where the regimes are defined); with
``out_dir`` it writes ``stribeck.nc``, ``stribeck.csv`` and ``stribeck.png``
(:func:`~sealehl.studies.steady_curve.write_curve`). Documentation: ``docs/stribeck.md``.
"""

from __future__ import annotations

import tempfile
from pathlib import Path

import numpy as np
import xarray as xr

from ..case import Case, load_case
from ..errors import CaseError
from .steady import SteadyCriterion, SteadyRun, constant_speed_case, steady_point
from .steady_curve import curve_dataset, write_curve

#: The default speed range and number of points [m/s].
DEFAULT_SPEEDS = "1e-4:1"
DEFAULT_POINTS = 20


def parse_speeds(text: str, points: int = DEFAULT_POINTS, option: str = "--speeds",
                 points_option: str = "--points") -> np.ndarray:
    """The speeds [m/s] of ``LOW:HIGH`` (``points`` speeds, geometrically spaced, both ends
    included) or of a comma list ``V1,V2,...``; each a number in m/s or a velocity with units
    (``"0.1 mm/s:1 m/s"``). CaseError naming the option for anything else."""
    example = f"e.g. {option} 1e-4:1 (m/s, a log range of {points_option} speeds) or " \
              f"{option} 0.01,0.1,1"
    if not isinstance(text, str) or not text.strip():
        raise CaseError(f"{option} {text!r}: give a speed range LOW:HIGH or a list; {example}")
    range_ = ":" in text
    parts = text.split(":") if range_ else text.split(",")
    if range_ and len(parts) != 2 or any(not p.strip() for p in parts):
        raise CaseError(f"{option} {text!r}: expected LOW:HIGH or V1,V2,...; {example}")
    values = []
    for p in parts:
        try:
            v = _speed(p.strip(), f"{option} {text!r}: {p.strip()!r}")
        except CaseError as exc:
            raise CaseError(f"{exc}; {example}") from None
        if not v > 0:
            raise CaseError(f"{option} {text!r}: speed {p.strip()!r} must be positive "
                            f"(the curve is on a log axis); {example}")
        values.append(v)
    if not range_:
        if len(set(values)) < 2:
            raise CaseError(f"{option} {text!r}: a curve needs at least 2 different speeds; "
                            f"{example}")
        return np.unique(values)
    if isinstance(points, bool) or not isinstance(points, (int, np.integer)) or points < 2:
        raise CaseError(f"{points_option} {points!r}: a speed range needs at least 2 points, "
                        f"e.g. {points_option} 20")
    low, high = values
    if not high > low:
        raise CaseError(f"{option} {text!r}: LOW must be below HIGH; {example}")
    return np.geomspace(low, high, int(points))


def _speed(text: str, field: str) -> float:
    """A speed [m/s]: a plain number (m/s) or a velocity with units (``"30 mm/s"``)."""
    from ..units import check_range, to_si

    try:
        value = float(text)
    except ValueError:
        return to_si(text, "velocity", field)
    return check_range(value, "velocity", field, text)


def check_speeds(speeds) -> np.ndarray:
    """Sorted unique speeds [m/s] of a sequence, or CaseError (fewer than 2, non-positive)."""
    from ..units import check_range

    try:
        v = np.unique(np.asarray(speeds, dtype=float).ravel())
    except (TypeError, ValueError):
        raise CaseError(f"speeds {speeds!r}: expected numbers in m/s, e.g. [0.01, 0.1, 1] or "
                        "'1e-4:1'") from None
    for x in v:
        check_range(float(x), "velocity", "speeds", float(x))
        if not x > 0:
            raise CaseError(f"speeds: {x!r} m/s is not positive (the curve is on a log axis)")
    if len(v) < 2:
        raise CaseError(f"speeds {speeds!r}: a curve needs at least 2 different speeds")
    return v


def _run_points(cases, speeds, folder: Path, compute, scheduler, workers, progress):
    """(status, Dataset or None, message) per point, each stored as ``folder/points/<key>.nc``
    and reused from there: on the study engine (Dask), or with ``workers = 0`` one after another
    in this process (one compilation and one rest for all)."""
    from ..io.netcdf import read_dataset
    from . import engine

    points = [engine.make_point(c, {"speed": float(v)}, compute=compute)
              for c, v in zip(cases, speeds, strict=True)]
    if workers == 0:
        outcomes = [_in_process(p, folder, compute, progress) for p in points]
    else:
        outcomes = engine.run_points(points, folder, compute=compute, scheduler=scheduler,
                                     workers=workers, progress=progress)
    return [(o.status, read_dataset(o.path) if o.path is not None else None, o.message)
            for o in outcomes]


def _in_process(point, folder: Path, compute, progress: bool):
    """One point in this process, with the engine's storage and statuses."""
    import sys

    from ..io.netcdf import write_dataset
    from . import engine

    stored = engine.stored_outcome(folder, point.key)
    if stored is not None:
        return stored
    try:
        ds = compute(point.case)
    except Exception as exc:  # noqa: BLE001 (recorded as the point's outcome, as on a worker)
        return engine.Outcome(point.key, "error", None, f"{type(exc).__name__}: {exc}", False)
    path = engine.point_path(folder, point.key)
    path.parent.mkdir(parents=True, exist_ok=True)
    write_dataset(ds, path)
    failed = ds.attrs.get("status") == "failed"
    if progress:
        print(f"speed {point.labels['speed']:.4g} m/s: "
              f"{'failed' if failed else 'steady' if ds.attrs.get('steady') else 'not steady'}"
              f" ({ds.sizes.get('time', 1) - 1} steps)", file=sys.stderr, flush=True)
    return engine.Outcome(point.key, "failed" if failed else "completed", path,
                          ds.attrs.get("failure") if failed else None, False)


def stribeck(case: Case | str | Path | None = None, speeds=DEFAULT_SPEEDS, *,
             points: int = DEFAULT_POINTS, overrides: list[str] | None = None,
             out_dir: str | Path | None = None, criterion: SteadyCriterion | None = None,
             scheduler: str | None = None, workers: int | None = None,
             progress: bool = False, plots: bool = True) -> xr.Dataset:
    """Steady friction against rod speed: the Dataset of :func:`curve_dataset`.

    ``speeds``: ``"LOW:HIGH"`` (``points`` speeds, log-spaced) or ``"V1,V2,..."`` (m/s, or
    with units), or a sequence of speeds [m/s]. Each speed is the case at that constant speed
    run to a steady state (:mod:`sealehl.studies.steady`). The points run on the study
    engine (:mod:`sealehl.studies.engine`): a Dask ``LocalCluster`` of ``workers`` processes
    (default one per core), or the workers of the scheduler at ``scheduler``; ``workers = 0``
    runs them one after another in this process. Their Datasets are kept in
    ``out_dir/points/`` (a rerun reuses the finished ones; a temporary folder without
    ``out_dir``). With ``out_dir``, also ``stribeck.nc``, ``stribeck.csv`` and (``plots``)
    ``stribeck.png``. A failed point is NaN with its ``status`` and ``message``; it does not
    stop the others. Invalid input (the speeds, the workers, the case) is a CaseError before
    anything is written.
    """
    from ..build import check_inputs

    v = parse_speeds(speeds, points) if isinstance(speeds, str) else check_speeds(speeds)
    if workers != 0:
        from .engine import check_workers

        check_workers(workers, scheduler)
    elif scheduler is not None:
        raise CaseError(f"workers = 0 runs the points in this process; scheduler "
                        f"{scheduler!r} runs them on its cluster: give one of them")
    if not isinstance(case, Case):
        case = load_case(case, overrides)
    criterion = SteadyCriterion() if criterion is None else criterion
    cases = [constant_speed_case(case, float(s)) for s in v]
    check_inputs(cases[0])  # (the mesh, the files, the budget: before anything is written)
    compute = steady_point if criterion == SteadyCriterion() else SteadyRun(criterion)
    if out_dir is None:
        with tempfile.TemporaryDirectory(prefix="sealehl-stribeck-") as tmp:
            results = _run_points(cases, v, Path(tmp), compute, scheduler, workers, progress)
            return curve_dataset(case, v, results, criterion)
    from ..io.netcdf import check_output_folder
    from ..outdir import OutputLock

    out = check_output_folder(out_dir, "-o/--out")
    with OutputLock(out):
        results = _run_points(cases, v, out, compute, scheduler, workers, progress)
        ds = curve_dataset(case, v, results, criterion)
        write_curve(ds, out, plots=plots)
    return ds


