"""The work a case asks for, estimated before anything is meshed or stepped.

A case that is valid field by field can still ask for more than a machine can do: a bare
``diameter = 5`` is 5 m (SI), meshed at 80 um that is ~10^9 cells; an end time of 10^9 s at
``dt_max = 20 ms`` is 5 x 10^10 steps. :func:`check_work` refuses such a case with a
:class:`~sealehl.errors.CaseError` (exit code 2) that names the fields and the limit
(``solver.max_cells``, ``solver.max_steps``) the user can raise.

Cell count of a graded seal mesh (docs/geometry.md): the structured band of ``layers`` cells
of side ``l_c`` under a film zone of length ``L_f``, then sizes growing with the distance r from
the band, h(r) = min(l_c + g r, h_max), over the rest of the cross-section of area A. With the
region at distance r from the band a stadium of perimeter 2 L_f + pi r,

    N ~ L_f / l_c * layers + integral (2 L_f + pi r) / h(r)^2 dr,

up to the r where the stadium's area reaches A. It is an estimate (within a factor ~2 of gmsh's
count on the bundled meshes, tests/unit/case/test_budget.py), good enough to tell 10^3 from 10^7.

Memory follows the cells (:data:`MEMORY_PER_CELL`, measured): a mesh that would need more than
80 % of the machine's memory is refused even below ``solver.max_cells`` (1e5 cells is ~6.8 GB).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..errors import CaseError
from .motion import end_time as motion_end_time


@dataclass(frozen=True)
class Work:
    """Estimated size of a run."""

    cells: float  # finite elements of the seal mesh (0 for the rigid pad)
    film_nodes: float
    min_steps: float  # end time / dt_max: the fewest steps the stepper can take

    @property
    def memory(self) -> float:
        """Estimated peak memory of the run [bytes] (module docstring)."""
        return MEMORY_BASE + MEMORY_PER_CELL * self.cells


#: Peak resident memory of a coupled run, measured (`/usr/bin/time -v sealehl run`, short
#: history, the rig's O-ring at 1801 and 4977 cells: 0.83 and 1.02 GB): ~0.72 GB of Python,
#: JAX and XLA, plus ~61 kB a cell (solid tangent, sparse LU, film and records).
MEMORY_BASE = 0.72e9
MEMORY_PER_CELL = 61e3


def physical_memory() -> float | None:
    """This machine's memory [bytes], or None where the OS does not say."""
    import os

    try:
        return float(os.sysconf("SC_PHYS_PAGES") * os.sysconf("SC_PAGE_SIZE"))
    except (AttributeError, OSError, ValueError):
        return None


def graded_cells(area: float, film_length: float, fine: float, coarse: float, growth: float,
                 layers: int) -> float:
    """Estimated quad count of a graded mesh of a cross-section (module docstring)."""
    band = film_length / fine * layers
    rest = max(area - film_length * fine * layers, 0.0)
    if growth <= 0.0 or coarse <= fine:
        return band + rest / fine**2
    # stadium area a(r) = 2 L_f r + pi r^2 / 2 reaches `rest` at r_max
    lf = film_length
    r_max = (-2 * lf + math.sqrt(4 * lf**2 + 2 * math.pi * rest)) / math.pi
    r_grade = min((coarse - fine) / growth, r_max)  # where h reaches h_max
    r = np.linspace(0.0, r_grade, 2001)
    h = fine + growth * r
    graded = float(np.trapezoid((2 * lf + math.pi * r) / h**2, r))
    graded_area = 2 * lf * r_grade + math.pi * r_grade**2 / 2
    return band + graded + max(rest - graded_area, 0.0) / coarse**2


def estimate_work(case, end_time: float | None = None) -> Work:
    """The :class:`Work` of a case whose motion ends at ``end_time`` [s] (nothing is meshed;
    without ``end_time`` a csv motion's table is read for it)."""
    g = case.geometry
    if end_time is None:
        end_time = motion_end_time(case)
    min_steps = end_time / case.solver.dt_max
    if g.kind == "slider":
        return Work(0.0, float(g.nodes), min_steps)
    extent = g.mesh_extent()
    if extent is None:  # a user's mesh: its size is known once read (checked then)
        return Work(0.0, 0.0, min_steps)
    fine = g.contact_element_size
    area, film, coarse, layers = extent
    coarse = max(coarse, fine)
    cells = graded_cells(area, film, fine, coarse, g.growth, layers)
    return Work(cells, film / fine, min_steps)


def check_work(case, end_time: float | None = None) -> Work:
    """Raise :class:`CaseError` for a case whose estimated work exceeds its solver limits
    (``end_time`` as in :func:`estimate_work`)."""
    if end_time is None:
        end_time = motion_end_time(case)
    work = estimate_work(case, end_time)
    s = case.solver
    if work.min_steps > s.max_steps:
        raise CaseError(
            f"motion: the end time {end_time:.4g} s needs at least "
            f"{work.min_steps:.3g} steps at solver.dt_max = {s.dt_max:.3g} s, more than "
            f"solver.max_steps = {s.max_steps}: shorten the motion, or raise solver.dt_max or "
            "solver.max_steps"
        )
    if work.cells > s.max_cells:
        g = case.geometry
        raise CaseError(
            f"{g.size_label()} meshed at geometry.contact_element_size = {g.contact_element_size:.3g} m "
            f"is about {work.cells:.2g} cells, more than solver.max_cells = {s.max_cells} "
            "(a bare number is in SI units, metres: write \"5 mm\" for millimetres); give "
            "coarser element sizes or raise solver.max_cells"
        )
    memory = physical_memory()
    if memory is not None and work.memory > 0.8 * memory:
        raise CaseError(
            f"geometry: the mesh of about {work.cells:.2g} cells needs about "
            f"{work.memory / 1e9:.3g} GB, more than 80 % of this machine's "
            f"{memory / 1e9:.3g} GB: give coarser element sizes (solver.max_cells = "
            f"{s.max_cells} allows more than fits here)"
        )
    return work


def check_mesh(mesh, case) -> None:
    """Raise :class:`CaseError` for a mesh (e.g. a user's file) with more cells than allowed."""
    n = len(mesh.cells)
    if n > case.solver.max_cells:
        raise CaseError(f"geometry: the mesh has {n} cells, more than solver.max_cells = "
                        f"{case.solver.max_cells}: coarsen it or raise solver.max_cells")
