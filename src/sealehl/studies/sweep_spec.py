"""A sweep file (``SWEEP.toml``) read and validated into the points of a sweep.

A sweep file names a base case, overrides for every point and the swept keys::

    title = "test rig: friction against speed and viscosity"    # optional
    case = "test_rig"          # a case file (relative to this file) or a bundled case's name
    set = ["output.compare_stationary=false"]   # optional: overrides of every point (--set;
                               # a swept key's values replace its value here)
    combine = "cartesian"      # every combination (default), or "zip": the i-th of each

    [sweep]                    # dotted case paths; a list of values, or a range
    "lubricant.kinematic_viscosity" = ["46 mm^2/s", "137 mm^2/s"]
    "motion.speed" = {start = "1 mm/s", stop = "30 mm/s", num = 4, spacing = "log"}

A range is short for the list of its values in the units of ``start``. Everything is checked
before a point runs: the file's own keys, then the base case, then each swept value on the base
case, then every point's case (:func:`sealehl.load_case`, so a bad key or value is one message
naming the field, the value, what is allowed and a close match), then each point's size limits
and input files (:func:`sealehl.build.check_inputs` once per distinct set of input files, the
work estimate for every point). The labels of a point are the SI values of its case.
"""

from __future__ import annotations

import itertools
import math
import tomllib
from dataclasses import dataclass
from pathlib import Path
from typing import Annotated, Any

import tomli_w

from ..case import FILE_FIELDS, Case, bundled_case_path, load_case
from ..case.quantities import dimension_of
from ..errors import CaseError, close_match_hint
from ..io.tables import read_text
from ..stationary import stationary_variant
from ..units import SI_UNITS, registry
from .engine import Point, make_point

#: The top-level keys of a sweep file.
SWEEP_KEYS = ("title", "case", "set", "combine", "sweep")
COMBINE = ("cartesian", "zip")
RANGE_KEYS = ("start", "stop", "num", "spacing")
SPACINGS = ("linear", "log")
#: The most points one sweep may have (each is a whole run).
MAX_POINTS = 10_000
#: The variants of a point whose case asks for the stationary comparison: the case itself and
#: its stationary model (:func:`sealehl.stationary_variant`), each a point of its own.
VARIANTS = ("case", "stationary")


@dataclass(frozen=True)
class Axis:
    """A swept key: its dotted case path, the values as given (a range expanded), their SI
    labels (floats; strings for text) and the SI unit of the field (None for text)."""

    key: str
    values: tuple
    labels: tuple
    units: str | None


@dataclass(frozen=True)
class SweepSpec:
    """A validated sweep: where it came from (``source``, its ``text``), the base ``case`` (a
    path or a bundled name) with its ``overrides``, ``combine``, the ``axes``, the ``variants``
    of each parameter point (("case",), or ("case", "stationary") when the case asks for the
    stationary comparison) and the ``points`` in C order of :attr:`shape`."""

    source: str
    text: str
    title: str
    case: str
    overrides: tuple[str, ...]
    combine: str
    axes: tuple[Axis, ...]
    variants: tuple[str, ...]
    points: tuple[Point, ...]

    @property
    def shape(self) -> tuple[int, ...]:
        """(n_1, ..., n_k[, 2]) for cartesian, (n[, 2]) for zip; the last for the variants."""
        grid = (tuple(len(a.values) for a in self.axes) if self.combine == "cartesian"
                else (len(self.axes[0].values),))
        return grid + ((len(self.variants),) if len(self.variants) > 1 else ())


def read_sweep(path: str | Path, compute=None) -> SweepSpec:
    """Read and validate a sweep file (CaseError naming the file and the field)."""
    path = Path(path)
    text = read_text(path, "sweep file")
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise CaseError(f"sweep file {str(path)!r}: not valid TOML ({exc})") from None
    return sweep_from_dict(data, path.parent, str(path), text, compute=compute)


