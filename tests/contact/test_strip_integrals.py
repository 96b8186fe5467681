"""Strip influence integrals against quadrature of their definition and against Hertz theory.

Independent truths used here:
* the defining double integral (scipy ``dblquad``) and an adaptive quadrature of its
  closed-form eta integral (asinh), neither of which uses the module's table or its
  R_D derivative;
* Hertz theory (K. L. Johnson, *Contact Mechanics*, CUP 1985, §3.4 and §4.2): the
  pressure p0 sqrt(1 - x^2/a^2 - y^2/b^2) = (p0/a) sqrt(xl(y)^2 - x^2),
  xl(y) = a sqrt(1 - y^2/b^2), gives the combined displacement delta - A x^2 - B y^2
  inside the contact (``railsim.contact.hertz.hertz``, itself tested against closed
  forms), and for a circle the closed form of Johnson §3.4 (eq. 3.41 and the r > a
  expression after it): u_z(r) = pi p0 (2 a^2 - r^2) / (4 a E*) for r <= a,
  u_z(r) = p0 / (2 a E*) [(2 a^2 - r^2) asin(a/r) + a sqrt(r^2 - a^2)] for r > a,
  with 1/E* = 2 (1 - nu^2)/E; for an ellipse the centre displacement
  delta = p0 b' K(e) / E* (b' the minor semi-axis, e^2 = 1 - (b'/a')^2; Johnson §3.4).

Since u_z = I p0 / (pi a E*) for the strip shape (1/r kernel, Johnson §3.2), the
continuous influence integral of the Hertz ellipse is I(y) = pi a E* u_z(y) / p0, so
    circle:  I(y) = pi^2 (2 a^2 - y^2) / 4 (|y| <= a),
             I(y) = (pi/2) [(2 a^2 - y^2) asin(a/|y|) + a sqrt(y^2 - a^2)] (|y| > a),
    ellipse: I(0) = pi a min(a, b) K(1 - min(a,b)^2 / max(a,b)^2).
Strips of constant xl_j = xl(u_j) are a midpoint discretisation of the patch, so the
comparisons hold to a discretisation error that must fall with the number of strips.
"""

import math

import numpy as np
import pytest
from numpy.testing import assert_allclose
from scipy.integrate import dblquad, quad
from scipy.special import ellipk

from railsim.contact.hertz import contact_modulus, hertz
from railsim.contact.strip_integrals import (build_influence_table, influence, influence_all,
                                             influence_table, kp_force, sun_forces,
                                             unit_strip_function)

E, NU = 210e9, 0.3
E_STAR = contact_modulus(E, NU)  # E / (2 (1 - nu^2))
TAB = influence_table()
# curvature ratios A/B giving Hertz ellipses with a/b from about 5 to 0.2
RATIOS = [1 / 12, 1 / 4, 1.0, 4.0, 12.0]


# --- brute-force references ----------------------------------------------------------
def term_quad(u0, uj, wj, L):
    """One strip by adaptive quadrature of the closed-form eta integral.

    int_{-L}^{L} sqrt(L^2 - xi^2) [asinh(c2/|xi|) - asinh(c1/|xi|)] dxi with
    xi = L sin(theta), split where the integrand changes scale (|xi| = |c|).
    """
    c1, c2 = uj - wj / 2 - u0, uj + wj / 2 - u0
    f = lambda th: math.cos(th) ** 2 * (math.asinh(c2 / (L * math.sin(th)))
                                        - math.asinh(c1 / (L * math.sin(th))))
    cuts = sorted({math.asin(min(abs(c) / L, 1.0)) for c in (c1, c2)} | {0.0, math.pi / 2})
    return 2 * L * L * sum(quad(f, lo, hi, epsabs=0, epsrel=1e-12, limit=500)[0]
                           for lo, hi in zip(cuts[:-1], cuts[1:]))


