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

(p = 0 at x = +a(y); x decreasing). Where the traction would exceed the
bound mu p_n(x, y) the cell slides.

Sliding cells (Coulomb's law in the cell)
    Cell i of a strip (length h: dx, dx/2 for the leading cell) starts from
    the trial t = p_{i-1} + dp, dp the increment of the march above. With
    u = -D p, D = diag(L1, L2), the slip (wheel minus rail) over the cell is
    s h = D (p - t): zero in adhesion (p = t), the rigid slip times h at full
    sliding. Coulomb's law, p = -mu p_n s / |s| where |t| > mu p_n, makes p
    the closest point of the disc |p| <= mu p_n to t in the compliance metric
    D (the return mapping of anisotropic elastoplasticity)::

        p_k = t_k / (1 + kappa / L_k),   |p| = mu p_n,   kappa > 0

    a scalar equation for kappa, solved by Newton (:func:`_project`; monotone
    from a closed-form start, 2 steps in practice, direction exact to
    ~1e-12 rad). Kalker's
    FASTSIM instead scales t back onto the bound (p = mu p_n t / |t|), which
    is this solution only for L1 = L2 (then used as is); for C11 != C22 its
    slip D (p - t) is not parallel to p and at full sliding the force pointed
    along -(C11 xi, C22 eta): for xi = eta, nu = 0.28 that is 5.98, 3.76,
    1.31 deg off -(xi, eta) at a/b = 0.5, 1, 2.

    Spin. The three-flexibility increment weights the spin part of the rigid
    slip by L1/L3 and L2/L3 (1.2 to 1.5): right for the linear spin
    coefficients, but at full sliding the slip must be the true rigid slip
    w = (xi - phi y, eta + phi x), taken at the cell midpoint (the
    increment's spin term belongs to the cell's leading boundary, half a cell
    upstream). A sliding cell therefore projects the blend t + theta (v - t),
    v = p_{i-1} - D^-1 w h the trial with the true kinematics, with the
    sliding share of the increment theta = (|t| - mu p_n) / |dp| clipped to
    [0, 1] (:func:`_cell`): 0 at the onset of slip, so the tractions and
    forces stay continuous in the creepages (switching to v at the onset made
    the forces jump, by up to 32 N in a 20 x 20 sweep at phi = 10), 1 at full
    sliding. Without spin v = t.

    Checks (tests/contact/test_fastsim*.py) against the Coulomb full-slip
    integral -mu int p_n w/|w| dA: at xi = eta = 0.05 (a/b = 0.5, 1, 2, 20 x 20)
    the direction error is 0.031, 0.041, 0.028 deg with the parabolic bound,
    0.039, 0.048, 0.031 deg with the elliptic one (scaled-back trial: 5.98,
    3.76, 1.31 deg); with spin, at (xi, eta, phi) = (0.2, 0.2, 4), 0.020,
    0.035, 0.058 deg and Mz within 1.2 % (scaled-back trial: 5.6, 3.5, 1.1 deg,
    Mz +18 to +28 %). The rest is the elastic part of the slip (the traction
    turns along the strip) and falls as 1/creepage (0.07 to 0.22 deg at
    (0.05, 0.05, 1), 0.005 to 0.015 deg at (0.8, 0.8, 16)). The adhesion
    march is unchanged, so the linear limit is exactly Kalker's as before.
    Against the scaled-back trial the forces change most at full sliding (by
    the turn of the direction, up to 0.10 mu N at a/b = 0.5); in partial slip
    (20 x 20, |(xi, eta)| <= 1e-3) by up to 0.6 % of mu N without spin and,
    with spin of 0.5 to 2 1/m, up to 5 % (a/b = 0.5) and 1.4 % (a/b = 2) of
    mu N, about half of it from the projection, half from the spin blend.
    Cost of the exact sliding cells, measured per call
    against the scaled-back trial: 1.5-1.9x (no spin, partial slip), ~3x
    (mid creepage with spin) to 3.6x (full sliding with spin) for
    :func:`fastsim` at 10 x 10 and 20 x 20, 2.7-4.8x for
    :func:`fastsim_strips` (20 strips x 10 cells); each sliding cell costs
    ~4 divisions and 2 square roots in the strip's serial dependency chain
    instead of 1 and 1, partly hidden by marching two strips per loop.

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
      O(n^-1.5) for the elliptic one with its square-root edge);
    * strips j and ny-1-j (y -> -y) have the same cells and bound: without
      spin their tractions are equal and one of them is marched; with spin
      both are marched in the same loop.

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


