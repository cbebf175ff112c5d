"""Fuzzing the input files a case or a command names (issue 11, items 2 and 5).

Malformed files — random bytes, UTF-16/Latin-1 text, NUL bytes, ragged rows, extra headers,
text/NaN/inf/1e±300 cells, one row, duplicate/decreasing times, constant profiles, corrupt .msh
— are generated with hypothesis and fed through the entry points a user hits:
``sealehl.case.load_case`` of a small case file naming the file plus the object built from it
(``motion_for_case``, ``contact_table_for_case``, ``mesh_for_case``), and ``sealehl material
fit`` / ``fit-prony`` through ``sealehl.cli.main`` with ``sys.argv`` patched.

Allowed outcomes: a CaseError (exit 2) naming the field, option or file, or success with finite
results (exit 0 with finite JSON). Never a traceback, a hang (30 s per example) or a non-finite
result reported as success. The counts per outcome are printed.

Below them: one regression test per crash of the issue.
"""

from __future__ import annotations

import contextlib
import io
import json
import math
import os
import signal
import sys
from collections import Counter
from pathlib import Path

import numpy as np
import pytest
import tomli_w
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from sealehl.case import load_case
from sealehl.errors import CaseError

HANG_SECONDS = 30
GOOD = {"case error", "ok"}
CODECS = ("utf-8", "utf-8-sig", "utf-16", "utf-16-le", "latin-1", "nul", "binary-prefix",
          "random-bytes")

SLIDER = {"geometry": {"kind": "slider", "h_inlet": "50 um", "h_outlet": "10 um"},
          "lubricant": {"kinematic_viscosity": "137 mm^2/s"}}


# ------------------------------------------------------------------------------- strategies

WILD = st.sampled_from(["nan", "NaN", "inf", "-inf", "Infinity", "1e300", "-1e300", "1e-300",
                        "1e400", "-1e400", "", "x", "1,5", "0x10", "1e", "--1", "None", "µm",
                        "\u00a0", "1_0", "0", "-0", "1e-15", "5e-324"])


def _fmt(x: float) -> str:
    return repr(float(x))


@st.composite
def mutated_text(draw, header: list[str] | None, rows: list[list[str]],
                 clean: bool = False) -> bytes:
    """A table (header, rows of cells) with random damage (none when ``clean``), encoded in a
    random way."""
    rows = [list(r) for r in rows]
    header = list(header) if header is not None else None
    if clean:
        return "\n".join(([",".join(header)] if header else []) + [",".join(r) for r in rows]
                         ).encode()
    for _ in range(draw(st.sampled_from([0, 0, 0, 1, 1, 2, 3]))):
        op = draw(st.sampled_from(["cell", "ragged", "extra", "dup", "reverse", "truncate",
                                   "drop-header", "second-header", "comment", "blank",
                                   "header-typo"]))
        if op == "cell" and rows:
            r = draw(st.integers(0, len(rows) - 1))
            if rows[r]:
                rows[r][draw(st.integers(0, len(rows[r]) - 1))] = draw(WILD)
        elif op == "ragged" and rows:
            r = draw(st.integers(0, len(rows) - 1))
            rows[r] = rows[r][: draw(st.integers(0, max(len(rows[r]) - 1, 0)))]
        elif op == "extra" and rows:
            rows[draw(st.integers(0, len(rows) - 1))].append(draw(WILD))
        elif op == "dup" and rows:
            r = draw(st.integers(0, len(rows) - 1))
            rows.insert(r, list(rows[r]))
        elif op == "reverse":
            rows.reverse()
        elif op == "truncate":
            rows = rows[: draw(st.integers(0, 2))]
        elif op == "drop-header":
            header = None
        elif op == "second-header" and header is not None:
            rows.insert(0, list(header))
        elif op == "comment" and rows:
            rows.insert(draw(st.integers(0, len(rows))), ["# a comment, 1, 2"])
        elif op == "blank" and rows:
            rows.insert(draw(st.integers(0, len(rows))), [""])
        elif op == "header-typo" and header:
            header[draw(st.integers(0, len(header) - 1))] = draw(st.sampled_from(
                ["stres", "time [kg]", "v (furlong/s)", "°C", "frequency", "", "q"]))
    sep = draw(st.sampled_from([",", ";", "\t", " ", ", "]))
    eol = draw(st.sampled_from(["\n", "\r\n"]))
    lines = ([sep.join(header)] if header is not None else []) + [sep.join(r) for r in rows]
    text = eol.join(lines) + draw(st.sampled_from(["", eol]))
    codec = draw(st.sampled_from(CODECS)) if draw(st.integers(0, 5)) == 0 else "utf-8"
    if codec == "random-bytes":
        return draw(st.binary(max_size=300))
    if codec == "latin-1":
        return ("# mesuré à 20 °C, µm\n" + text).encode("latin-1")
    if codec in ("nul", "binary-prefix"):
        raw = text.encode()
        k = draw(st.integers(0, len(raw)))
        junk = b"\x00" if codec == "nul" else draw(st.binary(min_size=1, max_size=20))
        return raw[:k] + junk + raw[k:]
    return text.encode(codec)


