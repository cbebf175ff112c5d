"""Fuzzing of case input (issue 11, items 2 and 5): malformed case dictionaries, TOML texts and
``--set`` values, generated with hypothesis from the bundled cases, go through
:func:`sealehl.case.load_case` (or ``case_from_dict``) and then through the object-building step
:func:`sealehl.build.build_model` (no simulation is run).

Each example must end in one of two outcomes: a :class:`~sealehl.errors.CaseError` whose message
names the case field (``geometry.width``, ``[rod]``, ``--set ...``) or the case file, or success.
Any other exception, a warning turned error (a NaN computed on the way), or an example that
takes longer than :data:`HANG_S` is a failure. The counts per outcome are printed in the
terminal summary line of each fuzz test.

``build_model`` meshes with gmsh: it is only called for cases whose sizes are sane (lengths up
to 0.1 m and at most a few hundred elements across, see :func:`_cheap`); absurd-but-valid sizes
are refused by the work-size guard (sealehl.build.budget), tested in tests/unit/case/test_budget.py.
"""

from __future__ import annotations

import copy
import math
import os
import re
import signal
import time
import tomllib
import warnings
from collections import Counter
from pathlib import Path

import pytest
import tomli_w
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from sealehl import case as case_mod
from sealehl.case import bundled_case_path, case_from_dict, load_case
from sealehl.case.messages import walk_model
from sealehl.errors import BareNumberWarning, CaseError

BASES = {name: tomllib.loads(bundled_case_path(f"{name}.toml").read_text(encoding="utf-8"))
         for name in ("test_rig", "journal_wedge")}
SECTIONS = [k for k in case_mod.Case.model_fields if k != "title"]
#: Every key of each section (geometry: of all kinds), the keys the mutations pick from.
KEYS = {name: sorted(walk_model(case_mod.Case, (name,)).model_fields)
        for name in SECTIONS if name != "geometry"}
KEYS["geometry"] = sorted({k for m in case_mod.GEOMETRY_KINDS.values() for k in m.model_fields})

#: A message names a case field ("geometry.width", "geometry: ...", "[rod]"), an unknown
#: top-level key ("a: unknown key 'a' in the case"), an override or the case file.
_SECTION = "|".join(["title", *SECTIONS])
NAMED = re.compile(rf"\b(?:{_SECTION})(?:\.[\w.]+)?\b(?: = [^\n]*?)?:|\[(?:{_SECTION})\]|"
                   r"(?:^|\n)\s*(\S+): unknown key '\1' in the case\.|--set |case file |"
                   r"\bcase: ")

HANG_S = 30  # an example running longer than this is a hang

# --------------------------------------------------------------------------------------------
# Values
# --------------------------------------------------------------------------------------------

NASTY_FLOATS = [math.nan, math.inf, -math.inf, 1e300, -1e300, 1e-300, -1e-300, 0.0, -0.0,
                1e308, 5e-324, 1e19, -1.0, 0.5, 2.0, 1e-6, 1e6]
NASTY_INTS = [0, -1, 1, 3, 2**63, -(2**63) - 1, 10**400, 10**30]
MAGNITUDES = ["5", "-5", "0", "0.3", "nan", "inf", "-inf", "1e300", "1e-300", "1e400", "1e-400",
              "10**10**10", "2^2^2^2", "(10**12)**12", "abc", "", "1_000", "0x10", "5e"]
UNITS = ["mm", "m", "um", "nm", "s", "ms", "N", "MPa", "Pa", "Pa*s", "mm^2/s", "1/m", "1/MPa",
         "kg/m^3", "deg", "Hz", "mm/s", "m/s^2", "m^4", "degC", "", "furlong", "mm mm", "mm^99",
         "m**1e3", "Pa/m"]