#: Newton on the sliding cell's equation stops when | |q|^2 - 1 | <= this
#: (two steps after the closed-form start for |L1/L2 - 1| up to ~0.6).
_NEWTON_TOL = 2e-12
#: Iteration cap of that Newton. Its iterates increase monotonically towards
#: the root and the result is put exactly on the bound, so a capped iterate
#: would still be a traction on the bound, between the scaled-back trial and
#: the solution.
_NEWTON_MAXIT = 30


@njit(cache=True, error_model="numpy")
def _ratios(l1, l2):
    """r_k = max(L1, L2) / L_k >= 1, the flexibility ratios of :func:`_project`."""
    if l1 >= l2:
        return 1.0, l1 / l2
    return l2 / l1, 1.0


@njit(cache=True, error_model="numpy")
def _project(tx, ty, tabs, bound, r1, r2):
    """Closest point of the disc |p| <= bound to the trial traction t
    (|t| = tabs > bound > 0) in the compliance metric D = diag(L1, L2): the p
    with |p| = bound and D (t - p) = kappa p, kappa > 0, i.e.::

        p_k = t_k / P_k,   P_k = 1 + nu r_k,   W = (t_x P_2)^2 + (t_y P_1)^2 = (bound P_1 P_2)^2

    (nu = kappa / max(L1, L2) >= 0, r_k from :func:`_ratios`). With
    q_k = t_k / (bound P_k), 1/|q(nu)| is concave and increasing in nu
    (linear for r1 = r2), so Newton on 1/|q| - 1 started left of the root
    increases monotonically to it. The start is one exact Newton step from
    nu = 0; the iteration uses the step
    (W - Q) W / (U bound ((t_x P_2)^2 r_1 P_2 + (t_y P_1)^2 r_2 P_1)),
    Q = (bound P_1 P_2)^2, which is Newton's with sqrt(W) + sqrt(Q) replaced
    by U = (W + 3 Q) / (2 sqrt(Q)) >= sqrt(W) + sqrt(Q): no square root, never
    longer than Newton's step (so no overshoot) and quadratically convergent.
    p = bound (t_x P_2, t_y P_1) / sqrt(W) is exactly on the bound. r1 = r2,
    or a trial along an axis, gives the scaled-back trial (Kalker's FASTSIM)
    directly.
    """
    if r1 == r2 or tx == 0.0 or ty == 0.0:
        f = bound / tabs
        return tx * f, ty * f
    x2 = tx * tx
    y2 = ty * ty
    nu = (tabs - bound) * (x2 + y2) / (bound * (x2 * r1 + y2 * r2))
    p1 = 1.0
    p2 = 1.0
    w = x2 + y2
    for _ in range(_NEWTON_MAXIT):
        p1 = 1.0 + nu * r1
        p2 = 1.0 + nu * r2
        a2 = x2 * p2 * p2
        b2 = y2 * p1 * p1
        w = a2 + b2
        bp = bound * p1 * p2
        qq = bp * bp
        dw = w - qq
        if abs(dw) <= _NEWTON_TOL * qq:
            break
        nu += 2.0 * bp * dw * w / ((w + 3.0 * qq) * bound * (a2 * r1 * p2 + b2 * r2 * p1))
    f = bound / np.sqrt(w)
    return tx * p2 * f, ty * p1 * f


