"""Kalker's exact theory (railsim.contact.exact) against independent truths:
Hertz (Johnson 1985 §4.2, railsim.contact.hertz), Kalker's linear creepage
coefficients (Kalker 1990 Table E3, railsim/contact/data), the Coulomb
saturation mu N, Carter's 2D rolling solution (Carter 1926; Johnson 1985
§8.4; shared/reference/contact_models.md) and the mirror symmetries."""

import numpy as np
import pytest
from numpy.testing import assert_allclose

from railsim.contact import exact as ex
from railsim.contact.hertz import hertz
from railsim.contact.kalker import kalker_coefficients

G, NU = 82e9, 0.28
ES = G / (1.0 - NU)          # contact modulus E / (2 (1 - nu^2)) of two identical bodies
N = 10e3


def _grid(a, b, n, margin=0.05, ny=None):
    x, y, h = ex.ellipse_grid(a, b, N, G, NU, n, ny, margin)
    inf = ex.influence_coefficients(x.size, y.size, x[1] - x[0], y[1] - y[0], G, NU)
    return x, y, h, inf


def test_influence_numbers_closed_form_and_fft():
    # centre of a uniformly loaded square of side s: int dA / r = 4 s ln(1 + sqrt 2)
    # (Love 1929; Johnson 1985 §3.2); combined bodies: (1 - nu) / (pi G) times that
    s = 1e-4
    inf = ex.influence_coefficients(5, 4, s, s, G, NU)
    assert_allclose(inf.ann[3, 4], (1 - NU) / (np.pi * G) * 4 * s * np.log(1 + np.sqrt(2)),
                    rtol=1e-13)
    # far field: a point force, (1 - nu) / (pi G r) dA
    inf2 = ex.influence_coefficients(40, 3, s, s, G, NU)
    assert_allclose(inf2.ann[2, 39 + 30], (1 - NU) / (np.pi * G * 30 * s) * s * s, rtol=2e-4)
    # DC-FFT product = direct double sum (Liu et al. 2000)
    rng = np.random.default_rng(1)
    px, py = rng.random((4, 5)), rng.random((4, 5))
    sx, sy = inf.slip(px, py, 0.0, 0.0)
    un = inf.normal_displacement(px)
    dsx = np.zeros((4, 5))
    dsy = np.zeros((4, 5))
    dun = np.zeros((4, 5))
    for j in range(4):
        for i in range(5):
            for jj in range(4):
                for ii in range(5):
                    k = (3 + j - jj, 4 + i - ii)
                    dsx[j, i] += inf.bxx[k] * px[jj, ii] + inf.bxy[k] * py[jj, ii]
                    dsy[j, i] += inf.bxy[k] * px[jj, ii] + inf.byy[k] * py[jj, ii]
                    dun[j, i] += inf.ann[k] * px[jj, ii]
    assert_allclose(sx, dsx, rtol=1e-10, atol=1e-12 * np.abs(dsx).max())
    assert_allclose(sy, dsy, rtol=1e-10, atol=1e-12 * np.abs(dsy).max())
    assert_allclose(un, dun, rtol=1e-10)


def _normal_errors(a, b, n):
    x, y, h, inf = _grid(a, b, n)
    A, B = ex._hertz_curvatures(a, b, N, ES)
    ha, hb, p0, d0 = hertz(A, B, ES, N)
    pn, delta, info = ex.solve_normal(inf, h, N=N)
    assert info["converged"]
    dx, dy = x[1] - x[0], y[1] - y[0]
    # semi-axes: last contact element on each axis + half an element
    jc, ic = n // 2, n // 2
    ax = max(abs(x[pn[jc - 1] > 0]).max(), abs(x[pn[jc] > 0]).max()) + dx / 2
    by = max(abs(y[pn[:, ic - 1] > 0]).max(), abs(y[pn[:, ic] > 0]).max()) + dy / 2
    # peak pressure: Hertz at the element centres nearest the origin
    pc = p0 * np.sqrt(max(0.0, 1 - (dx / 2 / a) ** 2 - (dy / 2 / b) ** 2))
    return (ha, hb, p0, d0, pn, delta, ax, by, pc, dx, dy, inf, h)


