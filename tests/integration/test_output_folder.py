"""The output folder of a run: nothing touched by invalid input, an unfinished run not deleted by
a new one (``--restart``), one run at a time (the lock), input files checked on resume,
``--resume`` with the checkpoint folder, an empty ``-o``, SIGTERM like Ctrl-C, one folder check
for every subcommand."""

from __future__ import annotations

import json
import os
import re
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

import sealehl
from sealehl.errors import CaseError, RunInterrupted
from sealehl.outdir import LOCK_FILE, OutputLock

SEALEHL = [sys.executable, "-c", "from sealehl.cli import main; main()"]
FAST = ["geometry.nodes=41", "solver.dt_max=0.25", "solver.dt_initial=0.25"]
FAST_WEDGE = [a for o in FAST for a in ("--set", o)]


def _run(*args, cwd=None):
    return subprocess.run([*SEALEHL, *args], capture_output=True, text=True, cwd=cwd,
                          timeout=300, check=False)


def _tree(folder: Path) -> dict:
    """Every file below ``folder`` with its content (what must not change)."""
    return {str(p.relative_to(folder)): p.read_bytes() if p.is_file() else None
            for p in sorted(folder.rglob("*"))}


def _interrupted_run(out: Path, overrides=(), case="journal_wedge") -> None:
    """A run into ``out`` stopped by Ctrl-C after its second step: its checkpoint stays."""

    def ctrl_c(info):
        if info.index == 1:
            os.kill(os.getpid(), signal.SIGINT)

    with pytest.raises(RunInterrupted):
        sealehl.run(sealehl.load_case(case, [*FAST, *overrides]), out, plots=False,
                    hooks=[ctrl_c])
    assert (out / ".checkpoint" / "checkpoint.pkl").is_file()


def test_invalid_case_changes_nothing_in_the_output_folder(tmp_path):
    out = tmp_path / "out"
    _interrupted_run(out, ["output.compare_stationary=true"])
    before = _tree(out)
    # the size guard (budget.check_work), with a stationary run that must not be started
    proc = _run("run", "journal_wedge", "-o", str(out), "--no-progress", *FAST_WEDGE,
                "--set", "output.compare_stationary=true", "--set", "solver.max_steps=1")
    assert proc.returncode == 2, proc.stderr
    assert "max_steps" in proc.stderr and "Traceback" not in proc.stderr
    assert _tree(out) == before  # the resumable checkpoint is still there, untouched
    with pytest.raises(CaseError, match="max_steps"):
        sealehl.run(sealehl.load_case("journal_wedge", [*FAST, "solver.max_steps=2"]), out,
                    restart=True)  # (not even with restart)
    assert _tree(out) == before
    # a motion table that is missing: found while the model is built, nothing created
    case = tmp_path / "case.toml"
    case.write_text((Path(sealehl.__file__).parent / "data" / "journal_wedge.toml").read_text()
                    .replace('points = [["0 s", "0 m/s"], ["1 s", "0.5 m/s"]]',
                             'kind = "csv"\nfile = "missing.csv"'))
    new = tmp_path / "new" / "out"
    with pytest.raises(CaseError, match="motion.file"):
        sealehl.run(sealehl.load_case(case, [*FAST, "output.compare_stationary=true"]), new)
    assert not (tmp_path / "new").exists()
    assert sealehl.resume(out, plots=False).attrs["status"] == "completed"


def test_folder_check_leaves_no_folder_it_created(tmp_path):
    from sealehl.io.netcdf import check_output_folder

    target = tmp_path / "a" / "b" / "c"
    assert check_output_folder(target) == target
    assert list(tmp_path.iterdir()) == []
    with pytest.raises(CaseError, match="an empty folder name"):
        check_output_folder("")


