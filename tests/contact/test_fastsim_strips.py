"""FASTSIM on a strip patch (``fastsim_strips``) against independent truths:
the elliptic FASTSIM it must reproduce, Kalker's linear theory, closed-form
integrals of the simplified theory in the adhesion limit, mu N and the
Coulomb full-slip integral at full sliding, and statics/symmetry."""

import numpy as np
import pytest
from numpy.testing import assert_allclose

from railsim.contact.fastsim import fastsim, fastsim_flexibilities, fastsim_strips
from railsim.contact.kalker import kalker_creep_coefficients, kalker_linear

A, B, G, NU, N, MU = 0.006, 0.004, 8.0e10, 0.28, 1.0e5, 0.3
C11, C22, C23 = kalker_creep_coefficients(A, B, NU)
L1, L2, L3 = fastsim_flexibilities(A, B, G, C11, C22, C23)


def _hertz_strips(ny, a=A, b=B, n=N):
    """Strips of the Hertz ellipse exactly as fastsim discretises it."""
    dy = 2.0 * b / ny
    y = -b + (np.arange(ny) + 0.5) * dy
    s = np.sqrt(1.0 - y * y / (b * b))
    return y, np.full(ny, dy), a * s, 1.5 * n / (np.pi * a * b) * s


def _two_patches():
    """A non-elliptic patch: two separated lobes, unequal strip widths, a
    flat-topped (rectangle-like) lobe and a lens-shaped one."""
    y1 = np.linspace(-0.012, -0.006, 7)           # rectangle-like lobe
    w1 = np.full(7, 0.001)
    xl1 = np.full(7, 0.004)
    p01 = np.full(7, 6.0e8)
    y2 = np.array([0.002, 0.0035, 0.0055, 0.0075, 0.009])  # lens, unequal widths
    w2 = np.array([0.001, 0.002, 0.002, 0.002, 0.001])
    s = np.sqrt(1.0 - ((y2 - 0.0055) / 0.0045) ** 2)
    xl2 = 0.007 * s
    p02 = 1.1e9 * s
    return (np.concatenate([y1, y2]), np.concatenate([w1, w2]),
            np.concatenate([xl1, xl2]), np.concatenate([p01, p02]))


def _run(patch, xi, eta, phi, nx, dxi=None, mu=MU, flex=(L1, L2, L3)):
    y, w, xl, p0 = patch
    n = len(y)
    if dxi is None:
        dxi = np.zeros(n)
    fo = np.full(n, np.nan)
    go = np.full(n, np.nan)
    f = np.array(fastsim_strips(n, y, w, xl, p0, xi, eta, phi, dxi, *flex, mu, nx, fo, go))
    return f, fo, go


def _normal_force(patch):
    y, w, xl, p0 = patch
    return np.pi / 2 * p0 * xl * w


CREEP = [(1e-4, 0.0, 0.0), (0.0, 1e-4, 0.0), (0.0, 0.0, 0.1),
         (1e-3, -5e-4, 0.3), (-1e-3, 2e-3, -1.0),          # partial slip
         (0.5, 0.0, 0.0), (0.0, -0.5, 0.0), (0.1, 0.2, 2.0), (0.0, 0.0, 50.0)]  # saturated


# 1. Hertz ellipse cut into fastsim's own strips: same discretisation, so the
# same result to rounding (fastsim is tested against Kalker linear and mu N in
# test_fastsim.py). The only difference is the form of the bound,
# p0_j sqrt(1 - x^2/a_j^2) vs p_max sqrt(1 - y_j^2/b^2 - x^2/a^2): equal
# algebraically, ~1e-16 apart in floating point.
@pytest.mark.parametrize("nx,ny", [(20, 20), (7, 13)])
@pytest.mark.parametrize("creep", CREEP)
def test_hertz_strips_reproduce_elliptic_fastsim(nx, ny, creep):
    ref = np.array(fastsim(A, B, G, C11, C22, C23, MU, N, *creep, nx, ny, True))
    f, fo, go = _run(_hertz_strips(ny), *creep, nx)
    scale = np.abs(ref[:2]).max()
    assert_allclose(f[:2], ref[:2], rtol=1e-12, atol=1e-12 * scale)
    assert_allclose(f[2], ref[2], rtol=1e-12, atol=1e-12 * scale * A)
    assert_allclose([fo.sum(), go.sum()], f[:2], rtol=1e-12, atol=1e-12 * scale)


