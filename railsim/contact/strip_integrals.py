"""Influence integrals of the semi-Hertzian (strip) normal-contact models.

Used by the Kik-Piotrowski model (:func:`kp_force`) and by the curved-contact-
patch model with Sun et al.'s strip forces (:func:`sun_forces`, "Railway
dynamics with curved contact patch", eq. 8).

Geometry. A patch is cut into lateral strips j = 0..n-1: centre ``u[j]``
(lateral, unrolled coordinate along the surface [m]), width ``w[j]`` [m] and
half-length ``xl[j] >= 0`` [m] in the rolling direction x. The pressure in
strip j has the semi-elliptic shape ``P sqrt(xl_j^2 - x^2)`` (one constant P).
The strips of several patches may share the arrays; strips need not be
contiguous nor of equal width; ``xl[j] = 0`` is an empty strip.

Influence integral. With the 1/r kernel of the Boussinesq solution, at the
point (x = 0, u0)::

    I(u0) = sum_j int_{u_j - w_j/2}^{u_j + w_j/2} int_{-xl_j}^{xl_j}
                sqrt(xl_j^2 - xi^2) / sqrt(xi^2 + (u0 - eta)^2)  dxi deta   [m^2]

Reduction to one function of one variable (exact). The eta integral is
``asinh``; scaling xi = xl s then gives for each strip, with
``c1 = u_j - w_j/2 - u0``, ``c2 = u_j + w_j/2 - u0`` (edges relative to u0)::

    T_j = xl_j^2 [h(c2 / xl_j) - h(c1 / xl_j)],
    h(t) = int_{-1}^{1} sqrt(1 - s^2) asinh(t / |s|) ds      (odd in t)

so the strip's aspect ratio and distance enter only through t, and the log
singularity of the self term (u0 inside strip j) is inside h and exact. h has
the closed-form derivative (Carlson's R_D, DLMF 19.25.1 with K - E = (m/3)
R_D(0, 1 - m, 1), m = 1/(1 + t^2), and the homogeneity of R_D)::

    h'(t) = 2 int_0^1 sqrt(1 - s^2) / sqrt(s^2 + t^2) ds
          = 2 sqrt(1 + t^2) [K(m) - E(m)] = (2/3) (1 + t^2) R_D(0, t^2, 1 + t^2)

and the limits ``h(t) = 2 t ln(4/t) + O(t^3 ln t)`` (t -> 0) and
``h(t) = (pi/2) ln t + pi ln 2 + pi/4 + pi / (32 t^2) + ...`` (t -> inf; the
constant is -2 int_0^1 sqrt(1-s^2) ln s ds, checked by quadrature).

Table (:func:`build_influence_table`, cached by :func:`influence_table`). One
float64 array of shape (ncell + 1, 4). Row 0 is the header
``(m, base, ncell, g_inf)``; rows 1..ncell hold the cubic Hermite
coefficients ``(c0, c1, c2, c3)`` of h on cell k in the local variable s in
[0, 1): ``h = c0 + s (c1 + s (c2 + s c3))``. The cells are 2^m = 32 per
octave of t, uniform in t inside the octave, for 2^-20 <= t < 2^20 (1280
cells, 40 kB): the cell index and s are read off the bits of the float t
(exponent and leading m mantissa bits; ``base`` is the index of 2^-20), so an
evaluation costs a multiply, integer ops and one cubic, no log. Node values
come from Gauss-Legendre integration (8 points per cell) of the closed-form
h' with ``scipy.special.elliprd``, node slopes from h' itself. Outside the
table the two limits above are used (relative error < 1e-12). Build time
2.6 ms (plus the first import of scipy.special); nothing is done at import
(module import ~2.5 ms on top of the package).

Accuracy (measured against adaptive quadrature of the asinh form and
``dblquad`` of the defining double integral; tests in
tests/contact/test_strip_integrals.py):

* h(t), 1e-8 <= t <= 1e8: max relative error 3.9e-9;
* one strip, xl/w from 0.01 to 1000: ~1e-9 for the self term and near
  strips, growing to 1.3e-6 for strips 100-10^4 widths away (there the term
  is a difference of nearby h values and carries the ~1e-6 relative error
  of the interpolated h');
* I(u0) of whole random patches (30 strips, xl/w 1e-3 to 1e3, points inside
  and outside): max relative error 8.5e-7. (Target was 1e-3.)

Against Hertz the remaining differences are the strip discretisation
(constant xl_j per strip), not the integral: for a Hertz ellipse (a/b from
0.2 to 5) in n uniform strips, I(0), the Kik-Piotrowski force and the sum of
the Sun forces converge as O(n^-2) (about 3e-4 at n = 40), the per-strip
pressure factor of the Sun method as O(n^-1.2..-1.5), worst at the two end
strips (5e-3 at n = 40).

Speed (njit driver, this machine): 6.1-6.4 ns per pair term (strip j seen
from point u0) for n = 20-40: the full set of I(u_i), i = 0..n-1, costs
2.6 us for n = 20 and 9.8 us for n = 40; :func:`sun_forces` costs the same
plus O(n).

Valid input and caller notes: any xl/w and any distance (no range limit:
outside the table the asymptotic forms of h take over); widths >= 0,
strips must not overlap (overlapping strips simply add); ``xl <= 0`` strips
are skipped; the functions are pure (no allocation, no global state), so
they may run in parallel threads; pass the array from
:func:`influence_table` (or :func:`build_influence_table`) as ``tab``.

References
----------
Kik, W., Piotrowski, J. (1996) A fast, approximate method to calculate
normal load at contact between wheel and rail and creep forces during
rolling, 2nd Mini Conference on Contact Mechanics and Wear of Rail/Wheel
Systems, Budapest, 52-61; Piotrowski, J., Kik, W. (2008) A simplified model
of wheel/rail contact mechanics for non-Hertzian problems and its
application in rail vehicle dynamic simulations, Vehicle System Dynamics
46(1-2), 27-48.
Sun, Y., Zhai, W., Guo, Y. (2018) A robust non-Hertzian contact method for
wheel-rail normal contact analysis, Vehicle System Dynamics 56(12),
1899-1921; "Railway dynamics with curved contact patch" (seed 000), eq. 8.
K. L. Johnson, *Contact Mechanics*, CUP 1985, §3.2 (Boussinesq), §3.4.
NIST DLMF §19.25 (elliptic integrals in Carlson's form).
"""

