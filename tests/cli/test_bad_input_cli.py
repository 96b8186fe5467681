"""Each fault class of issue 11's report, through the real CLI: one error line naming the file and the
field, exit code 2, nothing written."""

from pathlib import Path

import pytest
import yaml
from typer.testing import CliRunner

from railsim.cli import app

ROOT = Path(__file__).resolve().parents[2]
SCEN = str(ROOT / "scenarios" / "seed001_R450.yaml")
runner = CliRunner()


@pytest.mark.parametrize("override, file, field, words", [
    ("vehicle.wheelsets.0.inertia=[1120, 0, 1120]", "manchester_wagon.yaml", "wheelsets.0.inertia.1", "greater than 0"),
    ("vehicle.bodies.0.mass=.inf", "manchester_wagon.yaml", "bodies.0.mass", "finite number"),
    ("speed.value=.inf", "seed001_R450.yaml", "speed.value", "finite number"),
    ("speed.value=1e-6", "seed001_R450.yaml", "speed", "outside 0.36-600 km/h"),
    ("speed.value=1000", "seed001_R450.yaml", "speed", "outside 0.36-600 km/h"),
    ("track.segments.0.length=1.0e8", "seed001_R450.yaml", "segments.0.length", "less than or equal to 100000"),
    ("track.segments.0.length=.inf", "seed001_R450.yaml", "segments.0.length", "finite number"),
    ("solver.step=0", "seed001_R450.yaml", "solver.step", "greater than 0"),
    ("solver.step=false", "seed001_R450.yaml", "solver.step", "greater than 0"),
    ("solver.step=-0.001", "seed001_R450.yaml", "solver.step", "greater than 0"),  # ran one step and said done
    ("track.inclination='1:0'", "seed001_R450.yaml", "inclination", "n >= 5"),
    ("track.inclination=1:0", "seed001_R450.yaml", "inclination", "1:40"),  # YAML 1.1 reads 1:0 as 60
])
def test_a_bad_value_in_any_file_is_one_line(tmp_path, override, file, field, words):
    out = tmp_path / "x.mcap"
    res = runner.invoke(app, ["run", SCEN, "-o", str(out), "--set", "distance=0.3", "--set", override])
    assert res.exit_code == 2, res.output
    err = [ln for ln in res.output.splitlines() if ln.startswith("error: ")]
    assert len(err) == 1 and file in err[0] and f"field '{field}'" in err[0] and words in err[0], res.output
    assert not out.exists() and not Path(str(out) + ".partial").exists()


def _case(tmp_path, **kw):
    d = yaml.safe_load((ROOT / "cases" / "curvatures_fastsim.yaml").read_text())
    d.update(kw)
    p = tmp_path / "c.yaml"
    p.write_text(yaml.safe_dump(d))
    return str(p)


@pytest.mark.parametrize("kw, field", [
    ({"normal_force": 1e300}, "normal_force"), ({"geometry": {"type": "curvatures", "A": 1.0, "B": 1e-300}},
                                                "geometry.B"),
    ({"material": {"E": float("inf"), "nu": 0.28}}, "material.E"), ({"creepage": {"xi": float("nan")}}, "creepage.xi"),
])
def test_contact_solve_refuses_values_it_cannot_solve(tmp_path, kw, field):
    res = runner.invoke(app, ["contact", "solve", _case(tmp_path, **kw), "--json"])
    assert res.exit_code == 2 and f"field '{field}'" in res.output, res.output


def test_contact_geometry_refuses_a_step_that_would_need_gigabytes(tmp_path):
    res = runner.invoke(app, ["contact", "geometry", "--step", "1e-9", "-o", str(tmp_path / "g")])
    assert res.exit_code == 2 and "step_mm" in res.output and "0.001" in res.output, res.output
