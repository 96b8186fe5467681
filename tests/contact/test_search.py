"""Online contact search: closed forms, a brute-force 3D check, symmetry, multi-point contact."""

import numpy as np
import pytest
from numpy.testing import assert_allclose
from scipy.interpolate import CubicHermiteSpline
from scipy.optimize import fsolve

from railsim.contact import layout as L
from railsim.contact.geometry import WheelsetGeometry
from railsim.profiles import Profile


@pytest.fixture(scope="module")
def s1002_60e1():
    return WheelsetGeometry("S1002", "60E1", r0=0.46)


LAM = 0.05  # cone
RR = 0.040  # cylindrical rail head radius [m]


@pytest.fixture(scope="module")
def cone_on_cylinder():
    y = np.linspace(-60.0, 60.0, 241)
    wheel = Profile(y, -LAM * y, "wheel", "cone")
    t = np.linspace(-1.2, 1.2, 400)
    rail = Profile(1e3 * RR * np.sin(t), 1e3 * RR * (np.cos(t) - 1), "rail", "cylinder")
    return WheelsetGeometry(wheel, rail, r0=0.46, inclination=0.0)


def _cone_reference(y, geo):
    """Tangency of the two rolled cone generators with the two rail circles (plane geometry)."""
    r0, dtc, hg = 0.46, geo.tape_circle_half_distance, 0.5 * geo.gauge
    yg = -np.sqrt(RR**2 - (RR - 0.014) ** 2)  # gauge point of the circle, 14 mm below its top
    centres = [np.array([hg - yg, -RR]), np.array([-(hg - yg), -RR])]

    def generator(side, zc, roll):
        # bottom generator of the left/right cone in the y-z plane, two points
        sig = 1.0 if side == 0 else -1.0
        pts = []
        for yw in (-0.02, 0.02):
            u = sig * (dtc + yw)
            r = r0 - LAM * yw
            p = np.array([u, -r])
            c, s = np.cos(roll), np.sin(roll)
            pts.append(np.array([y + c * p[0] - s * p[1], zc + s * p[0] + c * p[1]]))
        return pts

    def foot(side, zc, roll):
        p1, p2 = generator(side, zc, roll)
        d = (p2 - p1) / np.linalg.norm(p2 - p1)
        q = centres[side]
        f = p1 + np.dot(q - p1, d) * d
        return f, np.linalg.norm(q - f) * np.sign(f[1] - q[1])

    def eqs(x):
        return [foot(0, *x)[1] - RR, foot(1, *x)[1] - RR]

    zc, roll = fsolve(eqs, [0.46, 0.0], xtol=1e-12)
    radii = []
    for side in (0, 1):
        f, _ = foot(side, zc, roll)
        sig = 1.0 if side == 0 else -1.0
        c, s = np.cos(roll), np.sin(roll)
        rel = f - np.array([y, zc])
        u = c * rel[0] + s * rel[1]  # back into the wheelset frame
        radii.append(r0 - LAM * (sig * u - dtc))
    return zc, roll, radii[0] - radii[1]


@pytest.mark.parametrize("y", [0.0, 0.001, 0.002, -0.003, 0.005])
def test_cone_on_cylinder_rolling_radius_difference(cone_on_cylinder, y):
    z, roll, out = cone_on_cylinder.rest(y)
    dr = out[0, 0, L.R_ROLL] - out[1, 0, L.R_ROLL]
    z_ref, roll_ref, dr_ref = _cone_reference(y, cone_on_cylinder)
    assert_allclose([z, roll], [z_ref, roll_ref], atol=1e-9)
    assert_allclose(dr, dr_ref, atol=2e-9)
    # and the textbook result 2 lambda y, exact without roll; the roll moves the contact on
    # the wheel by r0 sin(roll) and on the rail circle by RR sin(roll) (first order), so
    # |dr - 2 lambda y| <= 2 lambda (r0 + RR) |roll|
    assert abs(dr - 2 * LAM * y) <= 2 * LAM * (0.46 + RR) * abs(roll) * 1.001 + 1e-12