@st.composite
def motion_file(draw) -> bytes:
    clean = draw(st.booleans())
    n = draw(st.integers(2 if clean else 1, 8))
    good_steps = [0.1, 0.25, 1.0]
    steps = draw(st.lists(st.sampled_from(good_steps if clean else good_steps
                                          + [1e-15, 1e-9, 0.0, -0.1, 1e300]),
                          min_size=n - 1, max_size=n - 1))
    t = np.concatenate([[0.0], np.cumsum(steps)]) if n > 1 else np.array([0.0])
    v = draw(st.lists(st.floats(-2.0, 2.0, allow_nan=False), min_size=n, max_size=n)) if (
        clean or draw(st.integers(0, 5))) else draw(st.lists(st.sampled_from([1e6, -1e300, 0.5]),
                      min_size=n, max_size=n))
    header = draw(st.sampled_from([None, ["time [s]", "velocity [m/s]"],
                                   ["time [ms]", "velocity [mm/s]"], ["t", "v"]]))
    return draw(mutated_text(header, [[_fmt(a), _fmt(b)] for a, b in zip(t, v)], clean))


@st.composite
def psd_file(draw) -> bytes:
    n = draw(st.integers(1, 12))
    lq = np.sort(draw(st.lists(st.floats(3.0, 9.0), min_size=n, max_size=n, unique=True)))
    kind = draw(st.sampled_from(["power"] * 4 + ["constant", "random", "wild"]))
    if kind == "power":
        C = 1e-24 * (10.0 ** (lq - 4.0)) ** -3.6
    elif kind == "constant":
        C = np.full(n, 1e-30)
    elif kind == "random":
        C = 10.0 ** np.array(draw(st.lists(st.floats(-45, -20), min_size=n, max_size=n)))
    else:
        C = np.array(draw(st.lists(st.sampled_from([1e-300, 1e300, 1e-100, 1.0, 0.5]),
                                   min_size=n, max_size=n)))
    header = draw(st.sampled_from([None, ["q [rad/m]", "C [m^4]"], ["q", "C"]]))
    return draw(mutated_text(header, [[_fmt(10.0**a), _fmt(c)] for a, c in zip(lq, C)]))


@st.composite
def profile_file(draw) -> bytes:
    n = draw(st.sampled_from([1, 2, 3, 15, 16, 17, 40, 64, 64, 64]))
    dx = draw(st.sampled_from([1e-6, 1e-7, 1e-6, 1e-7, 1e-3, 1e-15, 1e-300, 1.0, 10.0]))
    kind = draw(st.sampled_from(["random"] * 4 + ["constant", "line", "wild", "tone"]))
    x = np.arange(n) * dx
    rng = np.random.default_rng(draw(st.integers(0, 2**16)))
    if kind == "random":
        z = rng.standard_normal(n) * draw(st.sampled_from([1e-8, 1e-6] * 3 + [1e-300, 1e300]))
    elif kind == "constant":
        z = np.full(n, draw(st.sampled_from([0.0, 1e-6, 3.0])))
    elif kind == "line":
        z = 1e-3 * x + 1e-6
    elif kind == "tone":
        z = 1e-6 * np.sin(2 * np.pi * np.arange(n) / 4)
    else:
        z = np.array(draw(st.lists(st.sampled_from([1e300, -1e300, 1e-300, 0.0]),
                                   min_size=n, max_size=n)))
    header = draw(st.sampled_from([None, ["x", "z"], ["x [m]", "z [m]"]]))
    return draw(mutated_text(header, [[_fmt(a), _fmt(b)] for a, b in zip(x, z)]))


STRETCH = st.sampled_from([st.floats(0.3, 3.0)] * 12 + [st.sampled_from(
    [1.0, 1e200, 1e-300, 0.0, -1.0, 1e3, 1e-3])]).flatmap(lambda s: s)
STRESS = st.sampled_from([st.floats(-1e7, 1e7)] * 12 + [st.sampled_from(
    [1e300, -1e300, 0.0, 1e-300, 1e12])]).flatmap(lambda s: s)


