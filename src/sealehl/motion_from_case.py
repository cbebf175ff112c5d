"""Case glue for the motion protocols: ``[motion]`` -> a :mod:`sealehl.protocol` object.

- :func:`motion_for_case` — the protocol of a ``[motion]`` section (points, sine, stroke, csv)
- :func:`read_velocity_csv` — a (time, velocity) table as a :class:`~.protocol.PiecewiseLinear`

A relative ``motion.file`` is resolved against ``base_dir`` when given, else the working directory
(:func:`sealehl.case.load_case` has already made the names in a case file absolute, from the
case file's folder) — as ``[rod]`` files and ``geometry.file`` are.
"""

from __future__ import annotations

import re
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from .errors import CaseError
from .protocol import MotionProtocol, PiecewiseLinear, Sine, Stroke
from .tables import check_increasing, read_rows, require_rows
from .units import to_si

if TYPE_CHECKING:
    from .case import Motion

__all__ = ["motion_for_case", "read_velocity_csv"]

#: Largest rod speed a velocity table may give [m/s] (hydraulic rods move at most ~10 m/s).
MAX_SPEED = 1e3

#: A unit in a header cell: "time [ms]", "velocity (mm/s)".
_HEADER_UNIT = re.compile(r"[\[(]\s*([^\])]+?)\s*[\])]\s*$")


def _column_scale(cell: str, dimension: str, field: str, where: str) -> float:
    match = _HEADER_UNIT.search(cell)
    if match is None:
        return 1.0  # no unit in the header: SI
    return to_si(f"1 {match.group(1)}", dimension, field=f"{field}: {where} header {cell!r}")


def read_velocity_csv(path: str | Path, field: str = "motion.file") -> PiecewiseLinear:
    """Read a rod-velocity table: two columns, time and velocity, linear in between.

    Read by :func:`sealehl.tables.read_rows` (UTF-8 text; separators comma, semicolon, tab or
    spaces; ``#`` starts a comment). One header line is allowed; a unit in brackets there
    converts its column (``time [ms], velocity [mm/s]``), otherwise the columns are SI (s, m/s).
    Every cell finite; times start at 0 and increase strictly, consecutive times at least
    :data:`sealehl.tables.RESOLUTION` of the end time apart; speeds at most
    :data:`MAX_SPEED`.
    """
    path = Path(path)
    table = read_rows(path, field, columns=2)
    scales = (1.0, 1.0)
    if table.header is not None and len(table.header) >= 2:
        where = f"{path.name} line {table.header_line}"
        scales = (_column_scale(table.header[0], "time", field, where),
                  _column_scale(table.header[1], "velocity", field, where))
    require_rows(table, 2)
    data = table.numbers((0, 1)) * np.array(scales)
    lines = table.lines
    for k, what in ((0, "time"), (1, "velocity")):
        bad = np.flatnonzero(~np.isfinite(data[:, k]))
        if bad.size:
            raise CaseError(f"{table.where(lines[bad[0]])}: the {what} overflows once converted "
                            f"to SI ({float(data[bad[0], k])!r})")
    t, v = data[:, 0], data[:, 1]
    if t[0] != 0.0:
        raise CaseError(f"{table.where(lines[0])}: the first time must be 0, got "
                        f"{float(t[0] / scales[0])!r}")
    fast = np.flatnonzero(np.abs(v) > MAX_SPEED)
    if fast.size:
        raise CaseError(f"{table.where(lines[fast[0]])}: velocity {float(v[fast[0]])!r} m/s; allowed "
                        f"|v| <= {MAX_SPEED:g} m/s")
    check_increasing(table, t, "times")
    return PiecewiseLinear.from_points(zip(t.tolist(), v.tolist(), strict=True))


def motion_for_case(motion: Motion, base_dir: str | Path | None = None) -> MotionProtocol:
    """The motion protocol described by a validated ``[motion]`` section (SI floats).

    ``kind`` "points" -> :class:`PiecewiseLinear`, "sine" -> :class:`Sine`, "stroke" ->
    :class:`Stroke`, "csv" -> :func:`read_velocity_csv` of ``motion.file``.
    """
    kind = motion.kind
    if kind == "points":
        return PiecewiseLinear.from_points(motion.points)
    if kind == "sine":
        duration = motion.duration if motion.duration is not None else (
            motion.cycles / motion.frequency)
        return Sine(motion.amplitude, motion.frequency, duration, phase=motion.phase,
                    mean_velocity=motion.mean_velocity)
    if kind == "stroke":
        return Stroke(motion.stroke, motion.speed, ramp_time=motion.ramp_time,
                      acceleration=motion.acceleration, cycles=int(motion.cycles),
                      dwell_time=motion.dwell_time, return_speed=motion.return_speed,
                      direction=1 if motion.direction == "positive" else -1)
    if kind == "csv":
        from .case import resolve_input_file

        return read_velocity_csv(resolve_input_file(motion.file, base_dir, "motion.file"))
    raise CaseError(f"motion.kind = {kind!r}: not allowed; allowed: points, sine, stroke, csv")
