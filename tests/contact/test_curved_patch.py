"""The curved contact patch of seed 000 against closed forms, exact geometry and energy balances.

Truths used here (independent of the kernels):

* Hertz (Johnson, *Contact Mechanics*, CUP 1985, §4.2; :func:`railsim.contact.hertz.hertz_from_approach`).
* The continuum limit of seed 000's patch on a quadric (curvature sums A, B; approach d). The patch
  limits (eq. 6) and strip lengths (eq. 7) make the patch the ellipse a' = sqrt(eps d / A),
  b' = sqrt(eps d / B) with x_L(y)^2 = a'^2 (1 - t^2), t = y / b', and Sun et al.'s per-strip
  factor (eq. 8) is P(y) = k delta(y) / I(y) with the rigid penetration delta(y) = d (1 - eps t^2) and
  I(y) the displacement of the shape sqrt(x_L^2 - x^2) at (0, y). That shape is the Hertzian
  pressure on the ellipse, whose displacement inside the ellipse is (p0 / E*)(L - M x^2 - N y^2)
  (Johnson §3.4, eqs. 3.59-3.61 for both half-spaces): with e^2 = 1 - minor^2/major^2,
  L = minor K(e), and along y: N = (b'/a'^2)((a'/b')^2 E(e) - K(e)) / e^2 when a' >= b',
  N = (a'/b'^2)(K(e) - E(e)) / e^2 when b' > a'. So the force is the KP force of that ellipse
  (tests/contact/test_kik_piotrowski.py) times
      (3/4) int_{-1}^{1} (1 - eps t^2) L / (L - N b'^2 t^2) (1 - t^2) dt.
  For eps = 0.5 on a circle the integrand factor is 1 and the patch is Hertz's (the strip_integrals
  docstring: Sun's matching is exact for a Hertzian pressure on the Hertz ellipse); eps = 0.55 on a
  circle gives +3.51 % force and +10 % area at the same approach; eps = 0.5 on an ellipse is not
  Hertz (+1.46 % at B/A = 0.2, -3.58 % at B/A = 5) since the patch has Hertz's area only for a circle.
* Exact circle geometry for a concave wheel arc (radius R_w) on a convex rail arc (R_r < R_w).
* Energy: for one vertical degree of freedom the elastic force is a function of the height only, so
  with restitution 1 the mechanical energy is conserved. With a damping factor c(ddelta) of the
  penetration velocity alone and no gravity, m w dw = -F_el(delta) c(w) d(delta) separates: the
  rebound speed follows from int_{-w_out}^{w_in} w / c(w) dw = 0 whatever F_el is (for Hunt-Crossley,
  c = 1 + 1.5 (1 - e) w / v_ref, this is the first integral of Hunt & Crossley 1975).
"""

import math

import numpy as np
import pytest
from numpy.testing import assert_allclose
from scipy.integrate import quad
from scipy.optimize import brentq

from railsim.commands.contact import _quadric_contact
from railsim.contact import layout as L
from railsim.contact.curved_patch import damping_factor
from railsim.contact.engine import NOMINAL_RAIL, contact_forces, work_size
from railsim.contact.geometry import WheelsetGeometry
from railsim.contact.hertz import ellipke, hertz_from_approach
from railsim.contact.models import Material
from railsim.contact.registry import ModelTables, model_params

MAT = Material(E=210e9, nu=0.28)
ES = MAT.E_star
A0 = 1.0 / (2 * 0.46)
D0 = 1e-4
_WORK = np.zeros(work_size(2000))


def run_rows(model, out, reg, cz, strips=20, **opts):
    """Normal model on given rows/regions through the engine (static, ``given_creepage``)."""
    opts = dict(opts, strips=strips)
    opts.setdefault("restitution", 1.0)  # the engine applies eq. 11 at ddelta = 0: factor (1 + c_e)/2
    mp = model_params(MAT, 0.3, model, "kalker_linear", normal_options=opts)
    S = np.zeros((2, L.NSTRIPS_WHEEL, L.NSP))
    contact_forces(cz, np.zeros(6), 10.0, 2e-6, mp, *ModelTables.shared().args(), out, reg, S, _WORK, True, False,
                   NOMINAL_RAIL)
    return out[0, 0], S[0]


