"""The oil outside the air-side (x-max) edge of the film: the layer the rod carries out and back,
and the meniscus at the edge (``film.outlet_supply = "rod"``).

Oil that leaves the film through the air-side edge while the rod moves out (toward +x) stays on
the rod as a layer: the step's outflow (per unit width) is laid uniformly on the stretch of rod
that passed the edge in the step, the rod material coordinates ξ = X_edge − s_rod(t) between
the step's start and end (X_edge the edge node's reference position, s_rod the rod's
displacement). Oil that leaves while the rod is at rest or moves in collects in a **meniscus**
at the edge. When the rod moves in, the stretch of rod that enters brings its layer back to
the edge; the film takes in what it can carry, and the seal's edge scrapes off the rest into
the meniscus. The film's air-side edge node then has the fluid fraction

    θ_edge = min(1, 2 V / (h_edge |Δs|)),

V the oil available in the step (meniscus + the entering stretch's layer, per unit width), h_edge
the edge gap at the start of the step, Δs the rod's travel in the step: a layer of thickness t
on a rod at speed u carries u t, a gap h filled to θ carries θ h u / 2 (the Couette flux of a
seal at rest), so a layer fills the entering gap to 2 t / h. With Δs = 0 the meniscus is drawn
on where there is one (θ_edge = 1) and the edge is dry where there is none (θ_edge = 0).

The record is conservative: every step changes the oil outside by exactly the step's outflow
(the film's edge flow rate times the step), so the oil outside minus the oil outside at t = 0
equals the volume that crossed the edge. θ_edge is explicit (from the state at the start of
the step), so the film may take in a little more than was there; that deficit is drawn from
the meniscus, which may then go slightly negative (it is reported, never hidden: the
``air_side_oil`` output).

State: one array, ``[meniscus, layer per cell...]`` in m² (volume per unit width), on a fixed
grid of rod material coordinates over the rod's whole travel in the motion.
"""

from __future__ import annotations

import numpy as np

#: Cells of the layer's grid over the rod's travel.
CELLS = 4000


class AirSideLayer:
    """The oil outside the air-side edge (see the module docstring)."""

    def __init__(self, motion, x_edge: float, cells: int = CELLS) -> None:
        self.x_edge = float(x_edge)
        t = np.unique(np.concatenate([np.asarray(motion.kinks, dtype=float),
                                      np.linspace(0.0, motion.end_time, 2001)]))
        s = np.array([motion.displacement(ti) for ti in t])
        lo, hi = self.x_edge - float(s.max()), self.x_edge - float(s.min())
        pad = 1e-3 * max(hi - lo, 1e-9)
        self.edges = np.linspace(lo - pad, hi + pad, int(cells) + 1)

    def initial(self) -> np.ndarray:
        """A dry rod outside and no meniscus."""
        return np.zeros(len(self.edges))

    def _overlap(self, a: float, b: float) -> np.ndarray:
        """Length of each cell inside [a, b] (a <= b)."""
        return np.clip(np.minimum(self.edges[1:], b) - np.maximum(self.edges[:-1], a), 0.0, None)

    def _entering(self, layer: np.ndarray, s_old: float, s_new: float) -> np.ndarray:
        """The oil per cell on the stretch of rod that enters in a step inward (zeros else)."""
        if s_new >= s_old:
            return np.zeros(len(self.edges) - 1)
        a, b = self.x_edge - s_old, self.x_edge - s_new
        return layer[1:] * self._overlap(a, b) / np.diff(self.edges)

    def supply_fraction(self, layer: np.ndarray, s_old: float, s_new: float,
                        h_edge: float) -> float:
        """θ_edge of the step from s_old to s_new (module docstring)."""
        available = layer[0] + float(np.sum(self._entering(layer, s_old, s_new)))
        travel = abs(s_new - s_old)
        if available <= 0.0:
            return 0.0
        if travel == 0.0:
            return 1.0
        return float(min(1.0, 2.0 * available / (h_edge * travel)))

    def update(self, layer: np.ndarray, s_old: float, s_new: float, outflow: float) -> np.ndarray:
        """The record after a step whose air-side outflow (per unit width, positive out) was
        ``outflow`` [m²]: its change in total is exactly ``outflow``."""
        new = layer.copy()
        if s_new < s_old:  # the entering stretch's layer: into the film or scraped off
            entering = self._entering(layer, s_old, s_new)
            new[1:] -= entering
            new[0] += float(np.sum(entering))
        a, b = self.x_edge - s_new, self.x_edge - s_old
        # laid on the rod that leaves (a travel lost to round-off in x_edge - s: the meniscus)
        if outflow > 0.0 and b > a:
            new[1:] += outflow * self._overlap(a, b) / (b - a)
        else:  # into the meniscus, or taken in from it
            new[0] += outflow
        return new

    @staticmethod
    def total(layer: np.ndarray) -> float:
        """The oil outside, per unit width [m²]."""
        return float(np.sum(layer))