def test_cone_contact_angle_and_curvatures(cone_on_cylinder):
    z, roll, out = cone_on_cylinder.rest(0.0)
    c = out[0, 0]
    assert_allclose(c[L.GAMMA], np.arctan(LAM), atol=1e-6)  # normal of the cone
    assert_allclose(c[L.KRY], 1 / RR, rtol=1e-4)  # convex rail head
    assert abs(c[L.KWY]) < 1e-6  # straight generator
    assert_allclose(c[L.KWX], 1 / (c[L.R_ROLL] * np.sqrt(1 + LAM**2)), rtol=1e-9)  # Meusnier
    assert_allclose(out[0, 0, L.GAP], 0.0, atol=1e-10)


def test_mirror_symmetry(s1002_60e1):
    g = s1002_60e1
    for pose in [(0.004, 0.4599, 0.0003, 0.004), (-0.0065, 0.4601, -0.0007, -0.006),
                 (0.002, 0.4598, 0.0001, 0.0)]:
        a, _ = g.search(*pose)
        m = (-pose[0], pose[1], -pose[2], -pose[3])
        b, _ = g.search(*m)
        same = [L.ACTIVE, L.Y_W, L.Y_R, L.X, L.Z, L.GAMMA, L.R_ROLL, L.KWX, L.KWY, L.KRY, L.GAP,
                L.NZ, L.RX, L.RZ]
        flip = [L.Y, L.NY, L.RY]
        assert_allclose(a[0][:, same], b[1][:, same], atol=1e-12)
        assert_allclose(a[1][:, same], b[0][:, same], atol=1e-12)
        assert_allclose(a[0][:, flip], -b[1][:, flip], atol=1e-12)


def test_centred_wheelset_is_symmetric(s1002_60e1):
    z, roll, out = s1002_60e1.rest(0.0)
    assert abs(roll) < 1e-12
    assert_allclose(out[0, 0, L.R_ROLL], out[1, 0, L.R_ROLL], atol=1e-12)
    # S1002 on 60E1 at 1:40: tread contact near the tape circle, angle close to 1:40
    assert abs(out[0, 0, L.Y_W]) < 0.005
    assert_allclose(out[0, 0, L.GAMMA], np.arctan(1 / 40), atol=0.01)


def _brute_force_gap(g, pose, side, yw_c, half=0.004, n_y=801, n_th=1401):
    """Minimum vertical distance between the 3D wheel surface and the prismatic rail.

    Samples the surface of revolution over profile coordinate and angle, maps
    each point to the track frame and takes the rail height below it: an
    independent check of the trace-line construction.
    """
    y, zc, roll, yaw = pose
    R = (np.array([[np.cos(yaw), -np.sin(yaw), 0], [np.sin(yaw), np.cos(yaw), 0], [0, 0, 1]])
         @ np.array([[1, 0, 0], [0, np.cos(roll), -np.sin(roll)], [0, np.sin(roll), np.cos(roll)]]))
    sig = 1.0 if side == 0 else -1.0
    wt = g.wheel_tables[side]
    yw = np.linspace(yw_c - half, yw_c + half, n_y)
    F = wt.eval(yw)[:, 0]
    th = np.linspace(-0.35, 0.35, n_th)
    YW, TH = np.meshgrid(yw, th, indexing="ij")
    r = 0.46 + F[:, None]
    u = sig * (g.tape_circle_half_distance + YW)
    # body frame: axle along y, angle th from the bottom towards +x
    pb = np.stack([r * np.sin(TH), u, -r * np.cos(TH)], axis=-1)
    p = pb @ R.T + np.array([0, y, zc])
    eta = sig * p[..., 1] - 0.5 * g.gauge
    n = g.rn[side]
    rail = CubicHermiteSpline(g.ry0[side] + g.rdy[side] * np.arange(n), g.rtab[side, :n, 0],
                              g.rtab[side, :n, 1])
    zr = rail(eta)
    gap = p[..., 2] - zr
    i = np.unravel_index(np.argmin(gap), gap.shape)
    return gap[i], p[i][0]


