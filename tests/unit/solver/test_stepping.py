"""The adaptive stepper always ends: a model that cannot step past a given time ends the run
with a SimulationError (the steps before it kept), whatever the floating-point position."""

from __future__ import annotations

import pytest

from sealehl.errors import ConvergenceError, SimulationError
from sealehl.solver.stepping import StepControl, run_steps


class FailsFrom:
    """A model whose every step ending after ``t_fail`` fails to converge."""

    def __init__(self, t_fail: float) -> None:
        self.t_fail = t_fail
        self.attempts = 0

    def initial_state(self):
        return 0.0

    def step(self, state, t_old, t_new):
        self.attempts += 1
        if self.attempts > 10_000:  # the loop the stepper must not have
            raise AssertionError(f"stepper loops: {self.attempts} attempts at t = {t_old!r}")
        if t_new > self.t_fail:
            raise ConvergenceError("residual norm nan")
        return t_new, 3


def run(model, t_end, control, landmarks=()):
    steps = []
    with pytest.raises(SimulationError, match="smallest time step") as info:
        for step in run_steps(model, t_end, control, landmarks):
            steps.append(step)  # noqa: PERF402  (kept up to the error)
    return steps, info


def test_failure_where_t_plus_dt_min_rounds_above_dt_min_ends():
    # (t + 1e-7) - t = 1.0000000000287557e-07 at t = 0.0434792283: the former test
    # `t_new - t <= dt_min (1 + 1e-12)` never held there, and the same step was retried forever
    t_fail = 0.0434792283
    assert (t_fail + 1e-7) - t_fail > 1e-7 * (1 + 1e-12)
    model = FailsFrom(t_fail)
    steps, info = run(model, 2.0, StepControl(2e-4, 2e-2, 1e-7), landmarks=[t_fail])
    assert steps[-1].time == pytest.approx(t_fail, rel=1e-15)  # the computed steps are kept
    assert model.attempts < 100
    assert "t = 0.0434792" in str(info.value)


@pytest.mark.parametrize("gap", [1.001, 1.005, 1.0099])
def test_failure_just_before_a_stop_less_than_1_01_dt_min_away_ends(gap):
    # a stop between dt_min and 1.01 dt_min ahead is landed on whatever the proposal, so a
    # shrunk proposal never made the attempted step smaller: it looped too
    dt_min = 1e-7
    t0 = 0.25
    model = FailsFrom(t0)
    steps, _ = run(model, 1.0, StepControl(1e-3, 1e-2, dt_min), landmarks=[t0, t0 + gap * dt_min])
    assert steps[-1].time == pytest.approx(t0, rel=1e-15)
    assert model.attempts < 100


def test_step_limit_ends_the_run():
    model = FailsFrom(float("inf"))
    steps = []
    with pytest.raises(SimulationError, match="solver.max_steps = 50"):
        for step in run_steps(model, 1.0, StepControl(1e-3, 1e-3, 1e-4, max_steps=50)):
            steps.append(step)  # noqa: PERF402  (kept up to the error)
    assert len(steps) == 51  # the initial state and 50 steps


@pytest.mark.parametrize("t_end", [float("inf"), float("nan"), 0.0])
def test_end_time_must_be_finite(t_end):
    with pytest.raises(SimulationError, match="finite and positive"):
        list(run_steps(FailsFrom(1.0), t_end, StepControl(1e-3, 1e-2, 1e-6)))


def test_time_that_does_not_advance_in_floating_point_ends():
    # at t = 1e9 s the spacing of doubles is 1.2e-7 s: shrinking toward dt_min = 1e-8 s reaches
    # steps that leave t unchanged, which must end the run, not be retried
    model = FailsFrom(1e9)
    with pytest.raises(SimulationError, match="stalls|smallest time step"):
        list(run_steps(model, 1e9 + 1.0, StepControl(1e9, 1e9, 1e-8), landmarks=[1e9]))
    assert model.attempts < 100


def test_non_finite_outputs_end_the_run_as_failed(monkeypatch):
    # a model whose outputs turn NaN (e.g. an inf input that slipped through) must not give a
    # "completed" run with NaN friction: the step is kept and the run is marked failed
    import numpy as np

    import sealehl
    from sealehl.models.slider import SliderFilm

    original = SliderFilm.outputs

    def nan_late(self, state, t):
        out = dict(original(self, state, t))
        if t > 0.5:
            out["friction_force"] = float("nan")
        return out

    monkeypatch.setattr(SliderFilm, "outputs", nan_late)
    ds = sealehl.simulate("journal_wedge", overrides=["geometry.nodes=41", "solver.dt_max=0.25",
                                                      "solver.dt_initial=0.25"])
    assert ds.attrs["status"] == "failed"
    assert "non-finite results at t = 0.75 s: friction_force = nan" in ds.attrs["failure"]
    assert np.isnan(ds["friction_force"].values[-1]) and ds["time"].values[-1] == 0.75
