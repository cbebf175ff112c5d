"""The models: their equations, unknowns and steps (the solver drives them).

- :mod:`sealehl.models.seal` — the coupled seal (:class:`SealModel`, :class:`SealState`), with
  its parameter groups (:mod:`sealehl.models.setup`), the stages before the motion
  (:mod:`sealehl.models.stages`) and its post-processing (:mod:`sealehl.models.seal_outputs`);
- :mod:`sealehl.models.slider` — the rigid pad over the rod (:class:`SliderFilm`).

The sub-modules import JAX; import them directly (this package imports nothing).
"""