from __future__ import annotations

import math

import numpy as np
from llvmlite import ir
from numba import njit, types
from numba.extending import intrinsic

_HALF_PI = 0.5 * math.pi
_LOG4 = math.log(4.0)
#: constant of the large-t limit, h(t) - (pi/2) ln t -> pi ln 2 + pi/4
_G_INF = math.pi * math.log(2.0) + 0.25 * math.pi

#: table grid: 2^_TAB_M cells per octave of t, octaves 2^_TAB_E0 .. 2^_TAB_E1
_TAB_M = 5
_TAB_E0 = -20
_TAB_E1 = 20
_TAB_NGL = 8


@intrinsic
def _f64_bits(typingctx, x):
    """Bit pattern of a float64 as int64 (a bitcast; no memory round trip)."""
    if not isinstance(x, types.Float) or x.bitwidth != 64:
        return None
    sig = types.int64(types.float64)

    def codegen(context, builder, signature, args):
        return builder.bitcast(args[0], ir.IntType(64))

    return sig, codegen


def _h_prime(t):
    """h'(t) = (2/3) (1 + t^2) R_D(0, t^2, 1 + t^2) (vectorised, numpy)."""
    from scipy.special import elliprd

    t2 = t * t
    return (2.0 / 3.0) * (1.0 + t2) * elliprd(0.0, t2, 1.0 + t2)