@st.composite
def stress_file(draw) -> bytes:
    clean = draw(st.booleans())
    n = draw(st.integers(3 if clean else 0, 10))
    modes = st.sampled_from(["uniaxial", "biaxial", "planar"] + (
        [] if clean else ["Uniaxial", "shear", ""]))
    if clean:  # a plausible law's data: P = 2 (lam - lam^-2) (C10 + C01 / lam), uniaxial
        c10, c01 = draw(st.floats(1e4, 1e6)), draw(st.floats(0.0, 1e6))
        lams = draw(st.lists(st.floats(0.5, 3.0), min_size=n, max_size=n))
        rows = [[_fmt(a), _fmt(2 * (a - a**-2) * (c10 + c01 / a)), "uniaxial"] for a in lams]
        return draw(mutated_text(["stretch", "stress_Pa", "mode"], rows, True))
    rows = [[_fmt(draw(STRETCH)), _fmt(draw(STRESS)), draw(modes)] for _ in range(n)]
    header = draw(st.sampled_from([["stretch", "stress_Pa", "mode"]] * 6 + [
        ["mode", "stretch", "stress_Pa"], ["stretch", "stress", "mode"]]))
    if header[0] == "mode":
        rows = [[r[2], r[0], r[1]] for r in rows]
    return draw(mutated_text(header, rows))


MODULUS = st.sampled_from([st.floats(1e4, 1e9)] * 12 + [st.sampled_from(
    [1e300, 1e-300, 0.0, -1.0, 1e-3, 1e13])]).flatmap(lambda s: s)


@st.composite
def dma_file(draw) -> bytes:
    if draw(st.booleans()):  # clean: a one-term Maxwell solid
        f = np.geomspace(1e-2, 1e4, draw(st.integers(1, 12)))
        wt = 2 * np.pi * f * draw(st.floats(1e-4, 1.0))
        e_inf, e1 = draw(st.floats(1e5, 1e7)), draw(st.floats(1e5, 1e8))
        rows = [[_fmt(a), _fmt(e_inf + e1 * b**2 / (1 + b**2)), _fmt(e1 * b / (1 + b**2))]
                for a, b in zip(f, wt)]
        return draw(mutated_text(["frequency_Hz", "storage_Pa", "loss_Pa"], rows, True))
    n = draw(st.integers(0, 12))
    lf = np.sort(draw(st.lists(st.sampled_from([st.floats(-3, 8)] * 12 + [st.sampled_from(
        [-300.0, 300.0, 40.0])]).flatmap(lambda s: s), min_size=n, max_size=n)))
    rows = [[_fmt(10.0**a), _fmt(draw(MODULUS)), _fmt(draw(MODULUS))] for a in lf]
    return draw(mutated_text(["frequency_Hz", "storage_Pa", "loss_Pa"], rows))


def _good_msh() -> bytes:
    import tempfile

    from sealehl.geometry import rectangle_mesh, write_msh

    with tempfile.TemporaryDirectory() as d:
        m = rectangle_mesh(2e-3, 1e-3, element_size=2e-4, contact_element_size=1e-4)
        return write_msh(m, Path(d) / "good.msh").read_bytes()


@st.composite
def msh_file(draw) -> bytes:
    good = _msh_bytes()
    kind = draw(st.sampled_from(["good", "truncate", "flip", "insert", "empty", "random",
                                 "binary-header", "utf16", "digits"]))
    b = bytearray(good)
    if kind == "truncate":
        b = b[: draw(st.integers(0, len(b)))]
    elif kind == "flip":
        for _ in range(draw(st.integers(1, 10))):
            b[draw(st.integers(0, len(b) - 1))] = draw(st.integers(0, 255))
    elif kind == "insert":
        k = draw(st.integers(0, len(b)))
        b[k:k] = draw(st.binary(min_size=1, max_size=40))
    elif kind == "empty":
        b = bytearray(draw(st.sampled_from([b"", b"\n", b"   \n\n"])))
    elif kind == "random":
        b = bytearray(draw(st.binary(max_size=300)))
    elif kind == "binary-header":
        b = bytearray(b"$MeshFormat\n4.1 1 8\n" + draw(st.binary(max_size=300)))
    elif kind == "utf16":
        b = bytearray(good.decode().encode("utf-16"))
    elif kind == "digits":  # a coordinate made huge or not a number
        text = good.decode()
        k = text.index("$Nodes") + 20 + draw(st.integers(0, 200))
        b = bytearray((text[:k] + draw(st.sampled_from(["e400", "nan", "inf", "9" * 40]))
                       + text[k:]).encode())
    return bytes(b)


_MSH: list[bytes] = []


def _msh_bytes() -> bytes:
    if not _MSH:
        _MSH.append(_good_msh())
    return _MSH[0]


