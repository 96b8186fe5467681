"""Fast at low speed (issue 10 section 3): the implicit method against the RK44 reference.

``solver.method: implicit`` (:mod:`railsim.vehicle.implicit`) integrates with Exudyn's
generalized-alpha between contact events and with RK44 across them. These tests check that its
contact Jacobian is the derivative linear creep theory predicts, and that the run reproduces the
RK44 run (angle of attack and lateral displacement of every wheelset within 1 % of the largest
value along the run) while doing a fraction of the work.
"""

from pathlib import Path

import numpy as np
import pytest
from numpy.testing import assert_allclose

from railsim.config.scenario import Contact, Solver
from railsim.config.track import load_track
from railsim.config.vehicle import load_vehicle
from railsim.contact import layout as L
from railsim.contact.kalker import kalker_coeffs
from railsim.results import read_run
from railsim.simulate import run_scenario
from railsim.vehicle.implicit import AUTO_IMPLICIT_BELOW, ContactJacobian
from railsim.vehicle.model import VehicleModel

ROOT = Path(__file__).resolve().parents[2]
SCEN = ROOT / "scenarios"
WAGON = ROOT / "vehicles" / "manchester_wagon.yaml"
V10 = 10.0 / 3.6


def _deviation(ref, run):
    """Largest |run - ref| along the run per wheelset, relative to the largest |ref|, for the
    lateral displacement and the angle of attack (the run interpolated to the reference's samples)."""
    keep = ref.t <= run.t[-1] + 1e-9
    out = []
    for col in (1, 2):  # lateral displacement, angle of attack
        a = ref.wheelsets[keep, :, col]
        b = np.stack([np.interp(ref.t[keep], run.t, run.wheelsets[:, w, col]) for w in range(a.shape[1])], axis=1)
        out.append(np.abs(a - b).max(axis=0) / np.abs(a).max(axis=0))
    return out


def _pair(tmp_path, scenario, sets):
    """The same case with RK44 (auto step) and with the implicit method."""
    out = {}
    for method in ("RK44", "implicit"):
        path = tmp_path / f"{method}.mcap"
        s = run_scenario(SCEN / scenario, path, sets + [f"solver.method={method}"])
        out[method] = (s, read_run(path))
    return out


def test_contact_jacobian_is_the_linear_creep_damping():
    """With Kalker's linear creep law the velocity Jacobian of a centred wheelset is known in closed
    form: longitudinal, lateral, spin and yaw damping sum_wheels G a b C_ij (lever)^2 / V. The finite
    differences of the kernel reproduce it; the model's own results are untouched by them."""
    contact = Contact(normal_model="hertz", tangential_model="kalker_linear")
    m = VehicleModel(load_vehicle(WAGON), load_track(ROOT / "tracks" / "straight.yaml"), V10, contact,
                     start_station=15.0)
    q, qt = m.coordinates()
    m.evaluate(q, qt)
    before = m.contacts.copy()
    jac = ContactJacobian(m)
    jac.compute(q, qt)
    assert np.array_equal(m.contacts, before)
    assert jac.kernel_calls == 25 and jac.one_sided == 0
    G, nu = m.material.G, m.material.nu
    for w, i in enumerate(b.index for b in m.bodies if b.is_wheelset):
        D = jac.D[6 * i:6 * i + 6, 6 * i:6 * i + 6]
        f11 = f22 = spin = yaw = 0.0
        for side in range(2):
            o = m.contacts[w, side, 0]
            c11, c22, _, _ = kalker_coeffs(o[L.A], o[L.B], nu, m.kcoef)
            f11 += G * o[L.A] * o[L.B] * c11
            f22 += G * o[L.A] * o[L.B] * c22
            spin += G * o[L.A] * o[L.B] * c11 * o[L.R_ROLL] ** 2
            yaw += G * o[L.A] * o[L.B] * c11 * o[L.RY] ** 2
        # coordinates: global velocity x, y; body-frame angular velocity y (axle) and z
        assert_allclose([D[0, 0], D[1, 1], D[4, 4], D[5, 5]], np.array([f11, f22, spin, yaw]) / V10, rtol=2e-3)
        # the stiff mode of the issue: the spin decays at ~1.7e4 1/s at 10 km/h
        assert 1.2e4 < D[4, 4] / m.cfg.wheelsets[w].inertia[1] < 2.5e4


