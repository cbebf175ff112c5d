"""``sealehl contact`` and the case-level API."""

from __future__ import annotations

import csv
import math

import numpy as np
import pytest
from typer.testing import CliRunner

from sealehl.build.contact import (
    contact_modulus_for_case,
    contact_table_for_case,
    friction_curve_for_case,
    psd_for_case,
)
from sealehl.case import case_from_dict
from sealehl.cli import app
from sealehl.errors import CaseError

BASE = {
    "geometry": {"kind": "slider", "h_inlet": "50 um", "h_outlet": "10 um"},
    "lubricant": {"kinematic_viscosity": "137 mm^2/s"},
    "material": {"model": "mooney-rivlin", "C10": "-0.0416 MPa", "C01": "1.62 MPa",
                 "D1": "0.0257 1/MPa", "prony": "nbr70"},
    "rod": {"roughness": "ground-steel"},
    "contact": {"gamma": 0.45},
}


def _toml(d: dict) -> str:
    import tomli_w

    return tomli_w.dumps(d)


@pytest.fixture()
def case_file(tmp_path):
    f = tmp_path / "case.toml"
    f.write_text(_toml(BASE))
    return f


def test_cli_writes_csv_and_plots(case_file, tmp_path):
    out = tmp_path / "out"
    res = CliRunner().invoke(app, ["contact", str(case_file), "-o", str(out)])
    assert res.exit_code == 0, res.output
    with open(out / "contact.csv") as fh:
        rows = list(csv.reader(fh))
    assert rows[0] == ["separation_m", "pressure_Pa", "area_ratio"]
    data = np.array(rows[1:], float)
    assert np.all(np.diff(data[:, 0]) > 0) and np.all(np.diff(data[:, 1]) < 0)
    assert np.all((data[:, 2] > 0) & (data[:, 2] < 1))
    for png in ("psd.png", "contact_curves.png", "rubber_friction.png"):  # nbr70: Prony
        assert (out / png).read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    # the API gives the same table (same cached object inputs)
    t = contact_table_for_case(case_from_dict(BASE))
    np.testing.assert_allclose(data[:, 0], t.separation, rtol=1e-8)  # 10 printed digits
    assert not [p for p in tmp_path.iterdir() if p.name.startswith(".contact-")]  # no temp left


def test_missing_material_is_a_clear_error(tmp_path):
    d = {k: v for k, v in BASE.items() if k != "material"}
    f = tmp_path / "c.toml"
    f.write_text(_toml(d))
    out = tmp_path / "out"
    res = CliRunner().invoke(app, ["contact", str(f), "-o", str(out)])
    assert res.exit_code != 0
    assert isinstance(res.exception, CaseError)
    assert "[material]" in str(res.exception) and "contact.modulus" in str(res.exception)
    assert not out.exists()  # nothing written


def test_smooth_rod_has_no_curves(tmp_path):
    d = {**BASE, "rod": {"roughness": "smooth"}}
    with pytest.raises(CaseError, match="smooth"):
        from sealehl.cli.contact import write_contact_files

        write_contact_files(case_from_dict(d), tmp_path / "o")
    assert float(contact_table_for_case(case_from_dict(d)).pressure_at(0.0)) == 0.0


def test_case_errors_name_the_field():
    with pytest.raises(CaseError, match="rod.*hurst, q0, q1"):
        case_from_dict({**BASE, "rod": {"roughness": "self-affine", "hurst": 0.8}})
    with pytest.raises(CaseError, match="only apply to roughness = 'self-affine'"):
        case_from_dict({**BASE, "rod": {"roughness": "ground-steel", "hurst": 0.8}})
    with pytest.raises(CaseError, match="modulus_source"):
        case_from_dict({**BASE, "contact": {"modulus_source": "fast"}})
    with pytest.raises(CaseError, match="gamma"):
        case_from_dict({**BASE, "contact": {"gamma": 1.5}})
    with pytest.raises(CaseError, match="psd_file"):
        psd_for_case(case_from_dict({**BASE, "rod": {"psd_file": "nope.csv"}}))