def quadric(A, B, d, eps, strips=20):
    out, reg = _quadric_contact(A, B, d, 41)
    return run_rows("curved_patch", out, reg, 1.0 / (2 * A) - d, strips=strips, epsilon=eps)


def sun_ellipse(A, B, d, eps):
    """Continuum force of the curved patch on a quadric (module docstring)."""
    a = math.sqrt(eps * d / A)
    b = math.sqrt(eps * d / B)
    minor, major = min(a, b), max(a, b)
    e2 = 1.0 - (minor / major) ** 2
    K, E = ellipke(e2)
    if e2 < 1e-12:
        Ly, Ny = a * math.pi / 2, math.pi / (4 * a)
    elif a >= b:
        Ly, Ny = b * K, (b / a**2) * ((a / b) ** 2 * E - K) / e2
    else:
        Ly, Ny = a * K, (a / b**2) * (K - E) / e2
    n_kp = 2.0 / 3.0 * math.pi * a * b * d * ES / (minor * K)
    f = quad(lambda t: (1 - eps * t * t) * Ly / (Ly - Ny * b * b * t * t) * (1 - t * t), -1, 1)[0] / (4 / 3)
    return n_kp * f


def rel(x, ref):
    return abs(x / ref - 1.0)


# --- Hertzian geometry -------------------------------------------------------------------------
def test_circle_with_eps_half_is_hertz():
    """A = B, eps = 0.5: Hertz's force and patch. Measured with N_S = 20 (16 strips in the patch):
    N +2.3e-3, a +7.9e-3 (equivalent ellipse of narrower end strips), b -1.2e-3; O(n^-2) in N."""
    NH, aH, bH, p0H = hertz_from_approach(A0, A0, ES, D0)
    o20, S = quadric(A0, A0, D0, 0.5, 20)
    o40, _ = quadric(A0, A0, D0, 0.5, 40)
    assert_allclose(o20[L.FN], NH, rtol=4e-3)
    assert_allclose(o20[L.A], aH, rtol=1e-2)
    assert_allclose(o20[L.B], bH, rtol=2e-3)
    assert rel(o40[L.FN], NH) < 0.35 * rel(o20[L.FN], NH)
    assert rel(o40[L.A], aH) < 0.5 * rel(o20[L.A], aH)
    # Hertzian pressure: the peak strip pressure is Hertz's p0
    n = int(o20[L.NSTRIP])
    assert_allclose(S[:n, L.SP_P0].max(), p0H, rtol=5e-3)
    # the resultant of the (slightly tilted) strip normals is the plane normal
    assert_allclose([o20[L.NY], o20[L.NZ]], [0.0, 1.0], atol=1e-12)
    assert np.ptp(S[:n, L.SP_NY]) > 1e-3  # the strips' own normals do tilt (curved mid-surface)


@pytest.mark.parametrize("eps", [0.5, 0.55])
@pytest.mark.parametrize("ratio", [0.2, 0.5, 1.0, 2.0, 5.0])
def test_quadric_matches_the_continuum_closed_form(eps, ratio):
    """Force on a quadric against the continuum closed form; measured 1.1e-3..3.1e-3 at N_S = 20,
    1.1e-4..8.1e-4 at N_S = 40."""
    A, B = A0, ratio * A0
    N = sun_ellipse(A, B, D0, eps)
    o20, _ = quadric(A, B, D0, eps, 20)
    o40, _ = quadric(A, B, D0, eps, 40)
    assert_allclose(o20[L.FN], N, rtol=4e-3)
    assert rel(o40[L.FN], N) < 0.35 * rel(o20[L.FN], N)
    # the patch is the virtual-penetration ellipse: lateral extent 2 b'
    assert_allclose(o20[L.B], math.sqrt(eps * D0 / B), rtol=2e-3)