# 2. Linear limit against Kalker's linear theory (kalker_linear). As in
# test_fastsim.py: the x integration is exact (cell averages), the y midpoint
# rule on the strip integrand a_j^2 overestimates by exactly 1/(2 ny^2) for xi
# and eta; for spin the error is O(ny^-2.5), below 1/(2 ny^2).
@pytest.mark.parametrize("ny", [20, 50])
def test_linear_limit_kalker(ny):
    patch = _hertz_strips(ny)
    corr = 1.0 + 0.5 / ny**2
    lin = np.array(kalker_linear(A, B, G, C11, C22, C23, 0.0, 1e-7, 0.0, 0.0))
    assert_allclose(_run(patch, 1e-7, 0.0, 0.0, 10)[0][0], lin[0] * corr, rtol=1e-9)
    lin = np.array(kalker_linear(A, B, G, C11, C22, C23, 0.0, 0.0, 1e-7, 0.0))
    assert_allclose(_run(patch, 0.0, 1e-7, 0.0, 10)[0][1], lin[1] * corr, rtol=1e-9)
    lin = np.array(kalker_linear(A, B, G, C11, C22, C23, 0.0, 0.0, 0.0, 1e-5))
    assert_allclose(_run(patch, 0.0, 0.0, 1e-5, 10)[0][1], lin[1], rtol=0.5 / ny**2)


# 2b. Linear limit on a non-elliptic patch, strip by strip, against the closed
# form of the simplified theory: p_x = -((xi + dxi_j)/L1 - phi y_j/L3)(xl - x),
# p_y = -(eta/L2)(xl - x) - (phi/L3)(xl^2 - x^2)/2, integrated over
# [-xl, xl]: int (xl - x) = 2 xl^2, int (xl^2 - x^2)/2 = 2 xl^3/3,
# int x (xl - x) = -2 xl^3/3, int x (xl^2 - x^2) = 0. The cell averages make
# the forces exact; the moment arm at the cell midpoints loses exactly
# (eta/L2) xl dx^2/6 per strip, i.e. a factor (1 - 1/nx^2) on the eta part.
@pytest.mark.parametrize("nx", [5, 10, 40])
def test_linear_limit_non_elliptic_closed_form(nx):
    patch = _two_patches()
    y, w, xl, p0 = patch
    xi, eta, phi = 2e-7, -3e-7, 4e-5
    dxi = 1e-7 * np.sin(np.arange(len(y)))
    f, fo, go = _run(patch, xi, eta, phi, nx, dxi)
    fx_j = -2 * w * xl**2 * ((xi + dxi) / L1 - phi * y / L3)
    fy_j = -2 * w * xl**2 * eta / L2 - 2.0 / 3.0 * w * xl**3 * phi / L3
    mz = np.sum(2.0 / 3.0 * w * xl**3 * eta / L2 * (1 - 1.0 / nx**2) - y * fx_j)
    assert_allclose(fo, fx_j, rtol=1e-9)
    assert_allclose(go, fy_j, rtol=1e-9)
    assert_allclose(f, [fx_j.sum(), fy_j.sum(), mz], rtol=1e-9)


