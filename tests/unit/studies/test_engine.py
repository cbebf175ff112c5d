"""The point runner without a cluster: keys, stored points reused as they are (no cluster is
started for a sweep whose points are all stored), the checks of its arguments."""

from __future__ import annotations

import os

import numpy as np
import pytest
import xarray as xr

import sealehl
from sealehl.errors import CaseError
from sealehl.studies import engine
from sealehl.studies.engine import (
    check_workers,
    compute_name,
    make_point,
    outcomes_summary,
    point_path,
    run_points,
)


@pytest.fixture
def points():
    return [make_point(sealehl.load_case("journal_wedge", [f"geometry.nodes={n}"]),
                       {"geometry.nodes": float(n)}) for n in (41, 61)]


def _store(folder, key, **attrs):
    path = point_path(folder, key)
    path.parent.mkdir(parents=True, exist_ok=True)
    xr.Dataset({"f": ("time", np.arange(3.0))}, attrs=attrs).to_netcdf(path, engine="h5netcdf")
    return path


def test_stored_points_are_reused_without_starting_a_cluster(tmp_path, points, monkeypatch):
    def no_cluster(*args):
        raise AssertionError("a cluster was started for points that are all stored")

    monkeypatch.setattr(engine, "_client", no_cluster)
    a = _store(tmp_path, points[0].key, status="completed")
    b = _store(tmp_path, points[1].key, status="failed", failure="Newton did not converge")
    # a writer killed mid-write left its temporary file (a process id that is not running)
    dead = point_path(tmp_path, points[1].key).with_name(f".{points[1].key}.nc.{2**22 + 7}.tmp")
    dead.write_bytes(b"half")
    mine = point_path(tmp_path, points[1].key).with_name(f".{points[1].key}.nc.{os.getpid()}.tmp")
    mine.write_bytes(b"being written")
    out = run_points(points, tmp_path, progress=False)
    assert [(o.status, o.path, o.message, o.reused) for o in out] == [
        ("completed", a, None, True), ("failed", b, "Newton did not converge", True)]
    assert not dead.exists() and mine.exists()  # (a live writer's file is left alone)
    assert outcomes_summary(out) == "2 points: 1 completed, 1 failed; 2 reused from an earlier run"


def test_the_same_case_twice_is_one_point(tmp_path, points, monkeypatch):
    monkeypatch.setattr(engine, "_client", None)  # (never called: both stored)
    _store(tmp_path, points[0].key, status="completed")
    out = run_points([points[0], points[0]], tmp_path, progress=False)
    assert out[0] == out[1] and out[0].reused


@pytest.mark.parametrize(("workers", "scheduler", "message"), [
    (0, None, r"workers = 0: must be a whole number of 1 or more"),
    (True, None, r"workers = True"),
    (2, "tcp://127.0.0.1:8786", r"workers = 2: the workers of scheduler .* are its own"),
])
def test_bad_worker_counts_are_refused(workers, scheduler, message):
    with pytest.raises(CaseError, match=message):
        check_workers(workers, scheduler)


def test_a_compute_must_be_sendable_by_name():
    assert compute_name(None) == "sealehl.simulation.simulate"
    assert compute_name(sealehl.stationary_variant) == "sealehl.stationary.stationary_variant"
    with pytest.raises(CaseError, match="must be a module-level function"):
        compute_name(lambda case: case)


def test_a_point_needs_a_validated_case():
    with pytest.raises(CaseError, match="expected a validated sealehl Case"):
        make_point({"geometry": {}}, {})


def test_a_scheduler_that_cannot_be_reached_is_one_message_and_writes_nothing(
        tmp_path, points, monkeypatch):
    monkeypatch.setattr(engine, "SCHEDULER_TIMEOUT", "1s")  # (nothing listens on port 1)
    with pytest.raises(CaseError, match=r"scheduler 'tcp://127.0.0.1:1': cannot connect"):
        run_points(points, tmp_path / "out", scheduler="tcp://127.0.0.1:1", progress=False)
    assert not (tmp_path / "out").exists()
