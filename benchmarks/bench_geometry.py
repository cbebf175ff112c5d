"""Time the seal meshes: paper-size O-ring (14 um at the contact), coarse test mesh, .msh and VTU I/O.

Run: ``.venv/bin/python benchmarks/bench_geometry.py``. Prints medians over repeats.
"""

from __future__ import annotations

import statistics
import tempfile
import time
from pathlib import Path

import numpy as np

from sealehl.geometry import oring_mesh, read_msh, rectangle_mesh, write_msh
from sealehl.io.vtu import VTUSeries, stress_cell_data


def median_time(fn, repeats: int) -> tuple[float, object]:
    times, out = [], None
    for _ in range(repeats):
        t0 = time.perf_counter()
        out = fn()
        times.append(time.perf_counter() - t0)
    return statistics.median(times), out


def main() -> None:
    cases = [
        ("O-ring 5 mm, paper size (14 um, defaults)", lambda: oring_mesh(5e-3), 5),
        (
            "O-ring 5 mm, coarse (100 um / 500 um, growth 0.2)",
            lambda: oring_mesh(
                5e-3, contact_element_size=100e-6, element_size=500e-6, growth=0.2
            ),
            10,
        ),
        (
            "O-ring 5 mm, 14 um, no structured band",
            lambda: oring_mesh(5e-3, contact_layers=0),
            5,
        ),
        (
            "block 4 x 2 mm, 10 um film, graded to 200 um",
            lambda: rectangle_mesh(
                4e-3, 2e-3, contact_element_size=10e-6, element_size=200e-6
            ),
            5,
        ),
    ]
    paper = None
    for label, fn, repeats in cases:
        t, mesh = median_time(fn, repeats)
        paper = paper or mesh
        print(f"{label:55s} {t * 1e3:8.1f} ms   {mesh.summary()}")

    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / "oring.msh"
        t, _ = median_time(lambda: write_msh(paper, path), 5)
        print(f"{'write_msh (paper size)':55s} {t * 1e3:8.1f} ms")
        t, _ = median_time(lambda: read_msh(path), 5)
        print(f"{'read_msh (paper size)':55s} {t * 1e3:8.1f} ms")
        series = VTUSeries(Path(tmp) / "vtu", paper)
        u = np.zeros((paper.n_nodes, 2))
        cells = stress_cell_data(np.ones((paper.n_cells, 4)))
        t, _ = median_time(lambda: series.write(0.0, u, velocity=u, cell_data=cells), 10)
        size = (Path(tmp) / "vtu" / "seal_00000.vtu").stat().st_size
        print(f"{'VTU snapshot (paper size, u, v, 6 cell arrays)':55s} {t * 1e3:8.1f} ms"
              f"   {size / 1024:.0f} KiB per file")


if __name__ == "__main__":
    main()
