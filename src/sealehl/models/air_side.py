"""The oil outside the air-side (x-max) edge of the film: the layer the rod carries out and back,
and the meniscus at the edge (``film.outlet_supply = "rod"``).

The rod drags oil out of the edge node onto itself when it moves out (toward +x): the edge's
Couette flux θ h c⁺ (:func:`sealehl.film.reynolds.outlet_drag`) is laid uniformly on the
stretch of rod that passed the edge in the step, the rod material coordinates
ξ = X_edge − s_rod(t) between the step's start and end (X_edge the edge node's reference
position, s_rod the rod's displacement). The rest of the edge's outflow (squeezed out, pushed
out by the pressure, or at rest) goes into a **meniscus** at the edge. When the rod moves in,
the stretch that enters brings its layer to the edge, into the meniscus; the film draws on
the meniscus as it needs, and what it does not take stays there (scraped off by the seal's
edge).

The edge node and the meniscus are one balance, solved with the film
(:func:`sealehl.film.reynolds.outlet_meniscus`): the meniscus at the end of the step is
M = R + (q_out − D) Δt ≥ 0, R the oil that can reach the edge in the step (the meniscus and the
entering layer, :meth:`AirSideLayer.reservoir`), and the edge node is full while M > 0 and
partly filled (θ < 1) when M = 0. The film thus never takes more than is there, and every step
changes the oil outside by exactly its outflow q_out Δt.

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

    def reservoir(self, layer: np.ndarray, s_old: float, s_new: float) -> float:
        """The oil that can reach the edge in the step from s_old to s_new [m²]: the meniscus
        and the layer on the stretch of rod that enters."""
        return float(layer[0] + np.sum(self._entering(layer, s_old, s_new)))

    def update(self, layer: np.ndarray, s_old: float, s_new: float, outflow: float,
               drag: float) -> np.ndarray:
        """The record after a step whose edge outflow was ``outflow`` and whose part dragged
        onto the rod was ``drag`` (both per unit width over the step [m²]): the entering layer
        into the meniscus, the drag onto the rod that left, the rest of the outflow into the
        meniscus; the total changes by exactly ``outflow``."""
        new = layer.copy()
        if s_new < s_old:  # the entering stretch's layer reaches the edge
            entering = self._entering(layer, s_old, s_new)
            new[1:] -= entering
            new[0] += float(np.sum(entering))
        a, b = self.x_edge - s_new, self.x_edge - s_old
        # laid on the rod that leaves (a travel lost to round-off in x_edge - s: the meniscus)
        if drag != 0.0 and b > a:
            new[1:] += drag * self._overlap(a, b) / (b - a)
            new[0] += outflow - drag
        else:
            new[0] += outflow
        return new

    @staticmethod
    def total(layer: np.ndarray) -> float:
        """The oil outside, per unit width [m²]."""
        return float(np.sum(layer))
