"""The coupled run of an O-ring in its gland (docs/gland.md, "The coupled run"): the mount by
interference and the sealed pressure with the film and the rod's rough contact, against the
static mount of the same case; the coupled Jacobian with the groove walls, the sealed pressure
and the anchor's spring against finite differences; a stroke cycle from the CLI with its
per-cycle and air-side oil balances; the refusal of a gland run without a sealed pressure."""

from __future__ import annotations

import subprocess
import sys
from functools import cache

import numpy as np
import pytest

from sealehl.io.netcdf import load_results

SEALEHL = [sys.executable, "-c", "from sealehl.cli import main; main()"]

# the strokes example on a coarse mesh (0.1 mm film cells, 0.45 mm elsewhere: 320 nodes), 0.2
# MPa in 4 steps (with the film in, this coarse mesh's pressure ramp stalls near 0.29 MPa),
# one cycle of 1 mm strokes at 0.1 m/s
COARSE = ['geometry.contact_element_size="0.1 mm"', 'geometry.element_size="0.45 mm"',
          "geometry.growth=0.3", 'gland.pressure="0.2 MPa"', "gland.pressure_steps=4",
          "load.mount_steps=6", "output.snapshots=[]",
          ('motion={kind="stroke", stroke="1 mm", speed="0.1 m/s", ramp_time="2 ms", cycles=1, '
          'dwell_time="1 ms"}')]


@pytest.fixture()
def example(repo):
    return str(repo / "examples" / "rod_seal" / "oring_strokes.toml")


@cache
def _coupled_and_static(path: str):
    import sealehl
    from sealehl.build import build_model

    case = sealehl.load_case(path, COARSE)
    model = build_model(case)
    model.initial_state()
    return model, sealehl.mount_case(case)


def test_mount_and_sealed_pressure_agree_with_the_static_mount(repo):
    """Mounted, the coupled model's rod and groove-bottom forces are the static mount's to
    1e-3 (measured 6e-4: the rod's rough contact law in place of the static hard wall, the
    seal a few 0.1 um further off); the anchor's spring carries only the film's shear
    (measured 3e-5 N) and the dry film nothing. Sealing 0.2 MPa, the walls agree to a few %
    (measured: outlet flank 2.4 %, bottom 1.0 %; the rod's total radial force, asperity +
    film, 2.9 % above the static contact force): the rod's Coulomb friction holds part of the
    axial force (4.6 N), and the film carries the sealed pressure on its zone as a radial
    traction only (the lubrication approximation: the axial force of the pressure on the film
    zone's steep free arc is missing, and the film's pressure there adds to the rod's force)."""
    model, (mounted, sealed) = _coupled_and_static(
        str(repo / "examples" / "rod_seal" / "oring_strokes.toml"))
    m = model.mounted_state
    F = model.wall_forces(m)
    rod = m.outputs["normal_force_solid"] + m.outputs["normal_force_fluid"] + F["rod"][1]
    assert rod == pytest.approx(mounted.rod_force, rel=1e-3)
    assert F["bottom"][1] == pytest.approx(mounted.wall_forces["bottom"][1], rel=1e-3)
    assert abs(model.anchor_force(m)) < 1e-6 * mounted.rod_force
    assert m.outputs["normal_force_fluid"] == 0.0
    s = model.sealed_state
    Fs, Ss = model.wall_forces(s), sealed.mounted.wall_forces
    assert Fs["inlet_flank"] == (0.0, 0.0) and Fs["outlet_flank"][0] < 0.0
    assert Fs["outlet_flank"][0] == pytest.approx(Ss["outlet_flank"][0], rel=5e-2)
    assert Fs["bottom"][1] == pytest.approx(Ss["bottom"][1], rel=3e-2)
    rod = s.outputs["normal_force_solid"] + s.outputs["normal_force_fluid"] + Fs["rod"][1]
    assert rod == pytest.approx(sealed.mounted.rod_force, rel=5e-2)