def test_eps_055_difference_from_hertz():
    """Circle with eps = 0.55 (the default): +3.51 % force and +10 % area against Hertz at the same
    approach (closed form); eps = 0.5 with B/A = 5 differs from Hertz by -3.58 %."""
    NH, aH, bH, _ = hertz_from_approach(A0, A0, ES, D0)
    ratio = sun_ellipse(A0, A0, D0, 0.55) / NH
    assert_allclose(ratio, 1.0351, atol=1e-4)
    o, _ = quadric(A0, A0, D0, 0.55)
    assert_allclose(o[L.FN] / NH, ratio, rtol=4e-3)
    assert_allclose(o[L.A] * o[L.B] / (aH * bH), 1.1, rtol=1e-2)
    assert_allclose(sun_ellipse(A0, 5 * A0, D0, 0.5) / hertz_from_approach(A0, 5 * A0, ES, D0)[0], 0.9642,
                    atol=1e-4)


def test_static_solve_applies_no_damping():
    """``railsim contact solve`` (solve_case) on a circle with eps = 0.5 and the default restitution:
    Hertz's force (the static problem has no penetration velocity, so no damping)."""
    from railsim.commands.contact import solve_case
    from railsim.config.contact import ContactCase

    case = ContactCase(geometry={"type": "curvatures", "A": A0, "B": A0}, approach=D0,
                       normal_model="curved_patch", curved_patch={"epsilon": 0.5})
    assert_allclose(solve_case(case)["N"], hertz_from_approach(A0, A0, ES, D0)[0], rtol=4e-3)


# --- damping, seed 000 eq. 11 ------------------------------------------------------------------
def eq11(v, ce, v0):
    """Seed 000 eq. 11, written out from the paper."""
    if v <= -v0:
        return ce
    if v >= v0:
        return 1.0
    r = (v + v0) / (2 * v0)
    return ce + (1 - ce) * (3 * r * r - 2 * r**3)


def test_damping_factor_eq11():
    ce, v0 = 0.5, 0.01
    assert damping_factor(-v0, ce, v0) == ce
    assert damping_factor(-1.0, ce, v0) == ce
    assert damping_factor(v0, ce, v0) == 1.0
    assert damping_factor(1.0, ce, v0) == 1.0
    assert_allclose(damping_factor(0.0, ce, v0), 0.5 * (1 + ce), rtol=1e-15)  # r = 1/2
    v = np.linspace(-2 * v0, 2 * v0, 4001)
    c = np.array([damping_factor(x, ce, v0) for x in v])
    assert_allclose(c, [eq11(x, ce, v0) for x in v], rtol=1e-14)
    assert np.all(np.diff(c) >= 0.0)  # monotonic
    # continuous with a continuous slope at +-v0 (smoothstep): one-sided slopes vanish
    h = 1e-9
    for x in (-v0, v0):
        assert abs(damping_factor(x + h, ce, v0) - damping_factor(x - h, ce, v0)) < 1e-12
    slope0 = (damping_factor(h, ce, v0) - damping_factor(-h, ce, v0)) / (2 * h)
    assert_allclose(slope0, 0.75 * (1 - ce) / v0, rtol=1e-6)  # (1 - c_e) (6r - 6r^2) dr/dv at r = 1/2
    assert damping_factor(0.3, 1.0, v0) == 1.0 and damping_factor(-0.3, 1.0, v0) == 1.0


