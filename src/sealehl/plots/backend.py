"""matplotlib for the figure modules: the non-interactive Agg backend, imported on first use
(so that importing sealehl does not import matplotlib), and the line styles they share."""

from __future__ import annotations

#: The stationary comparison run is drawn dashed.
STATIONARY_STYLE = "--"


def pyplot():
    """``matplotlib.pyplot`` on the Agg backend (figures go to files, never to a window)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt
