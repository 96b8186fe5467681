"""The Exudyn vehicle model and `railsim run`: statics, stability, curving, results, stops."""

from pathlib import Path

import numpy as np
import pytest
from numpy.testing import assert_allclose, assert_array_equal

from railsim.config.scenario import Contact
from railsim.config.track import load_track
from railsim.config.vehicle import load_vehicle
from railsim.errors import RailsimInputError
from railsim.results import read_run
from railsim.simulate import run_scenario
from railsim.vehicle import coupling as C
from railsim.vehicle.model import G_ACC, VehicleModel

ROOT = Path(__file__).resolve().parents[2]
SCEN = ROOT / "scenarios"
WAGON = ROOT / "vehicles" / "manchester_wagon.yaml"


def _model(V=20.0, offset=0.0, track="straight.yaml", vehicle=WAGON):
    return VehicleModel(load_vehicle(vehicle), load_track(ROOT / "tracks" / track), V, Contact(),
                        start_station=15.0, lateral_offset=offset)


@pytest.mark.parametrize("vehicle", ["manchester_wagon.yaml", "trailer.yaml"])
def test_static_wheel_loads_equal_weight_share(vehicle):
    path = ROOT / "vehicles" / vehicle
    if not path.is_file():
        pytest.skip(f"{vehicle} not present")
    m = _model(vehicle=path)
    q, qt = m.coordinates()
    m.evaluate(q, qt)
    Q = m.ws_state[:, [C.WS_QL, C.WS_QR]].ravel()
    share = m.total_mass * G_ACC / Q.size
    assert_allclose(Q, share, rtol=0.005)
    assert_allclose(Q.sum(), m.total_mass * G_ACC, rtol=0.005)


@pytest.mark.parametrize("radius", [0.46, 0.33, 0.45])
def test_a_wheel_radius_override_starts_the_vehicle_undeflected_and_in_equilibrium(radius):
    """The seed-001 study's wheel diameters (660-900 mm; the file's 920 mm draws its axleboxes at
    0.46 m): every suspension element starts at its static position (its preload only) and the
    wheel loads are the weight share, whatever the radius."""
    veh = load_vehicle(WAGON)
    veh = veh.model_copy(update={"wheelsets": [w.model_copy(update={"nominal_radius": radius})
                                               for w in veh.wheelsets]})
    m = VehicleModel(veh, load_track(ROOT / "tracks" / "straight.yaml"), 20.0, Contact(), start_station=15.0)
    q, qt = m.coordinates()
    m.evaluate(q, qt)
    assert np.abs(m.suspension_deflections()).max() < 1e-9
    Q = m.ws_state[:, [C.WS_QL, C.WS_QR]].ravel()
    assert_allclose(Q, m.total_mass * G_ACC / Q.size, rtol=0.005)


def test_the_seed001_study_base_point_runs_with_its_suspension_at_rest(tmp_path):
    """scenarios/seed001_study.yaml's base point (10 km/h, mu = 0.1, d0 = 660 mm, implicit): the run
    goes on past its start (it once stopped at t = 0 with 130 mm in every primary spring) and no
    element leaves 1 % of its range over the first 0.3 m."""
    s = run_scenario(SCEN / "seed001_R450.yaml", tmp_path / "base.mcap",
                     ["speed.value=10", "contact.friction=0.1", "vehicle.wheelsets.*.nominal_radius=0.33",
                      "distance=0.3"])
    assert s["stop_reason"] == "completed", s["stop_message"]
    assert s["solver_method"] == "implicit"
    assert s["suspension_peak_ratio"] < 0.01


def _straight_run(V, offset, T, tmp_path):
    s = run_scenario(SCEN / "hunting_straight.yaml", tmp_path / f"h{V}.mcap",
                     [f"speed.value={V}", "speed.unit=m/s", f"duration={T}", f"initial_lateral_offset={offset}"])
    return s, read_run(tmp_path / f"h{V}.mcap")