# --- conformal contact: circular arcs ----------------------------------------------------------
def arc_contact(Rr, Rw, d, gamma0, nsamp=41, A=A0, P=(0.72, -0.004), centre=(0.0, 0.45)):
    """Rows and region of a concave wheel arc (radius Rw) on a convex rail arc (Rr < Rw).

    The contact normal at the deepest point tilts by gamma0 (a flank contact); the wheel is moved
    along -n0 by d from internal tangency. Both curves are graphs z(y) in the track plane.
    """
    n0 = np.array([-math.sin(gamma0), math.cos(gamma0)])
    P = np.array(P)
    Cr = P - Rr * n0
    e = Rw - Rr + d
    Cw = Cr - e * n0
    D = np.linalg.norm(Cr - Cw)
    a = (D * D + Rr * Rr - Rw * Rw) / (2 * D)
    hh = math.sqrt(Rr * Rr - a * a)
    u = (Cw - Cr) / D
    base = Cr + a * u
    y1, y2 = sorted([base[0] - hh * u[1], base[0] + hh * u[1]])  # the two circle intersections
    ys = np.linspace(y1, y2, nsamp)
    wz = Cw[1] + np.sqrt(Rw * Rw - (ys - Cw[0]) ** 2)
    rz = Cr[1] + np.sqrt(Rr * Rr - (ys - Cr[0]) ** 2)
    out = np.zeros((2, L.MAXC, L.NF))
    reg = np.zeros((2, L.MAXC, L.MAXS_REGION + 1, L.NRG))
    H = reg[0, 0]
    H[0, L.RH_N] = nsamp
    H[0, L.RH_NB_LO] = H[0, L.RH_NB_HI] = -1
    H[0, L.RH_YW_LO], H[0, L.RH_YW_HI] = y1, y2
    H[0, L.RH_Y_LO], H[0, L.RH_Y_HI] = y1, y2
    H[0, L.RH_DMAX] = -(wz - rz).min()
    H[0, L.RH_IMAX] = int(np.argmin(wz - rz)) + 1
    S = H[1:nsamp + 1]
    S[:, L.RG_YW] = S[:, L.RG_WY] = ys
    S[:, L.RG_WZ], S[:, L.RG_RZ] = wz, rz
    S[:, L.RG_WSL] = -(ys - Cw[0]) / (wz - Cw[1])
    S[:, L.RG_RSL] = -(ys - Cr[0]) / (rz - Cr[1])
    S[:, L.RG_GAP] = wz - rz
    S[:, L.RG_SW] = Rw * np.arctan2(ys - Cw[0], wz - Cw[1])
    S[:, L.RG_SR] = Rr * np.arctan2(ys - Cr[0], rz - Cr[1])
    S[:, L.RG_KWX] = 2 * A
    S[:, L.RG_KWY] = -1 / Rw
    S[:, L.RG_KRY] = 1 / Rr
    S[:, L.RG_R] = 1 / (2 * A)
    S[:, L.RG_WYC] = ys - centre[0]
    S[:, L.RG_WZC] = wz - centre[1]
    o = out[0, 0]
    o[L.ACTIVE] = 1.0
    o[L.Y], o[L.Z] = P
    o[L.NY], o[L.NZ] = n0
    o[L.T1X] = 1.0
    o[L.T2Y], o[L.T2Z] = n0[1], -n0[0]
    o[L.DELTA], o[L.GAP] = d, -d
    o[L.GAMMA] = gamma0
    o[L.KWX], o[L.KWY], o[L.KRY], o[L.R_ROLL] = 2 * A, -1 / Rw, 1 / Rr, 1 / (2 * A)
    o[L.RY], o[L.RZ] = P[0] - centre[0], P[1] - centre[1]
    return out, reg, e


def test_conformal_arcs_patch_grows_with_conformity():
    """Concave wheel arc on a convex 13 mm rail arc, flank angle 30 deg, approach 30 um, eps 0.55:
    the curved patch's extent along the mid-surface (sum of strip widths) is the exact arc between
    the points where the radial penetration R_r - rho(psi) equals (1 - eps) d, within 1e-3 (measured
    3e-4..5e-4), and grows as R_w -> R_r (2.2 mm at R_w = 20 mm to 8.4 mm at 13.3 mm); by symmetry
    the resultant normal is the line of centres, the normal at the deepest point."""
    Rr, d, eps, g0 = 0.013, 30e-6, 0.55, math.radians(30)
    ext = []
    for Rw in (0.020, 0.016, 0.014, 0.0135, 0.0133):
        out, reg, e = arc_contact(Rr, Rw, d, g0)
        o, S = run_rows("curved_patch", out, reg, 0.45, epsilon=eps)
        n = int(o[L.NSTRIP])
        width = S[:n, L.SP_W].sum()

        def pen(p):  # along the ray from the rail centre at angle p from n0 (rho: wheel circle)
            return Rr - (-e * math.cos(p) + math.sqrt(Rw * Rw - (e * math.sin(p)) ** 2))

        psi = brentq(lambda p: pen(p) - (1 - eps) * d, 1e-9, 1.5)
        assert_allclose(width, 2 * psi * (Rr - 0.5 * d), rtol=1e-3)  # mid-surface radius Rr - d/2
        assert_allclose(o[L.GAMMA], g0, atol=math.radians(0.01))
        # the strip normals turn across the patch with the mid-surface's curvature, about
        # (1/R_r + 1/R_w)/2: over the n - 1 grid cells of width ds between the first and last strip
        # (the cut end strips keep the normal of their grid cell: the mid-surface is a polyline)
        g = np.arctan2(-S[:n, L.SP_NY], S[:n, L.SP_NZ])
        assert np.all(np.diff(g) > 0) or np.all(np.diff(g) < 0)
        assert_allclose(np.ptp(g), (n - 1) * S[1, L.SP_W] * 0.5 * (1 / Rr + 1 / Rw), rtol=5e-3)
        ext.append(width)
    assert np.all(np.diff(ext) > 0)
    assert ext[-1] > 3.5 * ext[0]


