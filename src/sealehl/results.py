"""From accepted steps to a self-describing xarray Dataset: the :class:`Recorder`.

The :class:`Recorder` is a consumer of the stepper's records; it asks the model for its
scalar outputs every step and for its profiles along the film nodes at snapshot times and at
animation frame times. The writers of the Dataset are in :mod:`sealehl.io`
(:func:`~sealehl.io.results_folder.write_results`; ``results.nc`` read back by
:func:`~sealehl.io.netcdf.load_results`), its figures in :mod:`sealehl.plots`.

The Dataset (every variable in SI, its unit in ``attrs["units"]``; the table of variables is
:data:`sealehl.output_variables.VARIABLES`):

- over ``time`` (every accepted step): the scalars, e.g. ``friction_force``, ``rod_velocity``;
- over ``snapshot`` (``[output] snapshots``) and ``(snapshot, node)``: ``snapshot_time`` and
  the profiles ``x``, ``film_thickness``, ``fluid_pressure``, ``solid_pressure``, ...;
- over ``frame`` (``[output] frames`` equally spaced times from 0 to the end, both included)
  and ``(frame, node)``: ``frame_time`` and the same profiles prefixed ``frame_``
  (``frame_x``, ``frame_fluid_pressure``, ...), the input of ``contact.gif``.

Profiles shorter than the longest one are padded with NaN along ``node``. A run may add a
second Dataset of the same layout, the "stationary" comparison run (rod velocity as relative
velocity, no dh/dt); it is stored as the NetCDF group ``stationary`` of the same
``results.nc`` and in ``timeseries_stationary.csv``.
"""

from __future__ import annotations

import numpy as np
import xarray as xr

from ._version import __version__
from .errors import SimulationError
from .output_variables import FRAME_PREFIX, VARIABLES
from .provenance import provenance

CITATIONS = [
    "sealehl: transient EHL simulation of translational hydraulic seals, version " + __version__,
    (
        "Transient Reynolds equation and seal model after: Finite Element based Transient "
        "Elastohydrodynamic Simulation of Translational Hydraulic Seals (the seed paper of sealehl)"
    ),
    (
        "Mass-conserving cavitation: Woloszynski, Podsiadlo, Stachowiak, Tribol. Lett. 58 (2015) "
        "18; Giacopini et al., J. Tribol. 132 (2010) 041702"
    ),
]


def frame_times(t_end: float, frames: int) -> np.ndarray:
    """The animation frame times: ``frames`` equally spaced times from 0 to ``t_end``."""
    return np.linspace(0.0, float(t_end), int(frames)) if frames > 0 else np.zeros(0)


def _hits(t: float, times) -> bool:
    """Whether ``t`` is one of ``times`` (to the stepper's landing tolerance)."""
    return any(abs(t - o) <= 1e-12 * max(1.0, abs(o)) for o in times)


def with_units(ds: xr.Dataset) -> xr.Dataset:
    """``ds`` with the ``units`` and ``long_name`` of each of its variables that
    :data:`~sealehl.output_variables.VARIABLES` lists (in place; returned for chaining)."""
    for name in ds.variables:
        if name in VARIABLES:
            var = VARIABLES[name]
            ds[name].attrs["units"], ds[name].attrs["long_name"] = var.units, var.long_name
    return ds