@pytest.mark.parametrize("yaw", [0.0, 0.01, -0.01])
def test_yaw_lead_of_flange_contact_against_brute_force(s1002_60e1, yaw):
    g = s1002_60e1
    z, roll, _ = g.rest(0.0075, yaw)
    pose = (0.0075, z - 2e-5, roll, yaw)  # 20 micrometres into the flange contact
    out, _ = g.search(*pose)
    c = out[0, 0]  # left wheel on its flange
    assert c[L.GAMMA] > 0.8  # flange (contact angle above 45 degrees)
    gap, x = _brute_force_gap(g, pose, 0, c[L.Y_W])
    assert_allclose(c[L.GAP_V], gap, atol=2e-7)
    assert_allclose(c[L.X], x, atol=3e-4)  # angular grid of 0.5 mrad * r
    if yaw != 0.0:
        # relative to the wheel centre the flange contact moves ahead by about
        # r tan(gamma) yaw (seed 001 Fig. 1; gamma includes roll and inclination, hence 10 %)
        x_wheel_centre = -np.sin(yaw) * np.cos(pose[2]) * (g.tape_circle_half_distance + c[L.Y_W])
        lead = c[L.R_ROLL] * np.tan(c[L.GAMMA]) * yaw
        assert_allclose(c[L.X] - x_wheel_centre, lead, rtol=0.1)
        assert abs(lead) > 0.005


def test_two_point_contact_tread_and_flange(s1002_60e1):
    """Where the rigid contact jumps from tread to flange, a loaded wheel touches at both."""
    g = s1002_60e1
    ys = np.round(np.arange(0.004, 0.0075, 0.0001), 6)
    tab = g.static_table(ys)
    # S1002 on 60E1 1:40: the contact jumps from the tread (~7 deg) to the flange root (~17 deg)
    jump = int(np.argmax(tab["gamma_left"] > np.radians(12.0)))
    assert jump > 0 and tab["yw_left"][jump - 1] - tab["yw_left"][jump] > 0.005
    # bisect the lateral shift at which both points touch at once
    lo, hi = ys[jump - 1], ys[jump]
    for _ in range(30):
        mid = 0.5 * (lo + hi)
        _, _, o = g.rest(mid)
        lo, hi = (mid, hi) if o[0, 0, L.GAMMA] < np.radians(12.0) else (lo, mid)
    z, roll, _ = g.rest(lo)
    out, _ = g.search(lo, z - 3e-5, roll, 0.0)
    left = out[0][out[0][:, L.ACTIVE] == 1.0]
    assert len(left) == 2
    assert abs(left[0, L.Y_W] - left[1, L.Y_W]) > 0.005
    assert max(left[:, L.GAMMA]) > np.radians(15) and min(left[:, L.GAMMA]) < np.radians(10)
    assert out[1, 0, L.ACTIVE] == 1.0 and out[1, 1, L.ACTIVE] == 0.0
    # two separate contacts (the ridge between them stands clear of the rail): each keeps its
    # whole approach for Hertz
    assert np.all(left[:, L.DELTA_RED] == 0.0) and out[1, 0, L.DELTA_RED] == 0.0


def _pair_rows(g1, g2, ridge, d1, d2):
    """Contact rows of one wheel with two active slots at coarse indices 2 and 6 (coarse vertical
    gaps g1, g2, the ridge between them at index 4) and approaches d1, d2 [m]; the scan in ``work``."""
    out = np.zeros((2, L.MAXC, L.NF))
    work = np.full(9, 1e-3)
    work[[1, 3]] = g1 + 0.5 * (ridge - g1)
    work[[5, 7]] = g2 + 0.5 * (ridge - g2)
    work[2], work[4], work[6] = g1, ridge, g2
    for c, (j, d) in enumerate(((2, d1), (6, d2))):
        out[0, c, L.ACTIVE] = 1.0
        out[0, c, L.DELTA] = d
        out[0, c, L.DELTA_RED] = j  # the coarse index, as the search leaves it
    return out, work