def term_dblquad(u0, uj, wj, L):
    """One strip by dblquad of the defining integral (xi = L sin(theta), eta split at u0)."""
    g = lambda th, eta: L * L * math.cos(th) ** 2 / math.hypot(L * math.sin(th), u0 - eta)
    lo, hi = uj - wj / 2, uj + wj / 2
    cuts = [lo] + ([u0] if lo < u0 < hi else []) + [hi]
    return 2 * sum(dblquad(g, a, b, 0.0, math.pi / 2, epsabs=0, epsrel=1e-10)[0]
                   for a, b in zip(cuts[:-1], cuts[1:]))


def one(u0, uj, wj, L):
    return influence(u0, 1, np.array([uj]), np.array([wj]), np.array([L]), TAB)


def hertz_strips(A, B, n, N=1e5):
    a, b, p0, delta = hertz(A, B, E_STAR, N)
    w = np.full(n, 2 * b / n)
    u = -b + w * (np.arange(n) + 0.5)
    xl = a * np.sqrt(1 - (u / b) ** 2)
    return a, b, p0, delta, u, w, xl


def curvatures(r):
    """Curvature sums (A, B) [1/m] with A/B = r (scale of a wheel-rail contact)."""
    return 2.5 * math.sqrt(r), 2.5 / math.sqrt(r)


# --- the table and the unit function -----------------------------------------------------
def test_table_is_cached_and_self_describing():
    assert influence_table() is TAB
    m, base, ncell, g_inf = TAB[0]
    assert TAB.shape == (int(ncell) + 1, 4)
    assert base == (1023 - 20) * 2 ** int(m)
    assert_allclose(g_inf, math.pi * math.log(2) + math.pi / 4, rtol=1e-15)
    assert_allclose(build_influence_table(), TAB, rtol=0, atol=0)


def test_unit_function_matches_quadrature():
    def h_ref(t):
        f = lambda s: math.sqrt(1 - s * s) * math.asinh(t / s)
        return 2 * quad(f, 0, 1, epsabs=0, epsrel=1e-13, limit=400, points=[min(t, 0.5)])[0]

    rng = np.random.default_rng(3)
    ts = np.concatenate([np.exp(rng.uniform(math.log(1e-7), math.log(1e7), 150)),
                         [2.0 ** -20, 2.0 ** 20, 1.0, 0.5, 3.0]])
    got = np.array([unit_strip_function(t, TAB) for t in ts])
    assert_allclose(got, [h_ref(t) for t in ts], rtol=1e-8)
    assert_allclose([unit_strip_function(-t, TAB) for t in ts], -got, rtol=0)  # odd
    assert unit_strip_function(0.0, TAB) == 0.0


# --- single strips against quadrature of the definition ------------------------------------
def test_strip_term_random_against_quadrature():
    """xl/w from 0.01 to 1000; self term, neighbours and up to 1e4 widths away."""
    rng = np.random.default_rng(0)
    got, ref = [], []
    for k in range(240):
        lam = 10 ** rng.uniform(-2, 3)
        wj = 10 ** rng.uniform(-4, -2)
        d = [rng.uniform(-0.5, 0.5), rng.choice([-1, 1]) * rng.uniform(0.5, 3),
             rng.choice([-1, 1]) * 10 ** rng.uniform(0.5, 4)][k % 3]
        uj = 0.3 - d * wj
        got.append(one(0.3, uj, wj, lam * wj))
        ref.append(term_quad(0.3, uj, wj, lam * wj))
    assert_allclose(got, ref, rtol=1e-5)  # measured max 1.3e-6 (target 1e-3)


@pytest.mark.parametrize("lam,d", [(0.01, 0.0), (1.0, 0.2), (1000.0, 0.0), (1000.0, 0.49),
                                   (1000.0, 3.0), (0.01, 5.0), (1.0, 30.0)])
def test_strip_term_against_dblquad(lam, d):
    """Self term (d = 0, inside), thin and elongated strips, near and far."""
    wj = 1e-3
    assert_allclose(one(0.0, -d * wj, wj, lam * wj), term_dblquad(0.0, -d * wj, wj, lam * wj),
                    rtol=2e-6)