FILE_NAMES = st.sampled_from(["data.csv"] * 30 + ["da\x00ta.csv", "missing.csv", "."])


# ------------------------------------------------------------------------- running one input


#: The message of the last outcome (for SEALEHL_FUZZ_VERBOSE=1: what the errors were).
_LAST = [""]


class _Hang(Exception):
    pass


def _alarm(signum, frame):
    raise _Hang()


def _finite(value) -> bool:
    if isinstance(value, dict):
        return all(_finite(v) for v in value.values())
    if isinstance(value, list | tuple):
        return all(_finite(v) for v in value)
    if isinstance(value, float):
        return math.isfinite(value)
    if isinstance(value, np.ndarray):
        return bool(np.all(np.isfinite(value)))
    return True


def _write(folder: Path, name: str, content: bytes, suffix: str) -> str:
    """Write ``content`` under a name like ``name`` (suffix replaced); return the name the case
    file gives."""
    name = name.replace(".csv", suffix)
    real = folder / name.replace("\x00", "")
    for old in folder.iterdir():
        if old.is_file():
            old.unlink()
    if name != "." and not name.startswith("missing"):
        real.write_bytes(content)
    return name


def _case_file(folder: Path, data: dict) -> Path:
    f = folder / "case.toml"
    f.write_text(tomli_w.dumps(data), encoding="utf-8")
    return f


def _api(folder: Path, build, field: str, name: str) -> str:
    """Outcome of load_case + building the object; a CaseError must name the field or file."""
    _LAST[0] = "ok"
    try:
        ok = build()
    except CaseError as exc:
        msg = str(exc)
        _LAST[0] = msg.replace(str(folder), "")
        stem = name.replace("\x00", "")
        named = field in msg or stem in msg or name in msg or str(folder) in msg
        return "case error" if named else f"unnamed case error: {msg}"
    return "ok" if ok else "non-finite result"


def _motion(folder: Path, content: bytes, name: str) -> str:
    from sealehl.build.motion import motion_for_case

    name = _write(folder, name, content, ".csv")
    case_file = _case_file(folder, {**SLIDER, "motion": {"kind": "csv", "file": name}})

    def build():
        p = motion_for_case(load_case(case_file).motion)
        vals = [p.end_time, p.max_speed, p.velocity(0.5 * p.end_time),
                p.displacement(p.end_time)]
        return _finite(vals) and p.end_time > 0.0

    return _api(folder, build, "motion.file", name)


def _rod(folder: Path, content: bytes, name: str, key: str) -> str:
    from sealehl.build.contact import contact_table_for_case

    name = _write(folder, name, content, ".csv")
    kind = "psd-file" if key == "psd_file" else "profile-file"
    case_file = _case_file(folder, {**SLIDER, "rod": {"roughness": kind, key: name},
                                    "contact": {"modulus": "10 MPa"}})

    def build():
        table = contact_table_for_case(load_case(case_file))
        return _finite([table.separation, table.pressure, table.area])

    return _api(folder, build, f"rod.{key}", name)


def _msh(folder: Path, content: bytes, name: str) -> str:
    from sealehl.build import mesh_for_case

    name = _write(folder, name, content, ".msh")
    case_file = _case_file(folder, {"geometry": {"kind": "mesh", "file": name},
                                    "lubricant": {"kinematic_viscosity": "137 mm^2/s"}})

    def build():
        mesh = mesh_for_case(load_case(case_file))
        return _finite(mesh.nodes) and mesh.n_cells > 0

    return _api(folder, build, "geometry.file", name)


def _cli(argv: list[str], named: list[str]) -> str:
    """Outcome of ``sealehl ARGV`` in-process (sealehl.cli.main with sys.argv patched)."""
    from sealehl.cli import main

    out, err = io.StringIO(), io.StringIO()
    old = sys.argv
    sys.argv = ["sealehl", *argv]
    code = 0
    try:
        with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
            main()
    except SystemExit as exc:
        code = exc.code if isinstance(exc.code, int) else 1
    finally:
        sys.argv = old
    text = err.getvalue()
    _LAST[0] = text.replace(str(_LAST_FOLDER[0]), "") if code else "ok"
    if code == 0:
        try:
            d = json.loads(out.getvalue())
        except ValueError:
            return f"exit 0 without JSON: {out.getvalue()[:200]!r}"
        return "ok" if _finite(d) else "non-finite result"
    if code == 2 and "Traceback" not in text and any(n in text for n in named):
        return "case error"
    return f"exit {code}: {text[-300:]!r}"


_LAST_FOLDER = [""]


