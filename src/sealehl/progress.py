"""The progress bar of a run on the terminal: a consumer of the stepper's records."""

from __future__ import annotations

from collections.abc import Callable
from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from .solver.stepping import StepInfo


class ProgressBar:
    """A rich progress bar of simulated time, step size and Newton iterations: a hook taking
    each :class:`StepInfo` (None stops it). ``follow`` adds a row for a run in another process:
    a callable returning its latest ``(time, dt, iterations)`` or None, read at each update."""

    def __init__(self, t_end: float, follow: Callable[[], tuple | None] | None = None) -> None:
        # rich is imported when a bar is shown (a run without one, e.g. --no-progress, and the
        # stationary child never pay for it)
        from rich.progress import BarColumn, Progress, TextColumn, TimeElapsedColumn

        self._bar = Progress(
            TextColumn("[bold]{task.description}"), BarColumn(),
            TextColumn("t = {task.completed:.4g} s"), TextColumn("dt = {task.fields[dt]:.2e} s"),
            TextColumn("Newton {task.fields[its]}"), TimeElapsedColumn(), transient=False,
        )
        self._task = self._bar.add_task("sealehl", total=t_end, dt=0.0, its=0)
        self._follow = follow
        self._other = (self._bar.add_task("stationary", total=t_end, dt=0.0, its=0)
                       if follow is not None else None)
        self._bar.start()

    def __call__(self, info: StepInfo | None) -> None:
        if info is None:
            self.stop()
            return
        self._bar.update(self._task, completed=info.time, dt=info.dt, its=info.iterations)
        self.refresh()

    def refresh(self) -> None:
        """Update the followed run's row."""
        latest = self._follow() if self._follow is not None else None
        if latest is not None:
            t, dt, its = latest
            self._bar.update(self._other, completed=t, dt=dt, its=its)

    def stop(self) -> None:
        self.refresh()
        self._bar.stop()