def sweep_from_dict(data: dict, base_dir: str | Path | None = None, source: str = "<dict>",
                    text: str | None = None, compute=None) -> SweepSpec:
    """Validate a sweep given as a dictionary (the sweep file's schema; a relative ``case`` is
    taken from ``base_dir``, default the working directory) and build its points."""
    where = f"sweep ({source})"
    if not isinstance(data, dict):
        raise CaseError(f"{where}: expected a table of {', '.join(SWEEP_KEYS)}")
    for key in data:
        if key not in SWEEP_KEYS:
            raise CaseError(f"{where}: unknown key {key!r}.{close_match_hint(str(key), SWEEP_KEYS)}"
                            f" Allowed: {', '.join(SWEEP_KEYS)}")
    case = _base_case(data.get("case"), Path(base_dir or "."), where)
    overrides = _overrides(data.get("set", []), where)
    combine = data.get("combine", "cartesian")
    if combine not in COMBINE:
        raise CaseError(f"{where}: combine = {combine!r}: not allowed; allowed: 'cartesian' or "
                        f"'zip'.{close_match_hint(str(combine), COMBINE)}")
    raw = data.get("sweep")
    if not isinstance(raw, dict) or not raw:
        raise CaseError(f'{where}: [sweep] is missing or empty; give the swept keys, e.g. '
                        '"lubricant.kinematic_viscosity" = ["46 mm^2/s", "137 mm^2/s"]')
    swept = _flatten(raw, "", where)
    base = _load(case, overrides, f"{where}: case {case!r}" + (
        f" with set = {list(overrides)}" if overrides else ""))
    title = data.get("title", f"sweep of {base.title}")
    if not isinstance(title, str):
        raise CaseError(f"{where}: title = {title!r}: must be a string")
    for key in swept:
        if key == "output.compare_stationary":
            raise CaseError(f"{where}: [sweep] {key!r}: cannot be swept; set it for every "
                            "point (a point of a case with the stationary comparison is run "
                            "as two points, the case and its stationary model)")
    values = {key: _values(key, spec, where) for key, spec in swept.items()}
    counts = [len(v) for v in values.values()]
    if combine == "zip" and len(set(counts)) > 1:
        lengths = ", ".join(f"{k} {len(v)}" for k, v in values.items())
        raise CaseError(f"{where}: combine = 'zip' needs the same number of values for every "
                        f"swept key; got {lengths}")
    n = math.prod(counts) if combine == "cartesian" else counts[0]
    if n > MAX_POINTS:
        raise CaseError(f"{where}: {n} points; a sweep may have at most {MAX_POINTS}")
    axes = [_axis(key, v, case, overrides, where) for key, v in values.items()]
    variants = VARIANTS if base.output.compare_stationary else VARIANTS[:1]
    points = _points(case, overrides, axes, combine, variants, compute, where)
    text = text if text is not None else tomli_w.dumps(data)
    return SweepSpec(source, text, title, case, tuple(overrides), combine, tuple(axes),
                     variants, tuple(points))


def _base_case(case: Any, base_dir: Path, where: str) -> str:
    """The base case's path (from the sweep file's folder) or a bundled case's name."""
    if not isinstance(case, str) or not case:
        raise CaseError(f'{where}: case = {case!r}: give the base case, a case file relative to '
                        'the sweep file or a bundled case\'s name, e.g. case = "test_rig"')
    path = base_dir / case
    if path.is_file():
        return str(path)
    bundled = sorted(p.stem for p in bundled_case_path("").glob("*.toml"))
    if Path(case).suffix == "" and case in bundled:
        return case
    raise CaseError(f"{where}: case = {case!r}: no such case file ({path}) and no bundled case "
                    f"of that name.{close_match_hint(case, bundled)} Bundled: "
                    f"{', '.join(bundled)}")


def _overrides(items: Any, where: str) -> list[str]:
    if isinstance(items, str) or not isinstance(items, list) or not all(
            isinstance(i, str) for i in items):
        raise CaseError(f"{where}: set = {items!r}: must be a list of section.key=value "
                        "strings, e.g. set = [\"output.compare_stationary=false\"]")
    return list(items)


