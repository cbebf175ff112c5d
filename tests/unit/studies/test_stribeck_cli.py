"""``sealehl stribeck`` refuses invalid input with one clear message, exit code 2 and nothing
written (the command's checks come before any model is built). In this process (``main`` with
its exit codes), and once as a separate process."""

from __future__ import annotations

import subprocess
import sys
import warnings
from types import SimpleNamespace

import pytest

import sealehl.cli.stribeck  # noqa: F401  (the command registers itself on the app)
from sealehl.cli import main


def _run(*args, monkeypatch, capsys):
    """``sealehl stribeck ARGS`` through :func:`sealehl.cli.main`: (exit code, stdout, stderr)."""
    monkeypatch.setattr(sys, "argv", ["sealehl", "stribeck", *args])
    monkeypatch.setattr(warnings, "showwarning", warnings.showwarning)  # (main replaces it)
    code = 0
    try:
        main()
    except SystemExit as exc:
        code = exc.code
    out = capsys.readouterr()
    return SimpleNamespace(returncode=code, stdout=out.out, stderr=out.err)


@pytest.mark.parametrize("args, match", [
    (["--speeds", "1e-4-1"], "--speeds '1e-4-1'"),
    (["--speeds", "0:1"], "must be positive"),
    (["--speeds", "-1e-3,1"], "must be positive"),
    (["--speeds", "1e-3:1", "--points", "1"], "--points 1: a speed range needs at least 2"),
    (["--speeds", "0.1"], "at least 2 different speeds"),
    (["--workers", "-2"], "workers = -2"),
    (["--set", "lubricant.kinematic_viscosty=1e-4"], "kinematic_viscosty"),
])
def test_invalid_input_exit_2_one_message_nothing_written(tmp_path, args, match, monkeypatch,
                                                          capsys):
    out = tmp_path / "out"
    proc = _run(*args, "-o", str(out), monkeypatch=monkeypatch, capsys=capsys)
    assert proc.returncode == 2, (proc.stdout, proc.stderr)
    lines = [line for line in proc.stderr.splitlines() if line.strip()]
    assert lines and lines[0].startswith("error: "), proc.stderr
    assert match in proc.stderr and "Traceback" not in proc.stderr
    assert not out.exists()


def test_points_must_be_a_number(tmp_path, monkeypatch, capsys):
    # typer's own check of the option type: a usage error, exit 2
    proc = _run("--points", "many", "-o", str(tmp_path / "out"), monkeypatch=monkeypatch,
                capsys=capsys)
    assert proc.returncode == 2 and "--points" in proc.stderr
    assert not (tmp_path / "out").exists()


def test_the_command_exits_2_as_a_process(tmp_path):
    # the console entry point end to end: exit status 2 and the message on stderr
    code = "import sealehl.cli.stribeck; from sealehl.cli import main; main()"
    proc = subprocess.run([sys.executable, "-c", code, "stribeck", "--speeds", "1:0.1", "-o",
                           str(tmp_path / "out")], capture_output=True, text=True, timeout=300,
                          check=False)
    assert proc.returncode == 2 and proc.stderr.startswith("error: --speeds '1:0.1'")
    assert not (tmp_path / "out").exists()