def _fit(folder: Path, content: bytes, name: str, options: list[str]) -> str:
    _LAST_FOLDER[0] = str(folder)
    name = _write(folder, name, content, ".csv")
    path = str(folder / name)
    return _cli(["material", "fit", path, "--json", *options],
                ["material fit DATA", path.replace("\x00", ""), "--", "fit"])


def _fit_prony(folder: Path, content: bytes, name: str, options: list[str]) -> str:
    _LAST_FOLDER[0] = str(folder)
    name = _write(folder, name, content, ".csv")
    path = str(folder / name)
    return _cli(["material", "fit-prony", path, "--json", *options],
                ["material fit-prony DATA", path.replace("\x00", ""), "--", "prony fit"])


FIT_OPTIONS = st.lists(st.sampled_from([["--model", "neo-hooke"], ["--model", "yeoh"],
                                        ["--d1", "0.0257 1/MPa"], ["--weighting", "relative"],
                                        ["--poisson", "0.3"], ["--d1", "1e300 1/Pa"]]),
                       max_size=2).map(lambda xs: [a for x in xs for a in x])
PRONY_OPTIONS = st.lists(st.sampled_from([["--per-decade", "2"], ["--per-decade", "1e6"],
                                          ["--per-decade", "nan"], ["--per-decade", "0"],
                                          ["--wlf", "17.44,51.6,20", "--temperature", "40"],
                                          ["--wlf", "nan,51.6,20", "--temperature", "40"],
                                          ["--wlf", "1e300,1,20", "--temperature", "30"],
                                          ["--wlf", "17.44,51.6", "--temperature", "40"]]),
                         max_size=2).map(lambda xs: [a for x in xs for a in x])

#: Input kind -> (strategy of the file's arguments, runner(folder, *arguments)).
KINDS = {
    "motion csv": (st.tuples(motion_file(), FILE_NAMES), _motion),
    "psd csv": (st.tuples(psd_file(), FILE_NAMES),
                lambda f, c, n: _rod(f, c, n, "psd_file")),
    "profile csv": (st.tuples(profile_file(), FILE_NAMES),
                    lambda f, c, n: _rod(f, c, n, "profile_file")),
    "material fit": (st.tuples(stress_file(), FILE_NAMES, FIT_OPTIONS), _fit),
    "dma fit-prony": (st.tuples(dma_file(), FILE_NAMES, PRONY_OPTIONS), _fit_prony),
    "msh": (st.tuples(msh_file(), FILE_NAMES), _msh),
}


def _fuzz(tmp_path: Path, examples_per_kind: int, capsys) -> Counter:
    counts: Counter = Counter()
    messages: Counter = Counter()
    failures: list[str] = []
    _msh_bytes()  # meshed once, outside the strategies (gmsh touches the global random state)
    for kind in KINDS:
        _fuzz_kind(tmp_path, kind, examples_per_kind, counts, messages, failures)
    with capsys.disabled():
        print(f"\nfuzz outcomes ({sum(counts.values())} examples):")
        for (kind, key), n in sorted(counts.items()):
            print(f"  {kind:14s} {key:20s} {n}")
        if os.environ.get("SEALEHL_FUZZ_VERBOSE"):
            for (kind, msg), n in sorted(messages.items()):
                print(f"  {n:4d} {kind:14s} {msg}")
    assert not failures, "\n".join(failures[:5])
    return counts


def _fuzz_kind(tmp_path, kind, examples, counts, messages, failures) -> None:
    @settings(max_examples=examples, deadline=None, database=None, derandomize=True,
              suppress_health_check=list(HealthCheck), print_blob=False)
    @given(KINDS[kind][0])
    def one(args):
        previous = signal.signal(signal.SIGALRM, _alarm)
        signal.alarm(HANG_SECONDS)
        try:
            outcome = KINDS[kind][1](tmp_path, *args)
        except _Hang:
            outcome = "hang"
        except Exception as exc:  # noqa: BLE001 - a traceback is what we are counting
            outcome = f"traceback {type(exc).__name__}: {exc}"
        finally:
            signal.alarm(0)
            signal.signal(signal.SIGALRM, previous)
        key = outcome if outcome in GOOD else outcome.split(":")[0]
        counts[(kind, key)] += 1
        messages[(kind, _LAST[0][:90])] += 1
        if outcome not in GOOD:
            failures.append(f"{kind}: {outcome} for {args!r}"[:2000])

    one()


def test_fuzz_input_files_fast(tmp_path, capsys):
    # the fast subset: every input kind, ~150 examples, a few seconds
    counts = _fuzz(tmp_path, 25, capsys)
    assert sum(counts.values()) >= 100
    assert {k for k, _ in counts} == set(KINDS)


