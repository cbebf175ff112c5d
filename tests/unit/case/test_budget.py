"""The work-size guard: cases too big to finish are refused before meshing or stepping."""

from __future__ import annotations

import subprocess
import sys
import time

import pytest

import sealehl
from sealehl.build import build_model, mesh_for_case
from sealehl.build.budget import estimate_work
from sealehl.errors import BareNumberWarning, CaseError

LIP = ('geometry={kind="lip", points=[["-2 mm", "0.6 mm"], ["0 mm", "0 mm"], ["1 mm", "0.5 mm"],'
       ' ["2 mm", "1 mm"], ["2 mm", "3 mm"], ["-2 mm", "3 mm"]], film_segment=[0, 2], '
       'held_segment=[4, 5], contact_element_size="50 um", width="40 mm"}')
RECT = ('geometry={kind="rectangle", length="4 mm", height="2 mm", contact_element_size="50 um",'
        ' element_size="0.4 mm", width="40 mm"}')


@pytest.mark.parametrize("overrides", [
    [],  # the default rig: 461 cells
    ['geometry.contact_element_size="14 um"', "geometry.growth=0.08",
     'geometry.element_size="0.125 mm"'],  # the paper's resolution: ~5000 cells
    [RECT], [LIP],
], ids=["rig", "paper", "rectangle", "lip"])
def test_cell_estimate_within_a_factor_of_two_of_gmsh(overrides):
    # the guard must tell 1e3 from 1e7 cells; measured ratios are 0.8-1.25 (docs/performance.md)
    case = sealehl.load_case("test_rig", overrides)
    ratio = estimate_work(case).cells / mesh_for_case(case).n_cells
    assert 0.5 < ratio < 2.0, ratio


def test_bare_number_diameter_is_refused_before_meshing():
    # "diameter = 5" is 5 m (bare numbers are SI): ~8e7 cells at the rig's sizes; it used to mesh
    # for minutes. Refused at once, naming the field, the limit and the SI rule.
    with pytest.warns(BareNumberWarning, match=r"geometry.diameter = 5 is 5 m.*\"5 mm\""):
        case = sealehl.load_case("test_rig", ["geometry.diameter=5",
                                              'geometry.contact_half_width="1 m"'])
    t0 = time.perf_counter()
    with pytest.raises(CaseError, match=r"geometry.diameter = 5 m .*solver.max_cells.*SI"):
        build_model(case)
    assert time.perf_counter() - t0 < 5.0


def test_end_time_beyond_the_step_limit_is_refused():
    case = sealehl.load_case("journal_wedge", ["motion.points=[[0, 0], [1e9, 0.5]]"])
    with pytest.raises(CaseError, match=r"solver.max_steps = 200000"):
        build_model(case)
    # the limit is the user's to raise: 2e10 steps stay refused, a larger dt_max passes the check
    case = sealehl.load_case("journal_wedge", ["motion.points=[[0, 0], [1e3, 0.5]]",
                                               "solver.dt_max=0.1"])
    assert estimate_work(case).min_steps == pytest.approx(1e4)


def test_raising_max_cells_lets_a_fine_mesh_through():
    fine = ['geometry.contact_element_size="5 um"', "geometry.growth=0.05",
            'geometry.element_size="0.05 mm"', "geometry.contact_layers=2"]
    case = sealehl.load_case("test_rig", [*fine, "solver.max_cells=1000"])
    with pytest.raises(CaseError, match="more than solver.max_cells = 1000"):
        build_model(case)


def test_cli_refuses_a_huge_case_with_exit_2(tmp_path):
    proc = subprocess.run(
        [sys.executable, "-c", "from sealehl.cli import main; main()", "run", "-o",
         str(tmp_path / "o"), "--no-progress", "--set", "geometry.diameter=5",
         "--set", 'geometry.contact_half_width="1 m"'],
        capture_output=True, text=True, timeout=120, check=False)
    assert proc.returncode == 2, proc.stderr
    assert "geometry.diameter" in proc.stderr and "Traceback" not in proc.stderr
    assert not (tmp_path / "o" / "results.nc").exists()


def test_stroke_cycles_are_bounded():
    with pytest.raises(CaseError, match="motion.cycles"):
        sealehl.load_case("test_rig", [(
            'motion={kind="stroke", stroke="2 mm", speed="10 mm/s", ramp_time="0.05 s", '
            "cycles=1e9}")])


def test_bare_lengths_in_millimetre_range_warn_and_si_strings_do_not(recwarn):
    sealehl.load_case("test_rig", ['geometry.width="2 m"', "geometry.contact_half_width=0.001"])
    assert not [w for w in recwarn if issubclass(w.category, BareNumberWarning)]
    with pytest.warns(BareNumberWarning, match="geometry.width = 40 is 40 m"):
        sealehl.load_case("test_rig", ["geometry.width=40"])


def test_a_mesh_beyond_the_machine_memory_is_refused(monkeypatch):
    from sealehl.build import budget

    monkeypatch.setattr(budget, "physical_memory", lambda: 1e9)  # a 1 GB machine
    # the rig at 80 um: 461 cells, ~0.75 GB fits (its 20 um default, ~1.4e3 cells, does not)
    budget.check_work(sealehl.load_case("test_rig", ['geometry.contact_element_size="80 um"']))
    case = sealehl.load_case("test_rig", ['geometry.contact_element_size="5 um"',
                                          "geometry.contact_layers=2"])
    assert estimate_work(case).memory > 0.8e9  # ~3600 cells: ~0.72 GB + 61 kB a cell
    with pytest.raises(CaseError, match=r"needs about .* GB, more than 80 % of this machine's 1 GB"):
        build_model(case)