# --- real profiles -----------------------------------------------------------------------------
@pytest.fixture(scope="module")
def geo():
    return WheelsetGeometry("S1002", "60E1")


def _mp(model, **opts):
    return model_params(MAT, 0.3, model, "kalker_linear", normal_options=opts or None)


def test_flange_root_curved_normal_differs_from_the_point_normal(geo):
    """S1002/60E1, lateral shift 5.5..6.25 mm, 30 um below the rigid rest: the wheel's flange root
    (concave) closes onto the rail's 13 mm gauge corner, the combined lateral curvature falls from
    18 to 1.1 1/m. The curved patch widens (2b 1.8 -> 7.2 mm) and its strip normals span up to 33 deg,
    and its resultant normal (eq. 9) departs from the search's single-point normal by 0.05 deg at
    5.5 mm, 2.7 deg at 6.25 mm (Kik-Piotrowski keeps the point normal)."""
    mpc, mpk = _mp("curved_patch", restitution=1.0), _mp("kik_piotrowski")
    B, width, dev = [], [], []
    for y in (5.5e-3, 5.75e-3, 6.0e-3, 6.1e-3, 6.2e-3, 6.25e-3):
        z0, roll, _ = geo.rest(y)
        pose = (y, z0 - 3e-5, roll, 0.0)
        os_, _ = geo.search(*pose)
        oc, _, S, st = geo.evaluate(*pose, mp=mpc)
        ok, _, _, _ = geo.evaluate(*pose, mp=mpk)
        assert st == 0 and oc[0, :, L.ACTIVE].sum() == 1
        c = oc[0, 0]
        n = int(c[L.NSTRIP])
        Sc = S[0, :n]
        # eq. 9: the resultant is the vector sum of the strip forces
        assert_allclose(c[L.FN] * np.array([c[L.NY], c[L.NZ]]),
                        [(Sc[:, L.SP_FN] * Sc[:, L.SP_NY]).sum(), (Sc[:, L.SP_FN] * Sc[:, L.SP_NZ]).sum()],
                        rtol=1e-12)
        g = np.arctan2(-Sc[:, L.SP_NY], Sc[:, L.SP_NZ])
        assert g.min() < c[L.GAMMA] < g.max()
        assert_allclose(ok[0, 0, L.GAMMA], os_[0, 0, L.GAMMA], rtol=1e-12)
        B.append(0.5 * (os_[0, 0, L.KWY] + os_[0, 0, L.KRY]))
        width.append(2 * c[L.B])
        dev.append(abs(c[L.GAMMA] - os_[0, 0, L.GAMMA]))
    dev = np.degrees(dev)
    assert np.all(np.diff(B) < 0)  # conformity increases
    assert np.all(np.diff(width) > 0)  # the patch widens
    assert np.all(np.diff(dev) > 0)  # and its normal departs further from the point normal
    assert dev[0] < 0.2 and dev[-1] > 2.0
    assert width[-1] > 3.5 * width[0]