@pytest.mark.slow
def test_fuzz_input_files_slow(tmp_path, capsys):
    # >= 1000 examples over every input kind (CI runs it; about a minute on 2 cores)
    counts = _fuzz(tmp_path, 200, capsys)
    assert sum(counts.values()) >= 1000


# --------------------------------------------------------------- regression tests (issue 11)


def _motion_case(tmp_path: Path, name: str = "v.csv") -> Path:
    return _case_file(tmp_path, {**SLIDER, "motion": {"kind": "csv", "file": name}})


def _read_motion(tmp_path: Path, content: bytes):
    from sealehl.build.motion import motion_for_case

    (tmp_path / "v.csv").write_bytes(content)
    return motion_for_case(load_case(_motion_case(tmp_path)).motion)


@pytest.mark.parametrize(("content", "match"), [
    ("t, v\n0, 0\n1, 0.1\n".encode("utf-16"), r"motion.file = .*v.csv'.*UTF-16 text"),
    ("t, v\n0, 0\n1, 0.1\n".encode("utf-16-le"), r"motion.file = .*NUL byte on line 1"),
    ("# vitesse mesurée\nt, v\n0, 0\n1, 0.1\n".encode("latin-1"),
     r"motion.file = .*not UTF-8 text \(byte 0xe9 on line 1"),
    (b"\x89PNG\r\n\x1a\n\x01\x02", r"motion.file = .*(binary|not UTF-8)"),
    (b"0, 0\n1\x00, 0.1\n", r"motion.file = .*NUL byte on line 2"),
    (b"0, 0\n1, \x01 0.1\n", r"binary content \(control character U\+0001 on line 2"),
    (b"0, 0\n1, nan\n", r"motion.file: v.csv line 2, column 2: 'nan'; expected a finite"),
    (b"0, 0\n1, inf\n", r"line 2, column 2: 'inf'; expected a finite number"),
    (b"0, 0\n1e400, 1\n", r"line 2, column 1: '1e400'; expected a finite number"),
    (b"0, 0\n", r"has 1 data rows; need at least 2"),
    (b"t, v\n", r"has no data rows after the header; need at least 2"),
    (b"0\n1\n", r"line 1: expected two columns"),
    (b"0, 0\n1, 0.1\n0.5, 0.2\n", r"line 3: times must increase strictly, got 1.0 then 0.5"),
    (b"0, 0\n1e-15, 0.1\n1, 0.1\n", (r"line 2: times 0.0 and 1e-15 are 1e-15 apart, closer than "
                                    r"the resolvable spacing")),
    (b"0, 0\n1, 1e6\n", r"line 2: velocity 1000000.0 m/s; allowed \|v\| <= 1000 m/s"),
    (b"t, v\nunits, here\n0, 0\n", r"line 2: not numbers"),
])
def test_motion_csv_errors(tmp_path, content, match):
    with pytest.raises(CaseError, match=match):
        _read_motion(tmp_path, content)


def test_motion_csv_utf8_bom_and_crlf_are_read(tmp_path):
    p = _read_motion(tmp_path, b"\xef\xbb\xbftime [ms]; velocity [mm/s]\r\n0; 0\r\n500; 20\r\n")
    assert p.times == (0.0, 0.5) and p.velocities == pytest.approx((0.0, 0.02), rel=1e-15)


def test_nul_in_a_file_name_names_the_field(tmp_path):
    # was ValueError: embedded null byte (from Path.resolve in load_case)
    # (refused by the case schema, or else by the reader)
    from sealehl.build.motion import motion_for_case

    with pytest.raises(CaseError, match=r"motion.file = 'v\\x00.csv': .*NUL"):
        motion_for_case(load_case(_motion_case(tmp_path, "v\x00.csv")).motion)
    from sealehl.io.tables import read_table

    with pytest.raises(CaseError, match=r"rod.psd_file = '.*p\\x00.csv': a file name cannot "
                                        r"contain a NUL byte"):
        read_table(tmp_path / "p\x00.csv", "rod.psd_file")


def _rod_case(tmp_path: Path, key: str, content: bytes, name: str = "r.csv"):
    from sealehl.build.contact import contact_table_for_case

    (tmp_path / name).write_bytes(content)
    kind = "psd-file" if key == "psd_file" else "profile-file"
    case = load_case(_case_file(tmp_path, {**SLIDER, "rod": {"roughness": kind, key: name},
                                           "contact": {"modulus": "10 MPa"}}))
    return contact_table_for_case(case)


def _profile(z) -> bytes:
    return ("x,z\n" + "".join(f"{i * 1e-6!r},{float(v)!r}\n" for i, v in enumerate(z))).encode()


