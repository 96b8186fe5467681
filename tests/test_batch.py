"""Batch studies (railsim.batch): designs, the process pool and a local Dask cluster giving the same
table, resume, a broken run among good ones, and a bad override refused before anything runs."""

import math
from pathlib import Path

import pytest
import yaml

from railsim.batch import expand, plan, read_table, run_study
from railsim.config.study import StudyConfig
from railsim.errors import RailsimInputError

ROOT = Path(__file__).resolve().parents[1]
#: short runs inside the R = 450 m curve (stations 80-120 m): 1 m at 50-60 km/h
SHORT = {"distance": 1.0, "start_station": 100.0, "output.rate_hz": 100}
#: columns that depend on the machine, not on the case
MACHINE = {"wall_time_s", "real_time_factor", "mcap"}


def _study(tmp_path, name="s", **kw) -> Path:
    d = {"name": name, "scenario": str(ROOT / "scenarios" / "seed001_R450.yaml"), "set": dict(SHORT),
         "design": "grid", "factors": {"speed.value": [50, 60], "contact.friction": [0.2, 0.3]}}
    d.update(kw)
    p = tmp_path / f"{name}.yaml"
    p.write_text(yaml.safe_dump(d, sort_keys=False))
    return p


def test_designs_expand_as_documented():
    f = {"a": [1, 2, 3], "b": [10, 20, 30]}
    assert len(expand(StudyConfig(name="x", scenario="s", design="grid", factors=f))) == 9
    z = expand(StudyConfig(name="x", scenario="s", design="zip", factors=f))
    assert [p for p, _ in z] == [{"a": 1, "b": 10}, {"a": 2, "b": 20}, {"a": 3, "b": 30}]
    o = expand(StudyConfig(name="x", scenario="s", design="one_at_a_time", factors=f, base={"b": 20},
                           cross={"c": ["u", "v"]}))
    # per cross value: the base point, then each factor's other values (the base is not run twice)
    assert len(o) == 2 * (1 + 2 + 2)
    assert o[0] == ({"c": "u", "a": 1, "b": 20}, "base")
    assert {fac for _, fac in o} == {"base", "a", "b"}
    with pytest.raises(ValueError, match="equal length"):
        StudyConfig(name="x", scenario="s", design="zip", factors={"a": [1], "b": [1, 2]})


def _rows(table):
    return {r["case_key"]: {k: v for k, v in r.items() if k not in MACHINE} for r in read_table(table)}


def _same(a, b):
    assert a.keys() == b.keys()
    for k in a:
        for c in a[k]:
            x, y = a[k][c], b[k][c]
            if isinstance(x, float) and math.isnan(x):
                assert isinstance(y, float) and math.isnan(y), (k, c)
            else:
                assert x == y, (k, c, x, y)