@pytest.mark.parametrize("a,b", [(6e-3, 6e-3), (3e-3, 6e-3), (6e-3, 3e-3)])
def test_normal_vs_hertz(a, b):
    errs = []
    for n in (20, 40):
        ha, hb, p0, d0, pn, delta, ax, by, pc, dx, dy, inf, h = _normal_errors(a, b, n)
        assert_allclose(pn.sum() * dx * dy, N, rtol=1e-12)
        # measured (margin 5 %): approach -1.9..-2.2e-4 (n=20), -1.3e-4 (n=40);
        # peak vs Hertz at the central element -7.5e-4..-7.8e-4, -1.0e-4..-1.1e-4
        assert_allclose(delta, d0, rtol=6e-4)
        assert_allclose(pn.max(), pc, rtol=3e-3)
        # semi-axes within one element
        assert abs(ax - ha) <= dx and abs(by - hb) <= dy
        errs.append((abs(delta / d0 - 1), abs(pn.max() / pc - 1)))
        if n == 40:
            # displacement control with Hertz's approach gives Hertz's force
            pd, _, inf_d = ex.solve_normal(inf, h, delta=d0)
            assert inf_d["converged"]
            assert_allclose(pd.sum() * dx * dy, N, rtol=1e-3)
    # the errors fall with refinement (n = 20 -> 40: approach ~1.5-2x, peak ~4x)
    assert errs[1][0] < errs[0][0] and errs[1][1] < errs[0][1] / 2


def test_normal_two_patches_complementarity():
    # non-Hertzian: two bumps 8 mm apart laterally, one 5 um higher
    R = 0.3

    def gap(X, Y):
        g1 = (X**2 + (Y - 4e-3) ** 2) / (2 * R)
        g2 = (X**2 + (Y + 4e-3) ** 2) / (2 * R) + 5e-6
        return np.minimum(g1, g2)

    x, y, h = ex.gap_grid(gap, (-3e-3, 3e-3), (-8e-3, 8e-3), 30, 80)
    inf = ex.influence_coefficients(30, 80, x[1] - x[0], y[1] - y[0], G, NU)
    pn, delta, info = ex.solve_normal(inf, h, N=N)
    assert info["converged"]
    g = h - delta + inf.normal_displacement(pn)
    on = pn > 0
    scale = delta
    assert np.abs(g[on]).max() < 1e-6 * scale
    assert g[~on].min() > -1e-6 * scale
    # two separate patches, the lower gap carries more
    upper = pn[y > 0].sum()
    lower = pn[y < 0].sum()
    assert upper > lower > 0.1 * upper
    assert not on[np.abs(y) < 1e-3].any()


def _coeffs(a, b, n):
    x, y, h, inf = _grid(a, b, n)
    pn, _, _ = ex.solve_normal(inf, h, N=N, tol=1e-9)
    c = np.sqrt(a * b)
    dA = (x[1] - x[0]) * (y[1] - y[0])
    out = {}
    for key, cr in (("xi", (1e-6, 0, 0)), ("eta", (0, 1e-6, 0)), ("phi", (0, 0, 1e-4))):
        px, py, sx, sy, st, info = ex.solve_tangential(inf, x, y, pn, 1e6, *cr)
        assert info["converged"] and (st[pn > 0] == 1).all()
        fx, fy = px.sum() * dA, py.sum() * dA
        mz = (x[None, :] * py - y[:, None] * px).sum() * dA
        out[key] = (fx, fy, mz)
    C11 = -out["xi"][0] / (G * c * c * 1e-6)
    C22 = -out["eta"][1] / (G * c * c * 1e-6)
    C23 = -out["phi"][1] / (G * c**3 * 1e-4)
    C32 = out["eta"][2] / (G * c**3 * 1e-6)
    C33 = -out["phi"][2] / (G * c**4 * 1e-4)
    return np.array([C11, C22, C23, C33]), C32, out