class Recorder:
    """Collects the model's outputs over the run.

    Profiles are stored at output times that are snapshot times (every output time when the
    recorder has no frame times, as before frames existed; the stepper must land on them) and,
    separately, as animation frames at the first step that reaches each frame time (the
    stepper need not land on those: cutting steps to hit 30 extra times made the rig's runs
    slower by a third; ``frame_time`` holds the step's own time).
    """

    def __init__(self, model, snapshot_times=(), frame_times=()) -> None:
        self.model = model
        self.snapshot_times = sorted(float(t) for t in snapshot_times)
        self.frame_times = sorted(float(t) for t in frame_times)
        self.series: dict[str, list[float]] = {}
        self.times: list[float] = []
        self.snapshots: list[tuple[float, dict[str, np.ndarray]]] = []
        self.frames: list[tuple[float, dict[str, np.ndarray]]] = []
        self._next_frame = 0  # index of the first frame time not yet reached
        #: the film's width normal to x [m] (plane width or rod circumference; None: unknown)
        self.film_width = getattr(model, "film_width", None)

    def contents(self) -> dict:
        """What has been recorded (for a checkpoint; :meth:`restore` puts it back)."""
        return {"series": self.series, "times": self.times, "snapshots": self.snapshots,
                "frames": self.frames, "next_frame": self._next_frame,
                "film_width": self.film_width}

    def restore(self, contents: dict) -> None:
        """Continue from :meth:`contents` of a recorder of the same case."""
        self.series = {k: list(v) for k, v in contents["series"].items()}
        self.times = list(contents["times"])
        self.snapshots = list(contents["snapshots"])
        self.frames = list(contents["frames"])
        self._next_frame = int(contents["next_frame"])
        self.film_width = contents.get("film_width", self.film_width)

    def is_snapshot(self, info) -> bool:
        """Whether the step ``info`` ends at a snapshot time."""
        return bool(info.is_output_time) and (
            not self.frame_times or _hits(info.time, self.snapshot_times))

    def __call__(self, info) -> None:
        """Record one :class:`~sealehl.solver.stepping.StepInfo`."""
        out = dict(self.model.outputs(info.state, info.time))
        out["time_step"] = info.dt
        out["newton_iterations"] = info.iterations
        self.times.append(info.time)
        for k, v in out.items():
            self.series.setdefault(k, []).append(float(v))
        # (each time once, should a step of zero length land on it again)
        snapshot = self.is_snapshot(info) and not (
            self.snapshots and _hits(info.time, [self.snapshots[-1][0]]))
        frame = False
        while (self._next_frame < len(self.frame_times) and info.time
               >= self.frame_times[self._next_frame] * (1.0 - 1e-12) - 1e-12):
            self._next_frame += 1
            frame = True
        if snapshot or frame:
            prof = self.model.profiles(info.state, info.time)
            if snapshot:
                self.snapshots.append((info.time, prof))
            if frame:
                self.frames.append((info.time, prof))

    def check_finite(self) -> None:
        """Raise :class:`~sealehl.errors.SimulationError` if the last recorded step has a
        non-finite scalar output (the step stays recorded, so the run shows where it broke)."""
        bad = [k for k, v in self.series.items() if v and not np.isfinite(v[-1])]
        if bad:
            shown = ", ".join(f"{k} = {self.series[k][-1]}" for k in bad[:3])
            raise SimulationError(f"non-finite results at t = {self.times[-1]:.6g} s: {shown}")

    def dataset(self, attrs: dict | None = None) -> xr.Dataset:
        """The recorded results as an :class:`xarray.Dataset` with units in ``attrs``."""
        data_vars = {k: ("time", np.asarray(v)) for k, v in self.series.items()}
        if "newton_iterations" in data_vars:
            data_vars["newton_iterations"] = (
                "time", np.asarray(self.series["newton_iterations"], dtype=np.int64))
        coords = {"time": ("time", np.asarray(self.times))}
        n_nodes = max((len(s[1]["x"]) for s in self.snapshots + self.frames), default=0)
        for dim, prefix, records in (("snapshot", "", self.snapshots),
                                     ("frame", FRAME_PREFIX, self.frames)):
            if not records:
                continue
            for name in records[0][1]:
                arr = np.full((len(records), n_nodes), np.nan)
                for i, (_, prof) in enumerate(records):
                    arr[i, : len(prof[name])] = prof[name]
                data_vars[prefix + name] = ((dim, "node"), arr)
            data_vars[f"{dim}_time"] = (dim, np.asarray([s[0] for s in records]))
        ds = with_units(xr.Dataset(data_vars, coords=coords))
        ds["time"].attrs.update(units="s", long_name="simulated time")
        ds.attrs.update(
            {"title": "sealehl results", "sealehl_version": __version__,
             "citations": "\n".join(CITATIONS), "status": "completed", **provenance()}
        )
        ds.attrs.update(attrs or {})
        return ds
