"""Kalker's FASTSIM: the simplified theory of rolling contact on a strip grid.

Kalker, J.J. (1982) "A fast algorithm for the simplified theory of rolling
contact", Vehicle System Dynamics 11(1), 1-13.

Conventions (:mod:`railsim.frames`): x along ``t1`` (rolling direction; the
material enters the patch at the leading edge x = +a(y) and leaves it at
x = -a(y)), y along ``t2``; creepages wheel minus rail; tractions, forces and
the spin moment (about ``n`` at the patch centre) act ON THE WHEEL.

Simplified theory. The elastic displacement difference is ``u = -L p`` with
one flexibility per creepage (Kalker 1982)::

    L1 = 8 a / (3 C11 G),  L2 = 8 a / (3 C22 G),  L3 = pi a sqrt(a/b) / (4 G C23)

chosen so that the adhesion (small creepage) solution reproduces Kalker's
linear Fx, Fy (incl. the spin part -G a b sqrt(ab) C23 phi). Marching along a
strip from the leading edge, the elastic traction grows by::

    dp_x/dx = (xi / L1 - phi y / L3),    dp_y/dx = (eta / L2 + phi x / L3)

(p = 0 at x = +a(y); x decreasing). Where |p| exceeds the traction bound
mu p_n(x, y) it is scaled back onto the bound (the slip direction is taken
as that of p, as in Kalker's FASTSIM). Consequence of the three
flexibilities: at full sliding the force points along -(C11 xi, C22 eta),
not exactly along -(xi, eta) (identical for pure xi or pure eta, and for
C11 = C22).

Discretisation used here
    * ``ny`` strips of equal width 2b/ny, evaluated at the strip midpoints y_j,
      half-length a_j = a sqrt(1 - y_j^2 / b^2);
    * ``nx`` cells of length dx = 2 a_j / nx per strip; the state carried is
      the cell *average* of the elastic traction, which the recursion above
      gives exactly (the spin term is quadratic in x; its cell average
      x_i^2 + dx^2/12 is used), so in the linear limit the x integration is
      exact and the only discretisation error is the midpoint rule in y.
      For xi and eta this error is exactly +1/(2 ny^2) relative (the strip
      integrand a_j^2 is quadratic in y); for the spin force (integrand
      a_j^3 ~ (1 - y^2/b^2)^1.5) it is O(ny^-2.5) and smaller;
    * the bound mu p_n is evaluated at the cell midpoints (x_i, y_j), with
      p_n either Kalker's parabolic pressure of FASTSIM,
      ``2 N / (pi a b) (1 - x^2/a^2 - y^2/b^2)``, or the Hertzian (elliptic)
      pressure ``3 N / (2 pi a b) sqrt(1 - x^2/a^2 - y^2/b^2)``
      (``elliptic_bound=True``). At full sliding |F| tends to mu N as the grid
      is refined (midpoint-rule error O(n^-2) for the parabolic bound,
      O(n^-1.5) for the elliptic one with its square-root edge).

No arrays are allocated; :func:`fastsim_field` writes the traction field into
caller-provided arrays for post-processing (wear, plots).
"""

from __future__ import annotations

import numpy as np
from numba import njit


@njit(cache=True)
def fastsim_flexibilities(a, b, G, C11, C22, C23):
    """Kalker's flexibilities L1, L2, L3 [m/Pa] (Kalker 1982, eq. for the
    simplified theory fitted to the linear theory)."""
    l1 = 8.0 * a / (3.0 * C11 * G)
    l2 = 8.0 * a / (3.0 * C22 * G)
    l3 = np.pi * a * np.sqrt(a / b) / (4.0 * G * C23)
    return l1, l2, l3


