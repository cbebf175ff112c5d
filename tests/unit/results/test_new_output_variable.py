"""A new output variable touches two places: the model that computes it and the table of output
variables (:mod:`sealehl.output_variables`). The recorder, the Dataset, ``results.nc`` and
``timeseries.csv`` take it from there with its units and long name, unchanged.

Shown here with a wrapper of the rigid-pad model (:class:`~sealehl.models.slider.SliderFilm` of
the journal-wedge case) that adds one scalar (the power the friction dissipates, F v) and one
profile (the fluid shear's power per area along the film), registered in the table inside the
test only.
"""

import numpy as np
import pytest

import sealehl
from sealehl import output_variables
from sealehl.build import step_control
from sealehl.io.netcdf import load_results
from sealehl.io.results_folder import write_results
from sealehl.results import Recorder, frame_times
from sealehl.solver.stepping import run_steps

FAST_WEDGE = ["geometry.nodes=41", "solver.dt_max=0.25", "solver.dt_initial=0.25",
              "output.frames=3"]


class PowerPad:
    """The rigid pad with two more outputs; everything else is the pad's own."""

    def __init__(self, pad) -> None:
        self.pad = pad

    def __getattr__(self, name):
        return getattr(self.pad, name)

    def outputs(self, state, t: float) -> dict[str, float]:
        out = self.pad.outputs(state, t)
        out["friction_power"] = out["friction_force"] * out["rod_velocity"]
        return out

    def profiles(self, state, t: float) -> dict:
        prof = self.pad.profiles(state, t)
        prof["shear_power"] = prof["fluid_shear"] * self.pad.motion.velocity(t)
        return prof


@pytest.fixture
def registered():
    """The two new variables in the table, for this test only."""
    saved = dict(output_variables.VARIABLES)
    output_variables.register("friction_power", "W", "power dissipated by the friction force",
                              ("power pad",))
    output_variables.register("shear_power", "W/m^2", "power of the fluid shear per area",
                              ("power pad",), profile=True)
    yield
    output_variables.VARIABLES.clear()
    output_variables.VARIABLES.update(saved)


def _run(case, model):
    """What :func:`sealehl.simulate` does with a model: step it, record every step."""
    t_end = model.motion.end_time
    recorder = Recorder(model, case.output.snapshots, frame_times(t_end, case.output.frames))
    for info in run_steps(model, t_end, step_control(case), model.motion.kinks, case.output.snapshots):
        recorder(info)
    return recorder.dataset({"case_title": case.title})


def test_a_new_output_reaches_the_dataset_and_timeseries_csv(tmp_path, registered):
    case = sealehl.load_case("journal_wedge", FAST_WEDGE)
    ds = _run(case, PowerPad(sealehl.build_model(case)))

    power = ds["friction_power"]
    assert power.dims == ("time",)
    assert power.attrs == {"units": "W", "long_name": "power dissipated by the friction force"}
    np.testing.assert_array_equal(power.values,
                                  ds["friction_force"].values * ds["rod_velocity"].values)
    for name, dims in (("shear_power", ("snapshot", "node")),
                       ("frame_shear_power", ("frame", "node"))):
        assert ds[name].dims == dims and ds[name].attrs["units"] == "W/m^2", name
    assert ds["frame_shear_power"].attrs["long_name"] == \
        "power of the fluid shear per area (animation frame)"

    write_results(ds, tmp_path, plots=False)
    back, _ = load_results(tmp_path)
    assert back["friction_power"].attrs["units"] == "W"
    csv = np.genfromtxt(tmp_path / "timeseries.csv", delimiter=",", names=True)
    assert "friction_power_W" in csv.dtype.names
    np.testing.assert_allclose(csv["friction_power_W"], power.values, rtol=1e-9)


def test_the_table_names_the_models_of_each_variable():
    table = output_variables.VARIABLES
    assert table["friction_force"].models == ("seal", "rigid pad")
    assert table["solid_pressure"].models == ("seal",)
    assert table["time_step"].models == ("recorder",)
    for name in output_variables.PROFILE_VARIABLES:
        twin = table[output_variables.FRAME_PREFIX + name]
        assert twin.units == table[name].units and twin.models == table[name].models
