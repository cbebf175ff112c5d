"""The one step controller: a generator that advances a model through a stage, hooks observe.

:func:`advance` is the controller: it asks a stage's step rule for the next target, solves the
step, and tells the rule whether Newton converged (and how easily); the rule cuts or grows the
step, or gives up by raising. The rules of sealehl's stages:

- :class:`TimeSteps` — the motion (:func:`run_steps`): adaptive time steps that land exactly on
  protocol kinks and output times and shrink when Newton fails; they grow when Newton converges
  quickly, or, under error control (``StepControl.error_tolerance``), follow the model's
  estimate of the local time-discretisation error (:meth:`TimeSteps.judge`): a step whose
  estimate exceeds the tolerance is rejected and retried shorter;
- :class:`RestSteps` — a rest at constant load (quasi-static): steps double while Newton
  converges easily, are quartered when it fails;
- :class:`LoadLevels` — a mount through given load levels: a failed level is bisected;
- :class:`LoadSteps` — the static load stepping of :func:`sealehl.solver.static.solve_static`.

Recorders and progress bars are plain consumers of the :class:`StepInfo` records that
:func:`run_steps` yields; they are never branches in here.
"""

from __future__ import annotations

from collections.abc import Callable, Iterable, Iterator
from dataclasses import dataclass
from typing import Any, Protocol

import numpy as np

from ..errors import ConvergenceError, SimulationError


class SteppableModel(Protocol):
    """What the stepper needs of a model. Error control needs one more method,
    ``local_errors(old, new) -> [(error, k), ...]``: estimates of the local error of the step
    from ``old`` to ``new`` (in the unit of ``StepControl.error_tolerance``), each behaving as
    dt**k."""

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
    restart: bool = False  # error control: the last step crossed a jump, skip its estimate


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
    #: error control: the largest local error estimate a step may have (None: steps follow
    #: Newton's iteration count); the next step is ``safety (tol / err)**(1/k)`` times the last,
    #: within ``[min_factor, max_factor]``
    error_tolerance: float | None = None
    safety: float = 0.9
    min_factor: float = 0.2
    max_factor: float = 2.0


class StepRejected(ConvergenceError):
    """A converged step whose local error estimate exceeds the tolerance."""


def _merge_times(times: Iterable[float], t_end: float) -> np.ndarray:
    ts = np.unique(np.asarray([t for t in times if 0.0 < t <= t_end] + [t_end], dtype=float))
    return ts


class StepRule(Protocol):
    """The step-size rule of a stage, in its own parameter s (time, or load level)."""

    def propose(self, s: float) -> tuple[float, float] | None:
        """The next target and the step to it ``(s_new, ds)``, or None: the stage is done."""

    def accepted(self, s: float, s_new: float, iterations: int) -> None:
        """The step to ``s_new`` converged in ``iterations`` Newton iterations."""

    def failed(self, s: float, s_new: float, exc: ConvergenceError) -> None:
        """The step to ``s_new`` failed: cut the next proposal, or raise to give up."""


def advance(rule: StepRule, solve: Callable, state: Any,
            s: float = 0.0) -> Iterator[tuple[float, float, Any, int]]:
    """The step controller: from ``state`` at ``s``, take the steps ``rule`` proposes until
    it has none left, yielding ``(s_new, ds, state, iterations)`` for every accepted step.

    ``solve(state, s, s_new, ds) -> (state, iterations)`` raises :class:`ConvergenceError` when
    the step cannot be solved; the rule then cuts the step (or raises).
    """
    while (proposal := rule.propose(s)) is not None:
        s_new, ds = proposal
        try:
            new_state, its = solve(state, s, s_new, ds)
        except ConvergenceError as exc:
            rule.failed(s, s_new, exc)
            continue
        rule.accepted(s, s_new, its)
        s, state = s_new, new_state
        yield s, ds, state, its


def run_stage(rule: StepRule, solve: Callable, state: Any, s: float = 0.0) -> Any:
    """:func:`advance` to the end of a stage (mount, rest, static load): the last state."""
    for _, _, last, _ in advance(rule, solve, state, s):
        state = last
    return state


