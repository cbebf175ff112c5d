"""From accepted steps to a self-describing xarray Dataset, and the writers for it.

The :class:`Recorder` is a consumer of the stepper's records; it asks the model for its
scalar outputs every step and for its profiles along the film nodes at snapshot times and at
animation frame times. :func:`write_results` puts ``results.nc``, ``timeseries.csv`` and the
plots in a folder, atomically: everything is written into a temporary folder beside it first,
then moved. :func:`load_results` reads ``results.nc`` back.

The Dataset (every variable in SI, its unit in ``attrs["units"]``; see :data:`VARIABLES`):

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

import os
import shutil
import tempfile
from pathlib import Path

import numpy as np
import xarray as xr

from . import outdir
from ._version import __version__
from .errors import SimulationError
from .outdir import TEMP_PREFIX, remove_stale_temp
from .provenance import provenance

#: Units and descriptions of every recorded variable (SI).
VARIABLES: dict[str, tuple[str, str]] = {
    "rod_velocity": ("m/s", "rod surface velocity along +x at the end of the step"),
    "seal_velocity": ("m/s", "mean x-velocity of the contact nodes over the step (Eq. 15)"),
    "relative_velocity": ("m/s", "rod minus seal velocity, both means over the step (may "
                          + "exceed rod_velocity while accelerating)"),
    "holder_displacement": ("m", "displacement of the rigid holder normal to the rod (y)"),
    "friction_force": ("N", "tangential force of the rod on the seal along +x (solid + fluid)"),
    "friction_force_solid": ("N", "solid (asperity) part of the friction force"),
    "friction_force_fluid": ("N", "fluid shear part of the friction force"),
    "normal_force_solid": ("N", "normal force carried by asperity contact"),
    "normal_force_fluid": ("N", "normal force carried by the film pressure (gauge)"),
    "inertia_force_normal": ("N", "the seal's inertia force normal to the rod (y); solid + "
                             + "fluid - inertia = the holder load"),
    "min_film_thickness": ("m", "smallest gap over the film zone"),
    "flow_rate": ("m^3/s", "lubricant flow through the outlet (x-max) edge, along +x"),
    "flow_rate_inlet": ("m^3/s", "lubricant flow through the inlet (x-min) edge, along +x"),
    "stored_volume": ("m^3", "lubricant volume held in the film zone"),
    "time_step": ("s", "size of the step that ended at this time"),
    "newton_iterations": ("1", "Newton iterations of that step"),
    "snapshot_time": ("s", "time of the snapshot"),
    "x": ("m", "x-position of the film node"),
    "film_thickness": ("m", "gap between seal and rod"),
    "fluid_pressure": ("Pa", "film pressure (gauge)"),
    "solid_pressure": ("Pa", "nominal asperity contact pressure"),
    "fluid_shear": ("Pa", "fluid shear stress on the seal along +x"),
    "solid_shear": ("Pa", "solid shear stress on the seal along +x"),
    "contact_area_ratio": ("1", "real over nominal contact area A/A0"),
    "fluid_fraction": ("1", "fraction of the gap filled with liquid (theta)"),
    "frame_time": ("s", "time of the animation frame"),
}

#: The profile variables (over ``node``) among :data:`VARIABLES`.
PROFILE_VARIABLES = ("x", "film_thickness", "fluid_pressure", "solid_pressure", "fluid_shear",
                     "solid_shear", "contact_area_ratio", "fluid_fraction")
#: Prefix of the profile variables recorded at animation frames (``frame_fluid_pressure``, ...).
FRAME_PREFIX = "frame_"
VARIABLES.update({FRAME_PREFIX + k: (VARIABLES[k][0], VARIABLES[k][1] + " (animation frame)")
                  for k in PROFILE_VARIABLES})

#: The NetCDF group of ``results.nc`` that holds the stationary comparison run.
STATIONARY_GROUP = "stationary"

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

    def contents(self) -> dict:
        """What has been recorded (for a checkpoint; :meth:`restore` puts it back)."""
        return {"series": self.series, "times": self.times, "snapshots": self.snapshots,
                "frames": self.frames, "next_frame": self._next_frame}

    def restore(self, contents: dict) -> None:
        """Continue from :meth:`contents` of a recorder of the same case."""
        self.series = {k: list(v) for k, v in contents["series"].items()}
        self.times = list(contents["times"])
        self.snapshots = list(contents["snapshots"])
        self.frames = list(contents["frames"])
        self._next_frame = int(contents["next_frame"])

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
        ds = xr.Dataset(data_vars, coords=coords)
        for name in ds.variables:
            if name in VARIABLES:
                ds[name].attrs["units"], ds[name].attrs["long_name"] = VARIABLES[name]
        ds["time"].attrs.update(units="s", long_name="simulated time")
        ds.attrs.update(
            {"title": "sealehl results", "sealehl_version": __version__,
             "citations": "\n".join(CITATIONS), "status": "completed", **provenance()}
        )
        ds.attrs.update(attrs or {})
        return ds


def write_timeseries_csv(ds: xr.Dataset, path: Path) -> None:
    """Write every variable over ``time`` as CSV columns named ``name_unit``."""
    cols = ["time"] + [v for v in ds.data_vars if ds[v].dims == ("time",)]
    header = ",".join(
        f"{c}_{ds[c].attrs.get('units', '1').replace('^', '').replace('/', '_per_')}" for c in cols
    )
    table = np.column_stack([ds[c].values.astype(float) for c in cols])
    np.savetxt(path, table, delimiter=",", header=header, comments="", fmt="%.10g")


def check_output_folder(out_dir: str | Path, option: str | None = None, *,
                        netcdf: bool = True) -> Path:
    """Make sure the outputs can be written into ``out_dir`` before a run starts: the NetCDF
    backend (h5netcdf on h5py) is there and writes a small file into the folder (missing
    folders are created for the probe and removed again). Raises
    :class:`~sealehl.errors.CaseError` naming the folder and why. The one check of every
    subcommand's output folder: :func:`sealehl.outdir.check_output_folder`."""
    return outdir.check_output_folder(out_dir, option, netcdf=netcdf)


