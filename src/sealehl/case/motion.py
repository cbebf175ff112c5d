"""The ``[motion]`` section: the rod velocity history, chosen by ``kind``.

The section is data: :meth:`Motion.protocol` gives the :mod:`sealehl.protocol` object of the
analytic kinds (points, sine, stroke; pure, no files), the ``csv`` kind's table is read by
:func:`sealehl.build.motion.motion_for_case`. The loading step
(:func:`sealehl.case.loading.case_from_dict`) builds the analytic protocol once to check it (e.g.
a stroke too short for its ramps); validating the section builds nothing.
"""

from __future__ import annotations

from itertools import pairwise
from typing import Annotated, Any, Literal

from pydantic import AfterValidator, Field, model_validator

from ..protocol import MotionProtocol, PiecewiseLinear, Sine, Stroke
from .quantities import (
    Acceleration,
    Dimensionless,
    Frequency,
    Length,
    PositiveTime,
    PositiveVelocity,
    Section,
    Text,
    Time,
    Velocity,
)


def _check_points(points: list[tuple[float, float]]) -> list[tuple[float, float]]:
    if len(points) < 2:
        raise ValueError("needs at least two [time, velocity] points")
    times = [t for t, _ in points]
    if times[0] != 0.0:
        raise ValueError(f"the first point must be at time 0, got {times[0]} s")
    for a, b in pairwise(times):
        if not b > a:
            raise ValueError(f"times must increase strictly, got {a} s then {b} s")
    return points


#: The keys of each [motion] kind, and the defaults filled in when they are left out.
MOTION_KEYS: dict[str, dict[str, Any]] = {
    "points": {"points": [(0.0, 0.0), (1.0, 0.0)]},
    "sine": {"amplitude": None, "frequency": None, "duration": None, "cycles": None,
             "phase": 0.0, "mean_velocity": 0.0},
    "stroke": {"stroke": None, "speed": None, "return_speed": None, "ramp_time": None,
               "acceleration": None, "cycles": 1, "dwell_time": 0.0, "direction": "positive"},
    "csv": {"file": None},
}


class Motion(Section):
    """The rod velocity history, chosen by ``kind`` (sealehl.protocol; docs/case-file.md).

    "points": linear through [time, velocity] points; "sine": v_mean + A sin(2 pi f t + phase)
    for a duration or a number of cycles; "stroke": out-and-back cycles over a stroke length with
    linear ramps and optional dwells at the reversals; "csv": a (time, velocity) table file.
    Keys of another kind are errors; the chosen kind's defaults are filled in.
    """

    kind: Literal["points", "sine", "stroke", "csv"] = "points"
    points: Annotated[
        list[tuple[Time, Velocity]], AfterValidator(_check_points)
    ] | None = Field(None, description="points: [[time, velocity], ...] from time 0")
    amplitude: Velocity | None = Field(None, description='sine: velocity amplitude, "30 mm/s"')
    frequency: Frequency | None = Field(None, description='sine: "2 Hz"')
    duration: PositiveTime | None = Field(None, description="sine: end time (or cycles)")
    phase: Dimensionless | None = Field(
        None, description='sine: phase, radians or "90 deg" (default 0)')
    mean_velocity: Velocity | None = Field(None, description="sine: constant velocity added")
    cycles: float | None = Field(
        None, gt=0.0, le=100_000,
        description="sine: number of periods (or duration); stroke: cycles (1); at most 1e5 "
        "(each needs several time steps: solver.max_steps bounds a run)")
    stroke: Length | None = Field(None, description='stroke: travel of each stroke, "50 mm"')
    speed: PositiveVelocity | None = Field(
        None, description='stroke: speed of the first stroke, "0.1 m/s"')
    return_speed: PositiveVelocity | None = Field(
        None, description="stroke: speed of the return stroke (default speed)")
    ramp_time: PositiveTime | None = Field(None, description="stroke: ramp 0 <-> speed")
    acceleration: Acceleration | None = Field(None, description="stroke: or the ramp's slope")
    dwell_time: Time | None = Field(None, description="stroke: rest at each reversal (0)")
    direction: Literal["positive", "negative"] | None = Field(
        None, description="stroke: the first stroke moves the rod toward +x or -x")
    file: Text | None = Field(None, description="csv: path of a time, velocity table")

    @model_validator(mode="before")
    @classmethod
    def _kind_keys(cls, data: Any) -> Any:
        if not isinstance(data, dict) or not isinstance(data.get("kind", "points"), str) or (
                data.get("kind", "points") not in MOTION_KEYS):
            return data  # a wrong kind is reported by the Literal check
        kind = data.get("kind", "points")
        keys = MOTION_KEYS[kind]
        foreign = [k for k in data if k != "kind" and k in cls.model_fields and k not in keys]
        if foreign:
            raise ValueError(
                f"{foreign[0]} does not belong to kind = {kind!r} (it takes "
                f"{', '.join(keys)})"
            )
        filled = {k: v for k, v in keys.items() if v is not None and data.get(k) is None}
        return {**data, "kind": kind, **filled}

    @model_validator(mode="after")
    def _check_kind(self) -> Motion:
        need = {"sine": ("amplitude", "frequency"), "stroke": ("stroke", "speed"),
                "csv": ("file",)}.get(self.kind, ())
        missing = [k for k in need if getattr(self, k) is None]
        if missing:
            raise ValueError(f"kind = {self.kind!r} needs {', '.join(need)}; missing "
                             f"{', '.join(missing)}")
        one_of = {"sine": ("duration", "cycles"), "stroke": ("ramp_time", "acceleration")}
        if self.kind in one_of:
            a, b = one_of[self.kind]
            if (getattr(self, a) is None) == (getattr(self, b) is None):
                raise ValueError(f"kind = {self.kind!r} needs exactly one of {a} or {b}")
        if self.kind == "stroke" and self.cycles != int(self.cycles):
            raise ValueError(f"kind = 'stroke' needs a whole number of cycles, got {self.cycles}")
        return self

    def protocol(self) -> MotionProtocol | None:
        """The protocol of an analytic kind (SI floats; CaseError where it cannot be, e.g. a
        stroke too short for its ramps): "points" -> :class:`PiecewiseLinear`, "sine" ->
        :class:`Sine`, "stroke" -> :class:`Stroke`; ``None`` for "csv" (a file, read by
        :func:`sealehl.build.motion.motion_for_case`)."""
        if self.kind == "points":
            return PiecewiseLinear.from_points(self.points)
        if self.kind == "sine":
            duration = self.duration if self.duration is not None else (
                self.cycles / self.frequency)
            return Sine(self.amplitude, self.frequency, duration, phase=self.phase,
                        mean_velocity=self.mean_velocity)
        if self.kind == "stroke":
            return Stroke(self.stroke, self.speed, ramp_time=self.ramp_time,
                          acceleration=self.acceleration, cycles=int(self.cycles),
                          dwell_time=self.dwell_time, return_speed=self.return_speed,
                          direction=1 if self.direction == "positive" else -1)
        return None