def test_tread_and_flange_root_give_two_patches(geo):
    """At 5.0 mm lateral shift and 80 um below the rest both the tread (contact angle 7.7 deg) and the
    flange root (16.9 deg) touch: two active slots, each with its own strips and normal."""
    y = 5.0e-3
    z0, roll, _ = geo.rest(y)
    for model in ("curved_patch", "kik_piotrowski"):
        o, reg, S, st = geo.evaluate(y, z0 - 8e-5, roll, 0.0, mp=_mp(model, restitution=1.0))
        act = np.nonzero(o[0, :, L.ACTIVE] > 0)[0]
        assert len(act) == 2
        for c in act:
            assert o[0, c, L.NSTRIP] >= 10 and o[0, c, L.FN] > 1e4
            assert reg[0, c, 0, L.RH_N] > 0
        g = sorted(np.degrees(o[0, act, L.GAMMA]))
        assert 6 < g[0] < 9 and 15 < g[1] < 19


def _wheel_normal_forces(o):
    """Resultant normal force of each wheel's active patches (eq. 9 summed), (y, z) track frame [N]."""
    act = o[:, :, L.ACTIVE] > 0
    return np.stack([(o[:, :, L.FN] * o[:, :, L.NY] * act).sum(1), (o[:, :, L.FN] * o[:, :, L.NZ] * act).sum(1)], -1)


def test_default_region_sampling_is_converged(geo):
    """The search's region samples (``region_samples``, default 41) are a discretisation of the
    curved patch besides its strips (``strips``, N_S = 20). On S1002/60E1 from the tread (0 mm) through
    the two-point contact (5 mm) to the conformal flange root (6.25 mm), 30 and 80 um deep, with and
    without yaw, the wheel's normal force with 41 samples is within 0.1 % of the wheel load of the
    result with 121 (the most the layout holds), and that sampling error is below half the strips'
    own (20 against 60 strips): the default sampling does not limit the model's accuracy.
    (Measured when written: sampling at most 1.6e-4 of the load, at the flange root; strips 0.8e-3 to
    3.1e-3; 15 samples would reach 6.8e-3.)"""
    worst_s, worst_strips = [], []
    for y in (0.0, 2e-3, 4e-3, 5e-3, 5.5e-3, 6e-3, 6.25e-3):
        z0, roll, _ = geo.rest(y)
        for dz in (3e-5, 8e-5):
            for yaw in (0.0, 5e-3):
                pose = (y, z0 - dz, roll, yaw)
                f41 = _wheel_normal_forces(geo.evaluate(*pose, mp=_mp("curved_patch", restitution=1.0))[0])
                f121 = _wheel_normal_forces(
                    geo.evaluate(*pose, mp=_mp("curved_patch", restitution=1.0, region_samples=121))[0])
                f60 = _wheel_normal_forces(
                    geo.evaluate(*pose, mp=_mp("curved_patch", restitution=1.0, region_samples=121, strips=60))[0])
                load = np.abs(f121[:, 1])
                assert np.all(load > 1e3)  # both wheels loaded (8-115 kN here)
                e_s = (np.abs(f41 - f121).max(axis=1) / load).max()
                e_strips = (np.abs(f60 - f121).max(axis=1) / load).max()
                assert e_s < 1e-3, (pose, e_s)
                assert e_s < 0.5 * e_strips, (pose, e_s, e_strips)
                worst_s.append(e_s)
                worst_strips.append(e_strips)
    assert max(worst_s) < 0.2 * min(worst_strips)


# --- energy ------------------------------------------------------------------------------------
G = 9.81
M = 1500.0  # kg: a wheelset dropped flat (centred, no roll) onto the rails
H_DROP = 2e-4  # m: impact speed 0.063 m/s, > the tolerance velocity 0.01 m/s of eq. 11


def vertical_force(geo, mp, z, vz):
    """Vertical component of the normal forces of both wheels (the real kernel, with damping)."""
    out, _, _, _ = geo.evaluate(0.0, z, 0.0, 0.0, vel=(0.0, 0.0, vz, 0.0, 0.0, 0.0), V=10.0, mp=mp)
    act = out[:, :, L.ACTIVE] > 0
    return float((out[:, :, L.FN] * out[:, :, L.NZ])[act].sum()), float(out[0, 0, L.NZ])


