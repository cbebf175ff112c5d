"""Interruption and resume: checkpoints, `sealehl run --resume`, Ctrl-C, kills, unwritable output.

A run killed halfway (SIGKILL) and resumed from its checkpoint gives results equal to the last bit
to an uninterrupted run's; Ctrl-C keeps the steps computed so far; a killed parent leaves no
process and no temporary folder; an output folder that cannot be written is refused before the
run; outputs that cannot be written at the end are kept in the checkpoint.
"""

from __future__ import annotations

import errno
import json
import os
import signal
import subprocess
import sys
import time

import numpy as np
import pytest

import sealehl
from sealehl.errors import ConvergenceError, OutputError, RunInterrupted
from sealehl.solver.stepping import StepControl, run_steps

SEALEHL = [sys.executable, "-c", "from sealehl.cli import main; main()"]

# the rigid-pad wedge on 41 nodes, 250 steps of 4 ms, with its stationary comparison run
WEDGE = ["geometry.nodes=41", "solver.dt_max=0.004", "solver.dt_initial=0.004",
         "output.compare_stationary=true", "output.checkpoint_interval=0.2"]
# the test rig on a coarse mesh over the first 0.1 s (stick, breakaway), no stationary run
SMALL_RIG = ['geometry.contact_element_size="0.25 mm"', 'geometry.element_size="1 mm"',
             "geometry.contact_layers=2", "motion.points=[[0, 0], [0.1, 0.005]]",
             "output.frames=2", "output.snapshots=[0.05, 0.1]",
             "output.compare_stationary=false", "output.checkpoint_interval=0"]


def _sets(overrides):
    return [a for o in overrides for a in ("--set", o)]


def assert_same_results(a, b):
    """Every variable of ``results.nc`` (and of its stationary group) equal to the last bit."""
    (ds_a, st_a), (ds_b, st_b) = sealehl.load_results(a), sealehl.load_results(b)
    for x, y in ((ds_a, ds_b), (st_a, st_b)):
        assert (x is None) == (y is None)
        if x is None:
            continue
        assert set(x.variables) == set(y.variables)
        for name in x.variables:
            assert np.array_equal(x[name].values, y[name].values, equal_nan=True), name
        assert x.attrs["status"] == y.attrs["status"] == "completed"


def _read(path: str, binary: bool = False):
    with open(path, "rb" if binary else "r") as f:
        return f.read()


def _children(pid: int) -> list[int]:
    kids = []
    for entry in os.listdir("/proc"):
        if entry.isdigit():
            try:
                stat = _read(f"/proc/{entry}/stat")
            except OSError:
                continue
            if int(stat.rsplit(")", 1)[1].split()[1]) == pid:
                kids.append(int(entry))
    return kids


def _alive(pid: int) -> bool:
    """Whether a process exists and is not a zombie (an orphan's zombie is dead)."""
    try:
        return _read(f"/proc/{pid}/stat").rsplit(")", 1)[1].split()[0] != "Z"
    except OSError:
        return False


def _processes_naming(text: str) -> list[int]:
    found = []
    for entry in os.listdir("/proc"):
        if entry.isdigit() and int(entry) != os.getpid():
            try:
                cmd = _read(f"/proc/{entry}/cmdline", True).decode(errors="replace")
            except OSError:
                continue
            if text in cmd and _alive(int(entry)):
                found.append(int(entry))
    return found


def _wait_for_checkpoint(out, proc, t_min: float, timeout: float = 120.0,
                         child_done_by: float | None = None) -> dict:
    """The checkpoint's position once it has passed t_min (the run still going); with
    ``child_done_by``, any checkpoint once the stationary child has passed that time."""
    info = out / ".checkpoint" / "checkpoint.json"
    child = out / ".checkpoint" / "stationary" / "progress.txt"
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        if child_done_by is not None:
            try:
                if float(child.read_text().split()[0]) >= child_done_by:
                    t_min = 0.0
            except (OSError, ValueError, IndexError):
                pass
        assert proc.poll() is None, proc.communicate()[1]
        try:
            pos = json.loads(info.read_text())
            if pos["time"] >= t_min:
                return pos
        except (OSError, ValueError):
            pass
        time.sleep(0.05)
    raise AssertionError("no checkpoint in time")


@pytest.fixture(scope="module")
def wedge_reference(tmp_path_factory):
    out = tmp_path_factory.mktemp("reference") / "out"
    ds = sealehl.run(sealehl.load_case("journal_wedge", WEDGE), out, plots=False)
    assert ds.attrs["status"] == "completed" and ds.attrs["stationary_status"] == "completed"
    assert not (out / ".checkpoint").exists()  # removed once the outputs are written
    return out


