"""The ``railsim contact`` commands end to end (real files, real CLI)."""

import json

import numpy as np
import pyarrow.parquet as pq
import pytest
from numpy.testing import assert_allclose
from typer.testing import CliRunner

from railsim.cli import app
from railsim.contact.hertz import contact_modulus, hertz

runner = CliRunner()


def test_geometry_writes_csv_parquet_png(tmp_path):
    res = runner.invoke(app, ["contact", "geometry", "--range", "8", "--step", "0.5", "-o", str(tmp_path)])
    assert res.exit_code == 0, res.output
    assert "equivalent conicity" in res.output
    csv = np.genfromtxt(tmp_path / "contact_geometry.csv", delimiter=",", names=True)
    assert_allclose(csv["y_mm"][[0, -1]], [-8.0, 8.0])
    tab = pq.read_table(tmp_path / "contact_geometry.parquet")
    assert_allclose(tab.column("delta_r_mm").to_numpy(), csv["delta_r_mm"], rtol=1e-7)
    assert b"equivalent_conicity" in b"".join(tab.schema.metadata.keys())
    png = (tmp_path / "contact_geometry.png").read_bytes()
    assert png[:8] == b"\x89PNG\r\n\x1a\n" and len(png) > 10000


def test_geometry_off_centre_wheels_and_conicity_function(tmp_path):
    """Wheels of 460/459 mm radius (EN 15302 cases E5-E8): the no-roll delta_r is shifted
    by exactly 1 mm, the oscillation centred off y = 0, and the conicity function table
    gives both conventions up to the flange-contact amplitude."""
    res = runner.invoke(app, ["contact", "geometry", "--range", "9", "--step", "0.1", "--radius-right", "459",
                              "-o", str(tmp_path / "off")])
    assert res.exit_code == 0, res.output
    res0 = runner.invoke(app, ["contact", "geometry", "--range", "9", "--step", "0.1", "-o", str(tmp_path / "c")])
    assert res0.exit_code == 0, res0.output
    off = np.genfromtxt(tmp_path / "off" / "contact_geometry.csv", delimiter=",", names=True)
    cen = np.genfromtxt(tmp_path / "c" / "contact_geometry.csv", delimiter=",", names=True)
    assert_allclose(off["delta_r_noroll_mm"], cen["delta_r_noroll_mm"] + 1.0, atol=1e-6)
    meta = pq.read_table(tmp_path / "off" / "contact_geometry.parquet").schema.metadata
    y0 = float(meta[b"equilibrium_y_mm"])
    assert y0 < -1.0  # delta_r = r_left - r_right = 0 where the right wheel runs on a larger radius
    assert_allclose(np.interp(y0, cen["y_mm"], cen["delta_r_noroll_mm"]), -1.0, atol=1e-3)
    assert b"*_noroll: EN 15302" in meta[b"column_conventions"]
    con = np.genfromtxt(tmp_path / "c" / "contact_geometry_conicity.csv", delimiter=",", names=True)
    i3 = np.argmin(np.abs(con["amplitude_mm"] - 3.0))
    assert_allclose(con["tan_gamma_e_noroll"][i3], float(pq.read_table(tmp_path / "c" / "contact_geometry.parquet")
                                                         .schema.metadata[b"equivalent_conicity"]), rtol=5e-6)  # CSV: 6 digits
    fa = float(pq.read_table(tmp_path / "c" / "contact_geometry.parquet").schema.metadata[b"flange_contact_amplitude_mm"])
    assert 5.0 < fa < 8.0
    assert np.all(con["beyond_flange_contact"][con["amplitude_mm"] > fa + 1e-9] == 1.0)


def test_solve_json_matches_hertz(tmp_path):
    case = tmp_path / "case.yaml"
    case.write_text("geometry: {type: curvatures, A: 1.087, B: 3.0}\n"
                    "material: {E: 2.1e11, nu: 0.3}\nnormal_force: 1.0e5\n"
                    "creepage: {xi: 0.5, eta: 0.0, phi: 0.0}\nfriction: 0.3\n"
                    "tangential_model: fastsim\n")
    res = runner.invoke(app, ["contact", "solve", str(case), "--json"])
    assert res.exit_code == 0, res.output
    out = json.loads(res.output)
    for key in ("a", "b", "p_max", "approach", "area", "Fx", "Fy", "Mz", "normal_model", "tangential_model"):
        assert key in out
    a, b, p0, d = hertz(1.087, 3.0, contact_modulus(2.1e11, 0.3), 1e5)
    # contact solve runs the dynamics' kernel, whose Hertz is the tabulated unit solution
    # (relative error below 1e-7, tests/contact/test_hertz.py), not the exact AGM solution
    assert_allclose([out["a"], out["b"], out["p_max"], out["approach"]], [a, b, p0, d], rtol=1e-7)
    assert_allclose(out["area"], np.pi * a * b, rtol=2e-7)
    assert_allclose(abs(out["Fx"]), 0.3e5, rtol=0.01)  # full sliding: mu N


def test_solve_semi_axes_and_profiles(tmp_path):
    case = tmp_path / "ab.yaml"
    case.write_text("geometry: {type: semi_axes, a: 0.006, b: 0.004}\nnormal_force: 8.0e4\n"
                    "tangential_model: kalker_linear\ncreepage: {xi: 1.0e-4}\n")
    res = runner.invoke(app, ["contact", "solve", str(case), "--json"])
    assert res.exit_code == 0, res.output
    out = json.loads(res.output)
    assert_allclose([out["a"], out["b"]], [0.006, 0.004], rtol=1e-7)  # tabulated Hertz in the kernel
    case2 = tmp_path / "prof.yaml"
    case2.write_text("geometry: {type: profiles, wheel: S1002, rail: 60E1, lateral_shift_mm: 2}\n"
                     "approach: 1.0e-4\ntangential_model: polach\n")
    res = runner.invoke(app, ["contact", "solve", str(case2), "--json"])
    assert res.exit_code == 0, res.output
    out = json.loads(res.output)
    assert out["N"] > 1e4 and 0 < out["contact_angle"] < 0.5