def test_centred_vehicle_on_straight_track_stays_centred(tmp_path):
    s, r = _straight_run(40.0, 0.0, 1.0, tmp_path)
    assert s["stop_reason"] == "completed"
    assert np.abs(r.wheelsets[:, :, 1]).max() < 1e-6  # lateral displacement [m]
    assert np.abs(r.wheelsets[:, :, 2]).max() < 1e-6  # angle of attack [rad]
    # time-averaged wheel loads equal the weight share (the vertical modes ring slightly)
    Q = r.wheelsets[:, :, [4, 6]]
    share = 44458.0 * G_ACC / 8
    assert_allclose(Q.mean(), share, rtol=0.005)


def test_small_offset_decays_below_and_grows_above_the_critical_speed(tmp_path):
    """Critical speed of the Manchester wagon with S1002/60E1 1:40 and FASTSIM (mu = 0.3):
    between 40 and 60 m/s (benchmarks/critical_speed.py brackets it more closely)."""
    _, slow = _straight_run(30.0, 0.002, 3.0, tmp_path)
    _, fast = _straight_run(70.0, 0.002, 3.0, tmp_path)
    last = lambda r: np.abs(r.wheelsets[r.t >= r.t[-1] - 1.0, 0, 1]).max()
    assert last(slow) < 0.25 * 0.002
    assert last(fast) > 0.002  # a limit cycle larger than the initial offset


@pytest.fixture(scope="module")
def curve_run(tmp_path_factory):
    out = tmp_path_factory.mktemp("curve") / "r450.mcap"
    summary = run_scenario(SCEN / "seed001_R450.yaml", out)
    return summary, read_run(out)


def test_R450_leading_wheelset_moves_outward_with_positive_angle_of_attack(curve_run):
    summary, r = curve_run
    assert summary["stop_reason"] == "end of track"
    ws = r.wheelsets
    steady = ws[:, 0, 0] > 85.0  # leading wheelset in the circular curve (80-120 m)
    assert steady.sum() > 50
    lat = ws[steady, 0, 1]
    aoa = ws[steady, 0, 2]
    assert np.all(lat < -0.002)  # left curve: outward is to the right (-y)
    assert np.all(aoa > 0.001)  # yawed towards the outer rail
    # the outer (right) wheel carries the flange force: Y/Q positive and larger than inner
    assert np.all(ws[steady, 0, 8] > ws[steady, 0, 7])


def test_mcap_holds_every_channel(curve_run):
    summary, r = curve_run
    topics = {c.topic for c in r.channels}
    expected = {"/tf", "/run/stop"}
    expected |= {f"/bodies/{b}" for b in ["carbody", "bogie_front", "bogie_rear", "ws1", "ws2", "ws3", "ws4"]}
    expected |= {f"/wheelsets/ws{i}" for i in range(1, 5)}
    expected |= {f"/contacts/ws{i}/{s}" for i in range(1, 5) for s in ("left", "right")}
    assert expected <= topics
    for f in ("y_wheel", "y_rail", "contact_angle", "normal_force", "xi", "eta", "phi", "Fx", "Fy", "Mz",
              "a", "b", "penetration"):
        assert f in r.contacts, f
    active = r.contacts["active"]
    assert active[:, :, :, 0].all()  # every wheel touches in every step
    assert "scenario" in r.metadata and "git_revision" in r.metadata and "versions" in r.metadata
    assert r.summary["stop_reason"] == "end of track" and not r.truncated
    assert_allclose(r.summary["max_lateral_mm.ws1"], 1e3 * np.abs(r.wheelsets[:, 0, 1]).max(), rtol=1e-9)


def test_two_runs_are_identical(tmp_path):
    a = tmp_path / "a.mcap"
    b = tmp_path / "b.mcap"
    for p in (a, b):
        run_scenario(SCEN / "seed001_R450.yaml", p, ["distance=15.0"])
    ra, rb = read_run(a), read_run(b)
    assert ra.n_steps == rb.n_steps > 100
    assert_array_equal(ra.body_pose, rb.body_pose)
    assert_array_equal(ra.wheelsets, rb.wheelsets)
    assert_array_equal(ra.contact_array(), rb.contact_array())