class TimeSteps:
    """The motion's rule: proposals from :class:`StepControl`, landing exactly on ``stops``
    (kinks and output times) up to ``t_end``; its position is a :class:`StepperState`."""

    def __init__(self, control: StepControl, stops: np.ndarray, t_end: float,
                 at: StepperState, estimate: Callable | None = None) -> None:
        self.control, self.stops, self.t_end = control, stops, t_end
        self.dt, self.index = float(at.dt), int(at.index)
        self.attempts, self.k = int(at.attempts), int(at.stop)
        self.restart = bool(getattr(at, "restart", False))
        self.jumps = 0  # steps accepted across a jump (error control)
        self._rejected: tuple[float, float, float] | None = None  # (t, dt, error) first rejected
        self.estimate = estimate if control.error_tolerance is not None else None
        self.factor = 1.0  # error control: the step factor of the last judged step
        self.error = 0.0  # and its error over the tolerance

    def judge(self, old: Any, new: Any, t: float, t_new: float) -> None:
        """Error control: the step from ``old`` at ``t`` to ``new`` at ``t_new`` converged;
        from the model's local error estimates set the factor of the next step, and raise
        :class:`StepRejected` when the largest estimate exceeds the tolerance. Accepted as it
        is: a step at ``dt_min``, and a step across a jump (the error does not fall as the step
        is cut: after a 4 x cut it is still at least half the first rejected one's; a state
        that jumps, e.g. at t = 0 of a model started from another's state). The estimate of
        the step after a jump is skipped (its history lies across the jump)."""
        if self.estimate is None:
            return
        c = self.control
        dt = t_new - t
        if self.restart:
            self.restart, self.factor, self.error = False, 1.0, 0.0
            return
        tol = float(c.error_tolerance)
        factor, worst = c.max_factor, 0.0
        for err, k in self.estimate(old, new):
            ratio = float(err) / tol
            worst = max(worst, ratio)
            if ratio > 0.0:
                factor = min(factor, c.safety * ratio ** (-1.0 / k))
        self.factor, self.error = max(factor, c.min_factor), worst
        if worst <= 1.0 or dt <= c.dt_min * (1 + 1e-12):
            return
        first = self._rejected
        if first is not None and first[0] == t:
            if dt <= 0.25 * first[1] and worst >= 0.5 * first[2]:
                self.jumps += 1
                self.restart, self.factor = True, 1.0
                return
            self.factor = min(self.factor, 0.5)  # a second rejection: cut harder
        else:
            self._rejected = (t, dt, worst)
        raise StepRejected(f"local error {worst:.3g} x the tolerance {tol:.3g}")

    def position(self, t: float) -> StepperState:
        return StepperState(t, self.dt, self.index, self.attempts, self.k, self.restart)

    def propose(self, t: float) -> tuple[float, float] | None:
        control, stops = self.control, self.stops
        if not t < self.t_end * (1 - 1e-14):
            return None
        while self.k < len(stops) and stops[self.k] <= t * (1 + 1e-14) + 1e-300:
            self.k += 1
        next_stop = stops[self.k]
        dt = self.dt = min(self.dt, control.dt_max)
        if t + dt >= next_stop * (1 - 1e-12) or t + 1.01 * dt > next_stop:
            t_new = next_stop
        else:
            t_new = t + dt
        self.attempts += 1
        if t_new <= t:
            raise SimulationError(
                f"time stalls at t = {t!r} s: a step of {dt:.3g} s does not change it in "
                "floating point (raise solver.dt_min)"
            )
        if self.index >= control.max_steps or self.attempts > control.max_attempts:
            raise SimulationError(
                f"step limit reached at t = {t:.6g} s after {self.index} steps and "
                f"{self.attempts - 1} attempts (solver.max_steps = {control.max_steps}); raise "
                "solver.max_steps or solver.dt_max"
            )
        return t_new, t_new - t

    def failed(self, t: float, t_new: float, exc: ConvergenceError) -> None:
        control = self.control
        if isinstance(exc, StepRejected):
            self.dt = max((t_new - t) * self.factor, control.dt_min)
            return
        # final once the step cannot get smaller: the proposal was already at dt_min (the
        # landed step t_new - t may exceed dt_min by rounding, or by landing on a stop
        # less than 1.01 dt_min away), or the attempted step was at most dt_min
        if self.dt <= control.dt_min or t_new - t <= control.dt_min * (1 + 1e-12):
            raise SimulationError(
                f"step from t = {t:.6g} s failed at the smallest time step "
                f"dt_min = {control.dt_min:.3g} s: {exc}"
            ) from exc
        self.dt = max((t_new - t) * control.shrink, control.dt_min)

    def accepted(self, t: float, t_new: float, iterations: int) -> None:
        control = self.control
        used = t_new - t
        self.index += 1
        # the next proposal (before the yield, so that the step carries the whole position)
        if self.estimate is not None:
            # the error's factor, no growth after a hard Newton solve (as without error
            # control: a step that grows past Newton's reach fails and is cut by 4); a step cut
            # short to land on a stop does not judge the proposal it replaced: the proposal
            # stands unless this step's error asks for less
            factor = self.factor if iterations <= control.easy_iterations else min(self.factor, 1.0)
            grown = used * factor
            short = used < self.dt * (1 - 1e-9)
            dt = (min(self.dt, grown) if factor < 1.0 else max(self.dt, grown)) \
                if short else grown
            self.dt = min(max(dt, control.dt_min), control.dt_max)
        elif iterations <= control.easy_iterations:
            self.dt = min(max(self.dt, used) * control.grow, control.dt_max)
        else:
            self.dt = max(used, control.dt_min)