@njit(cache=True)
def _fastsim_core(a, b, G, C11, C22, C23, mu, N, xi, eta, phi, nx, ny,
                  elliptic_bound, px_out, py_out, slip_out):
    # px_out is None (fastsim) or an array (fastsim_field); numba prunes the
    # ``is not None`` branches at compile time, so fastsim allocates nothing.
    if N <= 0.0 or a <= 0.0 or b <= 0.0 or nx < 1 or ny < 1:
        if px_out is not None:
            for j in range(ny):
                for i in range(nx):
                    px_out[j, i] = 0.0
                    py_out[j, i] = 0.0
                    slip_out[j, i] = False
        return 0.0, 0.0, 0.0
    l1, l2, l3 = fastsim_flexibilities(a, b, G, C11, C22, C23)
    kx = xi / l1          # [Pa/m] traction gradient from xi
    ky = eta / l2         # from eta
    ks = phi / l3         # [Pa/m^2] spin: -ks*y for p_x, +ks*x for p_y
    if elliptic_bound:
        p0 = 1.5 * N / (np.pi * a * b)
    else:
        p0 = 2.0 * N / (np.pi * a * b)
    dy = 2.0 * b / ny
    fx = 0.0
    fy = 0.0
    mz = 0.0
    inv_a2 = 1.0 / (a * a)
    for j in range(ny):
        y = -b + (j + 0.5) * dy
        eta2 = y * y / (b * b)
        aj = a * np.sqrt(1.0 - eta2)
        dx = 2.0 * aj / nx
        dx2_12 = dx * dx / 12.0
        gx = -(kx - ks * y)   # d(p_x)/d(-x) on the wheel: p = -u/L, u accumulates slip
        # cell 0: average over [aj - dx, aj] of p(x) = -[(kx - ks y)(aj - x) + ... ]
        x = aj - 0.5 * dx
        px = gx * 0.5 * dx
        py = -(ky * 0.5 * dx + 0.5 * ks * (aj * aj - x * x - dx2_12))
        sfx = 0.0
        sfy = 0.0
        smz = 0.0
        for i in range(nx):
            if i > 0:
                xprev = x
                x = xprev - dx
                px = px + gx * dx
                py = py - (ky * dx + 0.5 * ks * (xprev * xprev - x * x))
            q = 1.0 - eta2 - x * x * inv_a2
            if q < 0.0:
                q = 0.0
            if elliptic_bound:
                bound = mu * p0 * np.sqrt(q)
            else:
                bound = mu * p0 * q
            pabs2 = px * px + py * py
            slipping = False
            if pabs2 > bound * bound:
                pabs = np.sqrt(pabs2)
                f = bound / pabs
                px *= f
                py *= f
                slipping = True
            if px_out is not None:
                px_out[j, i] = px
                py_out[j, i] = py
                slip_out[j, i] = slipping
            sfx += px
            sfy += py
            smz += x * py - y * px
        fx += sfx * dx
        fy += sfy * dx
        mz += smz * dx
    return fx * dy, fy * dy, mz * dy


@njit(cache=True)
def fastsim(a, b, G, C11, C22, C23, mu, N, xi, eta, phi, nx, ny, elliptic_bound):
    """Creep forces and spin moment by FASTSIM (Kalker 1982).

    Parameters
    ----------
    a, b : float
        Semi-axes of the contact ellipse [m], a along the rolling direction.
    G : float
        Combined shear modulus [Pa].
    C11, C22, C23 : float
        Kalker's creepage coefficients [-] (:func:`railsim.contact.kalker.kalker_coeffs`).
    mu : float
        Coefficient of friction [-].
    N : float
        Normal force [N] (<= 0 gives zero forces).
    xi, eta : float
        Longitudinal and lateral creepage [-].
    phi : float
        Spin creepage [1/m].
    nx, ny : int
        Cells per strip and number of strips (20 x 20 is the usual choice).
    elliptic_bound : bool
        False: Kalker's parabolic traction bound (original FASTSIM); True:
        Hertzian (elliptic) pressure as the bound.

    Returns
    -------
    (Fx, Fy, Mz) : tuple of float
        Forces on the wheel along t1, t2 [N] and spin moment about n at the
        patch centre [N m].
    """
    return _fastsim_core(a, b, G, C11, C22, C23, mu, N, xi, eta, phi, nx, ny,
                         elliptic_bound, None, None, None)