def test_derailment_stops_with_reason_and_readable_file(tmp_path):
    out = tmp_path / "d.mcap"
    s = run_scenario(SCEN / "derailment_R100.yaml", out)
    assert s["stop_reason"] == "derailment"
    assert "ws1" in s["stop_message"]
    r = read_run(out)
    assert not r.truncated and r.stop_reason == "derailment"
    assert r.n_steps > 100 and abs(r.wheelsets[-1, 0, 1]) > 0.02


def test_scenario_errors_name_file_and_field(tmp_path):
    bad = tmp_path / "bad.yaml"
    bad.write_text((SCEN / "seed001_R450.yaml").read_text().replace("speed: {value: 60.0, unit: km/h}",
                                                                        "speed: {value: 60.0, unit: kmh}"))
    with pytest.raises(RailsimInputError, match=r"bad\.yaml.*speed\.unit"):
        run_scenario(bad, tmp_path / "x.mcap")
    bad.write_text((SCEN / "seed001_R450.yaml").read_text().replace("friction: 0.3", "fricton: 0.3"))
    with pytest.raises(RailsimInputError, match=r"contact\.fricton.*unknown field"):
        run_scenario(bad, tmp_path / "x.mcap")
    bad.write_text((SCEN / "seed001_R450.yaml").read_text().replace("manchester_wagon.yaml", "nosuch.yaml"))
    with pytest.raises(RailsimInputError, match=r"field 'vehicle'.*not found"):
        run_scenario(bad, tmp_path / "x.mcap")
    veh = tmp_path / "v.yaml"
    veh.write_text(WAGON.read_text().replace("wheel_profile: S1002", "wheel_profile: S1003", 1))
    bad.write_text((SCEN / "seed001_R450.yaml").read_text().replace("../vehicles/manchester_wagon.yaml", str(veh)))
    with pytest.raises(RailsimInputError, match=r"unknown wheel profile 'S1003'"):
        run_scenario(bad, tmp_path / "x.mcap")


def test_output_channels_and_wall_time_stop(tmp_path):
    out = tmp_path / "c.mcap"
    s = run_scenario(SCEN / "seed001_R450.yaml", out, ["distance=3", "output.channels=[wheelsets]"])
    r = read_run(out)
    topics = {c.topic for c in r.channels}
    assert topics == {f"/wheelsets/ws{i}" for i in range(1, 5)} | {"/run/stop"}
    assert r.n_steps > 10 and np.all(np.isfinite(r.wheelsets))
    out2 = tmp_path / "w.mcap"
    s = run_scenario(SCEN / "seed001_R450.yaml", out2, ["stop.wall_time=0.3"])
    assert s["stop_reason"] == "wall-time limit"
    r = read_run(out2)
    assert r.stop_reason == "wall-time limit" and not r.truncated and r.n_steps > 0


@pytest.mark.parametrize("method", ["DOPRI5", "GeneralizedAlpha"])
def test_other_solvers_run(tmp_path, method):
    """DOPRI5 (adaptive) and GeneralizedAlpha (implicit, Newton tolerance 1e-4) agree with RK44
    on a short stretch of straight running with an initial offset."""
    sets = ["duration=0.3", "initial_lateral_offset=0.002", "speed.value=30", "speed.unit=m/s",
            "output.rate_hz=1000"]
    ref = read_run(_run(tmp_path, "RK44", sets))
    other = read_run(_run(tmp_path, method, sets))
    assert other.stop_reason == "completed"
    # the wheelsets pass contact jumps of S1002 on 60E1 (piecewise smooth forces); halving the
    # RK44 step changes the lateral displacement at 0.25 s by 0.7 um, the other methods by 3 um
    i = np.searchsorted(other.t, 0.25)
    for w in range(4):
        y_ref = np.interp(other.t[i], ref.t, ref.wheelsets[:, w, 1])
        assert_allclose(other.wheelsets[i, w, 1], y_ref, atol=1e-5)