def test_implicit_matches_rk44_through_contact_events(tmp_path, monkeypatch):
    """Seed 001, R = 450 m, 10 km/h, into the transition: the leading wheelsets' tread contacts
    split and merge at 3.3-4.6 s. Since a merging Hertz contact hands its load over
    (:func:`railsim.contact.search.shared_overlap`) the wheel loads no longer jump there (38 kN
    before), and the implicit run meets no event at the default criterion (10 % of the static
    wheel load). With the criterion at 2 % those load changes are events (2 measured): the
    implicit run hands them to RK44 and follows the RK44 run within 1 % (measured: 0.02 % lateral
    and 0.05-0.12 % angle of attack on the leading bogie, 0.5 % on the trailing bogie's
    sub-micron motion, about as far as RK44 at half its step is from RK44) with 9 % of its
    kernel calls."""
    import railsim.vehicle.implicit as I

    init = I.EventSwitchingSolver.__init__

    def tight(self, *a, **k):
        init(self, *a, **{**k, "load_jump": 0.02})

    monkeypatch.setattr(I.EventSwitchingSolver, "__init__", tight)
    runs = _pair(tmp_path, "seed001_R450.yaml", ["speed.value=10", "distance=16"])
    (s_ref, ref), (s, run) = runs["RK44"], runs["implicit"]
    assert s_ref["stop_reason"] == s["stop_reason"] == "completed"
    assert s["solver_method"] == "implicit" and s["contact_events"] >= 2, s["contact_events"]
    assert 0.0 < s["explicit_time"] < 0.2 * s["simulated_time"]
    assert np.all(np.diff(run.t) > 0)  # rolled-back steps never reach the output
    lat, aoa = _deviation(ref, run)
    assert lat.max() < 0.01 and aoa.max() < 0.01, (lat, aoa)
    assert np.abs(ref.wheelsets[:, 0, 1]).max() > 3e-4  # the leading wheelset has moved (0.55 mm)
    work = s["rhs_calls"] + s["contact_jacobian_kernel_calls"]
    assert work < 0.4 * s_ref["rhs_calls"]


def test_auto_method_is_implicit_at_low_speed_only(tmp_path):
    """``solver.method: auto``: implicit where creep damping limits RK44 below 0.3 ms (10 km/h),
    RK44 at 60 km/h."""
    methods = {}
    for v in (10, 60):
        s = run_scenario(SCEN / "seed001_R450.yaml", tmp_path / f"a{v}.mcap",
                         [f"speed.value={v}", "distance=0.5", "solver.method=auto"])
        assert s["stop_reason"] == "completed"
        methods[v] = s["solver_method"]
    assert methods == {10: "implicit", 60: "RK44"}
    assert Solver().method == "RK44" and AUTO_IMPLICIT_BELOW == 3e-4


@pytest.mark.slow
@pytest.mark.parametrize("scenario", ["seed001_R450.yaml", "seed001_R100.yaml"])
def test_implicit_matches_rk44_on_the_whole_seed001_track(tmp_path, scenario):
    """The whole seed-001 track at 10 km/h (35-40 s simulated; a few minutes of RK44): lateral
    displacement and angle of attack of every wheelset within 1 % along the run (measured: 0.21 %
    at R = 450 m, 0.09 % at R = 100 m), with a sixth (R = 450 m) and a third (R = 100 m) of RK44's
    kernel calls."""
    runs = _pair(tmp_path, scenario, ["speed.value=10"])
    (s_ref, ref), (s, run) = runs["RK44"], runs["implicit"]
    assert s_ref["stop_reason"] == s["stop_reason"] == "end of track"
    assert abs(s["simulated_time"] - s_ref["simulated_time"]) < 0.01
    lat, aoa = _deviation(ref, run)
    assert lat.max() < 0.01 and aoa.max() < 0.01, (lat, aoa)
    assert s["rhs_calls"] + s["contact_jacobian_kernel_calls"] < 0.5 * s_ref["rhs_calls"]
