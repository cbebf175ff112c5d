"""Studies: many runs of one case, on a Dask cluster.

- :mod:`.engine` — the point runner: :class:`~.engine.Point` (a case, its labels, its key),
  :func:`~.engine.run_points` (each point on a Dask worker, stored in ``folder/points/``,
  reused on a rerun) and :class:`~.engine.Outcome`
- :mod:`.sweep_spec` — a sweep file (``SWEEP.toml``) read and validated into points
- :mod:`.combine` — the point Datasets of a sweep as one Dataset
- :mod:`.sweep` — :func:`~.sweep.sweep`, what ``sealehl sweep`` runs (docs/sweeps.md)
- :mod:`.steady` — one Stribeck point: a case at a constant speed run to a steady state
- :mod:`.steady_curve` — the Stribeck curve over ``speed``: regimes, files
- :mod:`.stribeck` — :func:`~.stribeck.stribeck`, what ``sealehl stribeck`` runs (its points
  through the engine too; docs/stribeck.md)

Nothing is imported here: ``import sealehl.studies`` loads neither Dask nor JAX.
"""