def _run(tmp_path, method, sets):
    out = tmp_path / f"{method}.mcap"
    run_scenario(SCEN / "hunting_straight.yaml", out, sets + [f"solver.method={method}"])
    return out


def test_low_speed_is_stable_with_the_automatic_step(tmp_path):
    """10 km/h (seed 001's base speed): creep damping is stiff; the automatic step (~0.17 ms)
    keeps RK44 stable through the transition into the R = 450 m curve."""
    out = tmp_path / "slow.mcap"
    s = run_scenario(SCEN / "seed001_R450.yaml", out, ["speed.value=10", "distance=8"])
    assert s["stop_reason"] == "completed"
    assert s["time_step"] < 2.5e-4
    r = read_run(out)
    assert np.all(np.isfinite(r.wheelsets)) and np.abs(r.wheelsets[:, :, 1]).max() < 0.01


def test_yaw_rate_is_the_derivative_of_the_yaw(curve_run):
    """The logged yaw rate (relative to the track) against the time derivative of the logged
    yaw angle (a second, independent evaluation)."""
    _, r = curve_run
    ws = r.wheelsets
    curve = ws[:, 0, 0] > 85.0
    yaw = -ws[:, 0, 2]  # angle of attack in a left curve is -yaw
    dyaw = np.gradient(yaw, r.t)
    m = curve & (np.abs(dyaw) < 0.05)
    assert m.sum() > 50
    assert_allclose(ws[m, 0, 9].mean(), dyaw[m].mean(), atol=2e-3)
    assert np.corrcoef(ws[:, 0, 9], dyaw)[0, 1] > 0.9


def test_trailer_runs_into_its_curve(tmp_path):
    """The 11-body trailer (axleboxes on penalty bearings) runs its seed-000 case stably."""
    out = tmp_path / "t.mcap"
    s = run_scenario(SCEN / "seed000_trailer.yaml", out, ["duration=2.0"])
    assert s["stop_reason"] == "completed"
    r = read_run(out)
    assert len(r.body_names) == 11
    assert np.all(np.isfinite(r.body_pose)) and np.abs(r.wheelsets[:, :, 1]).max() < 0.01
    share = 44482.0 * G_ACC / 8
    assert_allclose(r.wheelsets[:, :, [4, 6]].mean(), share, rtol=0.01)


@pytest.mark.slow
@pytest.mark.parametrize("scenario, sets", [("seed000_trailer.yaml", []), ("seed001_R100.yaml", []),
                                            ("seed001_R450.yaml", ["speed.value=10"])])
def test_full_shipped_scenarios(tmp_path, scenario, sets):
    """The shipped long cases to the end (about a minute each at 10 km/h)."""
    s = run_scenario(SCEN / scenario, tmp_path / "x.mcap", sets)
    assert s["stop_reason"] in ("completed", "end of track")
    r = read_run(tmp_path / "x.mcap")
    assert np.all(np.isfinite(r.wheelsets))


def test_creep_stiffness_estimate_predicts_the_explicit_stability_limit(tmp_path):
    """At 10 km/h the wheelset spin mode is damped by creep at lambda = 2 f11 r0^2 / (V Iy)
    (about 1.2e4 1/s); RK44 is stable for h lambda < 2.8. The automatic step (2 / lambda)
    keeps the longitudinal creepage at its physical size (~1e-6); twice that step crosses the
    limit and the spin mode grows until the creep force saturates."""
    def max_xi(sets):
        out = tmp_path / "x.mcap"
        s = run_scenario(SCEN / "seed001_R450.yaml", out, ["speed.value=10", "distance=3", "solver.method=RK44"] + sets)
        return s["time_step"], np.nanmax(np.abs(read_run(out).contacts["xi"]))
    h, xi_auto = max_xi([])
    _, xi_double = max_xi([f"solver.step={2 * h}"])
    assert xi_auto < 1e-5
    assert xi_double > 1e-4


