"""The output figures, the animation and the results file with its stationary group.

The Datasets come from the real :class:`~sealehl.results.Recorder` fed by a small analytic
model (a seal-like contact zone whose pressure grows with the rod speed), so they have
exactly the layout of a run; the journal wedge checks the frame recording end to end.
"""

import numpy as np
import pytest
import xarray as xr
from PIL import Image

import sealehl
from sealehl import plots
from sealehl.build.motion import end_time
from sealehl.errors import CaseError
from sealehl.io.netcdf import load_results
from sealehl.io.results_folder import write_results
from sealehl.results import Recorder, frame_times
from sealehl.solver.stepping import StepInfo

FAST_WEDGE = ["geometry.nodes=41", "solver.dt_max=0.25", "solver.dt_initial=0.25"]


class _ToyModel:
    """Accelerate to 30 mm/s over 1 s, decelerate to rest over the next second."""

    def __init__(self, stationary: bool = False, n_nodes: int = 40) -> None:
        self.x = np.linspace(-1e-3, 1e-3, n_nodes)
        self.stationary = stationary

    @staticmethod
    def velocity(t: float) -> float:
        return 0.03 * (t if t <= 1.0 else 2.0 - t)

    def outputs(self, state, t: float) -> dict[str, float]:
        v = self.velocity(t)
        f_solid = 20.0 * np.tanh(v / 1e-3) * (1.0 - 0.3 * v / 0.03)
        f_fluid = 40.0 * v * (1.1 if self.stationary else 1.0)
        return {"rod_velocity": v, "relative_velocity": v if self.stationary else 0.9 * v,
                "friction_force": f_solid + f_fluid, "friction_force_solid": f_solid,
                "friction_force_fluid": f_fluid}

    def profiles(self, state, t: float) -> dict[str, np.ndarray]:
        v = self.velocity(t)
        s = 1.0 - (self.x / 1e-3) ** 2
        p_fluid = 2e6 * s * v / 0.03 * (1.05 if self.stationary else 1.0)
        return {"x": self.x, "film_thickness": 1e-6 + 5e-6 * (self.x / 1e-3) ** 2 + 1e-5 * v,
                "fluid_pressure": p_fluid, "solid_pressure": 3e6 * s - 0.5 * p_fluid}


def _toy_dataset(stationary: bool = False, n_steps: int = 41, snapshots=(0.5, 1.0, 1.5),
                 frames: int = 7) -> xr.Dataset:
    """What simulate() returns for the toy model: steps landing on snapshots and frames."""
    fr = frame_times(2.0, frames)
    rec = Recorder(_ToyModel(stationary), snapshots, fr)
    outputs = [*snapshots, *fr]
    times = np.unique(np.round(np.concatenate([np.linspace(0.0, 2.0, n_steps), outputs]), 12))
    for i, t in enumerate(times):
        hit = any(abs(t - o) <= 1e-12 * max(1.0, o) for o in outputs)
        rec(StepInfo(i, float(t), float(t - times[i - 1]) if i else 0.0, 3, None, hit))
    return rec.dataset({"case_title": "toy seal"})


def _png_ok(path) -> None:
    with Image.open(path) as im:
        assert im.format == "PNG" and im.size[0] > 300 and im.size[1] > 200


@pytest.mark.parametrize("with_stationary", [False, True])
def test_every_figure_is_written(tmp_path, with_stationary):
    # both the plain run and the transient/stationary comparison draw all four outputs
    ds = _toy_dataset()
    st = _toy_dataset(stationary=True) if with_stationary else None
    written = plots.standard_plots(ds, tmp_path, stationary=st)
    names = ["friction.png", "profiles.png", "friction_cycle.png", "contact.gif"]
    assert [p.name for p in written] == names
    for name in names[:3]:
        _png_ok(tmp_path / name)
    with Image.open(tmp_path / "contact.gif") as gif:
        # one GIF frame per recorded profile frame (each differs: its time label)
        assert gif.format == "GIF" and gif.n_frames == ds.sizes["frame"] == 7


def test_figures_without_their_data_are_skipped(tmp_path):
    # missing data skips the figure, never an error
    ds = _toy_dataset(snapshots=(), frames=0)
    assert "snapshot" not in ds.dims and "frame" not in ds.dims
    written = plots.standard_plots(ds, tmp_path / "a")
    assert [p.name for p in written] == ["friction.png", "friction_cycle.png"]
    short = _toy_dataset(n_steps=2, snapshots=(), frames=0)
    assert short.sizes["time"] == 2
    assert [p.name for p in plots.standard_plots(short, tmp_path / "b")] == ["friction.png"]
    assert plots.standard_plots(short.drop_vars("friction_force"), tmp_path / "c") == []
    assert plots.plot_friction_cycle(ds.drop_vars("rod_velocity"), tmp_path / "d.png") is None
    # a stationary run without frames or snapshots leaves only its dashed lines out
    full = _toy_dataset()
    bare = _toy_dataset(stationary=True, snapshots=(), frames=0)
    assert len(plots.standard_plots(full, tmp_path / "e", stationary=bare)) == 4


