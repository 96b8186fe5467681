"""The stall guard (issue 11, ``stop.stall``) through the real CLI: a run whose progress per wall second
falls below the bound stops with reason ``stalled``, a message naming the setting, a closed file
that ``railsim info`` reads, and exit code 1; the default does not act on a healthy run.

Progress is slowed honestly: the bound is set far above what this machine does (a short run must
advance 5 simulated seconds per wall second), DOPRI5's bound on its mean accepted step is set above
its steps, and (in-process) the contact kernel is made to sleep so that one step does not end
within the window.
"""

import re
import time
from pathlib import Path

import pytest
from typer.testing import CliRunner

from railsim.cli import app
from railsim.config.scenario import Stall
from railsim.results.reader import read_run

ROOT = Path(__file__).resolve().parents[2]
SCEN = str(ROOT / "scenarios" / "seed001_R450.yaml")
#: the shipped R = 450 m scenario for a given duration
SHORT = ["--set", "distance=null"]
runner = CliRunner()


def _flat(text: str) -> str:
    return re.sub(r"\s+", " ", text)


def _run(tmp_path, *sets):
    out = tmp_path / "r.mcap"
    args = ["run", SCEN, "-o", str(out), *SHORT]
    for s in sets:
        args += ["--set", s]
    return runner.invoke(app, args), out


def _info(out):
    res = runner.invoke(app, ["info", str(out)])
    assert res.exit_code == 0, res.output
    return _flat(res.output)


@pytest.mark.parametrize("method", ["RK44", "implicit"])
def test_a_run_below_the_progress_bound_stops_as_stalled(tmp_path, method):
    # 5 simulated seconds per wall second: several times what any contact model does on this machine,
    # so the run (3 s, several wall seconds) is stopped after its first wall second whatever the load
    res, out = _run(tmp_path, "duration=3", f"solver.method={method}", "stop.stall.window=1",
                    "stop.stall.min_progress=5")
    assert res.exit_code == 1, res.output
    assert "seed001_R450: stalled" in _flat(res.output)
    run = read_run(out)
    assert not run.truncated and run.stop_reason == "stalled" and run.summary["stop_reason"] == "stalled"
    assert "stop.stall.min_progress = 5 s per stop.stall.window = 1 s" in run.stop_message
    assert f"solver.method {method}" in run.stop_message
    # stopped about one window after the start, with what was simulated until then in the file
    assert 0.0 < run.t[-1] < 3.0 and run.n_steps > 2
    assert "stop reason stalled (the simulation advanced" in _info(out)


def test_dopri5_steps_below_the_minimum_mean_step_stop_as_stalled(tmp_path):
    res, out = _run(tmp_path, "duration=1", "solver.method=DOPRI5", "stop.stall.min_step=0.005")
    assert res.exit_code == 1, res.output
    run = read_run(out)
    assert not run.truncated and run.stop_reason == "stalled"
    assert run.stop_message.startswith("DOPRI5's accepted step averaged")
    assert "below stop.stall.min_step = 0.005 s" in run.stop_message
    assert "stop reason stalled (DOPRI5's accepted step" in _info(out)


def test_the_default_does_not_act_on_a_healthy_run(tmp_path):
    """The defaults allow 300 times less progress than the slowest healthy runs make; this run
    (Hertz + FASTSIM, RK44) is far above the bound they imply."""
    res, out = _run(tmp_path, "duration=0.3")
    assert res.exit_code == 0, res.output
    run = read_run(out)
    assert run.stop_reason == "completed" and run.t[-1] == pytest.approx(0.3)
    d = Stall()
    assert (d.window, d.min_progress, d.min_step) == (60.0, 0.01, 1e-6)
    assert run.summary["real_time_factor"] > 10 * d.min_progress / d.window


@pytest.mark.parametrize("override, words", [
    ("stop.stall.window=0", "greater than or equal to 0.01"),
    ("stop.stall.min_progress=-1", "greater than or equal to 0"),
    ("stop.stall.min_step=.nan", "finite number"),
    ("stop.stall.wait=3", "is not a field"),
])
def test_bad_stall_settings_are_one_line(tmp_path, override, words):
    res, out = _run(tmp_path, "duration=0.1", override)
    assert res.exit_code == 2, res.output
    err = [ln for ln in res.output.splitlines() if ln.startswith("error: ")]
    assert len(err) == 1 and words in err[0] and "stop.stall." in err[0], res.output
    assert not out.exists()


@pytest.mark.parametrize("method", ["RK44", "implicit"])
def test_a_step_that_does_not_end_is_stopped_from_within(tmp_path, monkeypatch, method):
    """A step that does not end (the kernel sleeps 20 ms per call) is stopped by the check every 64
    right-hand sides: the solver is left with an exception, the run keeps the reason ``stalled``.
    The implicit method's steps take a few right-hand sides each, so they end; here the guard
    stops it where the implicit method restarts after the RK44 phase of a contact event (initial
    accelerations and a 25-call Jacobian, over a second with the sleeping kernel, at the
    restart's time: no progress over the window). Which of the two catches it depends on where
    the events fall (before merging contacts handed their load over,
    :func:`railsim.contact.search.shared_overlap`, an RK44 phase ran into the slow calls)."""
    import railsim.vehicle.coupling as C
    from railsim.simulate import run_scenario

    kernel = C.vehicle_forces
    calls = [0]

    def slow(*args):
        calls[0] += 1
        if calls[0] > 100:
            time.sleep(0.02)
        return kernel(*args)

    monkeypatch.setattr(C, "vehicle_forces", slow)
    out = tmp_path / "s.mcap"
    # progress over the window is only ever zero when no step ends within it
    s = run_scenario(SCEN, out, ["start_station=95", "distance=null", "duration=0.5", f"solver.method={method}",
                                 "stop.stall.window=0.01", "stop.stall.min_progress=1e-9"])
    assert s["stop_reason"] == "stalled", s["stop_message"]
    if method == "RK44":
        assert "wall without ending" in s["stop_message"]
    else:
        assert "advanced 0 s" in s["stop_message"] and "s; solver.method implicit)" in s["stop_message"]
    run = read_run(out)
    assert not run.truncated and run.stop_reason == "stalled" and run.n_steps >= 1
