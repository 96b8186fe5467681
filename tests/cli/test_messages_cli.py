"""Error messages through the real CLI: printed literally, one line, exit code 2 (issue 11)."""

from pathlib import Path

import yaml
from typer.testing import CliRunner

from railsim.cli import app

ROOT = Path(__file__).resolve().parents[2]
runner = CliRunner()


def _scenario(tmp_path, name, text):
    p = tmp_path / name
    p.write_text(text)
    return p


def test_messages_are_printed_literally_not_as_markup(tmp_path):
    # a file name with rich markup and an emoji code in it: printed as it is
    d = tmp_path / "[s]:x:[bold]"
    d.mkdir()
    p = d / "a.yaml"
    sc = yaml.safe_load((ROOT / "scenarios" / "seed001_R450.yaml").read_text())
    sc["speedd"] = 1
    p.write_text(yaml.safe_dump(sc))
    res = runner.invoke(app, ["run", str(p), "-o", str(tmp_path / "x.mcap")])
    assert res.exit_code == 2, res.output
    assert "[s]:x:[bold]" in res.output and "speedd" in res.output and "unknown field" in res.output
    err = [ln for ln in res.output.splitlines() if ln.startswith("error: ")]
    assert len(err) == 1 and "[s]:x:[bold]/a.yaml, field 'speedd'" in err[0] and "[/" not in res.output


def test_a_key_given_twice_is_refused_with_its_lines(tmp_path):
    text = (ROOT / "scenarios" / "seed001_R450.yaml").read_text().replace(
        "name: seed001_R450", "name: seed001_R450\nspeed: {value: 30.0, unit: km/h}")
    p = _scenario(tmp_path, "dup.yaml", text)
    res = runner.invoke(app, ["run", str(p), "-o", str(tmp_path / "x.mcap")])
    assert res.exit_code == 2
    assert "key 'speed' is given twice" in res.output and "dup.yaml" in res.output


def test_an_override_value_that_is_not_yaml(tmp_path):
    res = runner.invoke(app, ["run", str(ROOT / "scenarios" / "seed001_R450.yaml"), "-o", str(tmp_path / "x.mcap"),
                              "--set", "speed.value={"])
    assert res.exit_code == 2 and "not valid YAML" in res.output and "speed.value={" in res.output
    assert "Traceback" not in res.output