def build_influence_table():
    """Build the table of the unit strip function h (see the module docstring).

    Returns
    -------
    tab : ndarray of float, shape (ncell + 1, 4)
        Row 0: header ``(m, base, ncell, g_inf)`` (m mantissa bits per octave,
        bit index of the first cell, number of cells, large-t constant);
        rows 1..ncell: cubic Hermite coefficients ``(c0, c1, c2, c3)`` of h in
        the cell's local variable s in [0, 1).

    Notes
    -----
    Vectorised numpy and ``scipy.special.elliprd``; about 3 ms.
    """
    m, e0, e1 = _TAB_M, _TAB_E0, _TAB_E1
    nper = 1 << m
    ncell = (e1 - e0) * nper
    ex = np.repeat(np.arange(e0, e1), nper)
    frac = np.tile(np.arange(nper), e1 - e0) / nper
    tk = np.ldexp(1.0 + frac, ex)        # left cell ends
    dt = np.ldexp(1.0 / nper, ex)        # cell widths in t
    g, wg = np.polynomial.legendre.leggauss(_TAB_NGL)
    tq = tk[:, None] + 0.5 * dt[:, None] * (g[None, :] + 1.0)
    inc = (0.5 * dt[:, None] * wg[None, :] * _h_prime(tq)).sum(axis=1)
    t0 = tk[0]
    h = np.empty(ncell + 1)
    h[0] = 2.0 * t0 * (_LOG4 - math.log(t0))  # small-t limit, error O(t^3 ln t) ~ 1e-17
    h[1:] = h[0] + np.cumsum(inc)
    hp = _h_prime(np.append(tk, math.ldexp(1.0, e1)))
    d0 = hp[:-1] * dt
    d1 = hp[1:] * dt
    h0 = h[:-1]
    h1 = h[1:]
    tab = np.empty((ncell + 1, 4))
    tab[0] = (m, (1023 + e0) << m, ncell, _G_INF)
    tab[1:, 0] = h0
    tab[1:, 1] = d0
    tab[1:, 2] = 3.0 * (h1 - h0) - 2.0 * d0 - d1
    tab[1:, 3] = 2.0 * (h0 - h1) + d0 + d1
    return tab


_TABLE = None


def influence_table():
    """The influence table, built by :func:`build_influence_table` on the first call."""
    global _TABLE
    if _TABLE is None:
        _TABLE = build_influence_table()
    return _TABLE


@njit(cache=True)
def _h_cell(t, shift, base, ncell, mask, scale, ginf, tab):
    """h(t) for t >= 0 from the table (header already unpacked)."""
    bits = _f64_bits(t)
    k = (bits >> shift) - base
    if k < 0:
        if t > 0.0:
            return 2.0 * t * (_LOG4 - math.log(t))
        return 0.0
    if k >= ncell:
        return _HALF_PI * math.log(t) + ginf
    s = (bits & mask) * scale
    k += 1
    return tab[k, 0] + s * (tab[k, 1] + s * (tab[k, 2] + s * tab[k, 3]))


@njit(cache=True)
def unit_strip_function(t, tab):
    """The unit strip function h(t) = int_{-1}^{1} sqrt(1 - s^2) asinh(t/|s|) ds [-].

    A strip of half-length ``xl`` [m] spanning ``c1 <= eta - u0 <= c2`` [m]
    contributes ``xl^2 (h(c2/xl) - h(c1/xl))`` [m^2] to the influence integral.

    Parameters
    ----------
    t : float
        Argument [-], any sign (h is odd).
    tab : ndarray of float
        :func:`influence_table`.

    Returns
    -------
    float
        h(t) [-], relative error below 4e-9.
    """
    shift = 52 - int(tab[0, 0])
    v = _h_cell(abs(t), shift, int(tab[0, 1]), int(tab[0, 2]), (1 << shift) - 1,
                1.0 / (1 << shift), tab[0, 3], tab)
    return -v if t < 0.0 else v