def test_influence_of_two_patches_against_quadrature():
    """Contiguous strips of unequal widths, empty strips, a second patch after a gap."""
    rng = np.random.default_rng(7)
    w = np.concatenate([rng.uniform(0.2e-3, 1e-3, 15), rng.uniform(0.1e-3, 0.5e-3, 8)])
    edges = np.concatenate([[-4e-3], -4e-3 + np.cumsum(w[:15])])
    edges2 = np.concatenate([[edges[-1] + 6e-3], edges[-1] + 6e-3 + np.cumsum(w[15:])])
    u = np.concatenate([0.5 * (edges[:-1] + edges[1:]), 0.5 * (edges2[:-1] + edges2[1:])])
    xl = 10 ** rng.uniform(-5.5, -1.5, u.size)  # xl/w from ~0.01 to ~100
    xl[[0, 9, 22]] = 0.0
    n = u.size
    pts = np.concatenate([u, [edges[3], -0.05, 0.2, u[4] + 0.1 * w[4]]])
    got = [influence(p, n, u, w, xl, TAB) for p in pts]
    ref = [sum(term_quad(p, u[j], w[j], xl[j]) for j in range(n) if xl[j] > 0) for p in pts]
    assert_allclose(got, ref, rtol=1e-5)
    out = np.zeros(n + 2)
    influence_all(n, u, w, xl, TAB, out)
    assert_allclose(out[:n], got[:n], rtol=1e-15)


# --- exact properties -------------------------------------------------------------------
def test_symmetry_scaling_and_splitting():
    rng = np.random.default_rng(11)
    n = 12
    w = rng.uniform(0.3e-3, 1e-3, n)
    u = -5e-3 + np.cumsum(w) - w / 2
    xl = rng.uniform(0.0, 6e-3, n)
    pts = [u[2], u[7], 0.0, 0.02, -0.1]
    base = np.array([influence(p, n, u, w, xl, TAB) for p in pts])
    # mirror image
    assert_allclose([influence(-p, n, -u[::-1], w[::-1], xl[::-1], TAB) for p in pts], base,
                    rtol=1e-13)
    # order of the strips is irrelevant
    perm = rng.permutation(n)
    assert_allclose([influence(p, n, u[perm], w[perm], xl[perm], TAB) for p in pts], base,
                    rtol=1e-13)
    # homogeneous of degree 2 in lengths
    s = 37.0
    assert_allclose([influence(s * p, n, s * u, s * w, s * xl, TAB) for p in pts], s * s * base,
                    rtol=1e-12)
    # each strip split into two half-width strips of the same half-length
    u2 = np.ravel(np.column_stack([u - w / 4, u + w / 4]))
    w2 = np.repeat(w / 2, 2)
    xl2 = np.repeat(xl, 2)
    assert_allclose([influence(p, 2 * n, u2, w2, xl2, TAB) for p in pts], base, rtol=1e-13)
    # additive over strips
    parts = [influence(p, 5, u, w, xl, TAB) + influence(p, n - 5, u[5:], w[5:], xl[5:], TAB)
             for p in pts]
    assert_allclose(parts, base, rtol=1e-13)