def bounce(geo, mp, z_touch, v_in, g, dt=1e-6):
    """RK4 of the vertical motion from first touch (downwards at v_in) until the wheels leave."""
    def acc(z, v):
        return vertical_force(geo, mp, z, v)[0] / M - g

    z, v = z_touch, -v_in
    zs, vs = [z], [v]
    for _ in range(20000):
        k1z, k1v = v, acc(z, v)
        k2z, k2v = v + 0.5 * dt * k1v, acc(z + 0.5 * dt * k1z, v + 0.5 * dt * k1v)
        k3z, k3v = v + 0.5 * dt * k2v, acc(z + 0.5 * dt * k2z, v + 0.5 * dt * k2v)
        k4z, k4v = v + dt * k3v, acc(z + dt * k3z, v + dt * k3v)
        z += dt / 6 * (k1z + 2 * k2z + 2 * k3z + k4z)
        v += dt / 6 * (k1v + 2 * k2v + 2 * k3v + k4v)
        zs.append(z)
        vs.append(v)
        if z > z_touch and v > 0:
            return np.array(zs), np.array(vs)
    raise AssertionError("the wheelset did not leave the rails")


def energy(geo, mp_elastic, zs, vs, z_touch):
    """Kinetic + gravity + elastic potential (the elastic force integrated over the height)."""
    zg = np.linspace(zs.min() - 1e-7, z_touch, 4001)
    F = np.array([vertical_force(geo, mp_elastic, z, 0.0)[0] for z in zg])
    U = np.concatenate([[0.0], np.cumsum(0.5 * (F[1:] + F[:-1]) * np.diff(zg))])
    U = U[-1] - U
    return 0.5 * M * vs**2 + M * G * (zs - z_touch) + np.interp(zs, zg, U), F.max()


@pytest.fixture(scope="module")
def z_touch(geo):
    z, roll, _ = geo.rest(0.0)
    assert abs(roll) < 1e-12
    return z


@pytest.mark.parametrize("model", ["curved_patch", "kik_piotrowski"])
def test_drop_elastic_conserves_energy(geo, z_touch, model):
    """Restitution 1 (eq. 11 factor 1; Hunt-Crossley term 0): rebound to the drop height, energy
    constant within the integration error (measured 1.6e-6 in height and energy, dt = 1 us)."""
    mp = _mp(model, restitution=1.0)
    v_in = math.sqrt(2 * G * H_DROP)
    zs, vs = bounce(geo, mp, z_touch, v_in, G)
    h_out = (zs[-1] - z_touch) + vs[-1] ** 2 / (2 * G)
    assert_allclose(h_out, H_DROP, rtol=1e-5)
    E, _ = energy(geo, mp, zs, vs, z_touch)
    E0 = M * G * H_DROP
    assert np.abs(E - E0).max() < 1e-5 * E0


def test_drop_curved_patch_dissipates(geo, z_touch):
    """c_e = 0.5, v0 = 0.01 m/s. Unloading faster than v0 carries c_e of the elastic force, so (for
    v0 -> 0) 1/2 m v_out^2 = c_e (1/2 m v_in^2 + m g dmax) - m g dmax, i.e.
    h_out / h = c_e - (1 - c_e) dmax / h; the bands |ddelta| < v0 change the dissipated energy by at
    most (1 - c_e) m v0^2. Measured (m = 1500 kg, h = 200 um, dmax = 61 um): h_out / h = 0.351
    (prediction 0.348).

    Energy dE/dt = ddelta F_el (1 - c_d): it never increases while the penetration decreases or grows
    faster than v0, but eq. 11 gives c_d < 1 also for 0 < ddelta < v0 (loading slowly, near the
    deepest point), where the energy RISES a little: measured +0.16 % of the drop energy (bound
    0.70 %: (1 - c_e)/2 F_max over the band width m v0^2 / (2 (F_max - m g)))."""
    ce, v0 = 0.5, 0.01
    mp = _mp("curved_patch", restitution=ce, tolerance_velocity=v0)
    v_in = math.sqrt(2 * G * H_DROP)
    zs, vs = bounce(geo, mp, z_touch, v_in, G)
    h_out = (zs[-1] - z_touch) + vs[-1] ** 2 / (2 * G)
    dmax = z_touch - zs.min()
    assert h_out < H_DROP
    assert abs(h_out / H_DROP - (ce - (1 - ce) * dmax / H_DROP)) <= (1 - ce) * v0**2 / (G * H_DROP)
    E, Fmax = energy(geo, _mp("curved_patch", restitution=1.0), zs, vs, z_touch)
    E0 = M * G * H_DROP
    nz = vertical_force(geo, mp, zs[np.argmin(zs)], 0.0)[1]
    ddelta = -nz * vs
    dE = np.diff(E)
    band = (ddelta[1:] > 0) & (ddelta[:-1] < v0)  # loading slower than v0 somewhere in the step
    assert dE[~band].max() < 1e-7 * E0
    rise = dE[band & (dE > 0)].sum()
    assert 0 < rise <= 0.5 * (1 - ce) * Fmax * M * v0**2 / (2 * (Fmax - M * G))
    assert_allclose(E[-1] / E0, h_out / H_DROP, rtol=1e-4)


