"""Hertz against closed forms and the defining integral equations."""

import math

import numpy as np
import pytest
from numpy.testing import assert_allclose
from scipy.integrate import quad, solve_ivp
from scipy.special import ellipe, ellipk

from railsim.contact.hertz import (contact_modulus, ellipke, hertz, hertz_from_approach, hertz_shape,
                                   hertz_stiffness, hunt_crossley)

E_STAR = contact_modulus(210e9, 0.3)


@pytest.mark.parametrize("m", [0.0, 1e-8, 0.1, 0.5, 0.9, 0.99, 0.999999])
def test_elliptic_integrals_match_scipy(m):
    K, E = ellipke(m)
    assert_allclose([K, E], [ellipk(m), ellipe(m)], rtol=1e-14)


@pytest.mark.parametrize("N", [1e3, 5e4, 1.25e5])
def test_sphere_on_plane_closed_form(N):
    R = 0.46
    a, b, p0, d = hertz(1 / (2 * R), 1 / (2 * R), E_STAR, N)
    a_ref = (3 * N * R / (4 * E_STAR)) ** (1 / 3)
    assert_allclose([a, b], [a_ref, a_ref], rtol=1e-12)
    assert_allclose(d, a_ref**2 / R, rtol=1e-12)  # approach of a sphere
    assert_allclose(p0, 3 * N / (2 * math.pi * a_ref**2), rtol=1e-12)


def _hertz_integrals(a, b, N):
    """Curvature sums and approach of an ellipsoidal pressure on a half-space.

    The surface displacement under p0 sqrt(1 - x^2/a^2 - y^2/b^2) is
    delta - A x^2 - B y^2 with (Johnson 1985, eq. 3.58 ff.)
    A = 3N/(4 pi E*) int dw / ((a^2+w)^1.5 (b^2+w)^0.5 w^0.5), B likewise,
    delta = 3N/(4 pi E*) int dw / sqrt((a^2+w)(b^2+w)w).
    """
    c = 3 * N / (4 * math.pi * E_STAR)
    s = a * b  # scale for the substitution w = s t^2 (removes the w^-1/2 singularity)
    fA = lambda t: 2 * math.sqrt(s) / ((a * a + s * t * t) ** 1.5 * (b * b + s * t * t) ** 0.5)
    fB = lambda t: 2 * math.sqrt(s) / ((a * a + s * t * t) ** 0.5 * (b * b + s * t * t) ** 1.5)
    fd = lambda t: 2 * math.sqrt(s) / math.sqrt((a * a + s * t * t) * (b * b + s * t * t))
    A = c * quad(fA, 0, np.inf, epsabs=0, epsrel=1e-12, limit=200)[0]
    B = c * quad(fB, 0, np.inf, epsabs=0, epsrel=1e-12, limit=200)[0]
    d = c * quad(fd, 0, np.inf, epsabs=0, epsrel=1e-12, limit=200)[0]
    return A, B, d


@pytest.mark.parametrize("ratio", [1.0, 1.5, 3.0, 10.0, 50.0, 0.2, 0.05])
def test_against_integral_equations(ratio):
    """An independent solution: the ellipse must reproduce A, B and delta through the integrals."""
    A = 1.0 / (2 * 0.46)
    B = A * ratio
    N = 8e4
    a, b, p0, d = hertz(A, B, E_STAR, N)
    A2, B2, d2 = _hertz_integrals(a, b, N)
    assert_allclose([A2, B2, d2], [A, B, d], rtol=1e-9)
    assert (a >= b) == (A <= B)  # the long axis lies along the smaller curvature


def test_shape_limits():
    assert hertz_shape(1.0, 1.0) == (1.0, 0.0)
    # Greenwood's approximation b/a ~ (A/B)^(2/3) within a few percent at moderate ratios
    k, _ = hertz_shape(1.0, 4.0)
    assert_allclose(k, 4.0 ** (-2 / 3), rtol=0.05)


def test_inverse_problem_round_trip():
    A, B = 1.087, 2.5
    for N in [1e3, 3e4, 1.2e5]:
        a, b, p0, d = hertz(A, B, E_STAR, N)
        N2, a2, b2, p02 = hertz_from_approach(A, B, E_STAR, d)
        assert_allclose([N2, a2, b2, p02], [N, a, b, p0], rtol=1e-12)
    assert hertz_from_approach(A, B, E_STAR, -1e-6) == (0.0, 0.0, 0.0, 0.0)
    K = hertz_stiffness(A, B, E_STAR)
    assert_allclose(K * d**1.5, 1.2e5, rtol=1e-12)


def _bounce(e, v0=0.1, m=1000.0, K=1e10):
    def rhs(t, s):
        return [s[1], -hunt_crossley(s[0], s[1], K, e, v0) / m]

    def out(t, s):
        return s[0]

    out.direction = -1
    out.terminal = True
    T = 10 * (m / K) ** 0.4 * v0 ** -0.2
    sol = solve_ivp(rhs, (0, T), [1e-15, v0], events=out, rtol=1e-11, atol=1e-16, max_step=T / 2000)
    return -sol.y_events[0][0][1] / v0


def test_hunt_crossley_conserves_energy_without_damping():
    assert_allclose(_bounce(1.0), 1.0, rtol=1e-6)


def test_hunt_crossley_restitution():
    """Hunt & Crossley's damping reproduces e to first order in (1 - e)."""
    for e in (0.95, 0.98, 0.995):
        e_sim = _bounce(e)
        # the model's error is second order in (1 - e): bound it by 2 (1 - e)^2
        assert abs(e_sim - e) < 2 * (1 - e) ** 2, (e, e_sim)
    assert _bounce(0.8) < _bounce(0.9) < _bounce(0.99)
    assert hunt_crossley(-1e-6, 0.0, 1e10, 0.9, 0.1) == 0.0
    assert hunt_crossley(1e-6, -100.0, 1e10, 0.5, 0.1) == 0.0  # no pull during restitution


def test_tabulated_unit_solution_matches_exact():
    """The per-RHS fast path (tabulated shape functions) against the exact solution."""
    from railsim.contact.hertz import hertz_unit_tabulated, unit_table

    for r in np.exp(np.linspace(0.0, 11.9, 700)):
        for A, B in ((1.3, 1.3 * r), (1.3 * r, 1.3)):
            assert_allclose(hertz_unit_tabulated(A, B, E_STAR, unit_table()), hertz(A, B, E_STAR, 1.0), rtol=1e-7)