@njit(cache=True)
def influence(u0, n, u, w, xl, tab):
    """Influence integral of the strip pressure shape at (x = 0, u0).

    ``I(u0) = sum_j int int sqrt(xl_j^2 - xi^2) / sqrt(xi^2 + (u0 - eta)^2)
    dxi deta`` over strip j (|xi| <= xl_j, |eta - u_j| <= w_j/2), exact
    reduction to the tabulated unit function (module docstring). The combined
    surface displacement of two identical half-spaces at that point under the
    pressure ``P sqrt(xl_j^2 - x^2)`` is ``2 (1 - nu^2) P I / (pi E)``.

    Parameters
    ----------
    u0 : float
        Lateral coordinate of the evaluation point [m] (any, inside or
        outside the strips).
    n : int
        Number of strips used (the first ``n`` entries of the arrays).
    u, w, xl : ndarray of float
        Strip centres [m], widths [m] (>= 0) and half-lengths [m]
        (<= 0: empty strip, skipped).
    tab : ndarray of float
        :func:`influence_table`.

    Returns
    -------
    float
        I(u0) [m^2].

    References
    ----------
    Johnson, Contact Mechanics (1985), §3.2; Piotrowski & Kik (2008), VSD 46.
    """
    shift = 52 - int(tab[0, 0])
    base = int(tab[0, 1])
    ncell = int(tab[0, 2])
    mask = (1 << shift) - 1
    scale = 1.0 / (1 << shift)
    ginf = tab[0, 3]
    total = 0.0
    for j in range(n):
        L = xl[j]
        if L <= 0.0:
            continue
        iL = 1.0 / L
        c1 = u[j] - 0.5 * w[j] - u0
        c2 = c1 + w[j]
        h1 = _h_cell(abs(c1) * iL, shift, base, ncell, mask, scale, ginf, tab)
        h2 = _h_cell(abs(c2) * iL, shift, base, ncell, mask, scale, ginf, tab)
        if c1 < 0.0:
            h1 = -h1
        if c2 < 0.0:
            h2 = -h2
        total += L * L * (h2 - h1)
    return total


@njit(cache=True)
def influence_all(n, u, w, xl, tab, out):
    """I(u_i) at every strip centre, i = 0..n-1, into ``out[:n]`` [m^2].

    See :func:`influence`; returns nothing, allocates nothing.
    """
    if u.shape[0] < n or w.shape[0] < n or xl.shape[0] < n or out.shape[0] < n:
        raise ValueError("influence_all: an array is shorter than n")
    for i in range(n):
        out[i] = influence(u[i], n, u, w, xl, tab)


@njit(cache=True)
def sun_forces(n, u, w, xl, delta, E, nu, tab, f_out, p0_out):
    """Strip normal forces of Sun et al.'s semi-Hertzian method.

    For each strip i, the pressure ``P_i sqrt(xl_j^2 - x^2)`` on all strips j
    makes the combined displacement at (0, u_i) equal to the rigid
    penetration ``delta_i``::

        P_i = pi E delta_i / (2 (1 - nu^2) I(u_i)),
        f_i = P_i (pi/2) xl_i^2 w_i = pi^2 E delta_i xl_i^2 w_i / (4 (1 - nu^2) I(u_i))

    (curved-patch paper, eq. 8; identical materials of wheel and rail).

    Parameters
    ----------
    n : int
        Number of strips used.
    u, w, xl : ndarray of float
        Strip centres [m], widths [m] and half-lengths [m], as in
        :func:`influence`. All strips with ``xl > 0`` enter every I(u_i);
        pass the strips of one patch only if patches are to be independent.
    delta : ndarray of float
        Rigid penetration at each strip [m]; ``delta_i <= 0`` gives 0.
    E : float
        Young's modulus [Pa] of wheel and rail.
    nu : float
        Poisson's ratio [-].
    tab : ndarray of float
        :func:`influence_table`.
    f_out : ndarray of float
        Length >= n; receives f_i [N] (0 for ``xl_i <= 0`` or ``delta_i <= 0``).
    p0_out : ndarray of float
        Length >= n; receives the peak pressure ``P_i xl_i`` of strip i [Pa]
        (0 where f_i = 0).

    Returns
    -------
    float
        Sum of f_i [N] (a scalar sum; for a curved patch the caller sums the
        vectors f_i n_i).

    Raises
    ------
    ValueError
        If an array is shorter than ``n``.

    References
    ----------
    Sun, Zhai, Guo (2018), VSD 56(12) 1899-1921; "Railway dynamics with
    curved contact patch", eq. 8.
    """
    if (u.shape[0] < n or w.shape[0] < n or xl.shape[0] < n or delta.shape[0] < n
            or f_out.shape[0] < n or p0_out.shape[0] < n):
        raise ValueError("sun_forces: an array is shorter than n")
    k = math.pi * E / (2.0 * (1.0 - nu * nu))
    total = 0.0
    for i in range(n):
        f_out[i] = 0.0
        p0_out[i] = 0.0
        L = xl[i]
        d = delta[i]
        if L <= 0.0 or d <= 0.0:
            continue
        I = influence(u[i], n, u, w, xl, tab)
        if I <= 0.0:
            continue
        P = k * d / I
        p0_out[i] = P * L
        f = P * _HALF_PI * L * L * w[i]
        f_out[i] = f
        total += f
    return total


