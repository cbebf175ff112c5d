"""The work-size guard's cell estimate against gmsh's count, and the time of each meshing.

    python benchmarks/bench_budget.py

`sealehl.build.budget.estimate_work` must tell 1e3 from 1e7 cells before anything is meshed; this
prints its ratio to the real count for the bundled geometries (docs/performance.md).
"""

from __future__ import annotations

import time

import sealehl
from sealehl.build import mesh_for_case
from sealehl.build.budget import estimate_work

LIP = ('geometry={kind="lip", points=[["-2 mm", "0.6 mm"], ["0 mm", "0 mm"], ["1 mm", "0.5 mm"],'
       ' ["2 mm", "1 mm"], ["2 mm", "3 mm"], ["-2 mm", "3 mm"]], film_segment=[0, 2], '
       'held_segment=[4, 5], contact_element_size="50 um", width="40 mm"}')
CASES = {
    "rig, 80 um (default)": [],
    "rig, 40 um": ['geometry.contact_element_size="40 um"'],
    "rig, 20 um": ['geometry.contact_element_size="20 um"'],
    "paper: 14 um, growth 0.08": ['geometry.contact_element_size="14 um"', "geometry.growth=0.08",
                                  'geometry.element_size="0.125 mm"'],
    "rectangle 4 x 2 mm, 50 um / 0.4 mm": [
        ('geometry={kind="rectangle", length="4 mm", height="2 mm", contact_element_size="50 um",'
        ' element_size="0.4 mm", width="40 mm"}')],
    "rectangle, uniform 100 um": [
        ('geometry={kind="rectangle", length="4 mm", height="2 mm", '
        'contact_element_size="100 um", width="40 mm"}')],
    "lip, 50 um": [LIP],
}


def main() -> None:
    print(f"{'mesh':38s} {'gmsh':>6s} {'estimate':>8s} {'ratio':>6s} {'mesh s':>7s}")
    for name, overrides in CASES.items():
        case = sealehl.load_case("test_rig", overrides)
        t0 = time.perf_counter()
        n = mesh_for_case(case).n_cells
        dt = time.perf_counter() - t0
        est = estimate_work(case).cells
        print(f"{name:38s} {n:6d} {est:8.0f} {est / n:6.2f} {dt:7.2f}")


if __name__ == "__main__":
    main()