def test_kalker_linear_coefficients_circle():
    # Kalker 1990 Table E3 (C33 the nu = 0.25 value, see railsim/contact/data/README.md).
    # The upwind steady-rolling difference is first order: measured at a/b = 1, nu = 0.28,
    # n = 40 (60): C11 +2.46 % (+1.06 %), C22 +2.70 % (+1.35 %), C23 +0.65 % (-0.17 %),
    # C33 +8.0 % (+3.3 %); Richardson O(h) extrapolation of 40/60: -1.7, -1.3, -1.8, -6 %.
    a = b = 6e-3
    ref = np.array(kalker_coefficients(a, b, NU))
    c40, c32, out = _coeffs(a, b, 40)
    assert_allclose(c40[:3], ref[:3], rtol=0.03)
    assert_allclose(c40[3], ref[3], rtol=0.09)
    # reciprocity of the exact theory: C23 (Fy from spin) = C32 (Mz from eta)
    assert_allclose(c32, c40[2], rtol=1e-6)
    # no coupling of xi into Fy, Mz on the symmetric patch
    assert abs(out["xi"][1]) < 1e-9 * abs(out["xi"][0])


@pytest.mark.slow
@pytest.mark.parametrize("a,b", [(6e-3, 6e-3), (3e-3, 6e-3), (6e-3, 3e-3)])
def test_kalker_linear_convergence(a, b):
    ref = np.array(kalker_coefficients(a, b, NU))
    e = [np.abs(_coeffs(a, b, n)[0][:3] / ref[:3] - 1) for n in (30, 60)]
    assert (e[1] < 0.03).all()
    assert e[1].max() < e[0].max()


def test_saturation_and_direction():
    a, b = 6e-3, 4e-3
    x, y, h = ex.ellipse_grid(a, b, N, G, NU, 30)
    for xi, eta in ((0.05, 0.0), (-0.03, 0.04)):
        r = ex.solve_exact(x, y, h, G, NU, 0.3, xi, eta, 0.0, N=N)
        f = np.hypot(r.Fx, r.Fy)
        # measured |F|/(mu N) - 1: -1.5e-4; direction error < 0.05 deg
        assert_allclose(f, 0.3 * N, rtol=2e-3)
        cosang = -(r.Fx * xi + r.Fy * eta) / (f * np.hypot(xi, eta))
        assert cosang > np.cos(np.radians(0.2))
        assert (r.state[r.pn > 0] == 2).mean() > 0.97


def test_carter_2d():
    """Long strip (h = A x^2, length 12 a): the central row against Carter (1926)."""
    mu = 0.3
    a0 = 1e-3
    A = 1.0 / (2 * 0.5)                         # R = 0.5 m
    P1 = np.pi * ES * a0**2 / (4 * 0.5)        # force per length of a half-width a0
    nx, ny = 48, 25
    x, y, h = ex.gap_grid(lambda X, Y: A * X**2, (-1.2 * a0, 1.2 * a0), (-6 * a0, 6 * a0),
                          nx, ny)
    inf = ex.influence_coefficients(nx, ny, x[1] - x[0], y[1] - y[0], G, NU)
    pn, _, _ = ex.solve_normal(inf, h, N=P1 * 12 * a0)
    jc = ny // 2
    dx = x[1] - x[0]
    row = pn[jc]
    p0 = row.max()
    Pr = row.sum() * dx
    a = 2 * Pr / (np.pi * p0)                   # 2D Hertz: P' = pi a p0 / 2
    xs = 2 * (1 - NU) * mu * p0 / G            # Carter: xi_sat = mu a / R = 2 (1 - nu) mu p0 / G
    res = []
    for r in (0.25, 0.5, 0.75):
        px, py, sx, sy, st, info = ex.solve_tangential(inf, x, y, pn, mu, r * xs, 0.0, 0.0)
        assert info["converged"]
        f = -px[jc].sum() * dx / (mu * Pr)
        res.append(f)
        # adhesion zone at the leading edge, [l, a] with l = (2 xi/xi_sat - 1) a
        stick = x[st[jc] == 1]
        assert stick.size > 0 and stick.max() > 0.8 * a
        l = (2 * r - 1) * a
        assert abs((stick.min() - dx / 2) - l) <= 1.5 * dx
    carter = np.array([1 - (1 - r) ** 2 for r in (0.25, 0.5, 0.75)])
    # measured: 0.43719/0.75001/0.93813 vs Carter 0.4375/0.75/0.9375 (-0.07, +0.002, +0.07 %)
    assert_allclose(res, carter, rtol=5e-3)