def test_new_run_into_an_unfinished_run_is_refused_unless_restart(tmp_path):
    out = tmp_path / "out"
    _interrupted_run(out)
    before = _tree(out)
    t = json.loads((out / ".checkpoint" / "checkpoint.json").read_text())["time"]
    proc = _run("run", "journal_wedge", "-o", str(out), "--no-progress", "--no-plots",
                *FAST_WEDGE)
    assert proc.returncode == 2, proc.stderr
    err = proc.stderr
    assert "holds an unfinished run" in err and f"t = {t:.6g} s" in err
    assert "status interrupted" in err and f"sealehl run --resume {out}" in err
    assert "--restart" in err and "Traceback" not in err
    assert _tree(out) == before
    with pytest.raises(CaseError, match="holds an unfinished run"):
        sealehl.run(sealehl.load_case("journal_wedge", FAST), out, plots=False)
    sealehl.run(sealehl.load_case("journal_wedge", FAST), out, plots=False, restart=True)
    assert not (out / ".checkpoint").exists()
    assert sealehl.load_results(out)[0].attrs["status"] == "completed"
    # complete results and no checkpoint: overwritten as before
    ds = sealehl.run(sealehl.load_case("journal_wedge", FAST), out, plots=False)
    assert ds.attrs["status"] == "completed"
    assert sorted(p.name for p in out.iterdir()) == ["results.nc", "timeseries.csv"]


def test_a_locked_output_folder_is_refused(tmp_path):
    out = tmp_path / "out"
    _interrupted_run(out)
    before = _tree(out)
    with OutputLock(out):  # another run holds it
        for args in (["journal_wedge", "-o", str(out), "--restart", *FAST_WEDGE],
                     ["--resume", str(out)]):
            proc = _run("run", *args, "--no-progress", "--no-plots")
            assert proc.returncode == 2, proc.stderr
            assert f"{out}/ is in use by another sealehl run (pid {os.getpid()})" in proc.stderr
        assert {k for k in _tree(out)} == {*before, LOCK_FILE}
    assert _tree(out) == before  # the lock file is removed with the lock

    def inside(info):  # the run holds the lock while it steps
        if not hasattr(inside, "checked"):
            with pytest.raises(CaseError, match="in use by another sealehl run"):
                OutputLock(out).__enter__()
            inside.checked = True

    ds = sealehl.run(resume=out, plots=False, hooks=[inside])
    assert inside.checked and ds.attrs["status"] == "completed"
    assert not (out / LOCK_FILE).exists()
    # a lock file left by a dead process (kill -9) is no lock
    (out / LOCK_FILE).write_text("999999999\n")
    assert sealehl.run(sealehl.load_case("journal_wedge", FAST), out,
                       plots=False).attrs["status"] == "completed"
    assert not (out / LOCK_FILE).exists()


def test_two_runs_at_once_into_one_folder(tmp_path):
    out = tmp_path / "out"
    cmd = [*SEALEHL, "run", "journal_wedge", "-o", str(out), "--no-progress", "--no-plots",
           "--set", "geometry.nodes=41", "--set", "solver.dt_max=0.002",
           "--set", "solver.dt_initial=0.002", "--set", "output.compare_stationary=true"]
    # (500 steps: the first run must outlast the second's start, imports and checks included,
    # on a loaded machine)
    first = subprocess.Popen(cmd, stderr=subprocess.PIPE, text=True)
    try:
        deadline = time.monotonic() + 60
        while not (out / ".checkpoint" / "stationary" / "stderr.txt").exists():
            assert first.poll() is None and time.monotonic() < deadline
            time.sleep(0.02)
        second = subprocess.run(cmd, capture_output=True, text=True, timeout=120, check=False)
        assert second.returncode == 2, second.stderr
        assert f"is in use by another sealehl run (pid {first.pid})" in second.stderr
        err = first.communicate(timeout=300)[1]
    finally:
        if first.poll() is None:
            first.kill()
            first.communicate()
    assert first.returncode == 0, err
    assert not (out / ".checkpoint").exists() and not (out / LOCK_FILE).exists()
    assert sealehl.load_results(out)[0].attrs["stationary_status"] == "completed"