def _flatten(table: dict, prefix: str, where: str) -> dict[str, Any]:
    """Swept keys as dotted paths: quoted (``"a.b" = [...]``) or nested (``a.b = [...]``)."""
    out = {}
    for k, v in table.items():
        key = f"{prefix}{k}"
        if isinstance(v, dict) and not any(r in v for r in RANGE_KEYS):
            out.update(_flatten(v, f"{key}.", where))
        else:
            out[key] = v
    for key in out:
        parts = key.split(".")
        if not all(p.strip() for p in parts) or (len(parts) < 2 and key != "title"):
            raise CaseError(f"{where}: [sweep] {key!r}: a swept key is a dotted case path "
                            "section.key, e.g. \"lubricant.kinematic_viscosity\"")
    return out


def _values(key: str, spec: Any, where: str) -> list:
    """The values of a swept key: a list of scalars, or a range expanded into one."""
    label = f"{where}: [sweep] {key}"
    if isinstance(spec, dict):
        return _range(spec, label)
    if not isinstance(spec, list) or not spec:
        raise CaseError(f"{label} = {spec!r}: give a list of values, e.g. [\"1 mm/s\", "
                        "\"10 mm/s\"], or a range {start = ..., stop = ..., num = ...}")
    for v in spec:
        if isinstance(v, dict | list):
            raise CaseError(f"{label}: value {v!r}: a swept value is a number, a string or a "
                            "boolean (sweep the scalar keys of a section, e.g. motion.speed of "
                            "kind = \"stroke\")")
    return list(spec)


def _range(spec: dict, label: str) -> list:
    for k in spec:
        if k not in RANGE_KEYS:
            raise CaseError(f"{label}: unknown range key {k!r}.{close_match_hint(str(k), RANGE_KEYS)}"
                            f" Allowed: {', '.join(RANGE_KEYS)}")
    missing = [k for k in RANGE_KEYS[:3] if k not in spec]
    if missing:
        raise CaseError(f"{label}: a range needs start, stop and num; missing {', '.join(missing)}")
    num, spacing = spec["num"], spec.get("spacing", "linear")
    if isinstance(num, bool) or not isinstance(num, int) or not 2 <= num <= MAX_POINTS:
        raise CaseError(f"{label}: num = {num!r}: must be a whole number from 2 to {MAX_POINTS}")
    if spacing not in SPACINGS:
        raise CaseError(f"{label}: spacing = {spacing!r}: not allowed; allowed: 'linear' or "
                        f"'log'.{close_match_hint(str(spacing), SPACINGS)}")
    start, stop = spec["start"], spec["stop"]
    units = ""
    if all(isinstance(v, int | float) and not isinstance(v, bool) for v in (start, stop)):
        a, b = float(start), float(stop)
    elif all(isinstance(v, str) for v in (start, stop)):
        try:
            qa, qb = registry().Quantity(start), registry().Quantity(stop)
            a, b = float(qa.magnitude), float(qb.to(qa.units).magnitude)
        except Exception as exc:  # noqa: BLE001 (pint's parse and dimension errors)
            raise CaseError(f"{label}: start = {start!r}, stop = {stop!r}: not two quantities "
                            f"of one dimension ({exc})") from None
        units = f" {qa.units:~}"
    else:
        raise CaseError(f"{label}: start = {start!r}, stop = {stop!r}: give two numbers (SI) "
                        "or two strings with units, e.g. start = \"1 mm/s\", stop = \"1 m/s\"")
    if not (math.isfinite(a) and math.isfinite(b)) or a == b:
        raise CaseError(f"{label}: start = {start!r}, stop = {stop!r}: must be finite and differ")
    if spacing == "log" and not (a > 0 and b > 0):
        raise CaseError(f"{label}: spacing = 'log' needs start and stop above zero; got "
                        f"{start!r}, {stop!r}")
    import numpy as np

    grid = np.geomspace(a, b, num) if spacing == "log" else np.linspace(a, b, num)
    if not units and all(isinstance(v, int) for v in (start, stop)) and all(
            float(v).is_integer() for v in grid):
        return [int(v) for v in grid]  # (a count such as geometry.nodes stays whole)
    return [f"{float(v)!r}{units}" if units else float(v) for v in grid]


