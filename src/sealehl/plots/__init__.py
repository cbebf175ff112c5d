"""Figures, drawn from results alone (matplotlib is imported when the first one is drawn).

- :mod:`sealehl.plots.results_figures` — the standard figures of a run from its Dataset
  (``friction.png``, ``profiles.png``, ``friction_cycle.png``, ``contact.gif``), re-exported
  here; :mod:`sealehl.plots.cycles` — ``cycles.png`` of a stroke motion;
- :mod:`sealehl.plots.contact` — the figures of ``sealehl contact`` (rod spectrum, Persson
  curves, rubber friction).

The material-law figures of ``sealehl material fit`` are in :mod:`sealehl.materials.plots`.
"""

from .results_figures import (
    FIGURES,
    animate_contact,
    plot_friction,
    plot_friction_cycle,
    plot_profiles,
    standard_plots,
)

__all__ = [
    "FIGURES",
    "animate_contact",
    "plot_friction",
    "plot_friction_cycle",
    "plot_profiles",
    "standard_plots",
]