floats = st.one_of(st.sampled_from(NASTY_FLOATS), st.floats(allow_nan=True, allow_infinity=True))
ints = st.one_of(st.sampled_from(NASTY_INTS), st.integers())
quantities = st.builds(lambda m, u: f"{m} {u}".strip(), st.sampled_from(MAGNITUDES),
                       st.sampled_from(UNITS))
texts = st.one_of(
    st.text(max_size=12),
    st.sampled_from(["\x00", "a\x00b", "\ud800", "slider", "oring", "lip", "mesh", "rectangle",
                     "sine", "stroke", "csv", "points", "none", "smooth", "self-affine",
                     "psd-file", "relaxed", "instantaneous", "x" * 300, "no_such_file.csv"]),
)
#: Values at the edges of the allowed ranges (sealehl.units.RANGES): valid, but extreme.
EDGES = ["1e-12 m", "1000 m", "1 um", "1e-15 s", "1e12 s", "1e-12 m/s", "1000 m/s", "1e12 Pa",
         "1e-9 Pa", "-1e12 Pa", "1e9 N", "1e-12 N", "1e-15 1/Pa", "1e6 1/Pa", "1e-3 1/m",
         "1e12 1/m", "1e-60 m^4", "1 m^4", "1e-9 Pa*s", "1e9 Pa*s", "1e-12 m^2/s", "1e6 m^2/s",
         "1e-3 kg/m^3", "1e5 kg/m^3", "1e-9 Hz", "1e9 Hz", "1e20 Pa/m", "1e-12 m/s^2"]
scalars = st.one_of(floats, ints, quantities, st.sampled_from(EDGES), texts, st.booleans())
values = st.one_of(
    scalars,
    st.lists(scalars, max_size=3),
    st.lists(st.lists(scalars, min_size=2, max_size=2), max_size=3),
    st.dictionaries(st.text(max_size=6), scalars, max_size=2),
)

#: Contradictory or cross-field settings, as overrides.
CONTRADICTIONS = [
    'lubricant={dynamic_viscosity="0.1 Pa*s", kinematic_viscosity="100 mm^2/s"}',
    "lubricant={}",
    'load={normal_force="10 N", squeeze="0.1 mm"}',
    "load={}",
    'solver.dt_min="1 s"',
    'solver.dt_initial="1 s"',
    'film.cavitation_pressure="1 MPa"',
    'friction={model="contact-area"}',
    'friction={model="contact-area", shear_strength="1 MPa"}',
    'rod={roughness="smooth"}',
    'rod={roughness="self-affine", hurst=0.8, q0="1e4 1/m", q1="1e3 1/m", rms_height="1 um"}',
    'rod={roughness="self-affine", hurst=0.8, q0="1e4 1/m", q1="1.01e4 1/m", C0="1e-30 m^4"}',
    'rod={roughness="psd-file"}',
    'rod={psd_file="no_such.csv"}',
    'motion={kind="sine", amplitude="1 mm/s", frequency="1 Hz"}',
    'motion={kind="sine", amplitude="1 mm/s", frequency="1 Hz", cycles=2, duration="1 s"}',
    'motion={kind="stroke", stroke="1 mm", speed="1 m/s", ramp_time="1 s"}',
    'motion={kind="stroke", stroke="10 mm", speed="10 mm/s", ramp_time="0.1 s", cycles=1.5}',
    'motion={kind="csv"}',
    'motion={kind="csv", file="no_such.csv"}',
    "motion.points=[[0, 0]]",
    "motion.points=[[1, 0], [0, 1]]",
    "motion.points=[[0, 0], [0, 1]]",
    'geometry.kind="rectangle"',
    'geometry.kind="lip"',
    'geometry.kind="mesh"',
    'geometry.kind="slider"',
    'geometry.contact_half_width="10 mm"',
    'geometry.contact_element_size="2 mm"',
    "geometry.contact_layers=7",
    "geometry.contact_layers=1000",
    'geometry.element_size="1 um"',
    'geometry.plane="axisymmetric"',
    'geometry.rod_radius="10 mm"',
    'geometry.held_angle="180 deg"',
    'geometry.h_outlet="1 pm"',
    'geometry.profile="pocket"',
    'material.model="neo-hooke"',
    'material.C01="0.0416 MPa"',
    'material.C10="-2 MPa"',
    'material.D1="1e6 1/Pa"',
    "material.prony=[[0.6, 1], [0.5, 2]]",
    "material.prony=[]",
    'contact.modulus_source="-3 Hz"',
    'contact.modulus="1e12 Pa"',
    "output.frames=1000",
    "dynamics.rho_inf=2",
]