def test_empty_strips():
    n = 6
    u = np.arange(n) * 1e-3
    w = np.full(n, 1e-3)
    xl = np.array([0.0, 2e-3, 3e-3, 0.0, 1e-3, 0.0])
    delta = np.array([1e-5, 1e-5, -1e-6, 1e-5, 0.0, 1e-5])
    ref = influence(1.5e-3, 3, u[[1, 2, 4]], w[[1, 2, 4]], xl[[1, 2, 4]], TAB)
    assert influence(1.5e-3, n, u, w, xl, TAB) == pytest.approx(ref, rel=1e-15)
    f = np.full(n, np.nan)
    p = np.full(n, np.nan)
    tot = sun_forces(n, u, w, xl, delta, E, NU, TAB, f, p)
    assert np.all(f[[0, 2, 3, 4, 5]] == 0.0) and np.all(p[[0, 2, 3, 4, 5]] == 0.0)
    assert f[1] > 0 and tot == f[1]
    zero = np.zeros(n)
    assert influence(0.0, n, u, w, zero, TAB) == 0.0
    assert sun_forces(n, u, w, zero, delta, E, NU, TAB, f, p) == 0.0
    assert kp_force(n, u, w, zero, 0.0, 1e-5, E, NU, TAB) == (0.0, 0.0)
    assert kp_force(n, u, w, xl, 0.0, 0.0, E, NU, TAB) == (0.0, 0.0)
    assert sun_forces(0, u, w, xl, delta, E, NU, TAB, f, p) == 0.0


def test_short_arrays_raise():
    a = np.ones(3)
    with pytest.raises(ValueError):
        sun_forces(4, a, a, a, a, E, NU, TAB, np.ones(4), np.ones(4))
    with pytest.raises(ValueError):
        kp_force(4, a, a, a, 0.0, 1e-5, E, NU, TAB)
    with pytest.raises(ValueError):
        influence_all(4, a, a, a, TAB, np.ones(4))


# --- Hertz ----------------------------------------------------------------------------
def test_circle_closed_form_of_influence():
    """Johnson §3.4: I(y) of the Hertz circle, inside and outside, order-2 convergence."""
    a = 7e-3
    ys = np.array([0.0, 0.3 * a, 0.6 * a, 1.3 * a, 3 * a, 30 * a, 1000 * a])
    inside = ys <= a
    ref = np.empty_like(ys)
    ref[inside] = math.pi ** 2 * (2 * a * a - ys[inside] ** 2) / 4
    yo = ys[~inside]
    ref[~inside] = math.pi / 2 * ((2 * a * a - yo ** 2) * np.arcsin(a / yo)
                                  + a * np.sqrt(yo ** 2 - a * a))
    errs = []
    for n in (40, 80, 160):
        w = np.full(n, 2 * a / n)
        u = -a + w * (np.arange(n) + 0.5)
        xl = a * np.sqrt(1 - (u / a) ** 2)
        got = np.array([influence(y, n, u, w, xl, TAB) for y in ys])
        errs.append(np.abs(got / ref - 1))
    errs = np.array(errs)
    assert np.all(errs[0] < 1.5e-3)
    assert np.all(errs[2] < 1e-4)
    assert_allclose(errs[2, 0], 0.0, atol=2e-6)  # I(0) = pi^2 a^2 / 2
    # far away the error is the midpoint rule of the quadratic xl^2: exactly 1/(2 n^2)
    assert_allclose(errs[:, -1], [1 / (2 * n * n) for n in (40, 80, 160)], rtol=1e-3)
    order = np.log2(errs[0] / errs[2]) / 2
    assert np.all(order > 1.5), order


def test_circle_centre_displacement_closed_form():
    """delta = pi a p0 / (2 E*) (Johnson eq. 3.41 at r = 0) agrees with hertz() itself."""
    a, b, p0, delta = hertz(2.0, 2.0, E_STAR, 8e4)
    assert_allclose(delta, math.pi * a * p0 / (2 * E_STAR), rtol=1e-12)


@pytest.mark.parametrize("r", RATIOS)
def test_ellipse_centre_influence(r):
    """I(0) = pi a min(a,b) K(e) (Johnson §3.4 centre displacement), error O(n^-2)."""
    errs = []
    for n in (20, 40, 80):
        a, b, p0, delta, u, w, xl = hertz_strips(*curvatures(r), n)
        lo, hi = min(a, b), max(a, b)
        ref = math.pi * a * lo * ellipk(1 - (lo / hi) ** 2)
        assert_allclose(ref, math.pi * a * E_STAR * delta / p0, rtol=1e-10)  # same as hertz()
        errs.append(abs(influence(0.0, n, u, w, xl, TAB) / ref - 1))
    assert errs[1] < 3e-4
    assert math.log2(errs[0] / errs[2]) / 2 > 1.8


