"""Property-based tests (hypothesis) of the loaders and of ``contact solve`` (issue 11).

Mutated copies of the shipped files (one value replaced by something odd, a key removed, an
unknown key added) must give either a clean input error (exit code 2, one line naming the file)
or a finite result, never a traceback and never a hang. The default run tries a few hundred
mutations; ``pytest -m slow`` runs the 10,000-case profile.
"""

from __future__ import annotations

import copy
import json
import math
import tempfile
from pathlib import Path

import pytest
import yaml
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from typer.testing import CliRunner

from railsim.case import resolve_case
from railsim.cli import app
from railsim.errors import RailsimInputError

ROOT = Path(__file__).resolve().parents[1]
runner = CliRunner()

#: values a careless or hostile file may hold
ODD = st.sampled_from([0, -1, 1, 0.0, -0.0, 1e-300, -1e-300, 1e300, -1e300, float("inf"), float("-inf"),
                       float("nan"), "", "abc", "1:0", "[s]:x:", None, True, False, [], {}, [1, 2], {"a": 1},
                       "x" * 300, 2 ** 63, -(2 ** 63), "1e-9", ".inf", 0.5, 3, 1e6, 1e-6])
NUM = st.floats(allow_nan=True, allow_infinity=True, width=64)
VALUE = st.one_of(ODD, NUM, st.integers(-10 ** 12, 10 ** 12), st.text(max_size=8))


def _leaves(node, path=()):
    """Every (path, value) of a parsed YAML tree, containers included."""
    out = [(path, node)] if path else []
    if isinstance(node, dict):
        for k, v in node.items():
            out.extend(_leaves(v, path + (k,)))
    elif isinstance(node, list):
        for i, v in enumerate(node):
            out.extend(_leaves(v, path + (i,)))
    return out


@st.composite
def mutation(draw, data):
    """A copy of ``data`` with one change: a value replaced, a key removed, or an unknown key."""
    d = copy.deepcopy(data)
    leaves = _leaves(d)
    path, _ = draw(st.sampled_from(leaves))
    parent = d
    for p in path[:-1]:
        parent = parent[p]
    kind = draw(st.sampled_from(["replace", "replace", "replace", "delete", "unknown"]))
    if kind == "replace":
        parent[path[-1]] = draw(VALUE)
    elif kind == "delete" and isinstance(parent, dict):
        del parent[path[-1]]
    elif kind == "unknown" and isinstance(parent, dict):
        parent["zz_" + draw(st.text("abc", min_size=1, max_size=4))] = 1
    else:
        parent[path[-1]] = draw(VALUE)
    return d


def _dump(d) -> str:
    return yaml.safe_dump(d, sort_keys=False, allow_unicode=True)


def _finite(x) -> bool:
    if isinstance(x, float):
        return math.isfinite(x)
    if isinstance(x, dict):
        return all(_finite(v) for v in x.values())
    if isinstance(x, list):
        return all(_finite(v) for v in x)
    return True


# ------------------------------------------------------------------------------ contact solve
CASES = ["curvatures_fastsim.yaml", "profiles_polach.yaml", "flange_curved_patch.yaml"]
_CASE_DATA = {n: yaml.safe_load((ROOT / "cases" / n).read_text()) for n in CASES}


def _check_contact_solve(name, data):
    with tempfile.TemporaryDirectory() as tmp:
        p = Path(tmp) / name
        p.write_text(_dump(data))
        res = runner.invoke(app, ["contact", "solve", str(p), "--json"])
    if res.exit_code == 2:
        lines = [ln for ln in res.output.strip().splitlines() if ln.strip()]
        assert lines and lines[-1].startswith("error:") and "Traceback" not in res.output, res.output
        return
    assert res.exception is None or isinstance(res.exception, SystemExit), (
        f"{type(res.exception).__name__}: {res.exception}\n{_dump(data)}")
    assert res.exit_code == 0, res.output
    out = json.loads(res.output)
    assert _finite(out), f"non-finite result for\n{_dump(data)}\n{res.output[:2000]}"


