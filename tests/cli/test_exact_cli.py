"""``railsim contact solve`` with Kalker's exact theory (real files, real CLI)."""

import json
from pathlib import Path

import numpy as np
import pytest
from numpy.testing import assert_allclose
from typer.testing import CliRunner

from railsim.cli import app
from railsim.contact.hertz import contact_modulus, hertz

runner = CliRunner()
ROOT = Path(__file__).resolve().parents[2]

QUADRIC = """geometry: {type: curvatures, A: 0.6, B: 1.2}
material: {E: 2.1e11, nu: 0.28}
normal_force: 2.0e4
creepage: {xi: 0.0, eta: 0.0, phi: 0.0}
friction: 0.3
speed: 5.0
normal_model: exact
tangential_model: exact
exact: {nx: 40, ny: 40}
"""

PROFILES = """geometry:
  type: profiles
  wheel: S1002
  rail: 60E1
  inclination: "1:40"
  lateral_shift_mm: 3.0
  side: left
material: {G: 8.2e10, nu: 0.28}
{load}
creepage: {xi: -0.001, eta: 0.0005, phi: -0.2}
friction: 0.3
speed: 16.7
normal_model: exact
tangential_model: exact
exact: {nx: 32, ny: 32}
"""


def _solve(tmp_path, text, name="c.yaml", extra=()):
    f = tmp_path / name
    f.write_text(text)
    res = runner.invoke(app, ["contact", "solve", str(f), "--json", *extra])
    assert res.exit_code == 0, res.output
    return json.loads(res.stdout)


def test_quadric_normal_problem_is_hertz(tmp_path):
    """Without creepage the exact normal problem of two quadrics is Hertz's (Johnson 1985 §4.2):
    force, semi-axes within one element, peak pressure and approach within 0.5 %."""
    r = _solve(tmp_path, QUADRIC)
    a, b, p0, d = hertz(0.6, 1.2, contact_modulus(2.1e11, 0.28, 2.1e11, 0.28), 2.0e4)
    assert_allclose(r["N"], 2.0e4, rtol=1e-9)
    dx, dy = 2 * 1.25 * a / 40, 2 * 1.25 * b / 40
    assert abs(r["a"] - a) <= dx and abs(r["b"] - b) <= dy
    assert_allclose(r["p_max"], p0, rtol=5e-3)
    assert_allclose(r["approach"], d, rtol=5e-3)
    assert abs(r["Fx"]) < 1e-6 and abs(r["Fy"]) < 1e-6  # no creepage, no traction (same materials)


def test_quadric_full_slip_and_plots(tmp_path):
    """At large creepage the whole patch slides and |F| = mu N; --plots writes one PNG per contact."""
    text = QUADRIC.replace("xi: 0.0, eta: 0.0", "xi: 0.02, eta: -0.02")
    r = _solve(tmp_path, text, extra=["--plots", str(tmp_path / "png")])
    assert_allclose((r["Fx"] ** 2 + r["Fy"] ** 2) ** 0.5, 0.3 * 2.0e4, rtol=2e-3)
    assert r["Fx"] < 0 < r["Fy"]
    assert r["adhesion_area"] == 0.0 and r["slip_area"] == pytest.approx(r["area"])
    assert_allclose(r["power"], 0.3 * 2.0e4 * 0.02 * 2 ** 0.5 * 5.0, rtol=0.02)  # mu N |s| V
    png = (tmp_path / "png" / "c_contact1.png").read_bytes()
    assert png[:8] == b"\x89PNG\r\n\x1a\n" and len(png) > 20000


def test_profiles_force_and_approach_agree_and_are_close_to_hertz(tmp_path):
    """S1002 on 60E1 at y = 3 mm (tread): solving for 10 kN and then for the approach it found
    gives 10 kN back; the patch is within 5 % of the Hertz ellipse of the same contact."""
    r = _solve(tmp_path, PROFILES.replace("{load}", "normal_force: 1.0e4"))
    assert r["n_contacts"] == 1
    assert_allclose(r["N_total"], 1.0e4, rtol=1e-6)
    r2 = _solve(tmp_path, PROFILES.replace("{load}", f"approach: {r['approach']!r}"), "d.yaml")
    assert_allclose(r2["N_total"], 1.0e4, rtol=1e-3)
    h = _solve(tmp_path, PROFILES.replace("{load}", "normal_force: 1.0e4").replace("normal_model: exact",
               "normal_model: hertz").replace("tangential_model: exact", "tangential_model: fastsim"), "h.yaml")
    assert_allclose([r["a"], r["b"], r["p_max"]], [h["a"], h["b"], h["p_max"]], rtol=0.05)
    assert_allclose(r["contact_angle"], h["contact_angle"], atol=1e-3)


def test_exact_needs_both_models_and_a_large_enough_grid(tmp_path):
    f = tmp_path / "m.yaml"
    f.write_text(QUADRIC.replace("tangential_model: exact", "tangential_model: fastsim"))
    res = runner.invoke(app, ["contact", "solve", str(f)])
    assert res.exit_code == 2 and "set both normal_model and tangential_model to 'exact'" in res.output
    f.write_text(QUADRIC.replace("exact: {nx: 40, ny: 40}", "exact: {nx: 40, ny: 40, margin: 1.0}"))
    res = runner.invoke(app, ["contact", "solve", str(f)])
    assert res.exit_code == 2 and "exact.margin" in res.output
    f.write_text(QUADRIC.replace("normal_model: exact", "normal_model: hertz").replace(
        "tangential_model: exact", "tangential_model: fastsim"))
    res = runner.invoke(app, ["contact", "solve", str(f), "--plots", str(tmp_path)])
    assert res.exit_code == 2 and "--plots draws the exact solver's fields" in res.output


def test_seed002_dual_contact_load_split(tmp_path):
    """Seed 002's dual contact (flange root and tread at once): the exact solver's split of the
    vertical forces against Hertz on the same two contacts (a second method: each contact's own
    compliance), and seed 002's equal-stiffness rule (delta1/delta2)^1.5 from the reported
    vertical penetrations."""
    case = ROOT / "cases" / "seed002_dual_contact.yaml"
    r = _solve(tmp_path, case.read_text().replace("{nx: 40, ny: 40, margin: 1.5}", "{nx: 32, ny: 32, margin: 1.5}"))
    assert r["n_contacts"] == 2
    assert_allclose(sum(c["normal_force"] for c in r["contacts"]), 1.0e4, rtol=1e-6)
    c1, c2 = sorted(r["contacts"], key=lambda c: -c["vertical_force"])
    assert_allclose(r["load_split_rule"], (c1["vertical_approach"] / c2["vertical_approach"]) ** 1.5, rtol=1e-12)
    h = _solve(tmp_path, case.read_text().replace("normal_model: exact", "normal_model: hertz").replace(
        "tangential_model: exact", "tangential_model: fastsim"), "h.yaml")
    hv = sorted((c["normal_force"] * np.cos(c["contact_angle"]) for c in h["contacts"]), reverse=True)
    assert_allclose(r["load_split"], hv[0] / hv[1], rtol=0.03)
    assert r["load_split_rule"] > 1.5 * r["load_split"]  # the rule's equal stiffness does not hold here