@pytest.mark.parametrize(("content", "match"), [
    (_profile([2e-6] * 64), r"rod.profile_file: r.csv: the profile has no roughness"),
    (_profile(np.linspace(0, 1e-6, 64)), (r"rod.profile_file: r.csv: the profile has no "
                                         r"roughness")),
    (_profile([0.0, 1e-6]), r"rod.profile_file: r.csv has 2 data rows; need at least 16"),
    (_profile([1e300] * 20), r"rod.profile_file: r.csv: heights z up to 1e\+300 m"),
    (b"x,z\n0,1\n1e-300,2\n" * 1, r"rod.profile_file: r.csv has 2 data rows"),
    (_profile(range(20)).replace(b"\n3e-06,", b"\n2e-06,"),
     r"rod.profile_file: r.csv line 5: x must increase strictly"),
    ("x,z\n0,0\n1,1\n".encode("utf-16"), r"rod.profile_file = .*r.csv'.*UTF-16"),
])
def test_profile_errors(tmp_path, content, match):
    with pytest.raises(CaseError, match=match):
        _rod_case(tmp_path, "profile_file", content)


@pytest.mark.parametrize(("content", "match"), [
    (b"q,C\n1e4,1e-30\n1e5,1e-33\n", r"rod.psd_file: r.csv has 2 data rows; need at least 3"),
    (b"q,C\n1e4,1e-30\n1e5,nan\n1e6,1e-36\n", r"rod.psd_file: r.csv line 3, column 'C': 'nan'"),
    (b"q,C\n1e4,1e-30\n1e4,1e-31\n1e6,1e-36\n", (r"rod.psd_file: r.csv: two wavenumbers q are "
                                                r"equal")),
    (b"q,C\n1e4,1e300\n1e5,1e-31\n1e6,1e-36\n", (r"rod.psd_file: r.csv: PSD values C \[m\^4\] "
                                                r"must lie in")),
    (b"\x00\x01\x02", r"rod.psd_file = .*NUL byte"),
    # a header naming fewer columns than the rows hold (found by the slow fuzz: an IndexError)
    (b"q\n1e4,1e-30\n1e5,nan\n1e6,1e-36\n", r"rod.psd_file: r.csv line 3, column 2: 'nan'"),
])
def test_psd_errors(tmp_path, content, match):
    with pytest.raises(CaseError, match=match):
        _rod_case(tmp_path, "psd_file", content)


@pytest.mark.parametrize(("content", "match"), [
    (b"", r"geometry.file = .*m.msh': mesh file: the file is empty"),
    (b"\x00\x01\x02garbage", r"geometry.file = .*: not a gmsh mesh"),
    (b"$MeshFormat\n4.1 1 8\n\x00\x01\x02", r"geometry.file = .*m.msh': mesh file"),
])
def test_msh_errors_name_geometry_file(tmp_path, content, match):
    from sealehl.build import mesh_for_case

    (tmp_path / "m.msh").write_bytes(content)
    case = load_case(_case_file(tmp_path, {"geometry": {"kind": "mesh", "file": "m.msh"},
                                           "lubricant": {"kinematic_viscosity": "1 mm^2/s"}}))
    with pytest.raises(CaseError, match=match):
        mesh_for_case(case)


def test_msh_fuzz_baseline_reads(tmp_path):
    # the unmutated file of the .msh fuzzing is a valid mesh
    assert _msh(tmp_path, _msh_bytes(), "m.csv") == "ok"


EXAMPLES = Path(__file__).resolve().parents[3] / "examples" / "materials"


def _run_cli(argv: list[str]) -> tuple[int, str, str]:
    from sealehl.cli import main

    out, err = io.StringIO(), io.StringIO()
    old, sys.argv = sys.argv, ["sealehl", *argv]
    try:
        with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
            main()
        code = 0
    except SystemExit as exc:
        code = exc.code
    finally:
        sys.argv = old
    return code, out.getvalue(), err.getvalue()


@pytest.mark.parametrize(("rows", "match"), [
    ("1.1,1e5,uniaxial\n1e200,2e5,uniaxial\n", (r"line 3, column 'stretch': 1e\+200; allowed "
                                               r"0.01 .. 100")),
    ("1.1,1e5,uniaxial\n1.2,1e300,uniaxial\n", r"line 3, column 'stress_Pa': 1e\+300; allowed"),
])
def test_material_fit_data_ranges(tmp_path, rows, match):
    # were: LinAlgError traceback (stretch 1e200); exit 0 with rms_error_Pa: Infinity (1e300)
    import re

    f = tmp_path / "d.csv"
    f.write_text("stretch,stress_Pa,mode\n" + rows)
    code, out, err = _run_cli(["material", "fit", str(f), "--json"])
    assert code == 2 and re.search(match, err), err
    assert "material fit DATA: d.csv" in err and out == ""