@pytest.mark.parametrize("ridge_um", [-40.0, -20.0, 0.0, 20.0])
def test_shared_overlap_limits(ridge_um):
    """railsim.contact.search.shared_overlap in its limit cases (prominence p = 2 um, band
    Q = 5 p): a contact whose ridge is at the search's limit (q = 0) hands over all of its
    approach and its neighbour keeps all of its; ridges above the band leave both untouched; two
    contacts of equal depth share the fade evenly; and the reduction never exceeds the approach."""
    from railsim.contact.search import SHARE_BAND, shared_overlap

    p = 2e-6
    Q = SHARE_BAND * p
    r = ridge_um * 1e-6
    # the shallower contact at the limit: q2 = r - g2 - p = 0
    g1, g2 = r - 30e-6, r - p
    out, work = _pair_rows(g1, g2, r, 45e-6, 12e-6)
    shared_overlap(0, out, work, p)
    assert out[0, 0, L.DELTA_RED] == 0.0
    assert_allclose(out[0, 1, L.DELTA_RED], 12e-6, rtol=1e-12)
    # both ridges above the band: untouched
    out, work = _pair_rows(r - Q - p - 1e-7, r - Q - p - 5e-6, r, 45e-6, 12e-6)
    shared_overlap(0, out, work, p)
    assert out[0, 0, L.DELTA_RED] == 0.0 and out[0, 1, L.DELTA_RED] == 0.0
    # equal depths, q = Q / 2 on both sides: each hands over (1 - 1/2) * 1/2 of its approach
    g = r - p - 0.5 * Q
    out, work = _pair_rows(g, g, r, 30e-6, 20e-6)
    shared_overlap(0, out, work, p)
    assert_allclose(out[0, :2, L.DELTA_RED], [0.25 * 30e-6, 0.25 * 20e-6], rtol=1e-12)
    # continuity as the shallower contact approaches the limit: its reduction tends to its
    # approach, the deeper one's to 0
    for eps in (1e-7, 1e-8, 1e-9):
        out, work = _pair_rows(r - 30e-6, r - p - eps, r, 45e-6, 12e-6)
        shared_overlap(0, out, work, p)
        assert out[0, 0, L.DELTA_RED] < 45e-6 * eps / 28e-6
        assert 12e-6 - out[0, 1, L.DELTA_RED] < 12e-6 * 2 * eps / Q
    # an inactive slot gets 0
    assert out[0, 2, L.DELTA_RED] == 0.0 and np.all(out[1, :, L.DELTA_RED] == 0.0)


def test_lift_off_and_nan_status(s1002_60e1):
    out, st = s1002_60e1.search(0.0, 0.47, 0.0, 0.0)
    assert st & L.ST_LIFT_LEFT and st & L.ST_LIFT_RIGHT
    assert out[0, 0, L.GAP] > 0.009 and out[0, 0, L.ACTIVE] == 0.0
    _, st = s1002_60e1.search(np.nan, 0.46, 0.0, 0.0)
    assert st & L.ST_NAN


@pytest.mark.parametrize("y, yaw", [(0.004, 0.03), (0.0075, -0.04), (0.0065, 0.045), (-0.006, 0.045),
                                    (0.002, -0.02)])
def test_deepest_point_against_brute_force_over_the_whole_wheel(s1002_60e1, y, yaw):
    """At large yaw the flange contact moves far along the trace line; the search must find the
    deepest point anywhere on the wheel (brute force over the whole profile, both wheels)."""
    g = s1002_60e1
    z, roll, _ = g.rest(y, yaw)
    pose = (y, z - 2e-5, roll, yaw)
    out, st = g.search(*pose)
    for side in (0, 1):
        wt = g.wheel_tables[side]
        lo, hi = wt.y[0] + 0.004, wt.y[-1] - 0.004
        # coarse brute force over the whole profile, then a fine one around its minimum
        best = (np.inf, None)
        for yc in np.arange(lo, hi, 0.006):
            gap, _ = _brute_force_gap(g, pose, side, yc, half=0.003, n_y=61, n_th=351)
            if gap < best[0]:
                best = (gap, yc)
        fine, _ = _brute_force_gap(g, pose, side, best[1], half=0.0035, n_y=701, n_th=1401)
        assert_allclose(out[side, 0, L.GAP_V], fine, atol=3e-7)