def test_symmetry_and_spin_sign():
    a, b = 6e-3, 4e-3
    x, y, h = ex.ellipse_grid(a, b, N, G, NU, 24)
    inf = ex.influence_coefficients(24, 24, x[1] - x[0], y[1] - y[0], G, NU)
    kw = dict(G=G, nu=NU, mu=0.3, N=N, inf=inf)
    r1 = ex.solve_exact(x, y, h, xi=-1e-3, eta=1e-3, phi=0.0, **kw)
    r2 = ex.solve_exact(x, y, h, xi=-1e-3, eta=-1e-3, phi=0.0, **kw)
    assert_allclose([r2.Fx, r2.Fy, r2.Mz], [r1.Fx, -r1.Fy, -r1.Mz], rtol=1e-6)
    assert_allclose(r2.py, -r1.py[::-1], atol=1e-6 * r1.tau_max)
    assert r1.Fx > 0 and r1.Fy < 0 and r1.Mz > 0     # opposite to the creepages; Kalker's Mz sign
    # spin alone: Fy with the sign of Kalker's -G c^3 C23 phi
    for phi in (0.5, -0.5):
        r = ex.solve_exact(x, y, h, xi=0.0, eta=0.0, phi=phi, **kw)
        assert np.sign(r.Fy) == -np.sign(phi)
        assert np.sign(r.Mz) == -np.sign(phi)
        assert abs(r.Fx) < 1e-6 * abs(r.Fy)


def test_outputs_consistent():
    a, b = 6e-3, 4e-3
    x, y, h = ex.ellipse_grid(a, b, N, G, NU, 24)
    V = 20.0
    r = ex.solve_exact(x, y, h, G, NU, 0.3, -1e-3, 1e-3, 0.5, N=N, V=V)
    dA = (x[1] - x[0]) * (y[1] - y[0])
    assert_allclose(r.N, N, rtol=1e-12)
    assert r.info["tangential"]["converged"]
    tau = np.hypot(r.px, r.py)
    on = r.pn > 0
    assert (tau <= 0.3 * r.pn * (1 + 1e-9) + 1e-9).all()
    assert (tau[~on] == 0).all() and (r.state[~on] == 0).all()
    slip = r.state == 2
    # Coulomb in the slip elements: traction opposite to the micro-slip
    s = np.hypot(r.sx, r.sy)
    cosang = -(r.px * r.sx + r.py * r.sy)[slip] / (tau[slip] * s[slip])
    assert cosang.min() > 1 - 1e-6
    assert (r.sx[~slip] == 0).all()
    assert_allclose(r.power[slip], 0.3 * r.pn[slip] * s[slip] * V, rtol=1e-6)
    assert (r.power[~slip] == 0).all()
    assert_allclose(r.tau_max, tau.max())
    assert r.area == pytest.approx(on.sum() * dA)
    assert_allclose(r.area, np.pi * a * b, rtol=0.05)


def test_fft_products_match_full_padded_transforms():
    # the pruned transforms of Influence (real along x on the ny data rows, complex along y,
    # back only the ny rows kept) against plain rfft2/irfft2 of the 2 ny x 2 nx padding
    nx, ny = 13, 7
    inf = ex.influence_coefficients(nx, ny, 2e-4, 3e-4, G, NU)
    rng = np.random.default_rng(3)
    px, py = rng.standard_normal((2, ny, nx))
    s2 = (2 * ny, 2 * nx)
    qx, qy = np.fft.rfft2(px, s=s2), np.fft.rfft2(py, s=s2)
    sx = np.fft.irfft2(inf.fxx * qx + inf.fxy * qy, s=s2)[:ny, :nx]
    sy = np.fft.irfft2(inf.fxy * qx + inf.fyy * qy, s=s2)[:ny, :nx]
    un = np.fft.irfft2(inf.fnn * qx, s=s2)[:ny, :nx]
    b = inf.slip_product(np.stack([px, py]))
    assert_allclose(b[0], sx, rtol=0, atol=1e-13 * np.abs(sx).max())
    assert_allclose(b[1], sy, rtol=0, atol=1e-13 * np.abs(sy).max())
    assert_allclose(inf.normal_displacement(px), un, rtol=0, atol=1e-13 * np.abs(un).max())
    w = rng.standard_normal(2)
    s = inf.slip(px, py, w[0], w[1])
    assert_allclose(s[0], w[0] + sx, rtol=0, atol=1e-13 * np.abs(sx).max())