class RestSteps:
    """A rest of ``duration`` at constant load: first step ``dt_initial``; after a step that
    converged in at most ``easy_iterations`` the step doubles; a failed step is quartered, and
    the rest fails (ConvergenceError ``"{name} failed at t s of duration s: ..."``) once the
    step is below ``1e-9 duration``."""

    def __init__(self, duration: float, dt_initial: float, name: str = "the rest",
                 easy_iterations: int = 6) -> None:
        self.duration, self.dt, self.name = float(duration), float(dt_initial), name
        self.easy_iterations = easy_iterations

    def propose(self, t: float) -> tuple[float, float] | None:
        if not t < self.duration * (1 - 1e-12):
            return None
        self.dt = min(self.dt, self.duration - t)
        return t + self.dt, self.dt

    def failed(self, t: float, t_new: float, exc: ConvergenceError) -> None:
        if self.dt < 1e-9 * self.duration:
            raise ConvergenceError(
                f"{self.name} failed at {t:.6g} s of {self.duration:.6g} s: {exc}") from None
        self.dt *= 0.25

    def accepted(self, t: float, t_new: float, iterations: int) -> None:
        if iterations <= self.easy_iterations:
            self.dt *= 2.0


class LoadLevels:
    """A mount through the load ``levels`` in (0, 1] from 0: a failed level is bisected (the
    first one divided by 10); the mount fails (ConvergenceError) when more than ``max_levels``
    levels are pending or a level lies within 1e-9 of the last one reached."""

    def __init__(self, levels: Iterable[float], name: str = "load",
                 max_levels: int = 40) -> None:
        self.levels, self.name, self.max_levels = list(levels), name, max_levels

    def propose(self, done: float) -> tuple[float, float] | None:
        if not self.levels:
            return None
        return self.levels[0], self.levels[0] - done

    def failed(self, done: float, level: float, exc: ConvergenceError) -> None:
        if len(self.levels) > self.max_levels or level - done < 1e-9:
            raise ConvergenceError(
                f"mounting failed at {100 * level:.3g} % of the {self.name} (the last level "
                f"reached: {100 * done:.3g} %): {exc}") from None
        self.levels.insert(0, 0.5 * (done + level) if done > 0 else 0.1 * level)

    def accepted(self, done: float, level: float, iterations: int) -> None:
        self.levels.pop(0)


class LoadSteps:
    """Static load stepping from 0 to 1: steps of ``1/steps`` (the first ``first_step``), halved
    on failure down to ``min_step`` (then ConvergenceError), doubled after a success (capped at
    ``1/steps``). ``last_residual``: set by the solver for the failure message."""

    def __init__(self, steps: int, min_step: float, first_step: float | None) -> None:
        self.dlam0 = 1.0 / steps
        self.dlam = self.dlam0 if first_step is None else min(self.dlam0, first_step)
        self.min_step = min_step
        self.last_residual = np.nan

    def propose(self, lam: float) -> tuple[float, float] | None:
        if not lam < 1.0 - 1e-12:
            return None
        target = min(1.0, lam + self.dlam)
        return target, target - lam

    def failed(self, lam: float, target: float, exc: ConvergenceError) -> None:
        self.dlam *= 0.5
        if self.dlam < self.min_step:
            raise ConvergenceError(
                f"static solve: load step cut below {self.min_step} at load factor {lam:.4g} "
                f"(last |r| = {self.last_residual:.3e})") from None

    def accepted(self, lam: float, target: float, iterations: int) -> None:
        self.dlam = min(self.dlam0, 2.0 * self.dlam)


def run_steps(
    model: SteppableModel,
    t_end: float,
    control: StepControl,
    landmarks: Iterable[float] = (),
    output_times: Iterable[float] = (),
    start: tuple[Any, StepperState] | None = None,
    initial: Callable[[Any], Any] | None = None,
) -> Iterator[StepInfo]:
    """Advance ``model`` from t = 0 to ``t_end``, yielding every accepted step.

    The initial state is yielded first (index 0, dt 0): ``model.initial_state()``, or
    ``initial(model)`` where given (e.g. a state another run computed). ``landmarks`` (protocol kinks) and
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
        state = model.initial_state() if initial is None else initial(model)
        # (restart: the first step has no history of the motion to estimate its error from)
        at = StepperState(0.0, control.dt_initial, 0, 0, 0, restart=True)
        yield StepInfo(0, 0.0, 0.0, 0, state, 0.0 in outputs, at)
    else:
        state, at = start
    rule = TimeSteps(control, stops, t_end, at, getattr(model, "local_errors", None))
    if control.error_tolerance is not None and rule.estimate is None:
        raise SimulationError(f"{type(model).__name__} has no local error estimate: error "
                              "control (solver.error_tolerance) is not available for it")

    def solve(st, t0, t1, _dt):
        new, its = model.step(st, t0, t1)
        rule.judge(st, new, t0, t1)
        return new, its

    for t, dt, new, its in advance(rule, solve, state, float(at.time)):
        yield StepInfo(rule.index, t, dt, its, new,
                       any(abs(t - o) <= 1e-12 * max(1, o) for o in outputs), rule.position(t))
