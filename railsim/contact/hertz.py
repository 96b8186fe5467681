"""Hertz normal contact (elliptic patch) and the Hunt-Crossley force law.

Hertz's solution for two elastic bodies with curvature sums ``A`` (rolling
plane, x) and ``B`` (lateral plane, y), solved with complete elliptic
integrals (no fitted coefficient tables), after K. L. Johnson, *Contact
Mechanics*, CUP 1985, §4.2, eqs. (4.26)-(4.28) [with ``e^2 = 1 - (b/a)^2``
for the major semi-axis a along the direction of the smaller curvature sum]::

    B/A = [(a/b)^2 E(e) - K(e)] / [K(e) - E(e)]
    a^3 = 3 N [K(e) - E(e)] / (2 pi e^2 A E*)
    p0  = 3 N / (2 pi a b),     delta = p0 b K(e) / E*

with ``1/E* = (1 - nu1^2)/E1 + (1 - nu2^2)/E2``. For A = B this reduces to
the sphere on a plane, ``a = (3 N R / (4 E*))^(1/3)`` with ``R = 1/(2A)``.
The complete elliptic integrals are computed with the arithmetic-geometric
mean (Abramowitz & Stegun 17.6), accurate to round-off.

Caution (shared/reference/README.md): seed 003's Hertz numbers use (1 - nu)
where Hertz theory has (1 - nu^2); they are not used here.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit


@njit(cache=True)
def ellipke(m):
    """Complete elliptic integrals K(m), E(m) of parameter ``m = e^2`` (0 <= m < 1).

    Arithmetic-geometric mean, Abramowitz & Stegun 17.6.1-17.6.4.
    """
    a = 1.0
    b = math.sqrt(1.0 - m)
    c2 = m
    s = 0.5 * c2  # sum 2^(n-1) c_n^2, n = 0
    p = 0.5
    for _ in range(40):
        an = 0.5 * (a + b)
        cn = 0.5 * (a - b)
        b = math.sqrt(a * b)
        a = an
        p *= 2.0
        s += p * cn * cn
        if abs(cn) < 1e-17 * a:
            break
    K = math.pi / (2.0 * a)
    return K, K * (1.0 - s)


@njit(cache=True)
def _k_minus_e_over_m(m):
    """(K(m) - E(m)) / m, with its series for small m (avoids cancellation)."""
    if m < 1e-6:
        return math.pi / 4.0 * (1.0 + 0.375 * m)
    K, E = ellipke(m)
    return (K - E) / m


@njit(cache=True)
def _ratio(k):
    """Curvature ratio B/A (>= 1) of a Hertz ellipse with axis ratio k = minor/major."""
    m = 1.0 - k * k
    if m < 1e-6:
        return 1.0 + 0.75 * m  # series of the exact relation for a nearly circular patch
    K, E = ellipke(m)
    return (E / (k * k) - K) / (K - E)


@njit(cache=True)
def hertz_shape(A, B):
    """Axis ratio of the Hertz ellipse.

    Parameters
    ----------
    A, B : float
        Curvature sums in the rolling (x) and lateral (y) planes [1/m], > 0.

    Returns
    -------
    k : float
        Minor/major semi-axis ratio, 0 < k <= 1.
    m : float
        Parameter ``e^2 = 1 - k^2`` of the elliptic integrals.
    """
    rho = B / A if B >= A else A / B
    if rho < 1.0 + 1e-12:
        return 1.0, 0.0
    # initial guess k = 1 / (1.0339 rho^0.636) (B. J. Hamrock and D. Brewe, "Simplified
    # solution for stresses and deformations", J. Lubr. Technol. 105 (1983) 171-177; within
    # about 3 % for 1 <= rho <= 100), then secant on log k
    lr = math.log(rho)
    x0 = -0.636 * lr - 0.03334
    f0 = math.log(_ratio(math.exp(x0))) - lr
    x1 = x0 - 0.01
    f1 = math.log(_ratio(math.exp(x1))) - lr
    for _ in range(60):
        if f1 == f0:
            break
        x2 = x1 - f1 * (x1 - x0) / (f1 - f0)
        if x2 > 0.0:
            x2 = 0.5 * x1
        x0, f0 = x1, f1
        x1 = x2
        f1 = math.log(_ratio(math.exp(x1))) - lr
        if abs(f1) < 1e-14:
            break
    k = math.exp(x1)
    return k, 1.0 - k * k


@njit(cache=True)
def hertz(A, B, E_star, N):
    """Hertz contact ellipse for a given normal force.

    Parameters
    ----------
    A, B : float
        Curvature sums [1/m] in the rolling (x) and lateral (y) planes,
        ``A = (1/R1x + 1/R2x)/2``, ``B = (1/R1y + 1/R2y)/2``; both > 0.
    E_star : float
        Contact modulus [Pa], ``1/E* = (1-nu1^2)/E1 + (1-nu2^2)/E2``.
    N : float
        Normal force [N], >= 0.

    Returns
    -------
    a, b : float
        Semi-axes in the rolling and lateral directions [m].
    p0 : float
        Maximum pressure [Pa].
    delta : float
        Approach (mutual approach of distant points) [m].

    References
    ----------
    K. L. Johnson, *Contact Mechanics*, CUP 1985, §4.2.
    """
    if N <= 0.0:
        return 0.0, 0.0, 0.0, 0.0
    k, m = hertz_shape(A, B)
    As = A if A <= B else B  # curvature sum along the major axis
    major = (3.0 * N * _k_minus_e_over_m(m) / (2.0 * math.pi * As * E_star)) ** (1.0 / 3.0)
    minor = k * major
    if A <= B:
        a, b = major, minor
    else:
        a, b = minor, major
    p0 = 3.0 * N / (2.0 * math.pi * a * b)
    K, _ = ellipke(m)
    delta = p0 * minor * K / E_star
    return a, b, p0, delta


@njit(cache=True)
def hertz_stiffness(A, B, E_star):
    """Hertz constant ``C_h`` of ``N = C_h delta^1.5`` [N/m^1.5] for curvature sums A, B [1/m]."""
    _, _, _, d1 = hertz(A, B, E_star, 1.0)
    return d1 ** -1.5


@njit(cache=True)
def hertz_from_approach(A, B, E_star, delta):
    """Inverse Hertz problem (penalty contact): force and ellipse from the approach.

    The Hertz solution scales as ``a, b, p0 ~ N^(1/3)`` and ``delta ~ N^(2/3)``
    at fixed curvatures, so one solution at N = 1 N gives the rest.

    Returns ``(N, a, b, p0)`` for approach ``delta`` [m]; zero when ``delta <= 0``.
    """
    if delta <= 0.0:
        return 0.0, 0.0, 0.0, 0.0
    a1, b1, p1, d1 = hertz(A, B, E_star, 1.0)
    N = (delta / d1) ** 1.5
    s = N ** (1.0 / 3.0)
    return N, a1 * s, b1 * s, p1 * s


@njit(cache=True)
def hunt_crossley(delta, delta_dot, stiffness, restitution, v_ref):
    """Hunt-Crossley normal force with damping from a restitution coefficient.

    ``N = K delta^1.5 (1 + 1.5 (1 - e) delta_dot / v_ref)``, clamped at 0
    (no adhesion during restitution), after K. H. Hunt and F. R. E. Crossley,
    "Coefficient of restitution interpreted as damping in vibroimpact",
    J. Appl. Mech. 42 (1975) 440-445: the hysteresis damping
    ``chi = 3 K (1 - e) / (2 v)`` reproduces a restitution coefficient ``e``
    for an impact at velocity ``v`` (first order in 1 - e).

    Parameters
    ----------
    delta : float
        Penetration [m] (> 0 in contact).
    delta_dot : float
        Penetration rate [m/s] (> 0 approaching).
    stiffness : float
        Hertz constant K [N/m^1.5] (:func:`hertz_stiffness`).
    restitution : float
        Coefficient of restitution e, 0 < e <= 1.
    v_ref : float
        Reference (impact) velocity [m/s] at which ``e`` holds.
    """
    if delta <= 0.0:
        return 0.0
    f = stiffness * delta**1.5 * (1.0 + 1.5 * (1.0 - restitution) * delta_dot / v_ref)
    return f if f > 0.0 else 0.0


# --- tabulated unit-force solution for the per-RHS path ----------------------------------
#: the table spans curvature ratios 1 <= max(A,B)/min(A,B) <= exp(TAB_UMAX)
TAB_UMAX = 12.0
TAB_N = 6001


def _build_unit_table():
    """Unit-force Hertz solution against u = ln(max(A, B) / min(A, B)).

    Columns: ln k (axis ratio), ln q with q = (K - E)/m (major-axis factor) and
    ln K, each at A_small = 1; the semi-axes at force N and curvature sum A_s follow as
    major = (3 N q / (2 pi A_s E*))^(1/3), minor = k major, delta = p0 minor K / E*.
    Built from :func:`hertz_shape` (exact) on a uniform grid of u.
    """
    u = np.linspace(0.0, TAB_UMAX, TAB_N)
    tab = np.empty((TAB_N, 3))
    for i, ui in enumerate(u):
        k, m = hertz_shape(1.0, math.exp(ui))
        K, _ = ellipke(m)
        tab[i] = (math.log(k), math.log(_k_minus_e_over_m(m)), math.log(K))
    return tab


_UNIT_TABLE = None


def unit_table():
    """The tabulated unit-force Hertz solution (built on first use, about 0.1 s; not at import)."""
    global _UNIT_TABLE
    if _UNIT_TABLE is None:
        _UNIT_TABLE = _build_unit_table()
    return _UNIT_TABLE


@njit(cache=True)
def hertz_unit_tabulated(A, B, E_star, tab):
    """Hertz solution at N = 1 N from the tabulated shape functions (fast path).

    ``tab`` is :func:`unit_table`. Linear interpolation in u = ln(B/A) of ln k, ln((K-E)/m), ln K on a grid of
    step 0.002: relative error below 1e-7 against :func:`hertz` (measured 2.8e-8, tested). Beyond
    the table (ratio above e^12) the end values are used.

    Returns ``(a, b, p0, delta)`` at N = 1 N; they scale as N^(1/3), N^(1/3),
    N^(1/3), N^(2/3).
    """
    if B >= A:
        u = math.log(B / A)
        As = A
    else:
        u = math.log(A / B)
        As = B
    t = u * (TAB_N - 1) / TAB_UMAX
    i = int(t)
    if i >= TAB_N - 1:
        i = TAB_N - 2
        t = TAB_N - 1.0
    w = t - i
    lk = (1.0 - w) * tab[i, 0] + w * tab[i + 1, 0]
    lq = (1.0 - w) * tab[i, 1] + w * tab[i + 1, 1]
    lK = (1.0 - w) * tab[i, 2] + w * tab[i + 1, 2]
    k = math.exp(lk)
    major = (3.0 * math.exp(lq) / (2.0 * math.pi * As * E_star)) ** (1.0 / 3.0)
    minor = k * major
    if A <= B:
        a, b = major, minor
    else:
        a, b = minor, major
    p0 = 3.0 / (2.0 * math.pi * a * b)
    delta = p0 * minor * math.exp(lK) / E_star
    return a, b, p0, delta


def contact_modulus(E1, nu1, E2=None, nu2=None):
    """Contact modulus E* [Pa]; identical materials give ``E / (2 (1 - nu^2))``."""
    if E2 is None:
        E2, nu2 = E1, nu1
    return 1.0 / ((1 - nu1**2) / E1 + (1 - nu2**2) / E2)


def youngs_from_shear(G, nu):
    """Young's modulus [Pa] from shear modulus G [Pa] and Poisson's ratio."""
    return 2.0 * G * (1.0 + nu)