@njit(cache=True)
def sun_forces_flat(n, A, ou, ow, oxl, od, of, op, osc, E, nu, tab):
    """:func:`sun_forces` on arrays stored in one buffer, with the per-strip terms of the
    influence sums computed once.

    The strips' u, w, xl and delta are ``A[ou + j]``, ``A[ow + j]``, ``A[oxl + j]``,
    ``A[od + j]`` (j < n); f_i and the peak pressures go to ``A[of + i]`` and ``A[op + i]``;
    ``A[osc:osc + 4 n]`` is scratch. Returns the sum of f_i, as :func:`sun_forces`.

    The same arithmetic as :func:`sun_forces`, so the same results to the last bit: each
    strip's left edge ``u_j - w_j/2``, ``1/xl_j`` and ``xl_j^2`` are evaluated once instead of
    once per evaluation point, the empty strips (``xl <= 0``) are dropped from the sums
    (their order kept), and the sum over the strips reads the table only; a point that needs
    the limits outside the table (t < 2^-20 or t >= 2^20, rare) is summed again as
    :func:`influence` does. One buffer and offsets rather than array views: the views'
    reference counting would cost more than the small loops here.
    """
    if n < 0 or A.shape[0] < max(ou, ow, oxl, od, of, op) + n or A.shape[0] < osc + 4 * n:
        raise ValueError("sun_forces_flat: the buffer is shorter than the arrays")
    shift = 52 - int(tab[0, 0])
    base = int(tab[0, 1])
    ncell = int(tab[0, 2])
    mask = (1 << shift) - 1
    scale = 1.0 / (1 << shift)
    ginf = tab[0, 3]
    # packed strip terms (left edge, width, 1/xl, xl^2) of the non-empty strips, in order
    m = 0
    for j in range(n):
        L = A[oxl + j]
        if L <= 0.0:
            continue
        q = osc + 4 * m
        A[q] = A[ou + j] - 0.5 * A[ow + j]
        A[q + 1] = A[ow + j]
        A[q + 2] = 1.0 / L
        A[q + 3] = L * L
        m += 1
    k = math.pi * E / (2.0 * (1.0 - nu * nu))
    tf = tab.reshape(tab.size)  # row r of the table at 4 r
    uncell = np.uint64(ncell)
    zero = np.uint64(0)
    one = np.uint64(1)
    two = np.uint64(2)
    three = np.uint64(3)
    four = np.uint64(4)
    total = 0.0
    for i in range(n):
        A[of + i] = 0.0
        A[op + i] = 0.0
        L = A[oxl + i]
        d = A[od + i]
        if L <= 0.0 or d <= 0.0:
            continue
        u0 = A[ou + i]
        I = 0.0
        inside = True
        # unsigned indices: no negative-index wraparound code in the loop
        q = np.uint64(osc)
        for j in range(m):
            c1 = A[q] - u0
            c2 = c1 + A[q + one]
            iL = A[q + two]
            # h is odd: a strip right of u0 (c1 >= 0) adds l2 (h(c2/xl) - h(c1/xl)), one left of
            # it (c2 < 0) l2 (h(|c1|/xl) - h(|c2|/xl)) and the strip around it
            # l2 (h(c2/xl) + h(|c1|/xl)): the same floating-point values as the sign flips of
            # influence() (-a - -b is b - a exactly); -0.0 and NaN fall outside the table
            if c1 >= 0.0:
                t1 = c1 * iL
                t2 = c2 * iL
            elif c2 < 0.0:
                t1 = -c1 * iL
                t2 = -c2 * iL
            else:
                t1 = -c1 * iL
                t2 = c2 * iL
            b1 = _f64_bits(t1)
            b2 = _f64_bits(t2)
            k1 = np.uint64((b1 >> shift) - base)  # below the table (or negative): a huge value
            k2 = np.uint64((b2 >> shift) - base)
            if k1 >= uncell or k2 >= uncell:
                inside = False
                k1 = zero
                k2 = zero
            s1 = (b1 & mask) * scale
            s2 = (b2 & mask) * scale
            k1 = four * (k1 + one)
            k2 = four * (k2 + one)
            h1 = tf[k1] + s1 * (tf[k1 + one] + s1 * (tf[k1 + two] + s1 * tf[k1 + three]))
            h2 = tf[k2] + s2 * (tf[k2 + one] + s2 * (tf[k2 + two] + s2 * tf[k2 + three]))
            if c1 >= 0.0:
                I += A[q + three] * (h2 - h1)
            elif c2 < 0.0:
                I += A[q + three] * (h1 - h2)
            else:
                I += A[q + three] * (h2 + h1)
            q += four
        if not inside:
            # influence(u0, ...) term by term
            I = 0.0
            for j in range(n):
                Lj = A[oxl + j]
                if Lj <= 0.0:
                    continue
                iL = 1.0 / Lj
                c1 = A[ou + j] - 0.5 * A[ow + j] - u0
                c2 = c1 + A[ow + j]
                h1 = _h_cell(abs(c1) * iL, shift, base, ncell, mask, scale, ginf, tab)
                h2 = _h_cell(abs(c2) * iL, shift, base, ncell, mask, scale, ginf, tab)
                if c1 < 0.0:
                    h1 = -h1
                if c2 < 0.0:
                    h2 = -h2
                I += Lj * Lj * (h2 - h1)
        if I <= 0.0:
            continue
        P = k * d / I
        A[op + i] = P * L
        f = P * _HALF_PI * L * L * A[ow + i]
        A[of + i] = f
        total += f
    return total


