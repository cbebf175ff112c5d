"""`sealehl material fit / fit-prony` and the [material] case section."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from typer.testing import CliRunner

from sealehl.build.material import material_for_case
from sealehl.case import case_from_dict
from sealehl.cli import app
from sealehl.errors import CaseError
from sealehl.materials import Hyperelastic, Viscoelastic, small_strain_moduli
from sealehl.materials.viscoelastic import wlf_shift

EXAMPLES = Path(__file__).resolve().parents[2] / "examples" / "materials"
runner = CliRunner()


def test_fit_json_si_and_plot(tmp_path):
    # --json gives SI values (D1 in 1/Pa) and the paper's constants back from the synthetic
    # example (1 % noise): C01 within 2 %, C10 within 0.03 MPa; -o writes the Fig. 3-like PNG
    res = runner.invoke(app, ["material", "fit", str(EXAMPLES / "nbr70_stress_stretch.csv"),
                              "--model", "mooney-rivlin", "--d1", "0.0257 1/MPa", "--json",
                              "-o", str(tmp_path)])
    assert res.exit_code == 0, res.output
    d = json.loads(res.output)
    assert d["D1"] == pytest.approx(2.57e-8, rel=1e-12)
    assert d["C01"] == pytest.approx(1.62e6, rel=0.02)
    assert abs(d["C10"] + 0.0416e6) < 0.03e6
    assert d["rms_relative_error"] < 0.02
    assert set(d["drucker_stable_stretch"]) == {"uniaxial", "biaxial", "planar"}
    png = tmp_path / "material_fit.png"
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_fit_text_output_names_stability():
    res = runner.invoke(app, ["material", "fit", str(EXAMPLES / "nbr70_stress_stretch.csv"),
                              "--model", "neo-hooke"])
    assert res.exit_code == 0, res.output
    assert "C10" in res.output and "Drucker-stable" in res.output


def test_fit_prony_json_wlf_and_plot(tmp_path):
    # non-negative terms, sum g < 1, a fit within the 2 % noise of the example; the WLF shift
    # to 40 degC multiplies every tau by a_T = 10^(-17.44*20/(51.6+20))
    res = runner.invoke(app, ["material", "fit-prony", str(EXAMPLES / "nbr70_dma.csv"),
                              "--per-decade", "2", "--wlf", "17.44,51.6,20", "--temperature", "40",
                              "--json", "-o", str(tmp_path)])
    assert res.exit_code == 0, res.output
    d = json.loads(res.output)
    g = np.array(d["g"])
    assert np.all(g > 0) and g.sum() < 1
    assert d["rms_relative_error"] < 0.03
    aT = 10 ** (-17.44 * 20 / (51.6 + 20))
    assert d["wlf"]["a_T"] == pytest.approx(aT, rel=1e-12)
    np.testing.assert_allclose(d["wlf"]["tau_at_temperature_s"], np.array(d["tau_s"]) * aT)
    assert (tmp_path / "prony_fit.png").read_bytes()[:4] == b"\x89PNG"


def test_bad_inputs_raise_case_error(tmp_path):
    bad = tmp_path / "bad.csv"
    bad.write_text("stretch,stress_Pa,mode\n1.2,1e5,shear\n")
    res = runner.invoke(app, ["material", "fit", str(bad)])
    assert isinstance(res.exception, CaseError) and "column 'mode'" in str(res.exception)
    res = runner.invoke(app, ["material", "fit", str(EXAMPLES / "nbr70_stress_stretch.csv"),
                              "--model", "mooney"])
    assert isinstance(res.exception, CaseError) and "mooney-rivlin" in str(res.exception)
    res = runner.invoke(app, ["material", "fit-prony", str(EXAMPLES / "nbr70_dma.csv"),
                              "--wlf", "17.44,51.6"])
    assert isinstance(res.exception, CaseError)


def test_bad_csv_exit_code_2(tmp_path):
    # through the console entry point: exit 2, one message naming the column, no traceback
    bad = tmp_path / "bad.csv"
    bad.write_text("frequency,storage_Pa,loss_Pa\n1,1e6,1e5\n")
    exe = Path(sys.executable).with_name("sealehl")
    proc = subprocess.run([str(exe), "material", "fit-prony", str(bad)], capture_output=True,
                          text=True, timeout=120, check=False)
    assert proc.returncode == 2
    assert "frequency_Hz" in proc.stderr and "Traceback" not in proc.stderr


def test_wlf_shift_formula():
    # log10 a_T = -C1 (T - Tref) / (C2 + T - Tref); a_T(Tref) = 1
    assert wlf_shift(20.0, 20.0, 17.44, 51.6) == 1.0
    assert np.log10(wlf_shift(-23.0, 20.0, 8.86, 101.6)) == pytest.approx(8.86 * 43 / 58.6)
    with pytest.raises(CaseError, match="C2"):
        wlf_shift(-60.0, 20.0, 17.44, 51.6)


BASE_CASE = {
    "geometry": {"kind": "slider", "profile": "taper", "h_inlet": 5e-5, "h_outlet": 1e-5},
    "lubricant": {"dynamic_viscosity": 0.12},
}


def _case(material: dict):
    return case_from_dict({**BASE_CASE, "material": material})


def test_case_material_section_units_and_nbr70():
    # units parse to SI (D1 "0.0257 1/MPa" -> 2.57e-8 1/Pa) and prony = "nbr70" gives the
    # bundled viscoelastic set whose long-term moduli are the paper's (E = 9.344 MPa)
    case = _case({"model": "mooney-rivlin", "C10": "-0.0416 MPa", "C01": "1.62 MPa",
                  "D1": "0.0257 1/MPa", "density": "1.25 g/cm^3", "prony": "nbr70"})
    assert case.material.D1 == pytest.approx(2.57e-8, rel=1e-12)
    assert case.material.density == pytest.approx(1250.0)
    mat = material_for_case(case.material)
    assert isinstance(mat, Viscoelastic) and mat.n_terms == 26
    assert small_strain_moduli(material_for_case(case.material))[2] == pytest.approx(9.344e6, rel=1e-3)
    table = _case({"model": "neo-hooke", "C10": "0.5 MPa", "D1": "1e-3 1/MPa",
                   "prony": [[0.3, "10 ms"], [0.2, 1.0]]}).material
    vis = material_for_case(table)
    np.testing.assert_allclose(vis.tau, [0.01, 1.0])
    assert isinstance(material_for_case(_case({"model": "neo-hooke", "C10": 5e5, "D1": 1e-9}).material),
                      Hyperelastic)
    # Yeoh's C20, C30 are optional (default 0)
    yeoh = material_for_case(_case({"model": "yeoh", "C10": "0.5 MPa", "C20": "-0.01 MPa",
                            "D1": "1e-3 1/MPa"}).material)
    assert yeoh.params == {"C10": 5e5, "C20": -1e4, "C30": 0.0, "D1": 1e-9}


@pytest.mark.parametrize(
    "material,match",
    [
        ({"model": "mooney-rivlin", "C10": "0.1 MPa", "D1": "0.0257 1/MPa"}, "missing C01"),
        ({"model": "neo-hooke", "C10": 1e5, "C01": 1e5, "D1": 1e-9}, "C01 does not belong"),
        ({"model": "neo-hook", "C10": 1e5, "D1": 1e-9}, "Did you mean 'neo-hooke'"),
        ({"model": "neo-hooke", "C10": 1e5, "D1": "0.0257 MPa"}, "material.D1.*not a inverse"),
        ({"model": "neo-hooke", "C10": 1e5, "D1": 1e-9, "prony": [[0.7, 1.0], [0.4, 2.0]]},
         "sum of g < 1"),
        ({"model": "neo-hooke", "C10": 1e5, "D1": 1e-9, "prony": "nbr-70"}, "material.prony"),
        ({"model": "neo-hooke", "C10": 1e5, "D1": 1e-9, "c10": 1}, "Did you mean 'C10'"),
    ],
)
def test_case_material_errors(material, match):
    with pytest.raises(CaseError, match=match):
        _case(material)
