"""Kill a running `railsim run` (SIGINT, SIGTERM, SIGHUP, SIGKILL), then `railsim info` and `railsim replay` on
what is left (issue 11)."""

import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest
from typer.testing import CliRunner

from railsim.cli import app
from railsim.results.reader import read_run

ROOT = Path(__file__).resolve().parents[2]
runner = CliRunner()


def _start(out: Path):
    cmd = [sys.executable, "-c", "from railsim.cli import main; main()", "run",
           str(ROOT / "scenarios" / "seed001_R450.yaml"), "-o", str(out), "--set", "distance=100"]
    env = {**os.environ, "OMP_NUM_THREADS": "1", "OPENBLAS_NUM_THREADS": "1", "CI": "1"}
    proc = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, env=env, start_new_session=True)
    part = Path(str(out) + ".partial")
    t0 = time.time()
    # wait for the first complete chunk (256 kB) of the running simulation
    while time.time() - t0 < 300 and proc.poll() is None and not (part.exists() and part.stat().st_size > 300_000):
        time.sleep(0.1)
    assert part.exists() and proc.poll() is None, proc.communicate()
    return proc, part


@pytest.mark.parametrize("sig", ["SIGINT", "SIGTERM", "SIGHUP"])
def test_a_stop_signal_closes_the_file_with_its_reason(tmp_path, sig):
    out = tmp_path / "r.mcap"
    out.write_bytes(b"\x89MCAP0\r\n")  # an older run's file: replaced only when the new one is closed
    proc, part = _start(out)
    assert out.read_bytes() == b"\x89MCAP0\r\n"
    os.kill(proc.pid, getattr(signal, sig))
    _, err = proc.communicate(timeout=120)
    assert proc.returncode == 1, err.decode()
    assert out.is_file() and not part.exists()
    run = read_run(out)
    assert not run.truncated and run.stop_reason == "interrupted" and run.n_steps > 100
    assert run.stop_message.startswith("Ctrl-C" if sig == "SIGINT" else sig)
    assert run.summary["stop_reason"] == "interrupted"


def test_sigkill_leaves_a_partial_file_that_info_and_replay_read(tmp_path):
    out = tmp_path / "r.mcap"
    proc, part = _start(out)
    os.killpg(proc.pid, signal.SIGKILL)
    proc.communicate(timeout=60)
    assert part.is_file() and not out.exists()
    run = read_run(part)
    assert run.truncated and run.n_steps > 100 and run.stop_reason is None
    res = runner.invoke(app, ["info", str(part)])
    assert res.exit_code == 0, res.output
    rrd = tmp_path / "r.rrd"
    res = runner.invoke(app, ["replay", str(part), "--save", str(rrd)])
    assert res.exit_code == 0, res.output
    assert rrd.is_file() and "readable" in res.output
