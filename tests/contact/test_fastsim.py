"""FASTSIM against its independent limits (Kalker linear theory, mu N, the
Coulomb full-slip integral) and Coulomb's law in every sliding cell."""

import numpy as np
import pytest
from numpy.testing import assert_allclose

from railsim.contact.fastsim import fastsim, fastsim_field, fastsim_flexibilities
from railsim.contact.kalker import kalker_creep_coefficients, kalker_linear

A, B, G, NU, N, MU = 0.006, 0.004, 8.0e10, 0.28, 1.0e5, 0.3
C11, C22, C23 = kalker_creep_coefficients(A, B, NU)


def _lin(xi, eta, phi):
    return np.array(kalker_linear(A, B, G, C11, C22, C23, 0.0, xi, eta, phi))


def _fs(xi, eta, phi, n=20, elliptic=False, a=A, b=B, mu=MU):
    return np.array(fastsim(a, b, G, C11, C22, C23, mu, N, xi, eta, phi, n, n, elliptic))


# Midpoint rule in y. The x integration is exact in the linear limit (cell
# averages), so for xi and eta the only error is the y midpoint rule on the
# strip integrand a_j^2 = a^2 (1 - y_j^2/b^2), a quadratic:
#     sum_j h a_j^2 = (4/3) a^2 b + h^2 a^2 / (6 b),   h = 2b/ny
# i.e. a relative excess of exactly h^2/(8 b^2) = 1/(2 ny^2).
# For spin the integrand ~ (1 - y^2/b^2)^1.5 has f'(+-b) = 0, so the h^2 term
# vanishes and the error is O(ny^-2.5) (measured 2.6e-4 at ny=20, 2.6e-5 at 50).
@pytest.mark.parametrize("n", [20, 50])
@pytest.mark.parametrize("elliptic", [False, True])
def test_linear_limit_xi_eta(n, elliptic):
    corr = 1.0 + 0.5 / n**2
    fx = _fs(1e-7, 0.0, 0.0, n, elliptic)[0]
    assert_allclose(fx, _lin(1e-7, 0.0, 0.0)[0] * corr, rtol=1e-9)
    fy = _fs(0.0, 1e-7, 0.0, n, elliptic)[1]
    assert_allclose(fy, _lin(0.0, 1e-7, 0.0)[1] * corr, rtol=1e-9)


@pytest.mark.parametrize("n,tol", [(20, 0.5 / 20**2), (50, 0.5 / 50**2)])
def test_linear_limit_spin(n, tol):
    phi = 1e-5
    fy = _fs(0.0, 0.0, phi, n)[1]
    ref = -G * A * B * np.sqrt(A * B) * C23 * phi
    assert_allclose(_lin(0.0, 0.0, phi)[1], ref)
    assert_allclose(fy, ref, rtol=tol)


def test_linear_limit_combined_is_superposition():
    xi, eta, phi = 2e-7, -1e-7, 3e-6
    f = _fs(xi, eta, phi, 50)
    parts = _fs(xi, 0, 0, 50) + _fs(0, eta, 0, 50) + _fs(0, 0, phi, 50)
    assert_allclose(f, parts, rtol=1e-9, atol=1e-12)


@pytest.mark.parametrize("elliptic,n,tol", [(False, 50, 1e-3), (False, 200, 3e-5),
                                            (True, 50, 2e-3), (True, 200, 2e-4)])
def test_full_sliding_mu_n(elliptic, n, tol):
    # parabolic bound integrates to mu N exactly in the limit; midpoint error O(n^-2)
    for d in [(1.0, 0.0), (0.0, 1.0), (0.6, -0.8)]:
        f = _fs(0.5 * d[0], 0.5 * d[1], 0.0, n, elliptic)
        assert_allclose(np.hypot(f[0], f[1]), MU * N, rtol=tol)
        # direction opposite the creepage (Coulomb: the traction opposes the
        # slip, which tends to the rigid slip). Before the sliding cells were
        # solved exactly (scaled-back trial, Kalker's FASTSIM) it was
        # -(C11 xi, C22 eta), 2.2 deg off here. What is left at creepage 0.5,
        # measured 1.1e-5 to 3.4e-5 rad, is the elastic part of the slip and
        # falls as 1/creepage.
        assert_allclose(f[:2] / np.hypot(f[0], f[1]), -np.array(d), atol=1e-4)