@njit(cache=True)
def fastsim_field(a, b, G, C11, C22, C23, mu, N, xi, eta, phi, elliptic_bound,
                  px, py, slip):
    """FASTSIM with the traction field written into preallocated arrays.

    Same as :func:`fastsim`, with the grid taken from the shape of ``px``:
    ``px``, ``py`` (float, shape (ny, nx)) receive the cell-average tractions on
    the wheel [Pa], ``slip`` (bool, same shape) whether the cell slides. Strip
    ``j`` lies at y_j = -b + (j + 0.5) 2b/ny, cell ``i`` at
    x_i = a_j - (i + 0.5) 2 a_j / nx (i = 0 at the leading edge).

    Returns
    -------
    (Fx, Fy, Mz) : tuple of float
        As :func:`fastsim`.
    """
    ny, nx = px.shape
    return _fastsim_core(a, b, G, C11, C22, C23, mu, N, xi, eta, phi, nx, ny,
                         elliptic_bound, px, py, slip)


@njit(cache=True)
def fastsim_strips(n, y, w, xl, p0, xi, eta, phi, dxi, L1, L2, L3, mu, nx,
                   fx_out, fy_out):
    """FASTSIM on a non-elliptic contact patch given as lateral strips.

    The simplified theory of :func:`fastsim` (Kalker 1982) on a patch made of
    ``n`` independent strips, as in the semi-Hertzian (strip) contact models
    of Kik & Piotrowski and Sun et al. Strip ``j`` lies at lateral position
    ``y[j]`` relative to the reference point (where the creepages are given
    and about which ``Mz`` is taken), is ``w[j]`` wide, runs from the leading
    edge x = +xl_j to the trailing edge x = -xl_j (centred at x = 0) and
    carries the semi-elliptic pressure::

        p_n(x) = p0_j sqrt(1 - x^2 / xl_j^2),   N_j = (pi / 2) p0_j xl_j w_j

    Marching from the leading edge, the elastic traction grows as in
    :func:`fastsim`::

        dp_x/d(-x) = -((xi + dxi_j) / L1 - phi y_j / L3)
        dp_y/d(-x) = -(eta / L2 + phi x / L3)

    and is scaled back onto the bound mu p_n(x_i) where it exceeds it. The
    discretisation is that of :func:`fastsim` (``nx`` cells of length
    2 xl_j / nx, cell-average tractions, exact x integration in the linear
    limit, bound and moment arm at the cell midpoints); with the strips of a
    Hertz ellipse (``xl_j = a sqrt(1 - y_j^2/b^2)``,
    ``p0_j = 3 N / (2 pi a b) sqrt(1 - y_j^2/b^2)``, ``dxi = 0``) and its
    flexibilities it reproduces ``fastsim(..., elliptic_bound=True)`` to
    rounding. In the linear (adhesion) limit strip ``j`` gives exactly::

        Fx_j = -2 w_j xl_j^2 ((xi + dxi_j) / L1 - phi y_j / L3)
        Fy_j = -2 w_j xl_j^2 eta / L2 - (2/3) w_j xl_j^3 phi / L3

    and at full sliding |F| tends to mu sum_j N_j (midpoint rule of the
    square-root pressure in x, error O(nx^-1.5)).

    Parameters
    ----------
    n : int
        Number of strips used (the first ``n`` entries of the arrays).
    y : ndarray of float
        Lateral strip positions [m] along t2, relative to the reference point.
    w : ndarray of float
        Strip widths [m].
    xl : ndarray of float
        Strip half-lengths [m] along t1 (0: empty strip).
    p0 : ndarray of float
        Peak normal pressure of each strip [Pa] (0: empty strip).
    xi, eta : float
        Longitudinal and lateral creepage of the patch [-] (wheel minus rail).
    phi : float
        Spin creepage [1/m].
    dxi : ndarray of float
        Extra longitudinal creepage of each strip [-] (its own longitudinal
        creepage minus ``xi``, e.g. from the variation of the rolling radius
        across the patch); zeros for a flat patch, where the spin enters
        through -phi y_j / L3 alone. Uses the flexibility ``L1``.
    L1, L2, L3 : float
        Flexibilities [m/Pa] for xi (and dxi), eta and spin, e.g. from
        :func:`fastsim_flexibilities` of an equivalent ellipse. Must be > 0.
    mu : float
        Coefficient of friction [-].
    nx : int
        Cells per strip (10-20 is usual).
    fx_out, fy_out : ndarray of float
        Length >= ``n``; receive each strip's force on the wheel [N] along t1
        and t2 (0 for empty strips).

    Returns
    -------
    (Fx, Fy, Mz) : tuple of float
        Forces on the wheel along t1, t2 [N] and spin moment about n through
        the reference point, sum (x p_y - y p_x) dA [N m].

    Raises
    ------
    ValueError
        If an array is shorter than ``n``.

    References
    ----------
    Kalker, J.J. (1982) A fast algorithm for the simplified theory of rolling
    contact, Vehicle System Dynamics 11(1), 1-13.
    Kik, W., Piotrowski, J. (1996) A fast, approximate method to calculate
    normal load at contact between wheel and rail and creep forces during
    rolling, 2nd Mini Conference on Contact Mechanics and Wear of Rail/Wheel
    Systems, Budapest, 52-61; Piotrowski, J., Kik, W. (2008) A simplified
    model of wheel/rail contact mechanics for non-Hertzian problems and its
    application in rail vehicle dynamic simulations, Vehicle System Dynamics
    46(1-2), 27-48.
    Sun, Y., Zhai, W., Guo, Y. (2018) A robust non-Hertzian contact method
    for wheel-rail normal contact analysis, Vehicle System Dynamics 56(12),
    1899-1921.
    """
    if (y.shape[0] < n or w.shape[0] < n or xl.shape[0] < n or p0.shape[0] < n
            or dxi.shape[0] < n or fx_out.shape[0] < n or fy_out.shape[0] < n):
        raise ValueError("fastsim_strips: an array is shorter than n")
    ky = eta / L2          # [Pa/m]
    ks = phi / L3          # [Pa/m^2]: -ks*y for p_x, +ks*x for p_y
    fx = 0.0
    fy = 0.0
    mz = 0.0
    for j in range(n):
        aj = xl[j]
        wj = w[j]
        pj = p0[j]
        if nx < 1 or aj <= 0.0 or pj <= 0.0 or wj <= 0.0:
            fx_out[j] = 0.0
            fy_out[j] = 0.0
            continue
        yj = y[j]
        kx = (xi + dxi[j]) / L1
        dx = 2.0 * aj / nx
        dx2_12 = dx * dx / 12.0
        inv_a2 = 1.0 / (aj * aj)
        mp = mu * pj
        gx = -(kx - ks * yj)
        x = aj - 0.5 * dx
        px = gx * 0.5 * dx
        py = -(ky * 0.5 * dx + 0.5 * ks * (aj * aj - x * x - dx2_12))
        sfx = 0.0
        sfy = 0.0
        smz = 0.0
        for i in range(nx):
            if i > 0:
                xprev = x
                x = xprev - dx
                px = px + gx * dx
                py = py - (ky * dx + 0.5 * ks * (xprev * xprev - x * x))
            q = 1.0 - x * x * inv_a2
            if q < 0.0:
                q = 0.0
            bound = mp * np.sqrt(q)
            pabs2 = px * px + py * py
            if pabs2 > bound * bound:
                f = bound / np.sqrt(pabs2)
                px *= f
                py *= f
            sfx += px
            sfy += py
            smz += x * py - yj * px
        da = dx * wj
        fxj = sfx * da
        fyj = sfy * da
        fx_out[j] = fxj
        fy_out[j] = fyj
        fx += fxj
        fy += fyj
        mz += smz * da
    return fx, fy, mz
