"""`railsim run`, `railsim info` and `railsim replay` through the real CLI."""

from pathlib import Path

from typer.testing import CliRunner

from railsim.cli import app

ROOT = Path(__file__).resolve().parents[2]
runner = CliRunner()


def test_run_info_replay(tmp_path, monkeypatch):
    for var in ("HOME", "XDG_CONFIG_HOME", "XDG_DATA_HOME", "XDG_CACHE_HOME"):
        monkeypatch.setenv(var, str(tmp_path / "home"))
    monkeypatch.setenv("CI", "1")
    out = tmp_path / "r.mcap"
    res = runner.invoke(app, ["run", str(ROOT / "scenarios" / "seed001_R450.yaml"), "-o", str(out),
                              "--set", "distance=3"])
    assert res.exit_code == 0, res.output
    assert "max angle of attack" in res.output and "real-time factor" in res.output and str(out) in res.output
    res = runner.invoke(app, ["info", str(out)])
    assert res.exit_code == 0, res.output
    assert "/contacts/ws1/left" in res.output and "completed" in res.output
    rrd = tmp_path / "r.rrd"
    res = runner.invoke(app, ["replay", str(out), "--save", str(rrd)])
    assert res.exit_code == 0, res.output
    assert rrd.is_file() and rrd.stat().st_size > 10000


def test_bad_inputs(tmp_path):
    bad = tmp_path / "x.mcap"
    bad.write_text("not an mcap file at all")
    for cmd in (["info", str(bad)], ["replay", str(bad), "--save", str(tmp_path / "x.rrd")]):
        res = runner.invoke(app, cmd)
        assert res.exit_code == 2, res.output
        assert "not an MCAP file" in " ".join(res.output.split())
    sc = tmp_path / "s.yaml"
    sc.write_text((ROOT / "scenarios" / "seed001_R450.yaml").read_text().replace(
        "../vehicles/manchester_wagon.yaml", str(ROOT / "vehicles" / "manchester_wagon.yaml")).replace(
        "../tracks/seed001_R450.yaml", str(ROOT / "tracks" / "seed001_R450.yaml")).replace("speed:", "sped:"))
    res = runner.invoke(app, ["run", str(sc)])
    assert res.exit_code == 2 and "s.yaml" in res.output and "sped" in res.output
    res = runner.invoke(app, ["run", str(ROOT / "scenarios" / "seed001_R450.yaml"), "--set", "speed.value"])
    assert res.exit_code == 2 and "--set" in res.output


def test_ctrl_c_closes_the_file_with_its_reason(tmp_path):
    """SIGINT during a run: the run stops at the next step, the MCAP is closed with the stop
    record "interrupted" and is complete; the command exits 1."""
    import signal
    import subprocess
    import sys
    import time

    from railsim.results import read_run

    out = tmp_path / "i.mcap"
    p = subprocess.Popen([sys.executable, "-m", "railsim.cli", "run", str(ROOT / "scenarios" / "hunting_straight.yaml"),
                          "-o", str(out), "--set", "duration=60"], stdout=subprocess.PIPE, stderr=subprocess.STDOUT)
    t0 = time.time()
    part = out.with_name(out.name + ".partial")  # the file as it is being written
    while time.time() - t0 < 300 and (not part.exists() or part.stat().st_size < 300_000):
        time.sleep(0.2)
    p.send_signal(signal.SIGINT)
    p.wait(timeout=60)
    assert p.returncode == 1, p.stdout.read().decode()
    r = read_run(out)
    assert r.stop_reason == "interrupted" and not r.truncated and r.n_steps > 10
