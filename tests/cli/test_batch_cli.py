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
    res = runner.invoke(app, ["batch", str(p), "-j", "1", "-o", str(out), "--csv", "--scheduler", "dask-local"])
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


def test_ctrl_c_leaves_a_readable_table_that_resume_completes(tmp_path):
    import os
    import signal
    import subprocess
    import sys
    import time

    import pyarrow.parquet as pq

    st = {"name": "int", "scenario": str(ROOT / "scenarios" / "seed001_R450.yaml"),
          "set": {"start_station": 100.0, "output.rate_hz": 50}, "design": "zip", "mcap": False,
          "factors": {"distance": [0.3, 4.0, 4.1, 4.2]}}
    p = tmp_path / "int.yaml"
    p.write_text(yaml.safe_dump(st))
    out = tmp_path / "res"
    cmd = [sys.executable, "-c", "from railsim.cli import main; main()", "batch", str(p), "-j", "1", "-o", str(out)]
    env = {**os.environ, "OMP_NUM_THREADS": "1", "OPENBLAS_NUM_THREADS": "1"}
    proc = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, env=env, start_new_session=True)
    table = out / "results.parquet"
    t0 = time.time()
    while not table.exists() and time.time() - t0 < 300 and proc.poll() is None:
        time.sleep(0.2)
    assert table.exists(), proc.communicate()
    os.killpg(proc.pid, signal.SIGINT)  # what Ctrl-C in the terminal does: the whole process group
    _, err = proc.communicate(timeout=120)
    assert proc.returncode == 130, err.decode()
    assert b"--resume" in err
    rows = pq.read_table(table).to_pylist()  # consistent: written atomically after each run
    # the longest run goes to the worker first (batch.expected_simulated_time)
    assert 1 <= len(rows) < 4 and rows[0]["distance"] == 4.2
    res = runner.invoke(app, ["batch", str(p), "-j", "1", "-o", str(out), "--resume"])
    assert res.exit_code == 0, res.output
    done = sum(r["status"] not in ("interrupted", "error") for r in rows)  # an interrupted run is run again
    assert f"{done} already done" in res.output
    assert len(pq.read_table(table).to_pylist()) == 4