def _motion_case(folder: Path) -> Path:
    (folder / "v.csv").write_text("t, v\n0, 0\n1, 0.5\n")
    case = folder / "case.toml"
    case.write_text((Path(sealehl.__file__).parent / "data" / "journal_wedge.toml").read_text()
                    .replace('points = [["0 s", "0 m/s"], ["1 s", "0.5 m/s"]]',
                             'kind = "csv"\nfile = "v.csv"'))
    return case


def test_resume_refuses_an_input_file_that_changed_or_vanished(tmp_path):
    case = _motion_case(tmp_path)
    out = tmp_path / "out"
    _interrupted_run(out, case=str(case))
    before = _tree(out)
    motion = tmp_path / "v.csv"
    motion.write_text("t, v\n0, 0\n1, 0.6\n")
    proc = _run("run", "--resume", str(out), "--no-progress", "--no-plots")
    assert proc.returncode == 2, proc.stderr
    assert f"motion.file = {str(motion)!r} changed since the run started" in proc.stderr
    motion.unlink()
    with pytest.raises(CaseError, match=r"motion.file = .*v.csv' is gone"):
        sealehl.resume(out)
    assert _tree(out) == before
    motion.write_text("t, v\n0, 0\n1, 0.5\n")  # the same content again: resumable
    assert sealehl.resume(out, plots=False).attrs["status"] == "completed"


def test_resume_names_the_output_folder_and_empty_out_is_refused(tmp_path):
    out = tmp_path / "X"
    _interrupted_run(out)
    proc = _run("run", "--resume", str(out / ".checkpoint"), "-o", str(out), "--no-progress",
                "--no-plots")
    assert proc.returncode == 0, proc.stderr
    assert re.fullmatch(rf"results written to {re.escape(str(out))}/ \(wall time [\d.]+ s, \d+ "
                        r"steps\)", proc.stdout.strip()), proc.stdout
    _interrupted_run(out)
    proc = _run("run", "--resume", str(out / ".checkpoint") + "/", "--no-progress",
                "--no-plots")
    assert proc.returncode == 0 and proc.stdout.startswith(f"results written to {out}/ (wall time")
    proc = _run("run", "--resume", str(out), "-o", str(tmp_path / "other"), "--no-progress")
    assert proc.returncode == 2 and "names another folder" in proc.stderr
    cwd = tmp_path / "cwd"
    cwd.mkdir()
    proc = _run("run", "journal_wedge", "-o", "", "--no-progress", *FAST_WEDGE, cwd=cwd)
    assert proc.returncode == 2 and "an empty folder name" in proc.stderr, proc.stderr
    assert list(cwd.iterdir()) == []
    with pytest.raises(CaseError, match="an empty folder name"):
        sealehl.run(sealehl.load_case("journal_wedge", FAST), "")


@pytest.mark.skipif(os.name != "posix", reason="SIGTERM")
def test_sigterm_is_handled_like_ctrl_c(tmp_path):
    out = tmp_path / "out"
    proc = subprocess.Popen(
        [*SEALEHL, "run", "journal_wedge", "-o", str(out), "--no-progress", "--no-plots",
         "--set", "geometry.nodes=41", "--set", "solver.dt_max=0.004",
         "--set", "solver.dt_initial=0.004", "--set", "output.checkpoint_interval=0.2"],
        stderr=subprocess.PIPE, text=True)
    info = out / ".checkpoint" / "checkpoint.json"
    try:
        deadline = time.monotonic() + 120
        while not info.is_file():
            assert proc.poll() is None and time.monotonic() < deadline, proc.communicate()[1]
            time.sleep(0.05)
        proc.send_signal(signal.SIGTERM)
        err = proc.communicate(timeout=120)[1]
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.communicate()
    assert proc.returncode == 143, err
    lines = err.strip().splitlines()
    assert len(lines) == 1 and "interrupted by SIGTERM at t =" in lines[0], err
    assert f"sealehl run --resume {out}" in lines[0]
    ds, _ = sealehl.load_results(out)
    assert ds.attrs["status"] == "interrupted"
    assert json.loads(info.read_text())["status"] == "interrupted"
    assert not (out / LOCK_FILE).exists()


