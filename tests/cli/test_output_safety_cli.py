"""Output safety of `railsim run` (issue 11): no input file destroyed, no good output lost, no name
escaping the working folder."""

import os
from pathlib import Path

from typer.testing import CliRunner

from railsim.cli import app

ROOT = Path(__file__).resolve().parents[2]
SCEN = ROOT / "scenarios" / "seed001_R450.yaml"
runner = CliRunner()


def test_the_output_cannot_be_an_input_file(tmp_path):
    before = SCEN.read_bytes()
    for target in (SCEN, ROOT / "tracks" / "seed001_R450.yaml", ROOT / "vehicles" / "manchester_wagon.yaml"):
        res = runner.invoke(app, ["run", str(SCEN), "-o", str(target), "--force", "--set", "distance=0.3"])
        assert res.exit_code == 2 and "one of the run's input files" in res.output, res.output
    assert SCEN.read_bytes() == before


def test_an_existing_file_is_kept_unless_it_is_a_run_or_force_is_given(tmp_path):
    notes = tmp_path / "notes.mcap"
    notes.write_text("my notes")
    res = runner.invoke(app, ["run", str(SCEN), "-o", str(notes), "--set", "distance=0.3"])
    assert res.exit_code == 2 and "not an MCAP file" in res.output and "--force" in res.output
    assert notes.read_text() == "my notes"
    res = runner.invoke(app, ["run", str(SCEN), "-o", str(notes), "--set", "distance=0.3", "--force"])
    assert res.exit_code == 0, res.output
    good = notes.read_bytes()
    assert good[:8] == b"\x89MCAP0\r\n"
    # a run that fails before its first step leaves the good file as it was
    res = runner.invoke(app, ["run", str(SCEN), "-o", str(notes), "--set", "start_station=500"])
    assert res.exit_code == 2 and "does not fit" in res.output
    assert notes.read_bytes() == good and not Path(str(notes) + ".partial").exists()


def test_a_scenario_name_cannot_write_outside_the_working_folder(tmp_path, monkeypatch):
    work = tmp_path / "work"
    work.mkdir()
    monkeypatch.chdir(work)
    res = runner.invoke(app, ["run", str(SCEN), "--set", "distance=0.3", "--set", "name=../../escape"])
    assert res.exit_code == 0, res.output
    assert (work / "escape.mcap").is_file() and not list(tmp_path.glob("*.mcap"))
    assert os.listdir(work) == ["escape.mcap"]
