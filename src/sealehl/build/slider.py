"""The rigid-pad film model of a case (``geometry.kind = "slider"``): a :class:`SliderFilm`."""

from __future__ import annotations

import numpy as np

from ..case import Case
from ..models.slider import SliderFilm, gap_profile
from ..protocol import MotionProtocol
from .film import film_parameters


def build_slider(case: Case, motion: MotionProtocol) -> SliderFilm:
    """The film-only model of a rigid pad over the rod, moving by ``motion``."""
    g = case.geometry
    x = np.linspace(0.0, g.length, g.nodes)
    h0 = gap_profile(
        x, g.profile, length=g.length, h_inlet=g.h_inlet, h_outlet=g.h_outlet, h_land=g.h_land,
        h_pocket=g.h_pocket, pocket_start=g.pocket_start, pocket_end=g.pocket_end,
        step_position=g.step_position,
    )
    # Pressure scale: the hydrodynamic pressure 6 eta U L / h^2 at the largest speed (only the
    # complementarity rows use it).
    u_ref = max(motion.max_speed, abs(g.approach_velocity) * g.length / float(np.min(h0)), 1e-6)
    p_ref = 6.0 * case.lubricant.eta * u_ref * g.length / float(np.min(h0)) ** 2
    return SliderFilm(
        x, h0, motion, film_parameters(case, p_ref), width=g.width,
        approach_velocity=g.approach_velocity,
        tolerance=case.solver.tolerance, max_iterations=case.solver.max_iterations,
    )