def test_isotropic_flexibility_is_kalkers_scaled_back_trial():
    # C11 = C22 (L1 = L2): the exact solution of a sliding cell is the trial
    # scaled back onto the bound, so the full-sliding direction is exactly
    # opposite the creepage, as in Kalker's FASTSIM
    for d in [(0.6, -0.8), (0.28, 0.96)]:
        f = np.array(fastsim(A, B, G, C11, C11, C23, MU, N, 0.5 * d[0], 0.5 * d[1], 0.0, 20, 20, False))
        assert_allclose(f[:2] / np.hypot(f[0], f[1]), -np.array(d), atol=1e-13)


def _coulomb_full_slip(a, b, xi, eta, phi, elliptic, nr=200, nt=720):
    """Full-slip (Coulomb) forces and moment on the wheel,
    -mu int p_n w/|w| dA with the rigid slip w = (xi - phi y, eta + phi x),
    in plain numpy: x = a r cos t, y = b r sin t, Gauss-Legendre in r,
    trapezoidal (periodic) rule in t."""
    r, wr = np.polynomial.legendre.leggauss(nr)
    r = 0.5 * (r + 1.0)
    wr = 0.5 * wr
    t = 2.0 * np.pi * np.arange(nt) / nt
    R, T = np.meshgrid(r, t)
    x = a * R * np.cos(T)
    y = b * R * np.sin(T)
    if elliptic:
        pn = 1.5 * N / (np.pi * a * b) * np.sqrt(1.0 - R * R)
    else:
        pn = 2.0 * N / (np.pi * a * b) * (1.0 - R * R)
    da = a * b * R * wr[None, :] * (2.0 * np.pi / nt)
    wx = xi - phi * y
    wy = eta + phi * x
    ww = np.hypot(wx, wy)
    px = -MU * pn * wx / ww
    py = -MU * pn * wy / ww
    return np.array([np.sum(px * da), np.sum(py * da), np.sum((x * py - y * px) * da)])


def _angle_deg(f):
    return np.degrees(np.arctan2(f[1], f[0]))


# Full sliding against the Coulomb full-slip integral (independent of FASTSIM:
# the traction mu p_n opposite the local rigid slip). With C11 != C22 the
# scaled-back trial of Kalker's FASTSIM slid along -(C11 xi, C22 eta):
# 5.98, 3.76, 1.31 deg off at a/b = 0.5, 1, 2 (nu = 0.28) for xi = eta = 0.05.
# The exact sliding cells give (20 x 20) 0.031, 0.041, 0.028 deg (parabolic
# bound), 0.039, 0.048, 0.031 deg (elliptic). |F| is mu N up to the midpoint
# rule (1.5e-3 parabolic, 4.7e-3 elliptic at 20 x 20).
@pytest.mark.parametrize("ab", [0.5, 1.0, 2.0])
@pytest.mark.parametrize("elliptic", [False, True])
def test_full_slip_direction_against_coulomb_integral(ab, elliptic):
    a, b = A, A / ab
    c11, c22, c23 = kalker_creep_coefficients(a, b, NU)
    xi = eta = 0.05
    f = np.array(fastsim(a, b, G, c11, c22, c23, MU, N, xi, eta, 0.0, 20, 20, elliptic))
    ref = _coulomb_full_slip(a, b, xi, eta, 0.0, elliptic)
    assert_allclose(ref[:2] / np.hypot(*ref[:2]), -np.array([xi, eta]) / np.hypot(xi, eta), atol=1e-12)
    err = abs(_angle_deg(f) - _angle_deg(ref))
    skew = abs(np.degrees(np.arctan2(c22 * eta, c11 * xi)) - 45.0)  # the old direction error
    assert skew > 1.0
    assert err < 0.06
    assert_allclose(np.hypot(*f[:2]), np.hypot(*ref[:2]), rtol=6e-3 if elliptic else 2e-3)