def test_process_pool_and_local_dask_cluster_give_the_same_table_and_resume_skips(tmp_path):
    study = _study(tmp_path)
    r1 = run_study(study, tmp_path / "pool", workers=2, scheduler="local")
    assert r1["runs"] == 4 and r1["ran"] == 4 and r1["status"] == {"completed": 4}
    # a Dask cluster by its address (what --scheduler tcp://host:8786 does on a real cluster)
    from distributed import LocalCluster

    with LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None) as cluster:
        r2 = run_study(study, tmp_path / "dask", scheduler=cluster.scheduler_address)
    assert r2["ran"] == 4
    t1, t2 = _rows(tmp_path / "pool" / "results.parquet"), _rows(tmp_path / "dask" / "results.parquet")
    _same(t1, t2)
    row = next(iter(t1.values()))
    for col in ("aoa_mrad.ws1", "lateral_mm.ws1", "lead_mm.ws1", "max_YQ.ws1", "nadal_margin.ws1",
                "Tgamma_N.ws1.left", "Tgamma_N.ws1.right", "flange_contact", "status", "speed.value",
                "contact.friction"):
        assert col in row
    assert all(math.isfinite(r["aoa_mrad.ws1"]) and math.isfinite(r["Tgamma_N.ws1.right"]) for r in t1.values())
    assert all((tmp_path / "pool" / r["mcap"]).is_file() for r in read_table(tmp_path / "pool" / "results.parquet"))
    # resume: nothing left to do; then a third speed: only its two runs
    r3 = run_study(study, tmp_path / "pool", workers=2, resume=True)
    assert (r3["ran"], r3["skipped"]) == (0, 4)
    study2 = _study(tmp_path, factors={"speed.value": [50, 60, 55], "contact.friction": [0.2, 0.3]})
    r4 = run_study(study2, tmp_path / "pool", workers=2, resume=True)
    assert (r4["ran"], r4["skipped"], r4["runs"]) == (2, 4, 6)
    t4 = _rows(tmp_path / "pool" / "results.parquet")
    _same({k: t4[k] for k in t1}, t1)  # the old rows are kept as they were
    # the figures of the study from its table and MCAPs (a grid without cross values: one figure)
    from railsim.plots import plot_study

    pngs = plot_study(tmp_path / "pool")
    assert len(pngs) == 1 and pngs[0].read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    # without --resume an existing table is not overwritten
    with pytest.raises(RailsimInputError, match="--resume"):
        run_study(study, tmp_path / "pool", workers=1)


def test_a_broken_run_is_recorded_and_the_others_go_on(tmp_path):
    # start_station 500 m: the vehicle does not fit on the 120 m track; found when that run starts
    study = _study(tmp_path, factors={"start_station": [100.0, 500.0, 101.0]}, design="zip", mcap=False)
    r = run_study(study, tmp_path / "out", workers=2)
    rows = {row["start_station"]: row for row in read_table(tmp_path / "out" / "results.parquet")}
    assert rows[500.0]["status"] == "error" and "does not fit on the track" in rows[500.0]["message"]
    assert rows[100.0]["status"] in ("completed", "end of track") and rows[101.0]["status"] in (
        "completed", "end of track")
    assert r["failed"] == 1 and not list((tmp_path / "out" / "runs").glob("*.mcap"))  # mcap: false


def test_an_override_path_that_does_not_exist_is_refused_before_any_run(tmp_path):
    study = _study(tmp_path, factors={"speed.value": [50, 60], "vehicle.wheelsets.*.radius": [0.4]})
    with pytest.raises(RailsimInputError) as e:
        run_study(study, tmp_path / "out", workers=1)
    assert "vehicle.wheelsets.*.radius" in str(e.value) and "not a field" in str(e.value)
    assert not (tmp_path / "out").exists()
    with pytest.raises(RailsimInputError, match="not found"):
        plan(_study(tmp_path, name="t", scenario="nowhere.yaml"))


def test_expected_simulated_time_is_what_a_run_simulates(tmp_path):
    """The longest-first order of a study rests on this estimate: for a run given a distance it is
    that distance at the speed; for the seed-001 study's runs to the end of the track it is the
    time the runs stopped at (35.08 s at 10 km/h, from a full R = 100 m run, its summary's
    ``simulated_time``: leading wheelset at the end of the track)."""
    from railsim.batch import expected_simulated_time

    _, specs = plan(_study(tmp_path))
    assert [expected_simulated_time(s.case) for s in specs] == pytest.approx([1.0 / (v / 3.6) for v in (50, 50, 60, 60)], rel=1e-12)
    _, specs = plan(ROOT / "scenarios" / "seed001_study.yaml")
    t = {(s.params["track"].split("_")[-1], s.params["speed.value"]): expected_simulated_time(s.case) for s in specs}
    assert t[("R100.yaml", 10)] == pytest.approx(35.08, abs=0.01)
    assert t[("R450.yaml", 10)] == pytest.approx(35.08, abs=0.01)
    assert t[("R450.yaml", 60)] == pytest.approx(35.08 / 6, abs=0.01)