def write_results(ds: xr.Dataset, out_dir: str | Path, *, plots: bool = True,
                  extra=None, stationary: xr.Dataset | None = None) -> list[Path]:
    """Write ``results.nc``, ``timeseries.csv`` and (optionally) plots into ``out_dir``.

    ``stationary`` (optional) is the stationary comparison run, a Dataset of the same layout:
    it goes into the group ``stationary`` of ``results.nc`` (read both back with
    :func:`load_results`), into ``timeseries_stationary.csv``, and dashed into the plots.
    Files are written into a temporary folder in the same parent and moved into place only
    when all are complete (each by a rename), so a failure or a kill never leaves
    half-written files in ``out_dir``; the temporary folder of a writer that was killed
    (``.sealehl-<pid>-*``) is removed by the next write into the folder.
    ``extra(folder)`` may write more (e.g. the VTU series) into the temporary folder.
    Returns the paths written.
    """
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    remove_stale_temp(out_dir)  # of writers killed before they could remove theirs
    tmp = Path(tempfile.mkdtemp(prefix=f"{TEMP_PREFIX}{os.getpid()}-", dir=out_dir))
    try:
        ds.to_netcdf(tmp / "results.nc", engine="h5netcdf")
        write_timeseries_csv(ds, tmp / "timeseries.csv")
        if stationary is not None:
            stationary.to_netcdf(tmp / "results.nc", engine="h5netcdf", mode="a",
                                 group=STATIONARY_GROUP)
            write_timeseries_csv(stationary, tmp / "timeseries_stationary.csv")
        if plots:
            from . import plots as plotting

            plotting.standard_plots(ds, tmp, stationary=stationary)
        if extra is not None:
            extra(tmp)
        written = []
        for f in sorted(tmp.iterdir()):
            target = out_dir / f.name
            if f.is_dir() and target.is_dir():
                shutil.rmtree(target)
            os.replace(f, target)
            written.append(target)
        return written
    finally:
        shutil.rmtree(tmp, ignore_errors=True)


def load_results(path: str | Path) -> tuple[xr.Dataset, xr.Dataset | None]:
    """Read a ``results.nc`` (or the folder holding it): the run's Dataset and the
    stationary comparison run's (None when the file has no ``stationary`` group)."""
    import h5netcdf

    path = Path(path)
    if path.is_dir():
        path = path / "results.nc"
    ds = xr.load_dataset(path, engine="h5netcdf")
    with h5netcdf.File(path, "r") as f:
        has_stationary = STATIONARY_GROUP in f.groups
    stationary = (xr.load_dataset(path, engine="h5netcdf", group=STATIONARY_GROUP)
                  if has_stationary else None)
    return ds, stationary