def test_self_affine_and_file_spectra(tmp_path):
    rod = {"roughness": "self-affine", "hurst": 0.8, "q0": "1e4 1/m", "q_roll_off": "1e5 1/m",
           "q1": "1e8 1/m", "rms_height": "0.25 um"}
    s = psd_for_case(case_from_dict({**BASE, "rod": rod}))
    assert s.rms_height == pytest.approx(0.25e-6, rel=1e-12)
    f = tmp_path / "psd.csv"
    f.write_text("q,C\n" + "".join(f"{float(a)!r},{float(b)!r}\n" for a, b in zip(s.q, s.C)))
    c = case_from_dict({**BASE, "rod": {"psd_file": "psd.csv"}})
    from_file = psd_for_case(c, base_dir=tmp_path)  # relative to the case folder
    np.testing.assert_allclose(from_file.C, s.C, rtol=1e-15)


def test_modulus_sources():
    G = 2 * (-0.0416e6 + 1.62e6)
    K = 2 / 0.0257e-6
    E = 9 * K * G / (3 * K + G)
    nu = (3 * K - 2 * G) / (2 * (3 * K + G))
    relaxed, how = contact_modulus_for_case(case_from_dict(BASE))
    assert relaxed == pytest.approx(E / (1 - nu**2), rel=1e-12) and "relaxed" in how
    given, _ = contact_modulus_for_case(case_from_dict({**BASE, "contact": {"modulus": "8 MPa"}}))
    assert given == 8e6
    hz, how = contact_modulus_for_case(
        case_from_dict({**BASE, "contact": {"modulus_source": "10 Hz"}}))
    assert hz > relaxed and "10 Hz" in how  # the NBR 70 series stiffens with frequency
    inst, _ = contact_modulus_for_case(
        case_from_dict({**BASE, "contact": {"modulus_source": "instantaneous"}}))
    assert inst > hz


def test_cli_override_changes_gamma(case_file, tmp_path):
    res = CliRunner().invoke(app, ["contact", str(case_file), "-o", str(tmp_path / "g"),
                                   "--set", "contact.gamma=0.6", "--no-plots"])
    assert res.exit_code == 0, res.output
    g = np.loadtxt(tmp_path / "g" / "contact.csv", delimiter=",", skiprows=1)
    t45 = contact_table_for_case(case_from_dict(BASE))
    # at the same pressure the larger gamma gives a larger separation (u ∝ γ at small p)
    p = g[-1, 1]
    u45 = float(np.interp(np.log(p), np.log(t45.pressure[::-1]), t45.separation[::-1]))
    assert g[-1, 0] / u45 == pytest.approx(0.6 / 0.45, rel=0.1)


def test_friction_curve_for_case():
    mu = friction_curve_for_case(case_from_dict(BASE), np.logspace(-6, 0, 7), 1e6)
    assert np.all(mu > 0) and np.all(np.isfinite(mu))
    assert math.isfinite(float(mu.max()))


def test_example_case_runs(tmp_path):
    # the shipped example: E* = 12.1 MPa from the paper's constants; at 0.5 MPa nominal solid
    # pressure the ground-steel rod sits at a separation of a few nm (4.5 nm measured)
    from pathlib import Path

    from sealehl.case import load_case

    example = Path(__file__).resolve().parents[2] / "examples" / "contact" / "rig_contact.toml"
    res = CliRunner().invoke(app, ["contact", str(example), "-o", str(tmp_path / "ex"),
                                   "--no-plots"])
    assert res.exit_code == 0, res.output
    t = contact_table_for_case(load_case(example))
    assert t.E_star == pytest.approx(12.1e6, rel=0.01)
    h = float(np.interp(np.log(0.5e6), np.log(t.pressure[::-1]), t.separation[::-1]))
    assert 1e-9 < h < 1e-7