def test_fit_api_refuses_non_finite_and_overflowing_data():
    from sealehl.materials.hyperelastic_fit import fit_hyperelastic
    from sealehl.materials.prony_fit import fit_prony

    with pytest.raises(CaseError, match="stretches must lie in"):
        fit_hyperelastic([1.1, 1e200], [1e5, 2e5], "uniaxial")
    with pytest.raises(CaseError, match="stresses must be finite"):
        fit_hyperelastic([1.1, 1.2], [1e5, 1e300], "uniaxial")
    with pytest.raises(CaseError, match="per_decade = 1000000.0; allowed"):
        fit_prony([1.0, 10.0], [1e6, 2e6], [1e5, 2e5], per_decade=1e6)


@pytest.mark.parametrize(("options", "match"), [
    (["--per-decade", "1e6"], r"--per-decade 1000000.0: must lie in 0 < per-decade <= 10"),
    (["--per-decade", "nan"], r"--per-decade nan"),
    (["--wlf", "nan,51.6,20", "--temperature", "40"], r"--wlf 'nan,51.6,20'.*finite"),
    (["--wlf", "1e300,1,20", "--temperature", "30"], r"shift factor a_T"),
    (["-o", "/proc/x"], r"-o/--out '/proc/x': cannot write there"),
])
def test_fit_prony_options(options, match):
    # were: 23 GB (per-decade 1e6), exit 0 with NaN (wlf nan), FileNotFoundError (-o /proc/x)
    import re

    code, _out, err = _run_cli(["material", "fit-prony", str(EXAMPLES / "nbr70_dma.csv"),
                               "--json", *options])
    assert code == 2 and re.search(match, err) and "Traceback" not in err, err


def test_fit_output_folder_checked_before_fitting(tmp_path):
    (tmp_path / "file").write_text("")
    code, _, err = _run_cli(["material", "fit", str(EXAMPLES / "nbr70_stress_stretch.csv"),
                             "-o", str(tmp_path / "file")])
    assert code == 2 and "exists and is not a folder" in err
    code, _, err = _run_cli(["material", "fit", str(EXAMPLES / "nbr70_stress_stretch.csv"),
                             "-o", "/proc/x"])
    assert code == 2 and "-o/--out '/proc/x': cannot write there" in err
    assert not Path("/proc/x").exists()


def test_contact_needs_no_geometry_or_lubricant(tmp_path):
    # `sealehl contact` reads [material], [rod], [contact] only; unknown sections are errors
    f = tmp_path / "c.toml"
    f.write_text(tomli_w.dumps({"material": {"model": "neo-hooke", "C10": "0.5 MPa",
                                             "D1": "1e-3 1/MPa"},
                                "rod": {"roughness": "ground-steel"}}))
    code, _out, err = _run_cli(["contact", str(f), "-o", str(tmp_path / "out"), "--no-plots"])
    assert code == 0, err
    assert (tmp_path / "out" / "contact.csv").is_file()
    f.write_text(tomli_w.dumps({"rod": {"roughness": "ground-steel"}, "contat": {}}))
    code, _, err = _run_cli(["contact", str(f), "-o", str(tmp_path / "out2")])
    assert code == 2 and "'contat'" in err and "Did you mean 'contact'" in err


def test_digit_separators_are_not_numbers(tmp_path):
    # Python's float() reads "1_0" as 10: in a table it is a typo, not ten
    with pytest.raises(CaseError, match=r"motion.file: v.csv line 3: not numbers: '1_0, 0.1'"):
        _read_motion(tmp_path, b"t, v\n0, 0\n1_0, 0.1\n")


def test_a_fifo_or_device_is_not_a_regular_file(tmp_path):
    import os

    os.mkfifo(tmp_path / "v.csv")  # reading it would block
    with pytest.raises(CaseError, match=r"motion.file = .*v.csv': not a regular file"):
        _read_motion_file_only(tmp_path)
    (tmp_path / "v.csv").unlink()
    (tmp_path / "v.csv").symlink_to("/dev/zero")  # (the case names the link's target)
    with pytest.raises(CaseError, match=r"motion.file = '/dev/zero': not a regular file"):
        _read_motion_file_only(tmp_path)


def _read_motion_file_only(tmp_path: Path):
    from sealehl.build.motion import motion_for_case

    return motion_for_case(load_case(_motion_case(tmp_path)).motion)
