"""The Manchester contact benchmark (case A-2.2) against CONTACT's exact solver.

Reference: CONTACT (Vollebregt & Kalker), open version, examples/mbench_a22_{right,left}.ref_out
(tests/contact/data/contact_mbench_a22.csv, with the citation in its header): the full
boundary-element solution of both wheels at 21 lateral shifts with growing yaw, 10 kN per
wheel. railsim solves the same case (cases/mbench_wheelset_sweep.yaml, mirrored: railsim's left
wheel is CONTACT's right wheel) with Hertz + FASTSIM 20 x 20 through the dynamics' kernel.

Tolerances: the contact angle is geometry (0.3 deg); the normal force Hertz's load split
(0.5 %); the creep forces of FASTSIM against the exact theory within 3 % (Kalker's simplified
theory is a few per cent off the exact one at these near-saturated creepages: |F|/(mu N) is
0.94-0.99 here). Before FASTSIM's sliding cells followed Coulomb's law in the slip direction
(issue 8 §3), the saturated resultant pointed along (C11 xi, C22 eta): Fx was 14 % off
CONTACT, Y 4.5 % of mu N. Three shifts sit on the profiles' contact jumps (0, 0.5 and 5 mm, the ones
CONTACT's example picks) where the contact point, and with it every force, depends on details
below the resolution of either model; they are compared only for the load carried.
"""

import csv
from pathlib import Path

import numpy as np
import pytest

from railsim.commands.wheelset import solve_wheelset
from railsim.config.base import load_model
from railsim.config.contact import WheelsetCase

ROOT = Path(__file__).resolve().parents[2]
JUMPS_MM = (0.0, 0.5, 5.0)


def contact_reference():
    """CONTACT's rows per side ('left', 'right'; CONTACT's own sides), floats where numeric."""
    lines = [ln for ln in open(Path(__file__).parent / "data" / "contact_mbench_a22.csv") if not ln.startswith("#")]
    rows = list(csv.reader(lines))
    out = {"left": [], "right": []}
    for r in rows[1:]:
        d = dict(zip(rows[0], r))
        out[d["side"]].append({k: (v if k == "side" else float(v)) for k, v in d.items()})
    return out


@pytest.fixture(scope="module")
def solved():
    case_file = ROOT / "cases" / "mbench_wheelset_sweep.yaml"
    case = load_model(case_file, WheelsetCase)
    case = case.model_copy(update={"wheelset": case.wheelset.resolve_paths(case_file.parent)})
    return solve_wheelset(case, str(case_file))["rows"]


def test_case_is_contact_s(solved):
    ref = contact_reference()
    assert len(solved) == len(ref["right"]) == 21
    for r, c in zip(solved, ref["right"]):
        assert r["y_mm"] == pytest.approx(c["y_ws_mm"]) and r["yaw_mrad"] == pytest.approx(c["yaw_mrad"])
        assert r["angular_velocity_rad_s"] == pytest.approx(-c["vpitch_rad_s"])
        assert r["status"] == "ok"
        assert r["left_Q_N"] == pytest.approx(c["fz_tr_N"], rel=1e-4)


def _pairs(solved, ours, theirs):
    mirror = 1.0 if ours == "left" else -1.0  # Y towards the field side: +FY(tr) on CONTACT's right rail
    pairs = [(r, c) for r, c in zip(solved, contact_reference()[theirs]) if c["y_ws_mm"] not in JUMPS_MM]
    assert len(pairs) == 18
    return pairs, mirror


@pytest.mark.parametrize("ours,theirs", [("left", "right"), ("right", "left")])
def test_contact_point_against_contact_exact_solver(solved, ours, theirs):
    """Where the contact is and how large the creep force is: contact angle, position on the
    wheel, magnitude of the tangential force (near saturation: mu N times the slip share)."""
    pairs, mirror = _pairs(solved, ours, theirs)
    for r, c in pairs:
        assert abs(r[f"{ours}_contact_angle_deg"] - abs(np.degrees(c["delta_rad"]))) < 0.3, (r["y_mm"], "gamma")
        # CONTACT's reference location is its patch's reference point on a 0.2 mm grid, railsim's
        # the gap minimum; on the nearly conformal tread they differ by up to 2.5 grid cells
        # (CONTACT's profile y points to its right: towards the field on the right wheel, towards
        # the track centre on the left one; railsim's y_w points to the field side on both)
        assert abs(r[f"{ours}_y_wheel_mm"] - mirror * c["ycp_w_mm"]) < 0.5, (r["y_mm"], "y_w")
        ft = np.hypot(r[f"{ours}_Fx_N"], r[f"{ours}_Fy_N"])
        assert ft == pytest.approx(np.hypot(c["fx_N"], c["fs_N"]), rel=0.03), (r["y_mm"], "|F_t|")


@pytest.mark.parametrize("ours,theirs", [("left", "right"), ("right", "left")])
def test_forces_against_contact_exact_solver(solved, ours, theirs):
    pairs, mirror = _pairs(solved, ours, theirs)
    for r, c in pairs:
        fn = r[f"{ours}_N_N"] + (r[f"{ours}2_N_N"] if np.isfinite(r[f"{ours}2_N_N"]) else 0.0)
        assert fn == pytest.approx(c["fn_N"], rel=5e-3), (r["y_mm"], "N")
        assert r[f"{ours}_rail_Fx_N"] == pytest.approx(c["fx_tr_N"], rel=0.03), (r["y_mm"], "Fx")
        # Y = FN sin(gamma) - FS cos(gamma) (+/-): a difference of two large terms, so its error
        # is that of the creep force, 3 % of mu N, not 3 % of Y
        assert abs(r[f"{ours}_Y_N"] - mirror * c["fy_tr_N"]) < 0.03 * 0.3 * c["fn_N"], (r["y_mm"], "Y")
