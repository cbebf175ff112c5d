"""Adaptive time stepping as a generator: the model advances, hooks observe.

The stepper proposes a step, lands exactly on protocol kinks and output times, shrinks the step
when Newton fails and grows it when Newton converges quickly. Recorders and progress bars are
plain consumers of the :class:`StepInfo` records it yields; they are never branches in here.
"""

from __future__ import annotations

from collections.abc import Iterable, Iterator
from dataclasses import dataclass
from typing import Any, Protocol

import numpy as np

from ..errors import ConvergenceError, SimulationError


class SteppableModel(Protocol):
    """What the stepper needs of a model."""

    def initial_state(self) -> Any: ...

    def step(self, state: Any, t_old: float, t_new: float) -> tuple[Any, int]:
        """Advance from ``t_old`` to ``t_new``; return (new state, Newton iterations).

        Raises :class:`ConvergenceError` when the step cannot be solved.
        """


@dataclass(frozen=True)
class StepperState:
    """Where the stepper stands after an accepted step: resuming :func:`run_steps` from it
    (``start=(state, stepper)``) takes exactly the steps an uninterrupted run takes."""

    time: float
    dt: float  # the next proposed step size
    index: int
    attempts: int = 0
    stop: int = 0  # index of the next stop (landmark or output time)


@dataclass
class StepInfo:
    """One accepted step."""

    index: int
    time: float
    dt: float
    iterations: int
    state: Any
    is_output_time: bool
    stepper: StepperState | None = None  # the stepper's position after this step


@dataclass(frozen=True)
class StepControl:
    """Step-size rules."""

    dt_initial: float
    dt_max: float
    dt_min: float
    grow: float = 1.5
    shrink: float = 0.25
    easy_iterations: int = 4
    max_steps: int = 1_000_000
    max_attempts: int = 4_000_000


def _merge_times(times: Iterable[float], t_end: float) -> np.ndarray:
    ts = np.unique(np.asarray([t for t in times if 0.0 < t <= t_end] + [t_end], dtype=float))
    return ts


def run_steps(
    model: SteppableModel,
    t_end: float,
    control: StepControl,
    landmarks: Iterable[float] = (),
    output_times: Iterable[float] = (),
    start: tuple[Any, StepperState] | None = None,
) -> Iterator[StepInfo]:
    """Advance ``model`` from t = 0 to ``t_end``, yielding every accepted step.

    The initial state is yielded first (index 0, dt 0). ``landmarks`` (protocol kinks) and
    ``output_times`` are hit exactly. On a failure at ``dt_min`` a :class:`SimulationError`
    is raised; the steps yielded before it remain valid.

    ``start = (state, stepper)`` resumes from an accepted step (a yielded step's ``state`` and
    ``stepper``) without yielding it again: the model's ``step`` depends only on
    ``(state, t_old, t_new)``, so the steps that follow are those of an uninterrupted run.
    """
    if not (np.isfinite(t_end) and t_end > 0.0):
        raise SimulationError(f"the end time must be finite and positive, got {t_end!r} s")
    outputs = {float(t) for t in output_times}
    stops = _merge_times(list(landmarks) + list(outputs), t_end)
    if start is None:
        state = model.initial_state()
        t, dt, index, attempts, k = 0.0, control.dt_initial, 0, 0, 0
        yield StepInfo(0, 0.0, 0.0, 0, state, 0.0 in outputs, StepperState(t, dt, 0, 0, 0))
    else:
        state, at = start
        t, dt, index, attempts, k = (float(at.time), float(at.dt), int(at.index),
                                     int(at.attempts), int(at.stop))
    while t < t_end * (1 - 1e-14):
        while k < len(stops) and stops[k] <= t * (1 + 1e-14) + 1e-300:
            k += 1
        next_stop = stops[k]
        dt = min(dt, control.dt_max)
        if t + dt >= next_stop * (1 - 1e-12) or t + 1.01 * dt > next_stop:
            t_new = next_stop
        else:
            t_new = t + dt
        attempts += 1
        if t_new <= t:
            raise SimulationError(
                f"time stalls at t = {t!r} s: a step of {dt:.3g} s does not change it in "
                "floating point (raise solver.dt_min)"
            )
        if index >= control.max_steps or attempts > control.max_attempts:
            raise SimulationError(
                f"step limit reached at t = {t:.6g} s after {index} steps and {attempts - 1} "
                f"attempts (solver.max_steps = {control.max_steps}); raise solver.max_steps "
                "or solver.dt_max"
            )
        try:
            new_state, its = model.step(state, t, t_new)
        except ConvergenceError as exc:
            # final once the step cannot get smaller: the proposal was already at dt_min (the
            # landed step t_new - t may exceed dt_min by rounding, or by landing on a stop
            # less than 1.01 dt_min away), or the attempted step was at most dt_min
            if dt <= control.dt_min or t_new - t <= control.dt_min * (1 + 1e-12):
                raise SimulationError(
                    f"step from t = {t:.6g} s failed at the smallest time step "
                    f"dt_min = {control.dt_min:.3g} s: {exc}"
                ) from exc
            dt = max((t_new - t) * control.shrink, control.dt_min)
            continue
        used = t_new - t
        t = t_new
        state = new_state
        index += 1
        # the next proposal (before the yield, so that the step carries the whole position)
        if its <= control.easy_iterations:
            dt = min(max(dt, used) * control.grow, control.dt_max)
        else:
            dt = max(used, control.dt_min)
        yield StepInfo(index, t, used, its, state,
                       any(abs(t - o) <= 1e-12 * max(1, o) for o in outputs),
                       StepperState(t, dt, index, attempts, k))