@njit(cache=True, error_model="numpy")
def _cell(px, py, dpx, dpy, wx, wy, bound, spin, r1, r2):
    """One cell of the march: returns its traction and whether it slides.

    (px, py): traction of the previous cell (0 before the leading edge);
    (dpx, dpy): increment of the simplified theory over the cell (three
    flexibilities), so t = p + dp is the trial; (wx, wy): the rigid slip of
    the cell midpoint (true kinematics) over L1, L2 times the cell's length,
    so v = p - w is the trial of a cell with that slip (v = t without spin).

    |t| <= bound: the cell adheres, p = t. Otherwise it slides: with spin, t is
    first blended towards v by the sliding share of the increment,
    theta = (|t| - bound) / |dp| clipped to [0, 1] (0 at the onset of slip,
    so the traction is continuous there; -> 1 at full sliding), and the
    (blended) trial is projected onto the bound by :func:`_project`.
    """
    tx = px + dpx
    ty = py + dpy
    t2 = tx * tx + ty * ty
    if t2 <= bound * bound:
        return tx, ty, False
    if bound <= 0.0:
        return 0.0, 0.0, True
    tabs = np.sqrt(t2)
    if spin:
        dn = np.sqrt(dpx * dpx + dpy * dpy)
        idn = 1.0 / dn        # off the cell-to-cell dependency chain; inf if dn = 0 (then unused)
        excess = tabs - bound
        if excess >= dn:
            th = 1.0
        else:
            th = excess * idn
        tx = tx + th * ((px - wx) - tx)
        ty = ty + th * ((py - wy) - ty)
        t2 = tx * tx + ty * ty
        if t2 <= bound * bound:
            return tx, ty, True
        tabs = np.sqrt(t2)
    px, py = _project(tx, ty, tabs, bound, r1, r2)
    return px, py, True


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
    r1, r2 = _ratios(l1, l2)
    spin = phi != 0.0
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
    # strips j and jm = ny-1-j (y -> -y) share a_j, the cells and the bound;
    # without spin their tractions are the same and strip j is marched once,
    # with spin both are marched in the same loop (two independent chains)
    for j in range((ny + 1) // 2):
        jm = ny - 1 - j
        mirror = jm != j
        two = spin and mirror
        y = -b + (j + 0.5) * dy
        eta2 = y * y / (b * b)
        aj = a * np.sqrt(1.0 - eta2)
        dx = 2.0 * aj / nx
        dx2_12 = dx * dx / 12.0
        gx = -(kx - ks * y)   # d(p_x)/d(-x) on the wheel: p = -u/L, u accumulates slip
        gxm = -(kx + ks * y)
        wkx = (xi - phi * y) / l1     # rigid slip (true kinematics) over L1
        wkxm = (xi + phi * y) / l1
        px = 0.0
        py = 0.0
        qx = 0.0
        qy = 0.0
        x = aj
        sfx = 0.0
        sfy = 0.0
        sxp = 0.0     # sum of x p_y (Mz = sum (x p_y - y p_x) dA, y constant on a strip)
        sgx = 0.0
        sgy = 0.0
        sxq = 0.0
        for i in range(nx):
            if i == 0:
                # cell 0: average over [aj - dx, aj] of p(x) = -[(kx - ks y)(aj - x) + ...]
                x = aj - 0.5 * dx
                h = 0.5 * dx
                dpy = -(ky * h + 0.5 * ks * (aj * aj - x * x - dx2_12))
            else:
                xprev = x
                x = xprev - dx
                h = dx
                dpy = -(ky * dx + 0.5 * ks * (xprev * xprev - x * x))
            q = 1.0 - eta2 - x * x * inv_a2
            if q < 0.0:
                q = 0.0
            if elliptic_bound:
                bound = mu * p0 * np.sqrt(q)
            else:
                bound = mu * p0 * q
            wy = (eta + phi * x) / l2 * h
            px, py, sl = _cell(px, py, gx * h, dpy, wkx * h, wy, bound, spin, r1, r2)
            sfx += px
            sfy += py
            sxp += x * py
            if two:
                qx, qy, slm = _cell(qx, qy, gxm * h, dpy, wkxm * h, wy, bound, spin, r1, r2)
                sgx += qx
                sgy += qy
                sxq += x * qy
            else:
                slm = sl
            if px_out is not None:
                px_out[j, i] = px
                py_out[j, i] = py
                slip_out[j, i] = sl
                if two:
                    px_out[jm, i] = qx
                    py_out[jm, i] = qy
                    slip_out[jm, i] = slm
                elif mirror:
                    px_out[jm, i] = px
                    py_out[jm, i] = py
                    slip_out[jm, i] = sl
        if two:
            fx += (sfx + sgx) * dx
            fy += (sfy + sgy) * dx
            mz += ((sxp - y * sfx) + (sxq + y * sgx)) * dx
        elif mirror:
            fx += 2.0 * sfx * dx
            fy += 2.0 * sfy * dx
            mz += 2.0 * sxp * dx
        else:
            fx += sfx * dx
            fy += sfy * dx
            mz += (sxp - y * sfx) * dx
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
def _march_strips(ja, jb, y, w, xl, p0, xi, eta, phi, dxi, L1, L2, L3, mu, nx):
    """March non-empty strip ``ja`` and, if ``jb >= 0``, strip ``jb`` (same
    nx) of :func:`fastsim_strips` in one loop; returns (Fx, Fy, Mz) of each
    ((0, 0, 0) for ``jb < 0``)."""
    two = jb >= 0
    if not two:
        jb = ja
    ky = eta / L2          # [Pa/m]
    ks = phi / L3          # [Pa/m^2]: -ks*y for p_x, +ks*x for p_y
    r1, r2 = _ratios(L1, L2)
    spin = phi != 0.0
    aa = xl[ja]
    ab = xl[jb]
    ya = y[ja]
    yb = y[jb]
    xia = xi + dxi[ja]
    xib = xi + dxi[jb]
    gxa = -(xia / L1 - ks * ya)
    gxb = -(xib / L1 - ks * yb)
    wka = (xia - phi * ya) / L1   # rigid slip of the strip (true kinematics) over L1
    wkb = (xib - phi * yb) / L1
    dxa = 2.0 * aa / nx
    dxb = 2.0 * ab / nx
    d12a = dxa * dxa / 12.0
    d12b = dxb * dxb / 12.0
    ia2 = 1.0 / (aa * aa)
    ib2 = 1.0 / (ab * ab)
    mpa = mu * p0[ja]
    mpb = mu * p0[jb]
    pax = 0.0
    pay = 0.0
    pbx = 0.0
    pby = 0.0
    xa = aa
    xb = ab
    sax = 0.0
    say = 0.0
    saz = 0.0
    sbx = 0.0
    sby = 0.0
    sbz = 0.0
    for i in range(nx):
        if i == 0:
            xa = aa - 0.5 * dxa
            ha = 0.5 * dxa
            dya = -(ky * ha + 0.5 * ks * (aa * aa - xa * xa - d12a))
        else:
            xprev = xa
            xa = xprev - dxa
            ha = dxa
            dya = -(ky * dxa + 0.5 * ks * (xprev * xprev - xa * xa))
        qa = 1.0 - xa * xa * ia2
        if qa < 0.0:
            qa = 0.0
        pax, pay, _ = _cell(pax, pay, gxa * ha, dya, wka * ha, (eta + phi * xa) / L2 * ha,
                            mpa * np.sqrt(qa), spin, r1, r2)
        sax += pax
        say += pay
        saz += xa * pay - ya * pax
        if two:
            if i == 0:
                xb = ab - 0.5 * dxb
                hb = 0.5 * dxb
                dyb = -(ky * hb + 0.5 * ks * (ab * ab - xb * xb - d12b))
            else:
                xprev = xb
                xb = xprev - dxb
                hb = dxb
                dyb = -(ky * dxb + 0.5 * ks * (xprev * xprev - xb * xb))
            qb = 1.0 - xb * xb * ib2
            if qb < 0.0:
                qb = 0.0
            pbx, pby, _ = _cell(pbx, pby, gxb * hb, dyb, wkb * hb, (eta + phi * xb) / L2 * hb,
                                mpb * np.sqrt(qb), spin, r1, r2)
            sbx += pbx
            sby += pby
            sbz += xb * pby - yb * pbx
    da = dxa * w[ja]
    if not two:
        return sax * da, say * da, saz * da, 0.0, 0.0, 0.0
    db = dxb * w[jb]
    return sax * da, say * da, saz * da, sbx * db, sby * db, sbz * db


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

    and where it exceeds the bound mu p_n(x_i) the cell slides as in
    :func:`fastsim` (Coulomb's law solved in the cell with the flexibilities
    L1, L2; with spin, blended towards the true rigid slip of the cell,
    (xi + dxi_j - phi y_j, eta + phi x)). The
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
    square-root pressure in x, error O(nx^-1.5)), directed as the Coulomb
    full-slip integral of the rigid slip.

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
    fx = 0.0
    fy = 0.0
    mz = 0.0
    # non-empty strips are marched two at a time (two independent chains in
    # one loop, see _march_strips); forces are summed in strip order
    pend = -1
    for j in range(n):
        if nx < 1 or xl[j] <= 0.0 or p0[j] <= 0.0 or w[j] <= 0.0:
            fx_out[j] = 0.0
            fy_out[j] = 0.0
            continue
        if pend < 0:
            pend = j
            continue
        fxa, fya, mza, fxb, fyb, mzb = _march_strips(pend, j, y, w, xl, p0, xi, eta, phi, dxi,
                                                     L1, L2, L3, mu, nx)
        fx_out[pend] = fxa
        fy_out[pend] = fya
        fx_out[j] = fxb
        fy_out[j] = fyb
        fx += fxa
        fy += fya
        mz += mza
        fx += fxb
        fy += fyb
        mz += mzb
        pend = -1
    if pend >= 0:
        fxa, fya, mza, _, _, _ = _march_strips(pend, -1, y, w, xl, p0, xi, eta, phi, dxi,
                                               L1, L2, L3, mu, nx)
        fx_out[pend] = fxa
        fy_out[pend] = fya
        fx += fxa
        fy += fya
        mz += mza
    return fx, fy, mz