def test_drop_kik_piotrowski_hunt_crossley_dissipates(geo, z_touch):
    """Kik-Piotrowski with Hunt-Crossley damping (e = 0.5, v_ref = 0.05 m/s): the factor
    1 + 1.5 (1 - e) ddelta / v_ref is > 1 while loading and < 1 while unloading, so
    dE/dt = -1.5 (1 - e) F_el ddelta^2 / v_ref <= 0 at every instant; the rebound is lower
    (measured h_out / h = 0.222)."""
    mp = _mp("kik_piotrowski", restitution=0.5, v_ref=0.05)
    zs, vs = bounce(geo, mp, z_touch, math.sqrt(2 * G * H_DROP), G)
    h_out = (zs[-1] - z_touch) + vs[-1] ** 2 / (2 * G)
    assert h_out < 0.5 * H_DROP
    E, _ = energy(geo, _mp("kik_piotrowski", restitution=1.0), zs, vs, z_touch)
    E0 = M * G * H_DROP
    assert np.diff(E).max() < 1e-7 * E0
    assert_allclose(E[-1] / E0, h_out / H_DROP, rtol=1e-4)


@pytest.mark.parametrize("model", ["curved_patch", "kik_piotrowski"])
def test_impact_rebound_speed_first_integral(geo, z_touch, model):
    """No gravity: the rebound speed from the separable first integral (module docstring), for the
    real profile's elastic force whatever its law. Eq. 11 with c_e = 0.5: v_out / v_in = 0.709, close
    to sqrt(c_e) = 0.707 (c_e is the ratio of energies, not of speeds); Hunt-Crossley e = 0.5 at
    v_in = 1.25 v_ref: 0.609 (Hunt & Crossley's e holds to first order in 1 - e only)."""
    v_in = 0.0626
    if model == "curved_patch":
        ce, v0 = 0.5, 0.01
        mp = _mp(model, restitution=ce, tolerance_velocity=v0)

        def c(w):
            return eq11(w, ce, v0)
    else:
        e, v_ref = 0.5, 0.05
        mp = _mp(model, restitution=e, v_ref=v_ref)

        def c(w):
            return 1.0 + 1.5 * (1.0 - e) * w / v_ref
    zs, vs = bounce(geo, mp, z_touch, v_in, 0.0)
    nz = vertical_force(geo, mp, zs[np.argmin(zs)], 0.0)[1]  # both wheels: the same normal
    w_in = nz * v_in  # normal approach speed

    def integral(f, w):  # int_0^w f, split at the kink of eq. 11 at v0 = 0.01 m/s
        if model == "curved_patch" and w > 0.01:
            return quad(f, 0.0, 0.01)[0] + quad(f, 0.01, w)[0]
        return quad(f, 0.0, w)[0]

    def lhs(w):
        return integral(lambda s: s / c(s), w)

    def rhs(w):
        return integral(lambda s: s / c(-s), w)

    target = lhs(w_in)
    w_out = brentq(lambda w: rhs(w) - target, 1e-6, w_in)
    assert_allclose(vs[-1] * nz, w_out, rtol=1e-4)
    ratio = w_out / w_in
    assert_allclose(ratio, 0.7091 if model == "curved_patch" else 0.6094, atol=1e-3)