def _toml_value(value: Any) -> str:
    return tomli_w.dumps({"v": value}).split("=", 1)[1].strip()


def _load(case: str, overrides: list[str], where: str) -> Case:
    try:
        return load_case(case, overrides)
    except CaseError as exc:
        raise CaseError(f"{where}: {exc}") from None


def _label(case: Case, key: str) -> tuple[Any, str | None]:
    """The SI value of ``key`` in a validated case (a float, or a string) and its SI unit."""
    *path, last = key.split(".")
    parent = case
    for part in path:
        parent = getattr(parent, part, None) if not isinstance(parent, dict) else parent.get(part)
    value = getattr(parent, last, None) if not isinstance(parent, dict) else parent.get(last)
    info = getattr(type(parent), "model_fields", {}).get(last)
    dim = None
    if info is not None:
        dim = dimension_of(info.annotation) or (
            dimension_of(Annotated[Any, *info.metadata]) if info.metadata else None)
    if isinstance(value, bool):
        return ("true" if value else "false"), None
    if isinstance(value, int | float):
        return float(value), SI_UNITS.get(dim or "dimensionless")
    if isinstance(value, str):
        return value, None
    raise CaseError(f"[sweep] {key}: the case holds {value!r} there; a swept key must be a "
                    "number, a text or a boolean field")


def _axis(key: str, values: list, case: str, overrides: list[str], where: str) -> Axis:
    labels, units = [], None
    for i, v in enumerate(values):
        point = _load(case, [*overrides, f"{key}={_toml_value(v)}"],
                      f"{where}: [sweep] {key}, value {i + 1} of {len(values)} ({v!r})")
        try:
            label, units = _label(point, key)
        except CaseError as exc:
            raise CaseError(f"{where}: {exc}") from None
        if label in labels:
            j = labels.index(label)
            raise CaseError(f"{where}: [sweep] {key}: values {j + 1} and {i + 1} ({values[j]!r}, "
                            f"{v!r}) are the same {label!r}; give each value once")
        labels.append(label)
    return Axis(key, tuple(values), tuple(labels), units)


def _points(case: str, overrides: list[str], axes, combine: str, variants, compute,
            where: str) -> list[Point]:
    """Every point's validated case (and its stationary variant), in C order, each checked
    against its size limits; the input files read once per distinct set of them."""
    from ..build import check_inputs
    from ..build.budget import check_work
    from ..build.motion import end_time

    rows = (itertools.product(*(range(len(a.values)) for a in axes)) if combine == "cartesian"
            else zip(*(range(len(a.values)) for a in axes), strict=True))
    points, checked = [], set()
    for row in rows:
        sets = [f"{a.key}={_toml_value(a.values[i])}" for a, i in zip(axes, row, strict=True)]
        named = ", ".join(f"{a.key} = {a.values[i]!r}" for a, i in zip(axes, row, strict=True))
        label = f"{where}: the point {named}"
        point = _load(case, [*overrides, *sets], label)
        files = tuple(getattr(getattr(point, s, None), k, None) for s, k in FILE_FIELDS)
        try:
            if files not in checked:  # (reads the files and meshes; the tables are cached)
                check_inputs(point)
                checked.add(files)
            check_work(point, end_time(point))
        except CaseError as exc:
            raise CaseError(f"{label}: {exc}") from None
        labels = {a.key: a.labels[i] for a, i in zip(axes, row, strict=True)}
        for variant in variants:
            run = point if variant == "case" else stationary_variant(point)
            extra = {"variant": variant} if len(variants) > 1 else {}
            points.append(make_point(run, {**labels, **extra}, compute))
    return points
