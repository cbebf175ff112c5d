"""``sealehl mount``: the static mount in a gland from the command line; impossible glands."""

from __future__ import annotations

import csv
import subprocess
import sys

import numpy as np
import pytest

SEALEHL = [sys.executable, "-c", "from sealehl.cli import main; main()"]


def _run(*args):
    return subprocess.run([*SEALEHL, *args], capture_output=True, text=True, timeout=600,
                          check=False)


@pytest.fixture()
def example(repo):
    return str(repo / "examples" / "rod_seal" / "oring_gland.toml")


def _forces(path):
    with path.open(encoding="utf-8") as f:
        return {r["wall"]: (float(r["axial_force_N"]), float(r["radial_force_N"]))
                for r in csv.DictReader(f)}


def test_mount_writes_the_forces_and_the_rod_pressure(tmp_path, example):
    out = tmp_path / "out"
    proc = _run("mount", example, "-o", str(out))
    assert proc.returncode == 0, proc.stderr
    F = _forces(out / "mount_forces.csv")
    rod, bottom, hoop = F["rod"][1], F["bottom"][1], F["hoop"][1]
    # the example's number (measured 257.30 N; gmsh's mesh may differ by round-off between
    # platforms: 1e-3)
    assert rod == pytest.approx(257.30, rel=1e-3)
    # axisymmetric radial balance: rod + bottom = hoop force (F-bar: 1e-4 of the rod force)
    assert rod + bottom == pytest.approx(hoop, abs=1e-4 * rod)
    p0 = np.loadtxt(out / "mount_pressure.csv", delimiter=",", skiprows=1)
    assert p0[:, 1].max() > 0 and p0[0, 1] == 0 and p0[-1, 1] == 0  # contact inside the film
    assert "interference 0.63 mm" in proc.stdout
    # sealing gland.pressure = 1 MPa: the outlet flank holds the pressure's axial force, and
    # the rod's peak contact pressure rises by about the sealed pressure (Pascal; measured
    # 1.03 MPa; 15 %)
    S = _forces(out / "sealed_forces.csv")
    assert S["outlet_flank"][0] + S["pressure"][0] == pytest.approx(0.0, abs=1e-8 * rod)
    assert S["inlet_flank"] == (0.0, 0.0) and S["anchor"][0] == 0.0
    p1 = np.loadtxt(out / "sealed_pressure.csv", delimiter=",", skiprows=1)
    assert (p1[:, 1].max() - p0[:, 1].max()) / 1e6 == pytest.approx(1.0, abs=0.15)


def test_impossible_gland_exits_2_naming_the_field(tmp_path, example):
    out = tmp_path / "out"
    proc = _run("mount", example, "-o", str(out), "--set", 'gland.depth="4 mm"')
    assert proc.returncode == 2
    assert "gland.depth = 4 mm" in proc.stderr and "not positive" in proc.stderr
    assert "Traceback" not in proc.stderr
    assert not out.exists()  # nothing written
    proc = _run("mount", example, "-o", str(out), "--set", 'gland.width="3 mm"')
    assert proc.returncode == 2
    assert "gland.width = 3 mm: the seal is larger than the groove" in proc.stderr