# 3. Full sliding: every cell carries mu p_n, so |F| -> mu N with
# N = sum_j (pi/2) p0_j xl_j w_j. Error: midpoint rule of sqrt(1 - t^2) in x,
# measured +0.31 nx^-1.5 relative. Pure xi / pure eta: the force is exactly
# opposite the creepage, and the moment of pure xi is mu sum_j y_j N_j.
@pytest.mark.parametrize("patch_name", ["two_patches", "rectangle", "hertz"])
@pytest.mark.parametrize("nx", [50, 400])
def test_full_sliding_mu_n(patch_name, nx):
    patch = {"two_patches": _two_patches(),
             "rectangle": (np.linspace(-0.0045, 0.0045, 10), np.full(10, 0.001),
                           np.full(10, 0.005), np.full(10, 9e8)),
             "hertz": _hertz_strips(20)}[patch_name]
    nj = _normal_force(patch)
    tol = 0.4 * nx**-1.5
    for s in (1.0, -1.0):
        f, fo, _ = _run(patch, 5.0 * s, 0.0, 0.0, nx)
        assert_allclose(f[0], -s * MU * nj.sum(), rtol=tol)
        assert f[1] == 0.0
        assert_allclose(fo, -s * MU * nj, rtol=tol)
        assert_allclose(f[2], s * MU * np.sum(patch[0] * nj), rtol=tol,
                        atol=tol * MU * np.sum(np.abs(patch[0]) * nj))
        f, _, go = _run(patch, 0.0, 5.0 * s, 0.0, nx)
        assert f[0] == 0.0
        assert_allclose(f[1], -s * MU * nj.sum(), rtol=tol)
        assert_allclose(go, -s * MU * nj, rtol=tol)
    # combined: magnitude mu N, direction opposite the creepage (Coulomb; the
    # scaled-back trial of Kalker's FASTSIM slid along -(xi/L1, eta/L2), 2.2 deg
    # off here). Left at creepage 5: the elastic part of the slip, measured
    # 2e-7 to 3e-6 rad, ~1/creepage.
    xi, eta = 3.0, -4.0
    f = _run(patch, xi, eta, 0.0, nx)[0]
    assert_allclose(np.hypot(f[0], f[1]), MU * nj.sum(), rtol=tol)
    assert_allclose(f[:2] / np.hypot(f[0], f[1]), [-0.6, 0.8], atol=1e-5)


def _coulomb_full_slip(patch, xi, eta, phi, dxi, m=400):
    """Full-slip (Coulomb) forces and moment of a strip patch in plain numpy:
    per strip, -mu p_n w/|w| with the rigid slip w = (xi + dxi_j - phi y_j,
    eta + phi x), integrated in x by the Gauss-Chebyshev rule of the second
    kind (weight sqrt(1 - x^2/xl^2), the pressure's shape)."""
    y, w, xl, p0 = patch
    k = np.arange(1, m + 1)
    t = np.cos(k * np.pi / (m + 1))
    wt = np.pi / (m + 1) * np.sin(k * np.pi / (m + 1)) ** 2
    f = np.zeros(3)
    for j in range(len(y)):
        x = xl[j] * t
        wx = xi + dxi[j] - phi * y[j]
        wy = eta + phi * x
        ww = np.hypot(wx, wy)
        px = -MU * p0[j] * wx / ww
        py = -MU * p0[j] * wy / ww
        c = wt * xl[j] * w[j]
        f += [np.sum(c * px), np.sum(c * py), np.sum(c * (x * py - y[j] * px))]
    return f