def test_blown_up_integration_stops_as_diverged(tmp_path):
    """A step far beyond the contact mode's stability limit (10 ms against ~200 Hz) throws the
    wheelsets off within a few steps: the run stops with "diverged", not "derailment"."""
    out = tmp_path / "b.mcap"
    s = run_scenario(SCEN / "hunting_straight.yaml", out, ["solver.step=0.01", "duration=2"])
    assert s["stop_reason"] == "diverged" and "solver.step" in s["stop_message"]
    r = read_run(out)
    assert r.stop_reason == "diverged" and not r.truncated


def test_dopri5_steps_past_its_minimum_step_size(tmp_path):
    """Exudyn's DOPRI5 accepts a step at its minimum step size only once per run and then
    retries such a step forever (CSolverExplicit::Newton, Exudyn 1.13). With a floor far above
    what the tolerance needs, the run's guard lowers the floor step by step and the run ends;
    where three decades are not enough it stops with a solver error naming the settings, and
    the file holds the run up to there."""
    base = ["duration=0.02", "initial_lateral_offset=0.002", "speed.value=30", "speed.unit=m/s",
            "solver.method=DOPRI5", "solver.dopri_min_step=1e-3"]
    out = tmp_path / "d.mcap"
    s = run_scenario(SCEN / "hunting_straight.yaml", out, base + ["solver.dopri_tolerance=1e-8"])
    assert s["stop_reason"] == "completed" and s["dopri_floor_lowered"] > 0
    assert read_run(out).t[-1] == pytest.approx(0.02)
    s = run_scenario(SCEN / "hunting_straight.yaml", out, base + ["solver.dopri_tolerance=1e-12", "output.rate_hz=10000"])
    assert s["stop_reason"] == "solver error"
    assert s["stop_message"].startswith("DOPRI5 cannot meet solver.dopri_tolerance = 1e-12")
    r = read_run(out)
    assert r.stop_reason == "solver error" and not r.truncated and 0 < r.t[-1] < 0.02


def test_creep_table_in_the_vehicle_run(tmp_path):
    """tangential_model: table in a vehicle run: every logged creep force is what the table gives
    for that contact's logged patch, load and creepages (a direct call of the lookup as the
    second path), and the run is stable into the curve's transition."""
    from railsim.analysis.creep_table import default_table_path
    from railsim.contact.creep_table import table_creep
    from railsim.contact.kalker import kalker_coeffs, load_kalker_table
    from railsim.contact.models import Material
    from railsim.contact.registry import ModelTables

    if not default_table_path().is_file():
        pytest.skip("no shipped creep table")
    out = tmp_path / "t.mcap"
    s = run_scenario(SCEN / "seed001_R450.yaml", out, ["contact.tangential_model=table", "distance=40",
                                                       "output.channels=[wheelsets, contacts]"])
    assert s["stop_reason"] == "completed"
    r = read_run(out)
    assert np.all(np.isfinite(r.wheelsets)) and np.abs(r.wheelsets[:, :, 1]).max() < 0.01
    c = r.contacts
    act = c["active"] > 0
    mc = Contact()
    mat = Material(E=mc.material.youngs_modulus, nu=mc.material.nu)
    kc = load_kalker_table(require_c33=True).coef
    tab = ModelTables.shared().ctab
    idx = np.argwhere(act)
    for k in idx[:: max(1, len(idx) // 300)]:
        k = tuple(k)
        a, b = c["a"][k], c["b"][k]
        c11, c22, c23, _ = kalker_coeffs(a, b, mat.nu, kc)
        f = table_creep(tab, a, b, mat.G, c11, c22, c23, mc.friction, c["normal_force"][k], c["xi"][k], c["eta"][k],
                        c["phi"][k], 0.0)
        assert_allclose(f, [c["Fx"][k], c["Fy"][k], c["Mz"][k]], rtol=1e-6, atol=1e-6)
