"""The step rules of the one step controller: mount levels, rest steps, static load steps."""

from __future__ import annotations

from itertools import pairwise

import pytest

from sealehl.errors import ConvergenceError
from sealehl.solver.integrators import GeneralizedAlpha, wbz_coefficients
from sealehl.solver.stepping import LoadLevels, LoadSteps, RestSteps, advance, run_stage


def _solver(fails):
    """A step that fails when ``fails(s, s_new, ds)``; the state is the list of targets."""
    def solve(state, s, s_new, ds):
        if fails(s, s_new, ds):
            raise ConvergenceError("no")
        return [*state, s_new], 3
    return solve


def test_a_failed_mount_level_is_bisected_then_the_levels_go_on():
    tried = []

    def fails(s, s_new, ds):
        tried.append(s_new)
        return s_new - s > 0.3

    levels = run_stage(LoadLevels([0.1, 0.5, 1.0]), _solver(fails), [])
    assert levels == [0.1, 0.3, 0.5, 0.75, 1.0]
    assert tried == [0.1, 0.5, 0.3, 0.5, 1.0, 0.75, 1.0]


def test_a_mount_that_cannot_be_bisected_fails_by_name():
    with pytest.raises(ConvergenceError, match=r"mounting failed at .* of the squeeze"):
        run_stage(LoadLevels([1.0], name="squeeze"), _solver(lambda *a: True), [])


def test_rest_steps_double_when_easy_and_land_on_the_duration():
    steps = [ds for _, ds, _, _ in advance(RestSteps(1.0, 0.1), _solver(lambda *a: False), [])]
    assert steps[:3] == [0.1, 0.2, 0.4] and sum(steps) == pytest.approx(1.0)


def test_a_failing_rest_names_itself():
    with pytest.raises(ConvergenceError, match=r"the rest failed at 0 s of 1 s: no"):
        run_stage(RestSteps(1.0, 0.1), _solver(lambda *a: True), [])


def test_static_load_steps_halve_on_failure_and_regrow():
    loads = run_stage(LoadSteps(4, 1e-5, None), _solver(lambda s, t, ds: ds > 0.2), [])
    assert loads[-1] == 1.0 and all(b > a for a, b in pairwise(loads))
    with pytest.raises(ConvergenceError, match="load step cut below"):
        run_stage(LoadSteps(4, 1e-2, None), _solver(lambda *a: True), [])


def test_wbz_is_generalized_alpha_with_alpha_f_zero():
    for rho in (0.0, 0.5, 0.8, 1.0):
        wbz = GeneralizedAlpha.wbz(rho)
        am, beta, gamma = wbz_coefficients(rho)
        assert wbz.alpha_f == 0.0 and (wbz.alpha_m, wbz.beta, wbz.gamma) == (am, beta, gamma)
        assert am == (rho - 1.0) / (rho + 1.0) and gamma == 0.5 - am
    with pytest.raises(ValueError, match="variant"):
        GeneralizedAlpha(0.5, "newmark")