# 3b. Full sliding with spin and per-strip creepage on the non-elliptic patch
# against the Coulomb full-slip integral. The sliding cells follow the true
# kinematics (rigid slip at the cell midpoint on L1, L2), so the direction and
# Mz converge to it as the creepages grow (the rest is the elastic part of the
# slip, ~1/creepage). Measured (nx = 10, 20): 0.203, 0.184 deg and Mz +0.1,
# +0.7 % at 4 (0.05, -0.03, 3); 0.068, 0.052 deg, Mz -0.8, -0.2 % at 16 (0.05,
# -0.03, 3); Kalker's scaled-back trial there: 2.6, 1.6 deg and Mz -50, -58 %.
# |F| = mu N up to the midpoint rule in x (0.31 nx^-1.5).
@pytest.mark.parametrize("nx", [10, 20])
def test_full_sliding_with_spin_against_coulomb_integral(nx):
    patch = _two_patches()
    n = len(patch[0])
    dxi0 = 2e-3 * np.sin(np.arange(n))
    errs = []
    for s in (4.0, 16.0):
        xi, eta, phi, dxi = 0.05 * s, -0.03 * s, 3.0 * s, s * dxi0
        f = _run(patch, xi, eta, phi, nx, dxi)[0]
        ref = _coulomb_full_slip(patch, xi, eta, phi, dxi)
        errs.append(abs(np.degrees(np.arctan2(f[1], f[0]) - np.arctan2(ref[1], ref[0]))))
        assert_allclose(np.hypot(*f[:2]), np.hypot(*ref[:2]), rtol=0.4 * nx**-1.5)
        assert_allclose(f[2], ref[2], rtol=0.015)
    assert errs[0] < 0.3 and errs[1] < 0.1 and errs[1] < errs[0] / 2.5


def test_saturation_monotone_and_bounded():
    patch = _two_patches()
    nmu = MU * _normal_force(patch).sum()
    fx = np.array([_run(patch, x, 0.0, 0.0, 20)[0][0] for x in np.logspace(-6, 0, 30)])
    # strictly decreasing until every cell slides, then constant
    assert np.all(np.diff(fx) <= 0)
    assert np.all(np.diff(fx)[:15] < 0)
    assert np.all(np.abs(fx) <= nmu * (1 + 0.4 * 20**-1.5))


# 4. dxi is a per-strip longitudinal creepage on L1.
def test_uniform_dxi_is_xi():
    patch = _two_patches()
    n = len(patch[0])
    for xi, c, eta, phi in [(0.0, 1e-4, 0.0, 0.0), (2e-4, -5e-4, 1e-4, 0.5),
                            (0.01, 0.2, -0.1, 3.0)]:
        f, fo, _ = _run(patch, xi, eta, phi, 15, np.full(n, c))
        g, go2, _ = _run(patch, xi + c, eta, phi, 15)
        assert_allclose(f, g, rtol=1e-12, atol=1e-12 * np.abs(g[:2]).max() * A)
        assert_allclose(fo, go2, rtol=1e-12, atol=1e-12 * np.abs(go2).max())


def test_linear_dxi_moment_on_ellipse():
    # dxi_j = -k y_j (rolling radius varying linearly across the patch), adhesion
    # limit: p_x = (k y / L1)(a_j - x), so Fx = 0 by symmetry and
    # Mz = -(k/L1) sum_j h 2 y_j^2 a_j^2. The midpoint sum of the quartic
    # 2 a^2 (y^2 - y^4/b^2) is, by Euler-Maclaurin (exact for polynomials),
    # 2 a^2 (4 b^3/15 + b h^2/6 - 7 h^4/(120 b)), h = 2b/ny
    # (continuum: -(k/L1) 8 a^2 b^3 / 15).
    k = 1e-4
    for ny in (10, 40):
        patch = _hertz_strips(ny)
        h = 2 * B / ny
        f = _run(patch, 0.0, 0.0, 0.0, 10, -k * patch[0])[0]
        ref = -(k / L1) * 2 * A**2 * (4 * B**3 / 15 + B * h**2 / 6 - 7 * h**4 / (120 * B))
        assert_allclose(f[2], ref, rtol=1e-9)
        assert abs(f[0]) < 1e-9 * abs(ref) / B
        assert f[1] == 0.0