def test_coupled_jacobian_with_walls_pressure_and_anchor_against_finite_differences(repo):
    """The gland's blocks of the coupled Jacobian (elements, the groove walls, the follower
    pressure on the wetted edges, the anchor's spring, as assembled into the coupled pattern)
    against central differences of the coupled residual at the sealed state, along random
    directions of the solid unknowns off the film zone, on those rows: 1e-7 relative
    (measured 1e-9 to 7e-9; the differences' round-off). The film zone's rows hold the rod's
    contact and the film, the rig's blocks, tested with the interface; at this state the
    stages' clamp film has its kink max(p, p_cav) there, where differences err by O(d)."""
    model, _ = _coupled_and_static(str(repo / "examples" / "rod_seal" / "oring_strokes.toml"))
    s = model.sealed_state
    rng = np.random.default_rng(0)
    Z = model.unknowns(s)
    off_film = np.zeros(len(Z), bool)
    off_film[: model.n_eq] = True
    eqs = model.dofmap.node_eqs(model.film_nodes).ravel()
    off_film[eqs[eqs >= 0]] = False
    scale = model._increment_scale(0.0)
    for anchored in (True, False):
        model.anchored = anchored
        loads = model._loads(1.0, 0.0)

        def res(z, loads=loads):
            return model._system(z, s, 1e-3, loads, model.stage_interface, 0.0, None)

        J = res(Z)[1]()
        for _ in range(3):
            d = rng.standard_normal(len(Z)) * scale * 1e-5 * off_film
            fd = (res(Z + d)[0] - res(Z - d)[0]) / 2.0
            jd = J @ d
            err = np.linalg.norm((fd - jd)[off_film])
            assert err <= 1e-7 * np.linalg.norm(jd[off_film]), (anchored, err)
    model.anchored = False


def test_a_stroke_cycle_in_the_gland_from_the_cli(tmp_path, example):
    """One cycle out and in at 0.1 m/s, the air side starved (film.outlet_supply = "rod"):
    the per-cycle balance volume_from_pressure_side - leakage - stored_volume_change = 0 to
    the Newton tolerance (measured 1e-21 m^3 against 4e-9 m^3 carried: 1e-6 of it here, as
    for the rig), the air side's oil changes by exactly the air-side outflow (measured 2e-24
    m^3; 1e-12 of the carried volume), the ring rolls with the rod, and the film profiles at
    the snapshots are written."""
    out = tmp_path / "out"
    args = [*SEALEHL, "run", example, "-o", str(out), "--no-progress"]
    for s in [*COARSE[:-2], 'output.snapshots=["6 ms", "19 ms"]', COARSE[-1],
              'film.outlet_supply="rod"']:
        args += ["--set", s]
    proc = subprocess.run(args, capture_output=True, text=True, timeout=900, check=False)
    assert proc.returncode == 0, proc.stderr
    ds, _ = load_results(out / "results.nc")
    assert ds.sizes["cycle"] == 1 and list(ds["stroke"].values) == ["out", "in"]
    carried = float(np.max(np.abs(ds["volume_carried_out"])))
    assert carried > 0.0
    bal = ds["volume_from_pressure_side"] - ds["leakage"] - ds["stored_volume_change"]
    assert float(np.max(np.abs(bal))) < 1e-6 * carried
    outside = ds["air_side_oil"].values
    np.testing.assert_allclose(outside - outside[0], ds["leaked_volume"].values, rtol=0,
                               atol=1e-12 * carried)
    # the O-ring rolls with the rod in its frictionless groove (docs/gland.md): the contact
    # sticks, its mean velocity the rod's at full speed (measured 0.997 out, 0.998 in; 2 %),
    # and the friction is what holds the ring against the sealed pressure's torque, +x in both
    # strokes (measured 6.3 N out, 6.0 N in), not a sliding friction opposing the rod
    v, u = ds["rod_velocity"].values, ds["seal_velocity"].values
    for direction in (1.0, -1.0):
        full = np.isclose(v, 0.1 * direction)
        assert np.mean(u[full] / v[full]) == pytest.approx(1.0, abs=0.02)
    assert np.all(ds["stroke_friction_mean"] > 0)
    assert ds.sizes["snapshot"] == 2
    for name in ("cycles.png", "profiles.png", "timeseries.csv"):
        assert (out / name).is_file()


def test_a_gland_run_without_sealed_pressure_is_refused(tmp_path, repo):
    example = str(repo / "examples" / "rod_seal" / "oring_gland.toml")
    proc = subprocess.run([*SEALEHL, "run", example, "-o", str(tmp_path / "out"),
                           "--no-progress", "--set", "gland.pressure=0"],
                          capture_output=True, text=True, timeout=600, check=False)
    assert proc.returncode == 2
    assert "gland.pressure = 0 Pa" in proc.stderr and "sealehl mount" in proc.stderr
    assert "Traceback" not in proc.stderr and not (tmp_path / "out").exists()
