"""What a run does to the seal: the rod's motion history and the stages of a run.

- :mod:`sealehl.protocol.motion` — rod velocity histories (:class:`MotionProtocol`,
  :class:`PiecewiseLinear`, :class:`Sine`, :class:`Stroke`)
- :mod:`sealehl.protocol.stages` — the stages of a run: the load, the mount, the rest before
  the motion (:class:`Load`, :class:`Mount`, :class:`Rest`)
"""

from .motion import MotionProtocol, PiecewiseLinear, Sine, Stroke
from .stages import Load, Mount, Rest

__all__ = ["Load", "MotionProtocol", "Mount", "PiecewiseLinear", "Rest", "Sine", "Stroke"]