@pytest.mark.skipif(os.name != "posix", reason="SIGTERM")
def test_sigterm_is_passed_on_to_the_stationary_run(tmp_path, monkeypatch):
    from sealehl.interrupts import INTERRUPTS
    from sealehl.stationary import StationaryProcess

    case = sealehl.load_case("journal_wedge", ["geometry.nodes=41", "solver.dt_max=0.001",
                                               "solver.dt_initial=0.001"])
    monkeypatch.setattr(INTERRUPTS, "signum", signal.SIGTERM)  # what the parent got
    with StationaryProcess(case, tmp_path / "stationary") as job:
        deadline = time.monotonic() + 60
        while job.progress() is None:
            assert job._proc.poll() is None and time.monotonic() < deadline
            time.sleep(0.02)
        partial = job.interrupt()
        assert job._proc.returncode == 143
    assert partial.attrs["status"] == "interrupted" and float(partial["time"][-1]) < 1.0


def test_sigterm_in_python_raises_run_interrupted(tmp_path):
    def term(info):
        if info.index == 1:
            os.kill(os.getpid(), signal.SIGTERM)

    with pytest.raises(RunInterrupted, match="interrupted by SIGTERM at t =") as stop:
        sealehl.run(sealehl.load_case("journal_wedge", FAST), tmp_path / "out", plots=False,
                    hooks=[term])
    assert stop.value.signum == signal.SIGTERM
    assert signal.getsignal(signal.SIGTERM) is signal.SIG_DFL  # restored after the run
    assert sealehl.resume(tmp_path / "out", plots=False).attrs["status"] == "completed"


def test_one_folder_check_for_every_subcommand(tmp_path):
    from sealehl import outdir
    from sealehl.io import netcdf

    a_file = tmp_path / "a_file"
    a_file.write_text("")
    for check, label in ((netcdf.check_output_folder, "output folder"),
                         (outdir.check_output_folder, "output folder")):
        with pytest.raises(CaseError, match=f"{label} '{a_file}': exists and is not a folder"):
            check(a_file)
    with pytest.raises(CaseError, match=r"-o/--out '.*a_file/x': cannot write there"):
        outdir.check_output_folder(a_file / "x", "-o/--out")
    assert not Path(sealehl.__file__).parent.joinpath("cli", "_output.py").exists()
    proc = _run("run", "journal_wedge", "-o", str(a_file), "--no-progress")
    assert proc.returncode == 2 and "exists and is not a folder" in proc.stderr


def test_a_case_error_found_while_the_model_is_built_leaves_nothing(tmp_path):
    # the stationary run starts before the main model is built (it is the longer path); an
    # error found in that build (here: the contact-area friction law on a smooth rod) must
    # still leave no folder, no checkpoint and no child behind
    case = sealehl.load_case("test_rig", [
        'rod={roughness="smooth"}', 'friction.model="contact-area"',
        'friction.shear_strength="1 MPa"', "motion.points=[[0, 0], [0.01, 0.0003]]",
        "output.frames=0", "output.snapshots=[]", "output.compare_stationary=true"])
    out = tmp_path / "new" / "out"
    with pytest.raises(CaseError, match="contact-area"):
        sealehl.run(case, out)
    assert not (tmp_path / "new").exists()
    if sys.platform.startswith("linux"):  # (no process names the folder: the child is gone)
        from test_interrupt_resume import _processes_naming

        assert _processes_naming(str(tmp_path)) == []