def test_dxi_equivalent_to_longitudinal_spin_term():
    # In adhesion, spin acts on p_x through -phi y / L3 and dxi through dxi/L1:
    # dxi_j = -phi y_j L1/L3 reproduces the longitudinal part of the spin
    # (strip forces fx_j and the -y p_x part of Mz); the spin's lateral part
    # (phi x / L3 in p_y) is absent.
    patch = _two_patches()
    y = patch[0]
    phi, nx = 1e-4, 12
    _, fo_spin, _ = _run(patch, 0.0, 0.0, phi, nx)
    f, fo, go = _run(patch, 0.0, 0.0, 0.0, nx, -phi * y * L1 / L3)
    assert_allclose(fo, fo_spin, rtol=1e-9)
    assert np.all(go == 0.0)
    assert_allclose(f[2], -np.sum(y * fo_spin), rtol=1e-12)


# 5. Mirror symmetry y -> -y (with eta -> -eta, phi -> -phi, dxi mirrored with
# its strip): Fx unchanged, Fy and Mz flip; also in partial and full slip.
@pytest.mark.parametrize("creep", [(2e-4, 3e-4, 0.5), (1e-3, -2e-3, 3.0), (0.2, 0.1, 20.0)])
def test_mirror_symmetry(creep):
    y, w, xl, p0 = _two_patches()
    xi, eta, phi = creep
    dxi = 1e-4 * np.cos(np.arange(len(y)))
    f, fo, go = _run((y, w, xl, p0), xi, eta, phi, 15, dxi)
    g, ho, ko = _run((-y, w, xl, p0), xi, -eta, -phi, 15, dxi)
    scale = np.abs(f[:2]).max()
    assert_allclose(g[:2], [f[0], -f[1]], rtol=1e-12, atol=1e-12 * scale)
    assert_allclose(g[2], -f[2], rtol=1e-12, atol=1e-12 * scale * A)
    assert_allclose(ho, fo, rtol=1e-12, atol=1e-12 * scale)
    assert_allclose(ko, -go, rtol=1e-12, atol=1e-12 * scale)


def test_moment_transfer_of_reference_point():
    # statics without spin (the creepages do not depend on the reference
    # point): moving the reference point by -d along t2 (y -> y + d) leaves
    # the forces and changes Mz by -d Fx
    y, w, xl, p0 = _two_patches()
    d = 0.003
    for creep in [(1e-3, 5e-4, 0.0), (0.3, -0.1, 0.0)]:
        f = _run((y, w, xl, p0), *creep, 15)[0]
        g = _run((y + d, w, xl, p0), *creep, 15)[0]
        assert_allclose(g[:2], f[:2], rtol=1e-12, atol=1e-12 * np.abs(f[:2]).max())
        assert_allclose(g[2], f[2] - d * f[0], rtol=1e-9)


def test_empty_strips_and_errors():
    y, w, xl, p0 = _two_patches()
    n = len(y)
    xl_e, p0_e = xl.copy(), p0.copy()
    xl_e[[1, 4]] = 0.0
    p0_e[[2, 9]] = 0.0
    keep = np.setdiff1d(np.arange(n), [1, 2, 4, 9])
    creep = (1e-3, 5e-4, 1.0)
    f, fo, go = _run((y, w, xl_e, p0_e), *creep, 10)
    g = _run((y[keep], w[keep], xl[keep], p0[keep]), *creep, 10)[0]
    assert_allclose(f, g, rtol=1e-12)
    assert np.all(fo[[1, 2, 4, 9]] == 0.0) and np.all(go[[1, 2, 4, 9]] == 0.0)
    assert _run((y, w, xl, np.zeros(n)), *creep, 10)[0].tolist() == [0.0, 0.0, 0.0]
    with pytest.raises(ValueError):
        fastsim_strips(n + 1, y, w, xl, p0, 0.0, 0.0, 0.0, np.zeros(n),
                       L1, L2, L3, MU, 10, np.zeros(n), np.zeros(n))
