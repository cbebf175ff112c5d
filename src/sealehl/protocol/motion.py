"""Motion histories: the rod velocity as a function of time.

A protocol knows its velocity v(t) [m/s], its displacement (the exact integral of v since t = 0)
[m], the times where dv/dt jumps ("kinks", which the time stepper lands on exactly), its end time
and its largest speed. Every protocol here has that interface (:class:`MotionProtocol`):

- :class:`PiecewiseLinear` — linear between (time, velocity) points (ramps and holds; a CSV table)
- :class:`Sine` — v = v_mean + A sin(2 pi f t + phi)
- :class:`Stroke` — out-and-back stroke cycles with linear ramps and optional dwells at the
  reversal points (the hydraulic-cylinder test), built on :class:`PiecewiseLinear`

Before t = 0 the rod is at rest at zero displacement; after the end time the last velocity is held
(the displacement keeps growing linearly), so a step that ends a little past the end is harmless.
Pure functions of time: no files, no case objects (see :mod:`sealehl.build.motion`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from itertools import pairwise
from typing import NamedTuple, Protocol, runtime_checkable

import numpy as np

from ..errors import CaseError

__all__ = ["MotionProtocol", "PiecewiseLinear", "Sine", "Stroke"]


@runtime_checkable
class MotionProtocol(Protocol):
    """What a model and the stepper need of a rod-motion history (all SI)."""

    @property
    def end_time(self) -> float:
        """End of the protocol [s]: the run stops there."""

    @property
    def kinks(self) -> tuple[float, ...]:
        """Increasing times [s] where dv/dt jumps, 0 and ``end_time`` included."""

    @property
    def max_speed(self) -> float:
        """max |v(t)| over [0, end_time] [m/s]."""

    def velocity(self, t: float) -> float:
        """Rod velocity v(t) [m/s]."""

    def displacement(self, t: float) -> float:
        """Rod travel since t = 0, the exact integral of v from 0 to t [m]."""


@dataclass(frozen=True)
class PiecewiseLinear:
    """Velocity interpolated linearly between (time, velocity) points, held after the last.

    Parameters
    ----------
    times, velocities
        Strictly increasing times [s] starting at 0, and rod velocities there [m/s].
    """

    times: tuple[float, ...]
    velocities: tuple[float, ...]

    def __post_init__(self) -> None:
        if len(self.times) != len(self.velocities) or len(self.times) < 2:
            raise CaseError(
                f"a piecewise-linear motion needs two or more (time, velocity) points, got "
                f"{len(self.times)} times and {len(self.velocities)} velocities"
            )
        if self.times[0] != 0.0:
            raise CaseError(f"the first motion point must be at time 0, got {self.times[0]} s")
        for a, b in pairwise(self.times):
            if not b > a:
                raise CaseError(f"motion times must increase strictly, got {a} s then {b} s")

    @classmethod
    def from_points(cls, points) -> PiecewiseLinear:
        """From an iterable of (time [s], velocity [m/s]) pairs."""
        t, v = zip(*points, strict=True)
        return cls(tuple(float(a) for a in t), tuple(float(b) for b in v))

    @property
    def end_time(self) -> float:
        return self.times[-1]

    @property
    def kinks(self) -> tuple[float, ...]:
        return self.times

    def velocity(self, t: float) -> float:
        return float(np.interp(t, self.times, self.velocities))

    def displacement(self, t: float) -> float:
        """Rod travel since t = 0 [m]: the trapezoids of the linear segments up to t."""
        ts = np.asarray(self.times)
        vs = np.asarray(self.velocities)
        t = float(t)
        if t <= ts[0]:
            return 0.0
        k = min(int(np.searchsorted(ts, t, side="right")), len(ts))
        full = np.sum(0.5 * (vs[1:k] + vs[: k - 1]) * np.diff(ts[:k]))
        v_t = self.velocity(t)
        t_k = ts[k - 1]
        return float(full + 0.5 * (vs[k - 1] + v_t) * (t - t_k))

    @property
    def max_speed(self) -> float:
        return float(np.max(np.abs(self.velocities)))


@dataclass(frozen=True)
class Sine:
    """Harmonic rod velocity  v(t) = v_mean + A sin(omega t + phi),  omega = 2 pi f.

    Displacement (exact):  s(t) = v_mean t + (A / omega) (cos phi - cos(omega t + phi)).

    Parameters
    ----------
    amplitude
        Velocity amplitude A [m/s] (the stroke amplitude is A / omega).
    frequency
        f [Hz], positive.
    duration
        End time [s], positive; ``cycles / frequency`` for whole cycles.
    phase
        phi [rad]; 0 starts from v_mean with positive acceleration (a phase other than 0 or pi
        with v_mean = 0 starts the rod with a velocity jump at t = 0).
    mean_velocity
        v_mean [m/s], a constant velocity added to the oscillation.
    """

    amplitude: float
    frequency: float
    duration: float
    phase: float = 0.0
    mean_velocity: float = 0.0

    def __post_init__(self) -> None:
        if not (math.isfinite(self.frequency) and self.frequency > 0.0):
            raise CaseError(f"sine frequency must be positive, got {self.frequency} Hz")
        if not (math.isfinite(self.duration) and self.duration > 0.0):
            raise CaseError(f"sine duration must be positive, got {self.duration} s")

    @property
    def omega(self) -> float:
        """Angular frequency 2 pi f [rad/s]."""
        return 2.0 * math.pi * self.frequency

    @property
    def end_time(self) -> float:
        return self.duration

    @property
    def kinks(self) -> tuple[float, ...]:
        return (0.0, self.duration)  # smooth in between

    def velocity(self, t: float) -> float:
        t = min(max(float(t), 0.0), self.duration)
        return self.mean_velocity + self.amplitude * math.sin(self.omega * t + self.phase)

    def displacement(self, t: float) -> float:
        t = float(t)
        if t <= 0.0:
            return 0.0
        tc = min(t, self.duration)
        w, phi = self.omega, self.phase
        # cos(phi) - cos(w t + phi) = 2 sin(w t / 2 + phi) sin(w t / 2): no cancellation at small t
        s = self.mean_velocity * tc + (
            2.0 * self.amplitude / w * math.sin(0.5 * w * tc + phi) * math.sin(0.5 * w * tc)
        )
        return s + self.velocity(self.duration) * (t - tc)

    @property
    def max_speed(self) -> float:
        lo = self.phase
        hi = self.omega * self.duration + self.phase
        sines = [math.sin(lo), math.sin(hi)]
        # sin = +1 at pi/2 + 2 k pi, sin = -1 at 3 pi/2 + 2 k pi: is one inside [lo, hi]?
        for peak, value in ((0.5 * math.pi, 1.0), (1.5 * math.pi, -1.0)):
            k = math.ceil((lo - peak) / (2.0 * math.pi))
            if peak + 2.0 * math.pi * k <= hi:
                sines.append(value)
        return max(abs(self.mean_velocity + self.amplitude * s) for s in sines)


class StrokePhase(NamedTuple):
    """One stroke of a :class:`Stroke` motion: cycle index, direction of the rod (+1: toward
    +x), start, end of the motion, end of the dwell after it [s]."""

    cycle: int
    direction: int
    start: float
    stop: float
    end: float


@dataclass(frozen=True)
class Stroke:
    """Stroke cycles with reversal: out over ``stroke``, dwell, back, dwell; ``cycles`` times.

    Each stroke ramps the speed linearly from 0 to V over t_a, holds V for t_c, and ramps back
    to 0 over t_a, so it travels V t_a + V t_c = stroke, i.e.  t_c = stroke / V - t_a >= 0
    (t_c = 0: a triangular profile). t_a is ``ramp_time``, or V / ``acceleration``. The return
    stroke does the same at ``return_speed`` in the opposite direction, so the rod is back at
    its start (displacement 0) after every full cycle. The velocity is continuous; the kinks are
    the ramp ends and the dwell ends.

    Parameters
    ----------
    stroke
        Travel of each stroke [m], positive.
    speed
        Speed of the first stroke V [m/s], positive.
    ramp_time, acceleration
        Exactly one: the ramp duration t_a [s] (same for both strokes), or the acceleration
        [m/s^2] (t_a = V / a, per stroke).
    cycles
        Number of out-and-back cycles (>= 1).
    dwell_time
        Rest [s] at each reversal point (after the outward and after the return stroke).
    return_speed
        Speed of the return stroke [m/s]; default ``speed``.
    direction
        +1: the first stroke moves the rod toward +x; -1: toward -x.
    """

    stroke: float
    speed: float
    ramp_time: float | None = None
    acceleration: float | None = None
    cycles: int = 1
    dwell_time: float = 0.0
    return_speed: float | None = None
    direction: int = 1
    path: PiecewiseLinear = field(init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        back = self.speed if self.return_speed is None else self.return_speed
        for name, value in (("stroke", self.stroke), ("speed", self.speed),
                            ("return_speed", back)):
            if not (math.isfinite(value) and value > 0.0):
                raise CaseError(f"stroke motion: {name} must be positive, got {value}")
        if (self.ramp_time is None) == (self.acceleration is None):
            raise CaseError("stroke motion: give exactly one of ramp_time or acceleration")
        if self.ramp_time is not None and not self.ramp_time > 0.0:
            raise CaseError(f"stroke motion: ramp_time must be positive, got {self.ramp_time} s")
        if self.acceleration is not None and not self.acceleration > 0.0:
            raise CaseError(
                f"stroke motion: acceleration must be positive, got {self.acceleration} m/s^2"
            )
        if int(self.cycles) != self.cycles or self.cycles < 1:
            raise CaseError(f"stroke motion: cycles must be a whole number >= 1, got {self.cycles}")
        if not self.dwell_time >= 0.0:
            raise CaseError(f"stroke motion: dwell_time must be >= 0, got {self.dwell_time} s")
        if self.direction not in (1, -1):
            raise CaseError(f"stroke motion: direction must be +1 or -1, got {self.direction}")
        strokes = [self._stroke_times(self.speed, "speed"), self._stroke_times(back, "return_speed")]
        points = [(0.0, 0.0)]
        for _ in range(int(self.cycles)):
            for sign, (v, t_a, t_c) in zip((self.direction, -self.direction), strokes,
                                           strict=True):
                t0 = points[-1][0]
                points.append((t0 + t_a, sign * v))
                if t_c > 0.0:
                    points.append((t0 + t_a + t_c, sign * v))
                points.append((t0 + 2.0 * t_a + t_c, 0.0))
                if self.dwell_time > 0.0:
                    points.append((points[-1][0] + self.dwell_time, 0.0))
        object.__setattr__(self, "path", PiecewiseLinear.from_points(points))

    def _stroke_times(self, v: float, name: str) -> tuple[float, float, float]:
        """(V, ramp time t_a, constant-speed time t_c) of one stroke at speed V."""
        t_a = self.ramp_time if self.ramp_time is not None else v / self.acceleration
        t_c = self.stroke / v - t_a
        if t_c < -1e-12 * t_a:
            raise CaseError(
                f"stroke motion: the ramps at {name} = {v} m/s alone travel V t_a = {v * t_a} m, "
                f"more than stroke = {self.stroke} m; lower the speed, shorten ramp_time or "
                f"raise the acceleration"
            )
        return v, t_a, max(t_c, 0.0)

    @property
    def cycle_time(self) -> float:
        """Duration of one out-and-back cycle, dwells included [s]."""
        return self.path.end_time / int(self.cycles)

    def phases(self) -> tuple[StrokePhase, ...]:
        """The strokes in time order, each with the dwell that follows it (two per cycle)."""
        back = self.speed if self.return_speed is None else self.return_speed
        out = []
        t = 0.0
        for k in range(int(self.cycles)):
            for sign, v in ((self.direction, self.speed), (-self.direction, back)):
                _, t_a, t_c = self._stroke_times(v, "speed")
                stop = t + 2.0 * t_a + t_c  # (the path's points, summed in the same order)
                end = stop + self.dwell_time if self.dwell_time > 0.0 else stop
                out.append(StrokePhase(k, sign, t, stop, end))
                t = end
        return tuple(out)

    @property
    def end_time(self) -> float:
        return self.path.end_time

    @property
    def kinks(self) -> tuple[float, ...]:
        return self.path.kinks

    def velocity(self, t: float) -> float:
        return self.path.velocity(t)

    def displacement(self, t: float) -> float:
        return self.path.displacement(t)

    @property
    def max_speed(self) -> float:
        return self.path.max_speed