def test_gmres_solves_a_nonsymmetric_system_with_and_without_restarts():
    from railsim.contact.exact_tangential import _gmres

    rng = np.random.default_rng(4)
    n = 60
    A = np.eye(n) * 3 + rng.standard_normal((n, n)) / np.sqrt(n) + np.triu(rng.random((n, n)), 1) / n
    d = np.diag(A).copy()
    b = rng.standard_normal(n)
    x_ref = np.linalg.solve(A, b)

    def matvec(v, out):
        out[:] = A @ v

    def prec(v, out):
        out[:] = v / d

    for restart in (30, 5):
        x, its = _gmres(matvec, prec, b, 1e-10, 500, restart=restart)
        assert np.linalg.norm(A @ x - b) <= 1e-10 * np.linalg.norm(b) * 1.0001
        assert_allclose(x, x_ref, rtol=0, atol=1e-8 * np.abs(x_ref).max())
        assert 0 < its < 500
    assert _gmres(matvec, prec, np.zeros(n), 1e-10, 500)[1] == 0


def test_forcing_terms():
    from railsim.contact.exact_tangential import _forcing

    assert _forcing(None, 1.0, None, 1e-8, False) == pytest.approx(0.3)
    # fast convergence: 0.9 (|F_k| / |F_k-1|)^2, never below what the stopping test needs
    assert _forcing(0.3, 1e-2, 1.0, 1e-8, False) == pytest.approx(0.9e-4)
    assert _forcing(0.3, 1e-2, 1.0, 1e-5, False) == pytest.approx(1e-3)
    # slow convergence: capped at 0.5; the safeguard keeps a large previous value from collapsing
    assert _forcing(0.3, 1.0, 1.0, 1e-8, False) == pytest.approx(0.5)
    assert _forcing(0.5, 1e-3, 1.0, 1e-8, False) == pytest.approx(0.9 * 0.25)
    # no element slides: F is affine, solve the step to the stopping test
    assert _forcing(0.3, 2.0, 4.0, 1e-8, True) == pytest.approx(0.5e-8)


@pytest.mark.parametrize("creep", [(-2e-4, 1e-4, 0.1), (3e-4, 0.0, 0.0), (0.0, 0.0, 0.8), (-1e-3, 1e-3, 0.5)])
def test_tangential_solution_does_not_depend_on_the_start(creep):
    # the FASTSIM-like start (default), zero tractions and the converged solution itself give
    # the same tractions to the tolerance; from the solution no Newton step is taken
    a, b = 6e-3, 5e-3
    x, y, h, inf = _grid(a, b, 30)
    pn, _, _ = ex.solve_normal(inf, h, N=N, tol=1e-9)
    mu = 0.3
    px, py, sx, sy, st, info = ex.solve_tangential(inf, x, y, pn, mu, *creep)
    assert info["converged"] and info["iterations"] <= 12
    z = np.zeros_like(pn)
    px0, py0, _, _, st0, info0 = ex.solve_tangential(inf, x, y, pn, mu, *creep, p_init=(z, z))
    assert info0["converged"]
    scale = mu * pn.max()
    assert_allclose(px0, px, rtol=0, atol=1e-7 * scale)
    assert_allclose(py0, py, rtol=0, atol=1e-7 * scale)
    assert (st0 == st).all()
    px1, py1, _, _, st1, info1 = ex.solve_tangential(inf, x, y, pn, mu, *creep, p_init=(px, py))
    assert info1["iterations"] == 0 and info1["converged"]
    assert_allclose(px1, px, rtol=0, atol=1e-7 * scale)
    assert (st1 == st).all()