def _overrides_text(key: str, value) -> str:
    """``key=value`` as a user would write it: TOML when it is one, else the raw text."""
    try:
        return f"{key}={tomli_w.dumps({'v': value}).removeprefix('v = ').strip()}"
    except (TypeError, ValueError, OverflowError):
        return f"{key}={value}"


# --------------------------------------------------------------------------------------------
# Mutations of a bundled case
# --------------------------------------------------------------------------------------------


@st.composite
def mutated_dicts(draw):
    """(base name, case dictionary) with one to three mutations applied."""
    name = draw(st.sampled_from(sorted(BASES)))
    data = copy.deepcopy(BASES[name])
    for _ in range(draw(st.integers(1, 3))):
        op = draw(st.sampled_from(["set", "set", "set", "delete", "unknown", "section", "title",
                                   "perturb", "perturb", "perturb"]))
        section = draw(st.sampled_from(SECTIONS))
        if op == "perturb":  # a plausible change: a magnitude scaled, mostly still valid
            _perturb(data, draw)
        elif op == "title":
            data["title"] = draw(values)
        elif op == "section":
            data[section] = draw(values)
        elif op == "delete":
            if isinstance(data.get(section), dict) and data[section]:
                data[section].pop(draw(st.sampled_from(sorted(data[section]))))
            else:
                data.pop(section, None)
        else:
            table = data.setdefault(section, {})
            if not isinstance(table, dict):
                table = data[section] = {}
            key = (draw(st.sampled_from(KEYS[section])) if op == "set"
                   else draw(st.sampled_from(["widht", "Diameter", "foo", "", "kind ", "C_10"])))
            table[key] = draw(values)
    return name, data


def _perturb(data: dict, draw) -> None:
    """Scale one number of the case (``"5 mm"`` -> ``"7.3 mm"``, ``0.8`` -> ``0.4``)."""
    spots = [(table, key) for table in data.values() if isinstance(table, dict)
             for key, v in table.items()
             if isinstance(v, (int, float, str)) and not isinstance(v, bool)]
    if not spots:
        return
    table, key = draw(st.sampled_from(spots))
    factor = draw(st.sampled_from([0.0, -1.0, 0.1, 0.5, 0.9, 1.1, 2.0, 10.0, 1e3]))
    value = table[key]
    if isinstance(value, str):
        head, _, unit = value.partition(" ")
        try:
            table[key] = f"{float(head) * factor:g} {unit}".strip()
        except ValueError:
            return
    else:
        table[key] = type(value)(value * factor) if isinstance(value, float) else round(
            value * factor)


def _write_toml(data: dict, folder: Path) -> Path | None:
    """The dictionary as a TOML case file, or None when TOML cannot hold it (None, a NUL
    string is fine, surrogates or ints beyond 64 bits are not)."""
    try:
        text = tomli_w.dumps(data)
        tomllib.loads(text)
        text.encode("utf-8")
    except Exception:  # noqa: BLE001 - what tomli_w refuses, the dict path tests instead
        return None
    path = folder / "case.toml"
    path.write_text(text, encoding="utf-8")
    return path