@pytest.mark.parametrize("r", RATIOS)
def test_sun_forces_reproduce_hertz(r):
    """Per-strip pressure factor P_i -> p0/a and sum f_i -> N as the strips are refined."""
    A, B = curvatures(r)
    N = 1e5
    eF, eP, eC = [], [], []
    for n in (20, 40, 80, 160):
        a, b, p0, delta, u, w, xl = hertz_strips(A, B, n, N)
        f = np.zeros(n)
        pk = np.zeros(n)
        tot = sun_forces(n, u, w, xl, delta - B * u * u, E, NU, TAB, f, pk)
        assert tot == pytest.approx(f.sum(), rel=1e-14)
        assert_allclose(f, pk / xl * math.pi / 2 * xl * xl * w, rtol=1e-14)
        P = pk / xl
        eF.append(abs(tot / N - 1))
        eP.append(np.max(np.abs(P * a / p0 - 1)))
        eC.append(abs(P[n // 2] * a / p0 - 1))
    eF, eP, eC = map(np.array, (eF, eP, eC))
    # measured (a/b from 5 to 0.2): |sum f/N - 1| <= 3.2e-4 at n = 40, |P_i a/p0 - 1| <= 5.5e-3
    # (largest at the end strips, where xl has its square-root edge)
    assert np.all(eF < [2e-3, 5e-4, 1.5e-4, 4e-5])
    assert np.all(eP < [2e-2, 1e-2, 4e-3, 1.5e-3])
    assert np.all(eC < eP + 1e-15)
    orders = lambda e: np.log2(e[:-1] / e[1:])
    # convergence: the total force O(n^-2) (a/b = 5 reaches it late), the end strips O(n^-1.2..1.5)
    assert orders(eF)[-1] > 1.6, orders(eF)
    assert np.all(orders(eP) > 0.95) and orders(eP)[-1] > 1.2, orders(eP)


@pytest.mark.parametrize("r", RATIOS)
def test_kp_force_reproduces_hertz(r):
    A, B = curvatures(r)
    N = 1e5
    eN = []
    for n in (20, 40, 80):
        a, b, p0, delta, u, w, xl = hertz_strips(A, B, n, N)
        Nk, P = kp_force(n, u, w, xl, 0.0, delta, E, NU, TAB)
        assert_allclose(P, p0 / a, rtol=2e-3)
        V = np.sum(math.pi / 2 * xl * xl * w)
        assert_allclose(Nk, P * V, rtol=1e-14)
        eN.append(abs(Nk / N - 1))
    assert eN[1] < 4e-4 and eN[2] < 1e-4
    assert math.log2(eN[0] / eN[2]) / 2 > 1.9


def test_far_second_patch_decouples():
    """A copy of a Hertz patch far away changes the Sun forces by O(size/gap)."""
    A, B = curvatures(1.0)
    n = 20
    a, b, p0, delta, u, w, xl = hertz_strips(A, B, n)
    d = delta - B * u * u
    f1, p1 = np.zeros(n), np.zeros(n)
    ref = sun_forces(n, u, w, xl, d, E, NU, TAB, f1, p1)
    rel = []
    for gap in (10 * b, 100 * b, 1000 * b):
        cat = lambda x, y: np.concatenate([x, y])
        f2, p2 = np.zeros(2 * n), np.zeros(2 * n)
        tot = sun_forces(2 * n, cat(u, u + gap), cat(w, w), cat(xl, xl), cat(d, d), E, NU, TAB,
                         f2, p2)
        assert_allclose(f2[:n], f2[n:][::-1], rtol=1e-9)  # mirror images
        rel.append(1 - tot / (2 * ref))
    rel = np.array(rel)
    assert np.all(rel > 0) and rel[-1] < 1e-3
    assert_allclose(rel[1:] / rel[:-1], 0.1, rtol=0.05)