# With spin the full-slip limit needs the true kinematics in the sliding cells
# (the three-flexibility trial weights the spin's slip by L1/L3 ~ 1.2 and
# L2/L3 ~ 1.3-1.5, which scaled Mz at full slip by ~1.2-1.3) and the slip at
# the cell midpoint (not at the cell's leading edge). What remains at finite
# creepage is the elastic part of the slip (the traction turns along the
# strip), ~1/creepage. Measured (20 x 20, a/b = 0.5, 1, 2), parabolic bound:
# 0.073, 0.125, 0.219 deg at (xi, eta, phi) = (0.05, 0.05, 1), 0.020, 0.035,
# 0.058 deg at (0.2, 0.2, 4), 0.005, 0.009, 0.015 deg at (0.8, 0.8, 16);
# elliptic: 0.053, 0.096, 0.182 / 0.015, 0.027, 0.048 / 0.004, 0.007,
# 0.012 deg; Mz within 1.2 % from (0.2, 0.2, 4) on. Kalker's scaled-back
# trial at (0.2, 0.2, 4): 5.6, 3.5, 1.1 deg off and Mz +18, +27, +28 %.
@pytest.mark.parametrize("ab", [0.5, 1.0, 2.0])
@pytest.mark.parametrize("elliptic", [False, True])
def test_full_slip_with_spin_against_coulomb_integral(ab, elliptic):
    a, b = A, A / ab
    c11, c22, c23 = kalker_creep_coefficients(a, b, NU)
    errs = []
    for s in (1.0, 4.0, 16.0):
        xi, eta, phi = 0.05 * s, 0.05 * s, 1.0 * s
        f = np.array(fastsim(a, b, G, c11, c22, c23, MU, N, xi, eta, phi, 20, 20, elliptic))
        ref = _coulomb_full_slip(a, b, xi, eta, phi, elliptic)
        errs.append(abs(_angle_deg(f) - _angle_deg(ref)))
        if s >= 4.0:
            assert_allclose(f[2], ref[2], rtol=0.02)
            assert_allclose(np.hypot(*f[:2]), np.hypot(*ref[:2]), rtol=6e-3 if elliptic else 2e-3)
    assert errs[0] < 0.3
    assert errs[1] < 0.1
    assert errs[2] < 0.02
    assert errs[2] < errs[1] / 2.5 and errs[1] < errs[0] / 2.5  # ~ 1/creepage


# Coulomb's law in the discrete march, checked from the traction field alone:
# cell i of a strip has the trial t = p_{i-1} - (xi/L1, eta/L2) h (h = dx, dx/2
# for the leading cell, p_{-1} = 0). Adhering cells keep t; sliding cells lie
# on the bound and oppose their slip s = D (p - t) / h, D = diag(L1, L2).
@pytest.mark.parametrize("creep", [(2e-3, 1e-3), (0.05, -0.02), (-1e-3, 4e-3), (0.3, 0.3)])
def test_sliding_cells_obey_coulomb(creep):
    xi, eta = creep
    n = 16
    px = np.zeros((n, n))
    py = np.zeros((n, n))
    sl = np.zeros((n, n), dtype=np.bool_)
    fastsim_field(A, B, G, C11, C22, C23, MU, N, xi, eta, 0.0, False, px, py, sl)
    l1, l2, _ = fastsim_flexibilities(A, B, G, C11, C22, C23)
    dy = 2 * B / n
    y = -B + (np.arange(n) + 0.5) * dy
    aj = A * np.sqrt(1 - y**2 / B**2)
    dx = 2 * aj / n
    x = aj[:, None] - (np.arange(n)[None, :] + 0.5) * dx[:, None]
    bound = MU * 2 * N / (np.pi * A * B) * (1 - x**2 / A**2 - y[:, None] ** 2 / B**2)
    h = np.repeat(dx[:, None], n, axis=1)
    h[:, 0] *= 0.5
    tx = np.hstack([np.zeros((n, 1)), px[:, :-1]]) - xi / l1 * h
    ty = np.hstack([np.zeros((n, 1)), py[:, :-1]]) - eta / l2 * h
    pa = np.hypot(px, py)
    assert np.array_equal(sl, np.hypot(tx, ty) > bound)
    assert sl.any()
    ad = ~sl
    assert_allclose(px[ad], tx[ad], rtol=1e-12, atol=1e-12 * bound.max())
    assert_allclose(py[ad], ty[ad], rtol=1e-12, atol=1e-12 * bound.max())
    assert np.all(pa[ad] <= bound[ad])
    assert_allclose(pa[sl], bound[sl], rtol=1e-13)
    px, py, tx, ty, pa = px[sl], py[sl], tx[sl], ty[sl], pa[sl]
    sx = l1 * (px - tx)
    sy = l2 * (py - ty)
    ss = np.hypot(sx, sy)
    assert np.all(np.abs(px * sy - py * sx) / (pa * ss) < 1e-10)
    assert np.all((px * sx + py * sy) / (pa * ss) < 0)
    # Kalker's scaled-back trial t |p|/|t| breaks it: its slip D (p - t) is
    # not parallel to p (C11 != C22)
    ta = np.hypot(tx, ty)
    fx, fy = tx * pa / ta, ty * pa / ta
    sx0, sy0 = l1 * (fx - tx), l2 * (fy - ty)
    assert np.max(np.abs(fx * sy0 - fy * sx0) / (pa * np.hypot(sx0, sy0))) > 1e-2