@st.composite
def mutated_texts(draw):
    """Bytes of a case file: a bundled TOML text with bytes inserted, deleted or re-encoded."""
    name = draw(st.sampled_from(sorted(BASES)))
    text = bundled_case_path(f"{name}.toml").read_text(encoding="utf-8")
    op = draw(st.sampled_from(["insert", "delete", "encode", "truncate", "binary", "line"]))
    if op == "encode":
        encoding = draw(st.sampled_from(["utf-16", "utf-32", "latin-1", "cp1252"]))
        return (text + "# \u00e9\u00b5\n").encode(encoding)
    raw = text.encode("utf-8")
    if op == "binary":
        return draw(st.binary(max_size=200))
    at = draw(st.integers(0, len(raw)))
    if op == "insert":
        junk = draw(st.one_of(st.binary(min_size=1, max_size=8),
                              st.sampled_from([b"\x00", b"\xff\xfe", b"\"", b"[", b"=",
                                               b"\n[geometry]\n", b"nan", b"inf", b"1e300"])))
        return raw[:at] + junk + raw[at:]
    if op == "delete":
        return raw[:at] + raw[at + draw(st.integers(1, 20)):]
    if op == "truncate":
        return raw[:at]
    lines = text.splitlines(keepends=True)
    i = draw(st.integers(0, max(len(lines) - 1, 0)))
    value = draw(st.one_of(quantities, st.sampled_from(["nan", "inf", "-inf", "1e300", "1e-300",
                                                        "[]", "{}", "\"\\u0000\"", "true"])))
    line = lines[i]
    if "=" in line and not line.lstrip().startswith("#"):
        key = line.split("=", 1)[0]
        lines[i] = f"{key}= {value}\n" if value[:1] in "[{\"-0123456789nit" else (
            f"{key}= \"{value}\"\n")
    return "".join(lines).encode("utf-8")


@st.composite
def override_lists(draw):
    """(base name, overrides): one to three ``--set`` strings."""
    name = draw(st.sampled_from(sorted(BASES)))
    out = []
    for _ in range(draw(st.integers(1, 3))):
        kind = draw(st.sampled_from(["value", "value", "contradiction", "raw"]))
        if kind == "contradiction":
            out.append(draw(st.sampled_from(CONTRADICTIONS)))
        elif kind == "raw":
            out.append(draw(st.one_of(st.text(max_size=25), st.sampled_from(
                ["geometry", "=", "geometry.=1", ".width=1", "geometry..width=1",
                 "geometry.width", "geometry.kind.x=1", "geometry=5", "geometry={}",
                 "a.b.c.d=1", "motion.points=[[0,0],[inf,0.1]]", "rod.q0=1e-300",
                 "geometry.width=1e300 mm", "lubricant.density=\"\x00\""]))))
        else:
            section = draw(st.sampled_from(SECTIONS))
            key = draw(st.sampled_from(KEYS[section]))
            out.append(_overrides_text(f"{section}.{key}", draw(values)))
    return name, out


# --------------------------------------------------------------------------------------------
# The check of one example
# --------------------------------------------------------------------------------------------

COUNTS: dict[str, Counter] = {}
FAILURES: list[str] = []


class _Hang(Exception):
    pass


def _alarm(signum, frame):
    raise _Hang(f"no result within {HANG_S} s")


def _cheap(case) -> bool:
    """Whether build_model meshes this case in well under a second (sane sizes only)."""
    g = case.geometry
    if g.kind == "slider":
        return g.nodes <= 5000
    if g.kind == "oring":
        return g.diameter <= 0.1 and g.diameter / g.contact_element_size <= 400 and (
            g.element_size is None or g.element_size >= g.contact_element_size) and (
            g.growth >= 0.02)
    if g.kind == "rectangle":
        return max(g.length, g.height) <= 0.1 and (
            g.length * g.height / g.contact_element_size**2 <= 1e4)
    return False  # lip, mesh: no bundled base builds them