def _contact_given(n):
    @settings(max_examples=n, deadline=20000, suppress_health_check=list(HealthCheck), derandomize=n < 1000)
    @given(st.sampled_from(CASES).flatmap(lambda c: st.tuples(st.just(c), mutation(_CASE_DATA[c]))))
    def prop(args):
        _check_contact_solve(*args)
    return prop


def _warm_up():
    """Solve each shipped case once first (numba may compile for a minute; not a hang)."""
    for name in CASES:
        _check_contact_solve(name, _CASE_DATA[name])


def test_contact_solve_on_mutated_cases():
    _warm_up()
    _contact_given(150)()


@pytest.mark.slow
def test_contact_solve_on_mutated_cases_many():
    _warm_up()
    _contact_given(5000)()


# ------------------------------------------------------------------------------ scenario files
FILES = {"scenario": ROOT / "scenarios" / "seed001_R450.yaml", "vehicle": ROOT / "vehicles" / "manchester_wagon.yaml",
         "track": ROOT / "tracks" / "seed001_R450.yaml"}
_FILE_DATA = {k: yaml.safe_load(p.read_text()) for k, p in FILES.items()}


def _check_scenario(which, data):
    from railsim.track.alignment import Alignment

    with tempfile.TemporaryDirectory() as tmp:
        tmp = Path(tmp)
        texts = {k: _dump(v) for k, v in _FILE_DATA.items()}
        texts[which] = _dump(data)
        (tmp / "v.yaml").write_text(texts["vehicle"])
        (tmp / "t.yaml").write_text(texts["track"])
        sc = yaml.safe_load(texts["scenario"])
        if isinstance(sc, dict):  # the mutated scenario keeps its own vehicle and track fields
            if which != "scenario" or sc.get("vehicle") == _FILE_DATA["scenario"]["vehicle"]:
                sc["vehicle"] = "v.yaml"
            if which != "scenario" or sc.get("track") == _FILE_DATA["scenario"]["track"]:
                sc["track"] = "t.yaml"
        (tmp / "s.yaml").write_text(_dump(sc))
        try:
            case = resolve_case(tmp / "s.yaml")
        except RailsimInputError as exc:
            assert exc.file and str(exc).strip() and "\n" not in str(exc).strip(), str(exc)
            return
        # what the run derives at once: the alignment table, the start position and duration
        al = Alignment.from_config(case.track)
        assert math.isfinite(al.length) and al.length > 0
        assert math.isfinite(case.scenario.speed.si) and case.scenario.speed.si > 0


def _scenario_given(n):
    @settings(max_examples=n, deadline=20000, suppress_health_check=list(HealthCheck), derandomize=n < 1000)
    @given(st.sampled_from(list(FILES)).flatmap(lambda k: st.tuples(st.just(k), mutation(_FILE_DATA[k]))))
    def prop(args):
        _check_scenario(*args)
    return prop


def test_scenario_vehicle_and_track_loaders_on_mutated_files():
    _scenario_given(150)()


@pytest.mark.slow
def test_scenario_vehicle_and_track_loaders_on_mutated_files_many():
    _scenario_given(5000)()


# ------------------------------------------------------------------------------ profile files
@settings(max_examples=100, deadline=20000, suppress_health_check=list(HealthCheck), derandomize=True)
@given(st.lists(st.tuples(NUM, NUM), min_size=0, max_size=40), st.sampled_from(["wheel", "rail"]))
def test_profile_loader_on_random_point_files(points, kind):
    from railsim.profiles.profile import load_profile

    with tempfile.TemporaryDirectory() as tmp:
        p = Path(tmp) / "p.txt"
        p.write_text("\n".join(f"{y!r} {z!r}" for y, z in points) + "\n")
        try:
            prof = load_profile(p, kind)
        except RailsimInputError as exc:
            assert str(exc).strip()
            return
    y0, y1 = prof.y_range
    assert math.isfinite(y0) and math.isfinite(y1) and y1 > y0
