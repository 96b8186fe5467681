"""Resolving a scenario (railsim.case): overrides that reach every file, absolute paths, errors."""

import pickle
import shutil
from pathlib import Path

import pytest
import yaml

from railsim.case import resolve_case
from railsim.errors import RailsimInputError

ROOT = Path(__file__).resolve().parents[1]
SCEN = ROOT / "scenarios" / "seed001_R450.yaml"


def test_overrides_reach_the_scenario_the_vehicle_and_the_track():
    c = resolve_case(SCEN, ["speed.value=10", "vehicle.wheelsets.*.nominal_radius=0.37",
                            "vehicle.wheelsets.ws2.mass=1500", "track.segments.2.radius=100",
                            "solver.step=0.0002"])
    assert c.scenario.speed.value == 10 and c.scenario.solver.step == 0.0002
    assert [w.nominal_radius for w in c.vehicle.wheelsets] == [0.37] * 4
    assert [w.mass for w in c.vehicle.wheelsets] == [1813.0, 1500.0, 1813.0, 1813.0]
    assert c.track.segments[2].radius == 100.0
    # the files themselves are untouched
    assert yaml.safe_load((ROOT / "tracks" / "seed001_R450.yaml").read_text())["segments"][2]["radius"] == 450.0


def test_the_case_is_picklable_with_absolute_paths_and_a_key_of_its_effect():
    c = resolve_case(SCEN, ["track.segments.2.radius=100"])
    assert Path(c.vehicle_file).is_absolute() and Path(c.track_file).is_absolute()
    assert Path(c.scenario_file).is_absolute()
    c2 = pickle.loads(pickle.dumps(c))
    assert c2 == c and c2.key() == c.key()
    # the key follows the effect, not the spelling or the order (speed 60 km/h is the file's own value)
    assert resolve_case(SCEN, ["speed.value=60", "track.segments.2.radius=100.0"]).key() == c.key()
    assert resolve_case(SCEN).key() != c.key()


def test_another_vehicle_or_track_file_by_the_scenario_field():
    c = resolve_case(SCEN, ["track=../tracks/seed001_R100.yaml"])
    assert c.track.name == "seed001_R100" and c.track_file.endswith("seed001_R100.yaml")


def test_profile_files_become_absolute_relative_to_the_file_naming_them(tmp_path):
    veh = yaml.safe_load((ROOT / "vehicles" / "manchester_wagon.yaml").read_text())
    src = ROOT / "railsim" / "profiles" / "data" / "MBench_S1002_v3.prw"
    (tmp_path / "prof").mkdir()
    shutil.copy(src, tmp_path / "prof" / "w.prw")
    for w in veh["wheelsets"]:
        w["wheel_profile"] = "prof/w.prw"
    (tmp_path / "veh.yaml").write_text(yaml.safe_dump(veh))
    sc = yaml.safe_load(SCEN.read_text())
    sc["vehicle"] = "veh.yaml"
    sc["track"] = str(ROOT / "tracks" / "seed001_R450.yaml")
    (tmp_path / "s.yaml").write_text(yaml.safe_dump(sc))
    c = resolve_case(tmp_path / "s.yaml")
    assert all(w.wheel_profile == str((tmp_path / "prof" / "w.prw").resolve()) for w in c.vehicle.wheelsets)
    assert c.track.rail_profile == "60E1"  # a standard name stays a name


@pytest.mark.parametrize("item, field, words", [
    ("speed.valu=3", "speed.valu", "not a field"),
    ("vehicle.wheelsets.*.radius=0.3", "wheelsets.*.radius", "not a field"),
    ("vehicle.wheelsets.ws9.mass=3", "wheelsets.ws9.mass", "no item named 'ws9' (names: ws1, ws2, ws3, ws4)"),
    ("track.segments.7.radius=100", "segments.7.radius", "3 item(s): index 7 does not exist"),
    ("track.segments.0.radius=100", "segments.0.radius", "unknown field"),  # a tangent has no radius
    ("contact.friction=abc", "contact.friction", "valid number"),
    ("vehicle.wheelsets.*.nominal_radius=2", "wheelsets.0.nominal_radius", "less than 1"),
    ("speed", "--set", "PATH=VALUE"),
])
def test_an_override_that_does_not_fit_names_itself_the_file_and_the_field(item, field, words):
    with pytest.raises(RailsimInputError) as e:
        resolve_case(SCEN, [item])
    assert e.value.field == field and words in e.value.message
    if "=" in item:
        assert repr(item) in e.value.message
        target = item.split(".")[0]
        assert e.value.file.endswith({"vehicle": "manchester_wagon.yaml", "track": "seed001_R450.yaml"}.get(
            target, "seed001_R450.yaml"))