def check(test: str, load, build: bool = True) -> None:
    """Run ``load()`` (-> a Case) and build_model on it; count the outcome, record a failure."""
    from sealehl.build import build_model

    counts = COUNTS.setdefault(test, Counter())
    old = signal.signal(signal.SIGALRM, _alarm)
    signal.alarm(HANG_S)
    start = time.perf_counter()
    stage = "load"
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("error")
            warnings.simplefilter("ignore", BareNumberWarning)
            case = load()
            if not build:
                counts["loaded"] += 1
                return
            if not _cheap(case):
                counts["loaded (sizes not built)"] += 1
                return
            stage = "build"
            build_model(case)
        counts["built"] += 1
    except CaseError as exc:
        message = str(exc)
        if NAMED.search(message):
            counts[f"CaseError at {stage}"] += 1
            if stage == "build" and os.environ.get("SEALEHL_FUZZ_VERBOSE"):
                print(f"\n{test}: CaseError at build: {message}")
        else:
            counts["CaseError naming no field"] += 1
            FAILURES.append(f"{test}: CaseError naming no field: {message[:300]}")
    except _Hang as exc:
        counts["hang"] += 1
        FAILURES.append(f"{test}: hang at {stage}: {exc}")
    except Exception as exc:  # noqa: BLE001 - the failure the fuzzing looks for
        counts[f"{type(exc).__name__} (failure)"] += 1
        FAILURES.append(f"{test}: {stage}: {type(exc).__name__}: {str(exc)[:300]}")
    finally:
        signal.alarm(0)
        signal.signal(signal.SIGALRM, old)
        if time.perf_counter() - start > HANG_S:
            FAILURES.append(f"{test}: took {time.perf_counter() - start:.0f} s")


@pytest.fixture
def report(request):
    """Clear the record, run the test, then print its counts and assert no failure."""
    name = request.node.name
    COUNTS.pop(name, None)
    FAILURES.clear()
    start = time.perf_counter()
    yield name
    counts = COUNTS.get(name, Counter())
    line = (f"{name}: {sum(counts.values())} examples in {time.perf_counter() - start:.1f} s: "
            + ", ".join(f"{k} {v}" for k, v in sorted(counts.items())))
    capture = request.config.pluginmanager.get_plugin("capturemanager")
    if capture is not None:
        with capture.global_and_fixture_disabled():
            print(f"\n{line}")
    else:
        print(line)
    failures = sorted(set(FAILURES))
    assert not failures, f"{line}\n" + "\n".join(failures[:30])


def _run_examples(name: str, n: int, tmp_path: Path) -> None:
    """Run ``n`` examples of each generator (dicts, TOML files, texts, overrides)."""
    cfg = settings(max_examples=n, deadline=None, database=None, derandomize=True,
                   suppress_health_check=list(HealthCheck))

    @cfg
    @given(mutated_dicts(), st.sampled_from(["dict", "toml"]))
    def dicts(example, mode):
        base, data = example
        path = _write_toml(data, tmp_path) if mode == "toml" else None
        if path is None:
            check(name, lambda: case_from_dict(data, source=f"fuzzed {base}"))
        else:
            check(name, lambda: load_case(path))

    @cfg
    @given(mutated_texts())
    def texts_(raw):
        path = tmp_path / "text.toml"
        path.write_bytes(raw)
        check(name, lambda: load_case(path))

    @cfg
    @given(override_lists())
    def overrides(example):
        base, sets = example
        check(name, lambda: load_case(base, overrides=sets))

    dicts()
    texts_()
    overrides()


def test_fuzz_case_fast(report, tmp_path):
    """The fast subset: 3 x 60 examples, always run."""
    _run_examples(report, 60, tmp_path)


@pytest.mark.slow
def test_fuzz_case_slow(report, tmp_path):
    """At least 1000 examples (3 x 500)."""
    _run_examples(report, 500, tmp_path)


# --------------------------------------------------------------------------------------------
# Regressions: the crashes of issue 11 that concern case values
# --------------------------------------------------------------------------------------------


def _wedge(*sets):
    return load_case("journal_wedge", overrides=list(sets))


