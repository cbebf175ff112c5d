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

from .errors import CaseError
from .protocol import MotionProtocol, PiecewiseLinear, Sine, Stroke
from .units import to_si

if TYPE_CHECKING:
    from .case import Motion

__all__ = ["motion_for_case", "read_velocity_csv"]

#: A unit in a header cell: "time [ms]", "velocity (mm/s)".
_HEADER_UNIT = re.compile(r"[\[(]\s*([^\])]+?)\s*[\])]\s*$")


def _column_scale(cell: str, dimension: str, field: str, where: str) -> float:
    match = _HEADER_UNIT.search(cell)
    if match is None:
        return 1.0  # no unit in the header: SI
    return to_si(f"1 {match.group(1)}", dimension, field=f"{field}: {where} header {cell!r}")


def read_velocity_csv(path: str | Path, field: str = "motion.file") -> PiecewiseLinear:
    """Read a rod-velocity table: two columns, time and velocity, linear in between.

    Separators: comma, semicolon, tab or spaces; ``#`` starts a comment. One header line is
    allowed; a unit in brackets there converts its column (``time [ms], velocity [mm/s]``),
    otherwise the columns are SI (s, m/s). Times must start at 0 and increase strictly.
    """
    path = Path(path)
    try:
        text = path.read_text(encoding="utf-8")
    except OSError as exc:
        raise CaseError(f"{field} = {str(path)!r}: cannot be read ({exc.strerror})") from None
    scales = (1.0, 1.0)
    rows: list[tuple[float, float]] = []
    header_seen = False
    for lineno, line in enumerate(text.splitlines(), 1):
        body = line.split("#", 1)[0].strip()
        if not body:
            continue
        cells = [c.strip() for c in re.split(r"[,;\t]", body)]
        if len(cells) == 1:
            cells = body.split()
        where = f"{path.name} line {lineno}"
        try:
            values = [float(c) for c in cells[:2]]
        except ValueError:
            if rows or header_seen:
                raise CaseError(f"{field}: {where}: not numbers: {body!r}") from None
            header_seen = True  # the one header line
            if len(cells) >= 2:
                scales = (_column_scale(cells[0], "time", field, where),
                          _column_scale(cells[1], "velocity", field, where))
            continue
        if len(cells) < 2:
            raise CaseError(f"{field}: {where}: expected two columns (time, velocity), got "
                            f"{body!r}")
        t, v = values[0] * scales[0], values[1] * scales[1]
        if not rows and t != 0.0:
            raise CaseError(f"{field}: {where}: the first time must be 0, got {values[0]}")
        if rows and not t > rows[-1][0]:
            raise CaseError(f"{field}: {where}: times must increase strictly, got "
                            f"{rows[-1][0]} s then {t} s")
        rows.append((t, v))
    if len(rows) < 2:
        raise CaseError(f"{field}: {path.name} has {len(rows)} data rows; need at least 2")
    return PiecewiseLinear.from_points(rows)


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