@njit(cache=True)
def kp_force(n, u, w, xl, u0, delta0, E, nu, tab):
    """Kik-Piotrowski normal force of a strip patch.

    ``N = pi E delta0 / (2 (1 - nu^2)) V / I(u0)`` with the pressure-shape
    volume ``V = sum_j (pi/2) xl_j^2 w_j``: the pressure ``P sqrt(xl_j^2 - x^2)``
    whose combined displacement at the point of maximum penetration equals
    ``delta0``.

    Parameters
    ----------
    n : int
        Number of strips used.
    u, w, xl : ndarray of float
        Strip centres [m], widths [m] and half-lengths [m], as in :func:`influence`.
    u0 : float
        Lateral coordinate of the point of maximum penetration [m].
    delta0 : float
        Penetration there [m] (the one the displacement is matched to);
        ``<= 0`` gives (0, 0).
    E : float
        Young's modulus [Pa] of wheel and rail.
    nu : float
        Poisson's ratio [-].
    tab : ndarray of float
        :func:`influence_table`.

    Returns
    -------
    N : float
        Normal force [N].
    P : float
        Pressure shape factor ``pi E delta0 / (2 (1 - nu^2) I(u0))`` [Pa/m]:
        the peak pressure of strip j is ``P xl_j``.

    References
    ----------
    Piotrowski & Kik (2008), VSD 46(1-2) 27-48; Kik & Piotrowski (1996).
    """
    if u.shape[0] < n or w.shape[0] < n or xl.shape[0] < n:
        raise ValueError("kp_force: an array is shorter than n")
    if delta0 <= 0.0:
        return 0.0, 0.0
    V = 0.0
    for j in range(n):
        if xl[j] > 0.0:
            V += _HALF_PI * xl[j] * xl[j] * w[j]
    I = influence(u0, n, u, w, xl, tab)
    if V <= 0.0 or I <= 0.0:
        return 0.0, 0.0
    P = math.pi * E * delta0 / (2.0 * (1.0 - nu * nu) * I)
    return P * V, P