@pytest.mark.skipif(not sys.platform.startswith("linux"), reason="reads /proc")
def test_sigkill_halfway_leaves_no_process_and_resume_is_bit_identical(tmp_path, wedge_reference):
    out = tmp_path / "out"
    proc = subprocess.Popen([*SEALEHL, "run", "journal_wedge", "-o", str(out), "--no-progress",
                             "--no-plots", *_sets(WEDGE)], stderr=subprocess.PIPE, text=True)
    try:
        # halfway: the run's checkpoint past 0.3 s, or sooner should the stationary child (a
        # race on a loaded machine) be near its end: the child must still run when killed
        pos = _wait_for_checkpoint(out, proc, 0.3, child_done_by=0.7)
        kids = _children(proc.pid)
        assert kids, "the stationary run's process"
        for kid in kids:  # its files are in the run's checkpoint folder, not in a temp folder
            cmd = _read(f"/proc/{kid}/cmdline", True).decode()
            assert str(out / ".checkpoint" / "stationary") in cmd
        proc.kill()
    finally:
        if proc.poll() is None:
            proc.kill()
        proc.communicate()
    assert pos["time"] < 1.0 and pos["status"] == "running"
    deadline = time.monotonic() + 10.0
    while any(_alive(k) for k in kids) and time.monotonic() < deadline:
        time.sleep(0.1)
    assert not any(_alive(k) for k in kids), "the stationary child outlived its parent"
    assert _processes_naming(str(out)) == []  # no process of the run survives
    assert not (out / "results.nc").exists()
    assert list(out.glob(".sealehl-*")) == []
    assert (out / ".checkpoint" / "checkpoint.pkl").is_file()

    proc = subprocess.run([*SEALEHL, "run", "--resume", str(out), "--no-progress", "--no-plots"],
                          capture_output=True, text=True, timeout=600, check=False)
    assert proc.returncode == 0, proc.stderr
    assert_same_results(out, wedge_reference)
    assert not (out / ".checkpoint").exists()


def test_sigint_keeps_the_steps_so_far_and_says_how_to_resume(tmp_path):
    out = tmp_path / "out"
    overrides = [o for o in WEDGE if "compare_stationary" not in o]
    proc = subprocess.Popen([*SEALEHL, "run", "journal_wedge", "-o", str(out), "--no-progress",
                             "--no-plots", *_sets(overrides)], stderr=subprocess.PIPE, text=True)
    try:
        pos = _wait_for_checkpoint(out, proc, 0.2)
        proc.send_signal(signal.SIGINT)
        err = proc.communicate(timeout=120)[1]
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.communicate()
    assert proc.returncode == 130, err
    assert "Traceback" not in err
    lines = err.strip().splitlines()
    assert len(lines) == 1 and "interrupted at t =" in lines[0], err
    assert f"sealehl run --resume {out}" in lines[0]
    ds, _ = sealehl.load_results(out)
    assert ds.attrs["status"] == "interrupted"
    t = ds["time"].values
    assert pos["time"] <= t[-1] < 1.0 and len(t) == int(ds["time"].size)
    assert np.all(np.diff(t) > 0)  # every step once
    ckpt = json.loads((out / ".checkpoint" / "checkpoint.json").read_text())
    assert ckpt["status"] == "interrupted" and ckpt["time"] == t[-1]


def test_coupled_model_resumed_after_ctrl_c_is_bit_identical(tmp_path):
    # the seal model's state (solid, velocities and accelerations of the WBZ-alpha method, the
    # Prony history, the stick state of the Coulomb friction, the film) goes through the
    # checkpoint: the resumed run takes the same steps to the last bit
    case = sealehl.load_case("test_rig", SMALL_RIG)
    ref = tmp_path / "reference"
    sealehl.run(case, ref, plots=False)

    def ctrl_c(info):
        if info.index == 12:
            os.kill(os.getpid(), signal.SIGINT)  # held back until the step is recorded

    out = tmp_path / "out"
    with pytest.raises(RunInterrupted) as stop:
        sealehl.run(case, out, plots=False, hooks=[ctrl_c])
    assert "interrupted at t =" in stop.value.message
    part, _ = sealehl.load_results(out)
    assert part.attrs["status"] == "interrupted" and part.sizes["time"] == 13
    ds = sealehl.resume(out, plots=False)
    assert ds.attrs["status"] == "completed"
    assert_same_results(out, ref)
    assert sorted(p.name for p in (out / "vtu").iterdir()) == sorted(
        p.name for p in (ref / "vtu").iterdir())


