"""Suspension sanity (issue 11, ``stop.suspension`` and the elements' ``deflection_limit``) through the
real CLI. The reported case: with zero lateral and longitudinal primary stiffness a run said
"completed" while a bogie drifted 44 mm sideways off its wheelsets."""

import re
from pathlib import Path

import numpy as np
import pytest
from typer.testing import CliRunner

from railsim.cli import app
from railsim.results.reader import read_run

ROOT = Path(__file__).resolve().parents[2]
SCEN = str(ROOT / "scenarios" / "seed001_R450.yaml")
PRIMARY = [f"primary_ws{i}_{s}" for i in range(1, 5) for s in "lr"]
#: the wagon's primary springs with only their vertical stiffness left
NO_LATERAL = [f"vehicle.elements.{n}.stiffness=[0, 0, 1.22e6, 0, 0, 0]" for n in PRIMARY]
#: the shipped R = 450 m scenario started in the curve (60 km/h, 0.62 m/s^2 unbalanced): the bogies drift at once
IN_CURVE = ["start_station=95", "distance=null"]
runner = CliRunner()


def _run(tmp_path, sets):
    out = tmp_path / "r.mcap"
    args = ["run", SCEN, "-o", str(out)]
    for s in sets:
        args += ["--set", s]
    return runner.invoke(app, args), out


def _flat(text: str) -> str:
    return re.sub(r"\s+", " ", text)


def _quat_matrix(q):
    w, x, y, z = q
    return np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
                     [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
                     [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)]])


def _max_bogie_drift(run) -> float:
    """Largest lateral offset [m] of a wheelset centre from where it sits in its bogie frame at the start."""
    worst = 0.0
    for bogie, wss in (("bogie_front", ("ws1", "ws2")), ("bogie_rear", ("ws3", "ws4"))):
        b = run.body_pose[:, run.body(bogie)]
        for ws in wss:
            w = run.body_pose[:, run.body(ws)]
            y = np.array([(_quat_matrix(b[k, 3:]).T @ (w[k, :3] - b[k, :3]))[1] for k in range(run.n_steps)])
            worst = max(worst, float(np.abs(y - y[0]).max()))
    return worst


def test_a_bogie_sliding_off_its_wheelsets_stops_the_run(tmp_path):
    res, out = _run(tmp_path, IN_CURVE + ["duration=0.5"] + NO_LATERAL)
    assert res.exit_code == 1, res.output
    assert "seed001_R450: suspension out of range" in _flat(res.output)
    run = read_run(out)
    assert not run.truncated and run.stop_reason == "suspension out of range"
    m = run.stop_message
    name = re.match(r"element (primary_ws\d_[lr]) \((bogie_\w+)-(ws\d)\): lateral \(y\) deflection ([-+][\d.]+) mm, "
                    r"beyond its range of \+/-30 mm \(it has no stiffness in that direction\) \(default for a "
                    r"primary element: vehicle\.elements\.(primary_ws\d_[lr])\.deflection_limit\) at t = ", m)
    assert name, m
    assert name.group(1) == name.group(5) and 30.0 < abs(float(name.group(4))) < 44.0
    assert m.endswith("stop.suspension: warn lets the run go on")
    assert 0.0 < run.t[-1] < 0.5 and _max_bogie_drift(run) < 0.044
    res = runner.invoke(app, ["info", str(out)])
    assert res.exit_code == 0 and "stop reason suspension out of range (element primary_ws" in _flat(res.output)


def test_with_warn_the_run_goes_on_and_records_the_warnings(tmp_path):
    res, out = _run(tmp_path, IN_CURVE + ["duration=0.3", "stop.suspension=warn"] + NO_LATERAL)
    assert res.exit_code == 0, res.output
    assert "suspension range(s) exceeded (stop.suspension: warn)" in _flat(res.output)
    run = read_run(out)
    assert run.stop_reason == "completed" and run.t[-1] == pytest.approx(0.3)
    warns = run.summary["suspension_warnings"]
    # one warning per element and direction, at its first sample beyond the range: every primary spring
    assert sorted(re.match(r"element (\w+) ", w).group(1) for w in warns) == sorted(PRIMARY)
    assert all("lateral (y) deflection" in w and "beyond its range of +/-30 mm" in w for w in warns)
    assert run.summary["suspension_peak_ratio"] > 1.0 and _max_bogie_drift(run) > 0.044
    res = runner.invoke(app, ["info", str(out)])
    assert res.exit_code == 0 and "suspension_warnings" in res.output


def test_a_shipped_scenario_stays_in_range(tmp_path):
    """The shipped scenario started in the curve (a transient: the carbody swings against the bump
    stops) stays within every default range."""
    res, out = _run(tmp_path, IN_CURVE + ["duration=0.5"])
    assert res.exit_code == 0, res.output
    run = read_run(out)
    assert run.stop_reason == "completed" and "suspension_warnings" not in run.summary
    assert run.summary["suspension_peak_ratio"] < 0.8


def test_a_limit_in_the_vehicle_file_and_off(tmp_path):
    """``deflection_limit`` of one element replaces its default; ``stop.suspension: off`` checks nothing
    (an unquoted ``off`` is YAML's false: read as off)."""
    res, out = _run(tmp_path, IN_CURVE + ["duration=0.3", "vehicle.elements.bumpstop_bogie_rear.deflection_limit=0.005"])
    assert res.exit_code == 1, res.output
    run = read_run(out)
    assert run.stop_reason == "suspension out of range"
    assert run.stop_message.startswith("element bumpstop_bogie_rear (bogie_rear-carbody): lateral (y) deflection")
    assert "beyond its range of +/-5 mm (vehicle file:" in run.stop_message
    res, out = _run(tmp_path, IN_CURVE + ["duration=0.1", "stop.suspension=off",
                                          "vehicle.elements.bumpstop_bogie_rear.deflection_limit=0.0001"])
    assert res.exit_code == 0, res.output
    assert "suspension_peak" not in read_run(out).summary


@pytest.mark.parametrize("override, field, words", [
    ("vehicle.elements.primary_ws1_l.deflection_limit=[0.03, 0, 0.06]", "elements.0.spring_damper.deflection_limit.1",
     "greater than 0"),
    ("vehicle.elements.bumpstop_bogie_front.deflection_limit=-0.1", "elements.18.bump_stop.deflection_limit",
     "greater than 0"),
    ("stop.suspension=maybe", "stop.suspension", "'stop', 'warn' or 'off'"),
])
def test_bad_suspension_settings_are_one_line(tmp_path, override, field, words):
    res, out = _run(tmp_path, ["distance=0.3", override])
    assert res.exit_code == 2, res.output
    err = [ln for ln in res.output.splitlines() if ln.startswith("error: ")]
    assert len(err) == 1 and words in err[0], res.output
    assert not out.exists()


@pytest.mark.slow
@pytest.mark.parametrize("scenario", ["seed001_R450", "derailment_R100", "hunting_straight"])
def test_the_shipped_scenarios_run_within_the_ranges(tmp_path, scenario):
    """Whole shipped runs: none is stopped by the suspension check (derailment_R100 derails first)."""
    out = tmp_path / "r.mcap"
    res = runner.invoke(app, ["run", str(ROOT / "scenarios" / f"{scenario}.yaml"), "-o", str(out)])
    run = read_run(out)
    assert run.stop_reason in ("completed", "end of track", "derailment"), run.stop_message
    assert "suspension_warnings" not in run.summary and run.summary["suspension_peak_ratio"] < 1.0
    assert res.exit_code == (1 if run.stop_reason == "derailment" else 0)