# the bundled rig's rod before issue 13 (the default is ground steel now, whose spectrum has no
# q0, q1, rms_height to set): the self-affine rod whose fields these messages are about
_SELF_AFFINE = ('rod={roughness="self-affine", rms_height="1 um", hurst=0.8, q0="1e4 1/m", '
                'q_roll_off="1e5 1/m", q1="1e8 1/m"}')


def _rig(*sets):
    return load_case("test_rig", overrides=list(sets))


@pytest.mark.parametrize("sets, match", [
    (["geometry.width=inf"], r"geometry\.width = inf: must be a finite length, e\.g\. \"5 mm\""),
    (["geometry.width=nan"], r"geometry\.width = nan: must be a finite length"),
    (['geometry.width="inf mm"'], r"geometry\.width = 'inf mm': must be a finite length"),
    (["geometry.h_inlet=1e300"], r"geometry\.h_inlet = 1e\+300: out of range"),
    (["geometry.h_inlet=1e-300"], r"geometry\.h_inlet = 1e-300: out of range"),
    (['geometry.h_inlet="1 km"', 'geometry.h_outlet="1 pm"'], r"geometry: h_inlet / h_outlet"),
    (["lubricant.kinematic_viscosity=inf"], r"lubricant\.kinematic_viscosity = inf"),
    (["motion.points=[[0, 0], [inf, 0.1]]"], r"motion\.points\.1\.0 = inf: must be a finite"),
    (["motion.points=[[0, nan], [1, 0.1]]"], r"motion\.points\.0\.1 = nan: must be a finite"),
    (['motion={kind="sine", amplitude="1 mm/s", frequency="1 Hz", cycles=1, phase=nan}'],
     r"motion\.phase = nan: must be a finite number"),
    (['motion={kind="sine", amplitude="1 mm/s", frequency="1 Hz", cycles=inf}'],
     r"motion\.cycles = inf"),
    ([('motion={kind="stroke", stroke="10 mm", speed="10 mm/s", ramp_time="0.1 s", '
       "cycles=1e300}")], r"motion\.cycles = 1e\+300"),
    (['geometry.width="10**10**10 mm"'], r"geometry\.width.*exponent"),
])
def test_wedge_values_name_the_field(sets, match):
    with pytest.raises(CaseError, match=match):
        _wedge(*sets)


@pytest.mark.parametrize("sets, match", [
    (["geometry.kind=[]"], r"geometry: kind = \[\]: not allowed; allowed: 'slider'"),
    (["material.C10=inf"], r"material\.C10 = inf: must be a finite pressure"),
    (["material.D1=1e300"], r"material\.D1 = 1e\+300: out of range"),
    (['material.D1="1e6 1/Pa"'], r"material: D1 = .* bulk modulus"),
    (["contact.modulus=inf"], r"contact\.modulus = inf: must be a finite pressure"),
    (["rod.q0=1e-300"], r"rod\.q0 = 1e-300: out of range"),
    ([_SELF_AFFINE, 'rod.q0="1e-3 1/m"', 'rod.q1="1e10 1/m"'],
     r"rod: q1 / q0 = .* must lie between"),
    (["rod.rms_height=inf"], r"rod\.rms_height = inf: must be a finite length"),
    ([_SELF_AFFINE, 'rod.rms_height="1 m"'],
     r"rod: rms_height = 1 m: a rod's rms roughness is at most"),
    (["geometry.diameter=inf"], r"geometry\.diameter = inf: must be a finite length"),
    (["geometry.diameter=1e300"], r"geometry\.diameter = 1e\+300: out of range"),
    (['geometry.held_angle="180 deg"'], r"geometry: held_angle = .* must be in \(0, pi\)"),
    (['geometry.contact_element_size="2 mm"', 'geometry.element_size="2 mm"'],
     r"geometry: contact_element_size .* half-width"),
    (["geometry.contact_layers=12", 'geometry.contact_element_size="80 um"'],
     r"geometry: contact_layers x contact_element_size"),
    (["geometry.scale=inf"], r"geometry"),
])
def test_rig_values_name_the_field(sets, match):
    with pytest.raises(CaseError, match=match):
        _rig(*sets)