@pytest.mark.parametrize("text, field, words", [
    ("geometry: {type: curvatures, A: 1.0, B: 2.0}\nnormal_forc: 1.0e5\n", "normal_forc", "unknown field"),
    ("geometry: {type: curvatures, A: -1.0, B: 2.0}\nnormal_force: 1.0e5\n", "geometry.A", "greater than or equal to 0.001"),
    ("geometry: {type: curvatures, A: 1.0, B: 2.0}\n", None, "exactly one of 'normal_force'"),
    ("geometry: {type: curvatures, A: 1.0, B: 2.0}\nnormal_force: 1.0e5\ntangential_model: fastsimm\n",
     "tangential_model", "fastsim"),
    ("geometry: {type: profiles, wheel: S1003}\nnormal_force: 1.0e5\n", "geometry.wheel", "unknown wheel profile 'S1003'"),
    ("geometry: {type: curvatures, A: 1.0, B: 2.0\nnormal_force: 1.0e5\n", None, "not valid YAML"),
])
def test_solve_errors_name_file_and_field(tmp_path, text, field, words):
    case = tmp_path / "bad.yaml"
    case.write_text(text)
    res = runner.invoke(app, ["contact", "solve", str(case)])
    assert res.exit_code == 2
    msg = " ".join(res.output.split())
    assert "bad.yaml" in msg and words in msg, msg
    if field:
        assert field in msg, msg
    assert "Traceback" not in res.output


def test_geometry_errors(tmp_path):
    res = runner.invoke(app, ["contact", "geometry", "--wheel", "nosuch.prw", "-o", str(tmp_path)])
    assert res.exit_code == 2
    assert "unknown wheel profile 'nosuch.prw'" in " ".join(res.output.split())
    cfg = tmp_path / "g.yaml"
    cfg.write_text("wheel: S1002\ngauge: 1435\n")
    res = runner.invoke(app, ["contact", "geometry", str(cfg), "-o", str(tmp_path)])
    assert res.exit_code == 2
    assert "g.yaml" in res.output and "gauge" in res.output and "unknown field" in res.output
    res = runner.invoke(app, ["contact", "geometry", "--inclination", "1-40", "-o", str(tmp_path)])
    assert res.exit_code == 2 and "inclination" in res.output


def test_schema_export(tmp_path):
    res = runner.invoke(app, ["schema", "-o", str(tmp_path)])
    assert res.exit_code == 0, res.output
    s = json.loads((tmp_path / "contact_case.schema.json").read_text())
    assert s["additionalProperties"] is False
    assert "track.schema.json" in {p.name for p in tmp_path.iterdir()}


@pytest.mark.parametrize("text,field", [
    ("geometry: {type: curvatures, A: 1.0, B: 2.0}\nnormal_force: 1.0e5\ncreepage: {xi: .nan}\n", "creepage.xi"),
    ("geometry: {type: curvatures, A: 1.0, B: 2.0}\nnormal_force: .inf\n", "normal_force"),
    ("geometry: {type: curvatures, A: .inf, B: 2.0}\nnormal_force: 1.0e5\n", "geometry.A"),
    ("geometry: {type: curvatures, A: 1.0, B: 2.0}\nnormal_force: 1.0e5\nfriction: .nan\n", "friction"),
])
def test_non_finite_numbers_refused(tmp_path, text, field):
    """NaN and infinite numbers are refused with the field named (exit 2), never solved to NaN."""
    case = tmp_path / "nf.yaml"
    case.write_text(text)
    res = runner.invoke(app, ["contact", "solve", str(case), "--json"])
    assert res.exit_code == 2, res.output
    assert f"field '{field}'" in res.output and "finite" in res.output


def test_non_finite_result_is_an_error():
    from railsim.commands.contact import check_finite
    from railsim.errors import RailsimInputError

    check_finite({"N": 1.0, "name": "x"})  # finite: nothing
    with pytest.raises(RailsimInputError, match="not finite"):
        check_finite({"N": float("nan"), "Fx": 1.0}, "case.yaml")


def test_conicity_command_on_the_en15302_reference_table(tmp_path):
    """EN 15302:2008+A1 Annex E case E7 (wheel H, 918/920 mm wheels) from the command line:
    tan gamma_e = 0.270 at 3 mm (Annex F window 0.220-0.320), the function written as CSV."""
    from pathlib import Path

    table = Path(__file__).parents[1] / "analysis" / "data" / "en15302_delta_r_E7.csv"
    res = runner.invoke(app, ["contact", "conicity", str(table), "--amplitude", "3", "-o", str(tmp_path / "f.csv")])
    assert res.exit_code == 0, res.output
    f = np.genfromtxt(tmp_path / "f.csv", delimiter=",", names=True)
    t3 = f["tan_gamma_e"][np.argmin(np.abs(f["amplitude_mm"] - 3.0))]
    assert abs(t3 - 0.270) < 0.001 and "0.2699" in res.output
    bad = runner.invoke(app, ["contact", "conicity", str(table), "--column", "dr"])
    assert bad.exit_code == 2 and "field 'dr'" in bad.output.replace("\n", " ")
    far = runner.invoke(app, ["contact", "conicity", str(table), "--amplitude", "8"])
    assert far.exit_code == 2 and "leaves the delta_r table" in far.output.replace("\n", " ")