def test_frames_are_recorded_separately_from_snapshots():
    # the frame variables mirror the snapshot profiles at shared times; snapshots unchanged
    ds = _toy_dataset(snapshots=(0.5, 1.0, 1.5), frames=5)
    np.testing.assert_allclose(ds["frame_time"].values, [0.0, 0.5, 1.0, 1.5, 2.0], atol=1e-15)
    np.testing.assert_allclose(ds["snapshot_time"].values, [0.5, 1.0, 1.5], atol=1e-15)
    assert ds["frame_fluid_pressure"].dims == ("frame", "node")
    assert ds["fluid_pressure"].dims == ("snapshot", "node")
    assert ds["frame_fluid_pressure"].attrs["units"] == "Pa"
    np.testing.assert_array_equal(ds["frame_fluid_pressure"].values[1:4],
                                  ds["fluid_pressure"].values)


def test_recorder_stores_each_output_time_once():
    # a zero-length step landing on a snapshot/frame time again must not duplicate it
    rec = Recorder(_ToyModel(), [0.5], [0.0, 0.5])
    for i, t in enumerate([0.0, 0.25, 0.5, 0.5 + 1e-17, 1.0]):
        rec(StepInfo(i, t, 0.25, 2, None, t in (0.0, 0.5)))
    ds = rec.dataset()
    assert ds.sizes["snapshot"] == 1 and ds.sizes["frame"] == 2 and ds.sizes["time"] == 5
    # without frame times every output time is a snapshot, as before frames existed
    legacy = Recorder(_ToyModel())
    legacy(StepInfo(0, 0.3, 0.3, 2, None, True))
    assert legacy.dataset().sizes["snapshot"] == 1


def test_results_round_trip_with_stationary_group(tmp_path):
    # results.nc holds both runs losslessly; the stationary one in its own group and CSV
    ds, st = _toy_dataset(), _toy_dataset(stationary=True, n_steps=31)
    write_results(ds, tmp_path, plots=False, stationary=st)
    back, back_st = load_results(tmp_path / "results.nc")
    for original, loaded in ((ds, back), (st, back_st)):
        assert set(loaded.variables) == set(original.variables)
        assert dict(loaded.sizes) == dict(original.sizes)
        for name in original.variables:
            a, b = original[name].values, loaded[name].values
            scale = max(float(np.nanmax(np.abs(a))), 1e-300)
            assert np.nanmax(np.abs(a - b)) <= 1e-15 * scale, name
            assert np.array_equal(np.isnan(a), np.isnan(b)), name
        assert loaded.attrs["case_title"] == original.attrs["case_title"]
    csv = np.genfromtxt(tmp_path / "timeseries_stationary.csv", delimiter=",", names=True)
    assert len(csv) == st.sizes["time"]
    np.testing.assert_allclose(csv["friction_force_N"], st["friction_force"].values, rtol=1e-9)
    # a run without the comparison has no group; the folder path works as well
    write_results(ds, tmp_path / "plain", plots=False)
    again, none = load_results(tmp_path / "plain")
    assert none is None and again.sizes == back.sizes
    assert not (tmp_path / "plain" / "timeseries_stationary.csv").exists()


@pytest.mark.parametrize("value", ["-1", "2.5", "1000"])
def test_output_frames_validation(value):
    # frames is a count 0..200: anything else names the field
    with pytest.raises(CaseError, match=r"output\.frames"):
        sealehl.load_case("journal_wedge", overrides=[f"output.frames={value}"])


def test_journal_wedge_records_frames(tmp_path):
    # each frame is the first step at or after its frame time (the stepper does not land on
    # frame times); frames equal the snapshots where they coincide
    case = sealehl.load_case("journal_wedge", overrides=[*FAST_WEDGE, "output.frames=5"])
    assert case.output.frames == 5 and end_time(case) == pytest.approx(1.0)
    ds = sealehl.run(case, tmp_path)
    assert ds.attrs["status"] == "completed"
    wanted = np.linspace(0.0, end_time(case), 5)
    steps = ds["time"].values
    expected = np.array([steps[np.argmax(steps >= t - 1e-12)] for t in wanted])
    np.testing.assert_allclose(ds["frame_time"].values, expected, rtol=0, atol=1e-12)
    assert np.all(expected >= wanted - 1e-12)
    np.testing.assert_allclose(ds["snapshot_time"].values, case.output.snapshots, atol=1e-12)
    for k, t in enumerate(ds["snapshot_time"].values):
        j = int(np.argmin(np.abs(expected - t)))
        if abs(expected[j] - t) <= 1e-12:
            np.testing.assert_array_equal(ds["frame_fluid_pressure"].values[j],
                                          ds["fluid_pressure"].values[k])
    with Image.open(tmp_path / "contact.gif") as gif:
        assert gif.n_frames == 5
    for name in ("friction.png", "profiles.png", "friction_cycle.png"):
        assert (tmp_path / name).stat().st_size > 0
