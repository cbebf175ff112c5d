"""The rest before the motion (``load.rest_time``) and the like-for-like stationary comparison,
on the test rig with a coarse mesh (250 um at the contact, 2 layers) and a short ramp."""

import numpy as np
import pytest

import sealehl
from sealehl.stationary import stationary_variant

COARSE = ['geometry.contact_element_size="0.25 mm"', 'geometry.element_size="1 mm"',
          "geometry.contact_layers=2", "output.frames=0", "output.snapshots=[]",
          "output.compare_stationary=false",
          # the 1 um drum of the rest study (benchmarks/rest_time_breakaway.py), where a few
          # seconds drain the squeeze film; on the default's ground steel it takes far longer
          ('rod={roughness="self-affine", rms_height="1 um", hurst=0.8, q0="1e4 1/m", '
           'q_roll_off="1e5 1/m", q1="1e8 1/m"}')]
# the default's ramp (30 mm/s in 1 s) over 5 ms
SHORT = "motion.points=[[0, 0], [0.005, 0.00015]]"
LOAD = 31.1


def _rested(rest: str, *extra: str):
    return sealehl.load_case("test_rig", [*COARSE, SHORT, f'load.rest_time="{rest}"', *extra])


@pytest.fixture(scope="module")
def pair():
    case = _rested("0.5 s")
    return sealehl.simulate(case), sealehl.simulate(stationary_variant(case))


def test_both_variants_start_the_motion_from_the_same_rested_state(pair):
    # like for like: the stationary variant mounts and rests on the main run's transient film,
    # so the solid and fluid loads at t = 0 agree to the Newton tolerance of the force rows
    # (solver.tolerance = 1e-8 of the load; 1e-7 allows for a different iteration count)
    ds, st = pair
    assert ds.attrs["status"] == st.attrs["status"] == "completed", st.attrs.get("failure")
    for name in ("normal_force_solid", "normal_force_fluid", "min_film_thickness",
                 "stored_volume"):
        a, b = float(ds[name][0]), float(st[name][0])
        assert b == pytest.approx(a, rel=1e-7, abs=1e-7 * abs(a) + 1e-30), name
    # and that state still has a squeeze film: not the dry start of a film without storage
    assert float(st["normal_force_fluid"][0]) > 0.1 * LOAD


def test_the_stationary_film_drops_the_squeeze_film_the_transient_film_keeps(pair):
    # what the storage term does from t = 0+: without it the film at v_rod ~ 0 carries only its
    # hydrodynamic pressure (0.03 N at v_rod = 7 um/s), so the asperities take the squeeze
    # film's load at once (within 1 % of it in the first 0.3 ms, v_rod < 10 um/s); the
    # transient film keeps carrying it while it drains (0.5 s rest: ~10 N of 31.1 N)
    ds, st = pair
    t, ts = ds["time"].values, st["time"].values
    squeeze = float(ds["normal_force_fluid"][0])
    assert np.interp(0.004, t, ds["normal_force_fluid"].values) > 0.9 * squeeze
    early = (ts > 0.0) & (ts < 3e-4)
    assert early.any() and np.min(st["normal_force_fluid"].values[early]) < 0.01 * squeeze
    # both carry the holder load: solid + fluid - the cord's inertia force (the stationary
    # cord falls onto the asperities as its squeeze film vanishes: up to 6 N at first) = 31.1 N
    # to the Newton tolerance of the force rows
    for run in (ds, st):
        total = (run["normal_force_solid"].values + run["normal_force_fluid"].values
                 - run["inertia_force_normal"].values)
        np.testing.assert_allclose(total, LOAD, rtol=1e-7)


def test_a_longer_rest_drains_the_squeeze_film():
    # squeeze-out under the contact: the fluid share of the load at t = 0 falls with the rest
    # time and the asperities take it over (docs/theory/coupled.md, "Rest time and breakaway");
    # solid + fluid = the load to the Newton tolerance (the seal is at rest: no inertia force)
    fluid, solid = [], []
    for rest in ("0 s", "0.3 s", "2 s"):
        ds = sealehl.simulate(_rested(rest, "motion.points=[[0, 0], [0.0005, 0.000015]]"))
        assert ds.attrs["status"] == "completed", ds.attrs.get("failure")
        fluid.append(float(ds["normal_force_fluid"][0]))
        solid.append(float(ds["normal_force_solid"][0]))
    np.testing.assert_allclose(np.add(fluid, solid), LOAD, rtol=1e-7)
    assert fluid[0] > fluid[1] > fluid[2] > 0.0, fluid
    assert fluid[2] < 0.5 * fluid[0], fluid


def test_the_stationary_child_starts_from_the_state_it_is_handed(tmp_path):
    # a fresh run hands its rested state to the stationary child (StationaryProcess.hand_over),
    # so the mount and rest are computed once: the child's t = 0 is the state it was given
    # (here one whose recorded friction is marked, which its own mount would not give), and a
    # child told that none is coming (a main run that ended before t = 0) mounts itself
    from types import SimpleNamespace

    from sealehl.stationary import StationaryProcess

    variant = stationary_variant(_rested("0 s"))
    model = sealehl.build_model(variant)
    state = model.initial_state()
    own = float(state.outputs["friction_force"])
    state.outputs = {**state.outputs, "friction_force": own + 123.0}
    with StationaryProcess(variant, tmp_path / "handed", handover=True) as job:
        job.hand_over(SimpleNamespace(index=0, state=state))
        handed = job.result()
    with StationaryProcess(variant, tmp_path / "none", handover=True) as job:
        job.hand_over(None)
        itself = job.result()
    assert handed.attrs["status"] == itself.attrs["status"] == "completed"
    assert float(handed["friction_force"][0]) == own + 123.0
    assert float(itself["friction_force"][0]) == pytest.approx(own, abs=1e-9)
    # the motion from the handed state is the motion from the child's own: the same steps
    np.testing.assert_allclose(handed["friction_force"][1:], itself["friction_force"][1:],
                               rtol=0, atol=1e-9 * LOAD)
