"""`railsim batch`, `railsim plot study` and `railsim run --set` into the vehicle and track files,
through the real CLI."""

from pathlib import Path

import yaml
from typer.testing import CliRunner

from railsim.cli import app

ROOT = Path(__file__).resolve().parents[2]
runner = CliRunner()


def test_batch_one_run_then_resume_and_plot(tmp_path):
    st = {"name": "one", "scenario": str(ROOT / "scenarios" / "seed001_R450.yaml"),
          "set": {"distance": 0.5, "start_station": 100.0, "output.rate_hz": 100}, "design": "one_at_a_time",
          "factors": {"vehicle.wheelsets.*.nominal_radius": [0.46]}, "cross": {"track.segments.2.radius": [450.0]}}
    p = tmp_path / "one.yaml"
    p.write_text(yaml.safe_dump(st))
    out = tmp_path / "res"
    res = runner.invoke(app, ["batch", str(p), "-j", "1", "-o", str(out), "--csv"])
    assert res.exit_code == 0, res.output
    assert "1 runs: 1 run now, 0 already done; status completed 1" in res.output
    assert (out / "results.parquet").is_file() and (out / "results.csv").is_file()
    res = runner.invoke(app, ["batch", str(p), "-j", "1", "-o", str(out), "--resume"])
    assert res.exit_code == 0 and "0 run now, 1 already done" in res.output, res.output
    res = runner.invoke(app, ["plot", "study", str(out)])
    assert res.exit_code == 0, res.output
    assert "wrote" in res.output and len(list((out / "plots").glob("*.png"))) == 1


def test_a_bad_override_is_one_message_and_exit_code_2(tmp_path):
    res = runner.invoke(app, ["run", str(ROOT / "scenarios" / "seed001_R450.yaml"), "-o", str(tmp_path / "x.mcap"),
                              "--set", "vehicle.wheelsets.*.radius=0.4"])
    assert res.exit_code == 2
    assert "manchester_wagon.yaml" in res.output and "wheelsets.*.radius" in res.output
    assert "not a field" in res.output and not (tmp_path / "x.mcap").exists()
    st = {"name": "bad", "scenario": str(ROOT / "scenarios" / "seed001_R450.yaml"),
          "factors": {"track.segments.9.radius": [100.0]}}
    p = tmp_path / "bad.yaml"
    p.write_text(yaml.safe_dump(st))
    res = runner.invoke(app, ["batch", str(p), "-o", str(tmp_path / "bad")])
    assert res.exit_code == 2 and "index 9 does not exist" in res.output and not (tmp_path / "bad").exists()
    p.write_text(yaml.safe_dump({**st, "desing": "grid"}))
    res = runner.invoke(app, ["batch", str(p)])
    assert res.exit_code == 2 and "desing" in res.output and "unknown field" in res.output