@pytest.mark.parametrize("field", ["title", "geometry.file", "motion.file", "rod.psd_file",
                                   "rod.profile_file"])
def test_nul_in_title_and_file_names(field, tmp_path):
    data = copy.deepcopy(BASES["test_rig"])
    section, _, key = field.rpartition(".")
    if field == "title":
        data["title"] = "a\x00b"
    elif section == "geometry":
        data["geometry"] = {"kind": "mesh", "file": "seal\x00.msh"}
    elif section == "motion":
        data["motion"] = {"kind": "csv", "file": "v\x00.csv"}
    else:
        data["rod"] = {key: "r\x00.csv"}
    with pytest.raises(CaseError, match=rf"{re.escape(field)} = .*NUL"):
        case_from_dict(data)
    path = tmp_path / "case.toml"
    path.write_text(tomli_w.dumps(data), encoding="utf-8")
    with pytest.raises(CaseError, match=rf"{re.escape(field)} = .*NUL"):
        load_case(path)


def test_surrogate_title_is_refused():
    data = {**copy.deepcopy(BASES["journal_wedge"]), "title": "a\ud800"}
    with pytest.raises(CaseError, match=r"title = .*not valid Unicode"):
        case_from_dict(data)


def test_huge_int_is_not_finite():
    data = copy.deepcopy(BASES["journal_wedge"])
    data["geometry"]["width"] = 10**400
    with pytest.raises(CaseError, match=r"geometry\.width = 1000.*must be a finite length"):
        case_from_dict(data)


def test_motion_kind_list_is_a_clear_error():
    with pytest.raises(CaseError, match=r"motion\.kind = \[\]: not allowed"):
        _wedge("motion.kind=[]")


def test_values_at_the_edges_of_the_ranges_build():
    """The range bounds themselves are accepted and build (no overflow at the edges)."""
    from sealehl.build import build_model

    for sets in (['geometry.h_outlet="1 pm"', 'geometry.h_inlet="1 um"'],
                 ['lubricant.kinematic_viscosity="1e6 m^2/s"'],
                 ['geometry.approach_velocity="1000 m/s"']):
        build_model(_wedge(*sets))
    build_model(_rig('material.D1="6e-4 1/Pa"'))  # K = 3.3e3 Pa: just above 1e-3 G


# --------------------------------------------------------------------------------------------
# The CLI's last-resort handler
# --------------------------------------------------------------------------------------------

_BOOM = (
    "import sys, sealehl, sealehl.simulation as s\n"
    "def boom(*a, **k):\n"
    "    raise ZeroDivisionError('float division by zero\\nsecond line')\n"
    "s.simulate = s.run = sealehl.simulate = sealehl.run = boom\n"
    "from sealehl.cli import main\n"
    "main()\n"
)


@pytest.mark.parametrize("debug", [False, True])
def test_unexpected_error_is_one_line_exit_1(tmp_path, debug):
    import subprocess
    import sys

    args = [sys.executable, "-c", _BOOM, *(["--debug"] if debug else []), "run",
            "journal_wedge", "-o", str(tmp_path / "out")]
    proc = subprocess.run(args, check=False, capture_output=True, text=True, timeout=120,
                          cwd=tmp_path)
    assert proc.returncode == 1, proc.stderr
    lines = [ln for ln in proc.stderr.splitlines() if ln.strip()]
    if debug:
        assert "Traceback" in proc.stderr and "ZeroDivisionError" in proc.stderr
    else:
        assert "Traceback" not in proc.stderr
        assert lines[-1].startswith("internal error: ZeroDivisionError: float division by zero "
                                    "/ second line (case: journal_wedge); please report it")
        assert "--debug" in lines[-1]