# The spin blend (sliding cells move from the three-flexibility trial to the
# true kinematics by their sliding share, 0 at the onset of slip) keeps the
# forces continuous in the creepages. Switching to the true kinematics at the
# onset instead would jump by up to 32 N (phi = 10) in this sweep; a jump shows
# as a second difference of the size of the first differences, kinks only as
# <~ 3 % of them (measured 0.6, 1.3, 3.3 %).
@pytest.mark.parametrize("phi", [0.5, 2.0, 10.0])
def test_forces_continuous_in_creepage_with_spin(phi):
    xis = np.linspace(0.0, 4e-3, 2001)
    f = np.array([_fs(x, 1e-3, phi, 20)[:2] for x in xis])
    d1 = np.abs(np.diff(f, axis=0)).max(axis=1)
    d2 = np.abs(np.diff(f, 2, axis=0)).max(axis=1)
    assert d2.max() < 0.1 * np.median(d1)


def test_linear_limit_combined_against_kalker():
    # small combined creepages: the x integration is exact, the y midpoint rule
    # adds 1/(2 ny^2) to the xi and eta parts and O(ny^-2.5) to the spin part
    n = 50
    xi, eta, phi = 2e-7, -1e-7, 3e-6
    f = _fs(xi, eta, phi, n)
    lx, ly, _ = _lin(xi, eta, 0.0) * (1 + 0.5 / n**2)
    ls = _lin(0.0, 0.0, phi)[1]
    assert_allclose(f[0], lx, rtol=1e-9)
    assert_allclose(f[1], ly + ls, rtol=0.5 / n**2)


def test_saturation_monotone_and_bounded():
    xis = np.logspace(-6, 0, 40)
    fx = np.array([_fs(x, 0, 0)[0] for x in xis])
    assert np.all(np.diff(fx) <= 0)
    assert np.all(np.diff(fx)[:20] < 0)
    assert np.all(np.abs(fx) <= MU * N * (1 + 2e-3))


def test_symmetries():
    # xi -> -xi flips Fx only (without spin the patch is symmetric in y, so Mz
    # comes from x*p_y alone)
    p = _fs(2e-3, 1e-3, 0.0)
    assert_allclose(_fs(-2e-3, 1e-3, 0.0), [-p[0], p[1], p[2]], rtol=1e-12, atol=1e-9)
    assert_allclose(_fs(-2e-3, -1e-3, 0.0), -p, rtol=1e-12, atol=1e-9)
    # full reversal of all creepages incl. spin: only the forces flip exactly
    # in the linear regime (the leading edge does not move)
    q = _fs(2e-7, 1e-7, 1e-5)
    assert_allclose(_fs(-2e-7, -1e-7, -1e-5), -q, rtol=1e-9)


def test_lateral_creep_moment_sign():
    # traction grows towards the trailing edge x = -a: eta > 0 gives Mz > 0
    assert _fs(0.0, 1e-6, 0.0)[2] > 0
    assert _fs(0.0, 0.0, 1e-3)[2] < 0


def test_zero_normal_force():
    assert np.all(np.isfinite(_fs(1e-3, 1e-3, 1.0)))
    assert fastsim(A, B, G, C11, C22, C23, MU, 0.0, 1e-3, 0.0, 0.0, 20, 20, False) == (0.0, 0.0, 0.0)


def test_field_matches_and_adhesion_zone():
    px = np.zeros((20, 20))
    py = np.zeros((20, 20))
    sl = np.zeros((20, 20), dtype=np.bool_)
    args = (A, B, G, C11, C22, C23, MU, N, 1e-3, 5e-4, 0.2)
    f = fastsim_field(*args, False, px, py, sl)
    assert_allclose(f, fastsim(*args, 20, 20, False), rtol=1e-12)
    # slip starts at the trailing edge: the leading cell of the middle strips adheres
    assert not sl[10, 0] and sl[10, -1]
    dy = 2 * B / 20
    aj = A * np.sqrt(1 - ((np.arange(20) + 0.5) * dy - B) ** 2 / B**2)
    assert_allclose((px.sum(axis=1) * 2 * aj / 20).sum() * dy, f[0], rtol=1e-12)