def test_unwritable_output_folder_is_refused_before_the_run(tmp_path):
    a_file = tmp_path / "a_file"
    a_file.write_text("not a folder")
    for target in (a_file, a_file / "out"):
        t0 = time.monotonic()
        proc = subprocess.run([*SEALEHL, "run", "journal_wedge", "-o", str(target),
                               "--no-progress"], capture_output=True, text=True, timeout=120,
                              check=False)
        assert proc.returncode == 2, proc.stderr
        assert f"output folder {str(target)!r}" in proc.stderr and "Traceback" not in proc.stderr
        assert time.monotonic() - t0 < 60
    if os.geteuid() != 0:  # (root writes into read-only folders)
        ro = tmp_path / "read_only"
        ro.mkdir()
        ro.chmod(0o500)
        try:
            with pytest.raises(sealehl.CaseError, match="cannot write there"):
                sealehl.run("journal_wedge", ro, overrides=["geometry.nodes=41"])
        finally:
            ro.chmod(0o700)


def test_failed_write_keeps_the_run_and_resume_writes_it(tmp_path, monkeypatch):
    from sealehl import simulation

    out = tmp_path / "out"
    out.mkdir()
    stale = [out / ".sealehl-999999999-x1", out / ".sealehl-old"]  # dead writers' folders
    for folder in stale:
        (folder / "vtu").mkdir(parents=True)
        (folder / "results.nc").write_text("half")
    live = out / f".sealehl-{os.getpid()}-busy"  # a live process's: left alone
    live.mkdir()
    computed = []

    def disk_full(ds, *args, **kwargs):
        computed.append(ds)
        raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC))

    monkeypatch.setattr(simulation, "write_results", disk_full)
    case = sealehl.load_case("journal_wedge", ["geometry.nodes=41", "solver.dt_max=0.05",
                                               "solver.dt_initial=0.05"])
    with pytest.raises(OutputError, match="No space left on device") as err:
        sealehl.run(case, out, plots=False)
    assert f"sealehl run --resume {out}" in str(err.value)
    assert [p.exists() for p in stale] == [False, False]  # removed before the run
    assert live.exists()
    assert json.loads((out / ".checkpoint" / "checkpoint.json").read_text())["status"] == \
        "completed"
    monkeypatch.undo()
    ds = sealehl.resume(out, plots=False)  # writes without stepping again
    (written, _), expected = sealehl.load_results(out), computed[0]
    for name in expected.variables:
        assert np.array_equal(written[name].values, expected[name].values, equal_nan=True)
    assert ds.attrs["status"] == "completed" and not (out / ".checkpoint").exists()
    live.rmdir()


class _Model:
    """A model whose step count and Newton iterations depend on the state and times only."""

    def initial_state(self):
        return (0.0, 0)

    def step(self, state, t_old, t_new):
        if t_new - t_old > 0.03 and int(t_new * 1e4) % 3 == 0:
            raise ConvergenceError("too big")
        return (state[0] + (t_new - t_old) * np.sin(t_new), state[1] + 1), 2 + int(t_new * 7) % 5


def test_run_steps_resumed_from_any_step_takes_the_same_steps():
    control = StepControl(1e-3, 0.05, 1e-6)
    full = list(run_steps(_Model(), 1.0, control, landmarks=[0.3, 0.31], output_times=[0.5]))
    for k in (0, 7, len(full) // 2, len(full) - 2):
        again = list(run_steps(_Model(), 1.0, control, landmarks=[0.3, 0.31], output_times=[0.5],
                               start=(full[k].state, full[k].stepper)))
        assert [(s.index, s.time, s.dt, s.iterations, s.state, s.is_output_time)
                for s in again] == [(s.index, s.time, s.dt, s.iterations, s.state,
                                     s.is_output_time) for s in full[k + 1:]]


def test_a_checkpoint_of_another_version_names_the_way_out(tmp_path):
    # a checkpoint whose pickle names a class that has moved since (the seal state lived in
    # sealehl.coupled before the layout of issue 12): one clear CaseError, no traceback
    from sealehl.checkpoint import FILE, FOLDER, read_checkpoint

    folder = tmp_path / "out" / FOLDER
    folder.mkdir(parents=True)
    (folder / FILE).write_bytes(b"csealehl.coupled\nSealState\n.")  # pickle: a global, stop
    with pytest.raises(sealehl.CaseError, match=r"written by another sealehl version or layout.*--restart"):
        read_checkpoint(tmp_path / "out")
