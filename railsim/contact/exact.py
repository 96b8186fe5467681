"""Kalker's exact theory of steady rolling contact on a rectangular grid.

The variational ("CONTACT-like") boundary-element theory of Kalker for two
quasi-identical elastic half-spaces in steady rolling with Coulomb friction:
J. J. Kalker, *Three-dimensional elastic bodies in rolling contact*, Kluwer
1990, ch. 2-5 (the discretised problem and the influence numbers), as
implemented in Vollebregt & Kalker's CONTACT (E. A. H. Vollebregt, *User guide
for CONTACT*, VORtech, and the technical reports cited below).

Conventions (:mod:`railsim.frames`, as :mod:`railsim.contact.fastsim`): x along
``t1`` (rolling direction; material enters the potential contact area at
+x and leaves it at -x), y along ``t2``; creepages wheel minus rail; the
tractions ``px, py``, the forces and the spin moment act ON THE WHEEL, Mz
about ``n`` through the grid origin, ``sum (x py - y px) dA``. Pressure
``pn >= 0`` [Pa]. Arrays are indexed ``[j, i]`` with ``y[j]``, ``x[i]``
(element centres, uniform spacing dx, dy).

Same material (quasi-identity)
    Both bodies have shear modulus G and Poisson's ratio nu, so Kalker's
    difference parameter K = (G/4) [(1 - 2 nu1)/G1 - (1 - 2 nu2)/G2] is zero
    and the normal and tangential problems decouple (Kalker 1990, §1.5): the
    Cerruti normal displacement (1 - 2 nu) Q x / (4 pi G r^2) of a tangential
    force has opposite signs on the two bodies and cancels in the
    displacement difference, and so does the Boussinesq tangential
    displacement of a pressure. These coupling influence numbers are NOT
    included; the module is only valid for K = 0 (identical elastic
    constants; G, nu are those of either body, G = Kalker's combined
    modulus 2 G1 G2 / (G1 + G2) = G1).

Influence numbers (:func:`influence_coefficients`)
    Displacement difference u = u_wheel - u_rail at element I from a unit
    piecewise-constant traction on the wheel over element J (rectangle
    dx x dy), from the point-force solutions at z = 0 of Boussinesq
    (pressure) and Cerruti (tangential force) (K. L. Johnson, *Contact
    Mechanics*, CUP 1985, eqs. (3.19) and (3.20)), doubled for the two
    bodies::

        u_n = (1 - nu) / (pi G) * 1/r
        u_x = 1 / (pi G) * [(1 - nu)/r + nu x^2/r^3],   u_y = nu / (pi G) * x y / r^3

    (and u_y/u_x with x <-> y). Their integrals over a rectangle are closed
    forms (Love 1929 for the pressure: A. E. H. Love, "The stress produced in
    a semi-infinite solid by pressure on part of the boundary", Phil. Trans.
    R. Soc. A 228 (1929) 377-420; Kalker 1990, §5.1 for the tangential ones)
    through the antiderivatives F with d2F/dx dy = kernel::

        1/r     : x asinh(y/|x|) + y asinh(x/|y|)
        x^2/r^3 : y asinh(x/|y|)
        y^2/r^3 : x asinh(y/|x|)
        x y/r^3 : -r

    (terms depending on x or y alone cancel in the double difference
    F(x2, y2) - F(x1, y2) - F(x2, y1) + F(x1, y1)). The influence numbers
    depend on the offset (x_I - x_J, y_I - y_J) only (a Toeplitz structure),
    so u = A * p is a discrete convolution, evaluated by FFT with zero padding
    to 2 nx x 2 ny (the DC-FFT of S. Liu, Q. Wang, G. Liu, "A versatile method
    of discrete convolution and FFT (DC-FFT) for contact analyses", Wear 243
    (2000) 101-111). The kernel spectra are computed once per grid
    (:class:`Influence`).

Normal problem (:func:`solve_normal`)
    Deformed gap g = h - delta + A_nn * pn with the undeformed gap h(x, y)
    [m] and the approach delta [m]; find pn >= 0, g >= 0, pn g = 0. Solved by
    the conjugate-gradient active-set method of I. A. Polonsky and L. M. Keer,
    "A numerical method for solving rough contact problems based on the
    multi-level multi-summation and conjugate gradient techniques", Wear 231
    (1999) 206-219 (their algorithm with the FFT product instead of MLMS),
    in its load-controlled form (total force N prescribed; the approach is
    the mean gap on the contact set, removed in each step) or with the
    approach prescribed.

Tangential problem, steady rolling (:func:`solve_tangential`)
    Rigid slip w = (xi - phi y, eta + phi x); a wheel particle at x came from
    x + dx one element earlier (material flows to -x), so the micro-slip
    (wheel minus rail velocity over V) is s = w - du/dx, discretised upwind
    as in CONTACT's steady-state rolling (Kalker 1990, §5.2; Vollebregt,
    "Refinement of Kalker's rolling contact model", Proc. 8th CM2009)::

        s_I = w_I + (u_I - u_{I+})/dx,   I+ the element at x_I + dx

    i.e. s = w + B * p with the steady-rolling kernel
    B(d) = [A(d) - A(d + dx e_x)] / dx (upwind difference of the influence
    numbers; also a convolution). In the contact set C = {pn > 0}: adhesion
    |p| <= mu pn with s = 0, or slip |p| = mu pn with p = -mu pn s/|s|;
    p = 0 outside C. B is far from symmetric (nearly skew: -d/dx of a
    symmetric operator), so Gauss-Seidel and projection iterations diverge or
    crawl (measured: spectral radius of pointwise GS 2e8, of the exact
    transient step 0.93 at 20 x 20). Solved instead as F(p) = p - Proj(p - rho s(p)) = 0
    by a semismooth Newton method (Alart & Curnier 1991), each linear step by
    right-preconditioned GMRES (Saad & Schultz 1986) with the FFT product
    B * v; the preconditioner is the nearest-neighbour part of the Jacobian
    along the rolling direction (B(0) = -B(-dx): FASTSIM's march, Kalker
    1982), inverted by marching each row from the leading edge, which leaves
    GMRES 6-20 iterations per Newton step. See :func:`solve_tangential`.

Accuracy: the steady-state upwind difference is first order in dx, so the
creep forces converge as O(dx) (see tests/contact/test_exact.py); the normal
problem converges as O(h) in the contact radius and faster in force.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from numba import njit

__all__ = ["ExactResult", "Influence", "influence_coefficients", "solve_normal",
           "solve_tangential", "solve_exact", "ellipse_grid", "gap_grid"]


# --------------------------------------------------------------------------- influence numbers


def _rect_integral(F, xo, yo, dx, dy):
    """Double difference of the antiderivative F over [xo -+ dx/2] x [yo -+ dy/2]."""
    x1, x2 = xo - 0.5 * dx, xo + 0.5 * dx
    y1, y2 = yo - 0.5 * dy, yo + 0.5 * dy
    return F(x2, y2) - F(x1, y2) - F(x2, y1) + F(x1, y1)


def _xasinh(x, y):
    """x asinh(y/|x|), 0 at x = 0."""
    ax = np.abs(x)
    with np.errstate(divide="ignore", invalid="ignore"):
        v = x * np.arcsinh(y / ax)
    return np.where(ax > 0.0, v, 0.0)


def _F_xx(x, y):
    """Antiderivative of x^2 / r^3 (d2F/dxdy), up to functions of x or y alone."""
    return _xasinh(y, x)


def _F_yy(x, y):
    """Antiderivative of y^2 / r^3."""
    return _xasinh(x, y)


def _F_xy(x, y):
    """Antiderivative of x y / r^3."""
    return -np.hypot(x, y)


@dataclass(frozen=True)
class Influence:
    """Influence numbers of one grid and their FFT spectra (computed once).

    Attributes
    ----------
    nx, ny : int
        Elements along x and y.
    dx, dy : float
        Element size [m].
    G, nu : float
        Shear modulus [Pa] and Poisson's ratio [-] of both bodies.
    ann : ndarray, shape (2 ny - 1, 2 nx - 1)
        Normal influence numbers [m/Pa]: ``ann[ny-1+dj, nx-1+di]`` is the
        normal displacement difference at offset (di dx, dj dy) from unit
        pressure on an element.
    bxx, bxy, byy : ndarray, shape (2 ny - 1, 2 nx - 1)
        Steady-rolling kernels [1/Pa]: micro-slip per unit traction,
        ``B(d) = [A(d) - A(d + dx e_x)] / dx`` of the tangential influence
        numbers (see the module docstring).
    fnn, fxx, fxy, fyy : ndarray
        rfft2 spectra of the zero-padded, wrapped kernels (2 ny x 2 nx).
    """

    nx: int
    ny: int
    dx: float
    dy: float
    G: float
    nu: float
    ann: np.ndarray = field(repr=False)
    bxx: np.ndarray = field(repr=False)
    bxy: np.ndarray = field(repr=False)
    byy: np.ndarray = field(repr=False)
    fnn: np.ndarray = field(repr=False)
    fxx: np.ndarray = field(repr=False)
    fxy: np.ndarray = field(repr=False)
    fyy: np.ndarray = field(repr=False)

    def conv(self, spec, p):
        """Discrete convolution ``sum_J K(I - J) p_J`` on the grid (DC-FFT, Liu et al. 2000)."""
        ny, nx = self.ny, self.nx
        q = np.fft.rfft2(p, s=(2 * ny, 2 * nx))
        return np.fft.irfft2(q * spec, s=(2 * ny, 2 * nx))[:ny, :nx]

    def normal_displacement(self, pn):
        """Normal displacement difference [m] of the pressure ``pn`` [Pa]."""
        return self.conv(self.fnn, pn)

    def slip(self, px, py, wx, wy):
        """Micro-slip ``s = w + B * p`` [-] of tractions (px, py) [Pa] and rigid slip (wx, wy)."""
        ny, nx = self.ny, self.nx
        s2 = (2 * ny, 2 * nx)
        qx = np.fft.rfft2(px, s=s2)
        qy = np.fft.rfft2(py, s=s2)
        sx = np.fft.irfft2(self.fxx * qx + self.fxy * qy, s=s2)[:ny, :nx]
        sy = np.fft.irfft2(self.fxy * qx + self.fyy * qy, s=s2)[:ny, :nx]
        return wx + sx, wy + sy


def _spectrum(k, nx, ny):
    """rfft2 of kernel ``k`` (offsets -(n-1)..(n-1)) wrapped into a 2 ny x 2 nx array."""
    w = np.zeros((2 * ny, 2 * nx))
    w[:ny, :nx] = k[ny - 1:, nx - 1:]
    w[:ny, nx + 1:] = k[ny - 1:, :nx - 1]
    w[ny + 1:, :nx] = k[:ny - 1, nx - 1:]
    w[ny + 1:, nx + 1:] = k[:ny - 1, :nx - 1]
    return np.fft.rfft2(w)


_CACHE: dict = {}


def influence_coefficients(nx, ny, dx, dy, G, nu):
    """Influence numbers of piecewise-constant tractions on a rectangular grid.

    Parameters
    ----------
    nx, ny : int
        Number of elements along x (rolling direction) and y.
    dx, dy : float
        Element size [m].
    G : float
        Shear modulus of both bodies [Pa].
    nu : float
        Poisson's ratio of both bodies [-].

    Returns
    -------
    Influence
        Kernels and their spectra. Cached per (nx, ny, dx, dy, G, nu) (the last
        few grids).

    Notes
    -----
    Boussinesq and Cerruti point-force solutions (Johnson 1985, eqs. (3.19),
    (3.20)) integrated over the element in closed form (Love 1929; Kalker
    1990, §5.1), doubled for the displacement difference of two identical
    half-spaces; the normal-tangential coupling vanishes (K = 0, see the
    module docstring).
    """
    key = (int(nx), int(ny), float(dx), float(dy), float(G), float(nu))
    hit = _CACHE.get(key)
    if hit is not None:
        return hit
    nx, ny = key[0], key[1]
    di = np.arange(-(nx - 1), nx + 1)           # one extra offset for the upwind shift
    dj = np.arange(-(ny - 1), ny)
    xo = di[None, :] * dx
    yo = dj[:, None] * dy
    ixx = _rect_integral(_F_xx, xo, yo, dx, dy)
    iyy = _rect_integral(_F_yy, xo, yo, dx, dy)
    ixy = _rect_integral(_F_xy, xo, yo, dx, dy)
    i1 = ixx + iyy
    c = 1.0 / (np.pi * G)
    ann = (c * (1.0 - nu) * i1)[:, :-1]
    axx = c * ((1.0 - nu) * i1 + nu * ixx)
    ayy = c * ((1.0 - nu) * i1 + nu * iyy)
    axy = c * nu * ixy
    # B(d) = [A(d) - A(d + dx)] / dx on offsets -(nx-1)..(nx-1)
    bxx = (axx[:, :-1] - axx[:, 1:]) / dx
    byy = (ayy[:, :-1] - ayy[:, 1:]) / dx
    bxy = (axy[:, :-1] - axy[:, 1:]) / dx
    inf = Influence(nx, ny, float(dx), float(dy), float(G), float(nu), ann, bxx, bxy, byy,
                    _spectrum(ann, nx, ny), _spectrum(bxx, nx, ny), _spectrum(bxy, nx, ny),
                    _spectrum(byy, nx, ny))
    if len(_CACHE) >= 8:
        _CACHE.pop(next(iter(_CACHE)))
    _CACHE[key] = inf
    return inf


# --------------------------------------------------------------------------- normal problem


def solve_normal(inf, h, N=None, delta=None, tol=1e-10, maxit=1000, p_init=None):
    """Frictionless normal contact: pressure from the undeformed gap.

    Polonsky & Keer (1999) conjugate-gradient active-set method, with the
    convolution by FFT (:class:`Influence`).

    Parameters
    ----------
    inf : Influence
        Influence numbers of the grid.
    h : ndarray, shape (ny, nx)
        Undeformed gap [m] at the element centres (any shape; its minimum
        need not be zero).
    N : float, optional
        Total normal force [N] (load control). Exactly one of N, delta.
    delta : float, optional
        Approach [m] (displacement control): deformed gap
        g = h - delta + A_nn * pn.
    tol : float
        Stop when sum |p - p_prev| dA / sum p dA < tol.
    maxit : int
        Iteration cap.
    p_init : ndarray, optional
        Start pressure [Pa] (e.g. a previous solution).

    Returns
    -------
    pn : ndarray, shape (ny, nx)
        Pressure [Pa], >= 0.
    delta : float
        Approach [m] (given, or the mean of h + A_nn * pn on the contact set
        for load control).
    info : dict
        ``iterations``, ``error`` (last relative change), ``converged``.
    """
    if (N is None) == (delta is None):
        raise ValueError("solve_normal: give exactly one of N and delta")
    h = np.asarray(h, dtype=float)
    if h.shape != (inf.ny, inf.nx):
        raise ValueError(f"solve_normal: gap shape {h.shape} != grid {(inf.ny, inf.nx)}")
    dA = inf.dx * inf.dy
    conv = inf.normal_displacement
    load = N is not None
    if load and N <= 0.0:
        return np.zeros_like(h), 0.0, {"iterations": 0, "error": 0.0, "converged": True}
    if p_init is not None:
        p = np.maximum(np.asarray(p_init, dtype=float), 0.0).copy()
    elif load:
        p = np.full_like(h, N / (h.size * dA))
    else:
        p = np.where(h < delta, 1.0, 0.0) * (inf.G * 1e-6)
        if not p.any():
            return np.zeros_like(h), float(delta), {"iterations": 0, "error": 0.0,
                                                    "converged": True}
    t = np.zeros_like(h)
    G_old = 1.0
    flag = False
    err = np.inf
    it = 0
    for it in range(1, maxit + 1):
        g = conv(p) + h
        S = p > 0.0
        if not S.any():
            break
        if load:
            gbar = g[S].mean()
            g -= gbar
        else:
            g -= delta
        gS = g[S]
        G_new = float(gS @ gS)
        if flag:
            t[S] = gS + (G_new / G_old) * t[S]
        else:
            t[S] = gS
        t[~S] = 0.0
        G_old = G_new
        r = conv(t)
        if load:
            r -= r[S].mean()
        denom = float(r[S] @ t[S])
        if denom == 0.0:
            break
        tau = float(gS @ t[S]) / denom
        p_old = p.copy()
        p[S] -= tau * t[S]
        p[p < 0.0] = 0.0
        ol = (p == 0.0) & (g < 0.0)
        if ol.any():
            flag = False
            p[ol] -= tau * g[ol]
        else:
            flag = True
        if load:
            P = p.sum() * dA
            if P <= 0.0:
                break
            p *= N / P
        tot = p.sum()
        err = np.abs(p - p_old).sum() / tot if tot > 0.0 else 0.0
        if err < tol:
            break
    if load:
        S = p > 0.0
        delta = float((conv(p) + h)[S].mean()) if S.any() else float(h.min())
    return p, float(delta), {"iterations": it, "error": float(err), "converged": err < tol}


# --------------------------------------------------------------------------- tangential problem


@njit(cache=True)
def _precond(yx, yy, inC, mxx, mxy, myx, myy, nxx, nxy, nyx, nyy, vx, vy):
    """Apply the row-march preconditioner: v = M^-1 y.

    The generalised Jacobian of the Newton step is approximated by its
    nearest-neighbour part along the rolling direction, element I coupled to
    its upstream neighbour I+ only: ``M_I v_I - N_I v_{I+} = y_I`` with the
    2 x 2 blocks (mxx..) and (nxx..) of :func:`_jac_blocks` (for adhesion
    ``rho b (v_I - v_{I+})``, the upwind difference of FASTSIM's march). Solved by
    marching every row from the leading edge.
    """
    ny, nx = yx.shape
    for j in range(ny):
        ux = 0.0
        uy = 0.0
        for i in range(nx - 1, -1, -1):
            if not inC[j, i]:
                vx[j, i] = 0.0
                vy[j, i] = 0.0
                ux = 0.0
                uy = 0.0
                continue
            rx = yx[j, i] + nxx[j, i] * ux + nxy[j, i] * uy
            ry = yy[j, i] + nyx[j, i] * ux + nyy[j, i] * uy
            det = mxx[j, i] * myy[j, i] - mxy[j, i] * myx[j, i]
            ux = (myy[j, i] * rx - mxy[j, i] * ry) / det
            uy = (mxx[j, i] * ry - myx[j, i] * rx) / det
            vx[j, i] = ux
            vy[j, i] = uy


def _project(zx, zy, bound):
    """Closest point of the disc |p| <= bound to z, its derivative blocks and the slip mask."""
    za = np.hypot(zx, zy)
    slide = za > bound
    f = np.where(slide, bound / np.where(za > 0.0, za, 1.0), 1.0)
    nxv = np.where(slide, zx / np.where(za > 0.0, za, 1.0), 0.0)
    nyv = np.where(slide, zy / np.where(za > 0.0, za, 1.0), 0.0)
    # dProj = f (I - n n^T) on the sliding elements, I in adhesion
    dxx = f * (1.0 - nxv * nxv)
    dxy = -f * nxv * nyv
    dyy = f * (1.0 - nyv * nyv)
    return f * zx, f * zy, dxx, dxy, dyy, slide


def _gmres(matvec, prec, b, tol, maxit, restart=30):
    """Right-preconditioned restarted GMRES (Saad & Schultz 1986) on flat vectors."""
    n = b.size
    x = np.zeros(n)
    bn = np.linalg.norm(b)
    if bn == 0.0:
        return x, 0
    its = 0
    r = b.copy()
    while its < maxit:
        beta = np.linalg.norm(r)
        if beta <= tol * bn:
            break
        m = restart
        V = np.zeros((m + 1, n))
        Z = np.zeros((m, n))
        H = np.zeros((m + 1, m))
        V[0] = r / beta
        g = np.zeros(m + 1)
        g[0] = beta
        cs = np.zeros(m)
        sn = np.zeros(m)
        k = 0
        for k in range(m):
            its += 1
            Z[k] = prec(V[k])
            w = matvec(Z[k])
            for i in range(k + 1):
                H[i, k] = w @ V[i]
                w -= H[i, k] * V[i]
            H[k + 1, k] = np.linalg.norm(w)
            if H[k + 1, k] > 0.0:
                V[k + 1] = w / H[k + 1, k]
            for i in range(k):
                t = cs[i] * H[i, k] + sn[i] * H[i + 1, k]
                H[i + 1, k] = -sn[i] * H[i, k] + cs[i] * H[i + 1, k]
                H[i, k] = t
            d = np.hypot(H[k, k], H[k + 1, k])
            cs[k] = H[k, k] / d
            sn[k] = H[k + 1, k] / d
            H[k, k] = d
            H[k + 1, k] = 0.0
            g[k + 1] = -sn[k] * g[k]
            g[k] = cs[k] * g[k]
            if abs(g[k + 1]) <= tol * bn or its >= maxit:
                break
        kk = k + 1
        yv = np.linalg.solve(np.triu(H[:kk, :kk]), g[:kk])
        x += yv @ Z[:kk]
        r = b - matvec(x)
    return x, its


def solve_tangential(inf, x, y, pn, mu, xi, eta, phi, tol=1e-8, maxit=60, p_init=None):
    """Steady rolling tangential problem with Coulomb friction.

    Parameters
    ----------
    inf : Influence
        Influence numbers of the grid.
    x, y : ndarray
        Element centre coordinates [m] (lengths nx, ny) relative to the
        reference point of the creepages (spin axis).
    pn : ndarray, shape (ny, nx)
        Normal pressure [Pa] (:func:`solve_normal`); the contact set is pn > 0.
    mu : float
        Coefficient of friction [-].
    xi, eta : float
        Longitudinal and lateral creepage [-] (wheel minus rail).
    phi : float
        Spin creepage [1/m].
    tol : float
        Stop when max |F| < tol * min(mu max(pn), max|w| rho), F the
        residual of the projection equation [Pa] (see Notes).
    maxit : int
        Newton iteration cap.
    p_init : (ndarray, ndarray), optional
        Start tractions (px, py) [Pa].

    Returns
    -------
    px, py : ndarray, shape (ny, nx)
        Tractions on the wheel [Pa].
    sx, sy : ndarray
        Micro-slip [-] (0 in adhesion and outside the contact set).
    state : ndarray of int8
        0 exterior, 1 adhesion, 2 slip.
    info : dict
        ``iterations`` (Newton), ``krylov`` (GMRES iterations in all),
        ``residual`` (last max |F| over the scale of ``tol``), ``converged``.

    Notes
    -----
    Coulomb's law in every element of C is the fixed point
    ``p = Proj(p - rho s(p))`` on the disc |p| <= mu pn (any rho > 0:
    adhesion s = 0 inside the disc, p = -mu pn s/|s| on its boundary),
    s = w + B * p (Kalker 1990, §5.2). F(p) = p - Proj(p - rho s) = 0 is
    solved by a semismooth Newton method (the generalised Jacobian of the
    projection, as in the augmented-Lagrangian methods of P. Alart and
    A. Curnier, "A mixed formulation for frictional contact problems prone to
    Newton like solution methods", CMAME 92 (1991) 353-375), each step by
    right-preconditioned GMRES (Saad & Schultz 1986) with the FFT product
    B * v, the preconditioner :func:`_precond` (the nearest-neighbour, FASTSIM
    like part of the Jacobian, inverted by marching from the leading edge),
    and a backtracking line search on |F|. rho = 2 / (B_xx(0) + B_yy(0)).
    """
    x = np.asarray(x, dtype=float)
    y = np.asarray(y, dtype=float)
    pn = np.asarray(pn, dtype=float)
    ny, nx = pn.shape
    inC = pn > 0.0
    bound = mu * np.where(inC, pn, 0.0)
    wx = np.broadcast_to(xi - phi * y[:, None], (ny, nx)).copy()
    wy = np.broadcast_to(eta + phi * x[None, :], (ny, nx)).copy()
    b1 = inf.bxx[ny - 1, nx - 1]
    b2 = inf.byy[ny - 1, nx - 1]
    rho = 2.0 / (b1 + b2)
    if p_init is not None:
        px = np.where(inC, p_init[0], 0.0)
        py = np.where(inC, p_init[1], 0.0)
    else:
        px = np.zeros((ny, nx))
        py = np.zeros((ny, nx))
    # residual scale: the traction bound, or the traction whose own slip would be the
    # rigid slip (small creepage: the tractions are far below the bound)
    wmax = np.sqrt(wx**2 + wy**2)[inC].max() if inC.any() else 0.0
    scale = bound.max()
    if wmax > 0.0:
        scale = min(scale, wmax * rho)
    scale = max(scale, 1e-300)
    mask = np.concatenate([inC.ravel(), inC.ravel()]).astype(float)
    zero = np.zeros((ny, nx))

    def residual(px, py):
        sx, sy = inf.slip(px, py, wx, wy)
        zx = px - rho * sx
        zy = py - rho * sy
        qx, qy, dxx, dxy, dyy, slide = _project(zx, zy, bound)
        fx = np.where(inC, px - qx, 0.0)
        fy = np.where(inC, py - qy, 0.0)
        return fx, fy, (dxx, dxy, dyy), slide, sx, sy

    fx, fy, dP, slide, sx, sy = residual(px, py)
    fn = np.abs(np.concatenate([fx.ravel(), fy.ravel()])).max() / scale
    its = 0
    kry = 0
    vx = np.empty((ny, nx))
    vy = np.empty((ny, nx))
    for its in range(1, maxit + 1):
        if fn < tol:
            its -= 1
            break
        dxx, dxy, dyy = dP
        n_el = ny * nx

        def matvec(v):
            v = v * mask
            ux = v[:n_el].reshape(ny, nx)
            uy = v[n_el:].reshape(ny, nx)
            bx, by = inf.slip(ux, uy, zero, zero)
            tx = ux - rho * bx
            ty = uy - rho * by
            ox = ux - (dxx * tx + dxy * ty)
            oy = uy - (dxy * tx + dyy * ty)
            return np.concatenate([ox.ravel(), oy.ravel()]) * mask

        # nearest-neighbour blocks: J v ~ M_I v_I - N_I v_{I+}
        # t = v - rho (b (v_I - v_{I+}))  =>  M = I - D (I - rho b),  N = D rho b
        rb1 = rho * b1
        rb2 = rho * b2
        mxx = 1.0 - dxx * (1.0 - rb1)
        mxy = -dxy * (1.0 - rb2)
        myx = -dxy * (1.0 - rb1)
        myy = 1.0 - dyy * (1.0 - rb2)
        nxx = dxx * rb1
        nxy = dxy * rb2
        nyx = dxy * rb1
        nyy = dyy * rb2

        def prec(r):
            _precond(r[:n_el].reshape(ny, nx), r[n_el:].reshape(ny, nx), inC,
                     mxx, mxy, myx, myy, nxx, nxy, nyx, nyy, vx, vy)
            return np.concatenate([vx.ravel(), vy.ravel()])

        rhs = -np.concatenate([fx.ravel(), fy.ravel()])
        d, k = _gmres(matvec, prec, rhs, 1e-4, 300)
        kry += k
        dx_ = d[:n_el].reshape(ny, nx)
        dy_ = d[n_el:].reshape(ny, nx)
        alpha = 1.0
        for _ in range(12):
            qx = px + alpha * dx_
            qy = py + alpha * dy_
            gx, gy, gP, gsl, gsx, gsy = residual(qx, qy)
            gn = np.abs(np.concatenate([gx.ravel(), gy.ravel()])).max() / scale
            if gn < fn or alpha < 1e-3:
                break
            alpha *= 0.5
        px, py, fx, fy, dP, slide, sx, sy, fn = qx, qy, gx, gy, gP, gsl, gsx, gsy, gn
    # return the projected iterate (exactly within the bound; differs from p by |F|)
    sx, sy = inf.slip(px, py, wx, wy)
    px, py, _, _, _, slide = _project(px - rho * sx, py - rho * sy, bound)
    px = np.where(inC, px, 0.0)
    py = np.where(inC, py, 0.0)
    sx, sy = inf.slip(px, py, wx, wy)
    state = np.where(inC, np.where(slide, 2, 1), 0).astype(np.int8)
    stick = state != 2
    sx = np.where(stick, 0.0, sx)
    sy = np.where(stick, 0.0, sy)
    return px, py, sx, sy, state, {"iterations": its, "krylov": kry, "residual": float(fn),
                                   "converged": fn < tol}


# --------------------------------------------------------------------------- wrapper


@dataclass
class ExactResult:
    """Solution of one steady rolling contact problem (:func:`solve_exact`).

    Attributes
    ----------
    x, y : ndarray
        Element centres [m] along t1 (length nx) and t2 (length ny).
    pn : ndarray, shape (ny, nx)
        Normal pressure [Pa].
    px, py : ndarray
        Tangential tractions on the wheel [Pa].
    state : ndarray of int8
        0 exterior, 1 adhesion, 2 slip.
    sx, sy : ndarray
        Micro-slip (wheel minus rail velocity over V) [-].
    power : ndarray
        Frictional power density -p_t . s V [W/m^2] (>= 0).
    Fx, Fy : float
        Creep forces on the wheel [N].
    Mz : float
        Spin moment on the wheel about n through the grid origin [N m].
    N : float
        Normal force [N].
    delta : float
        Approach [m].
    area : float
        Contact area [m^2] (elements with pn > 0).
    tau_max : float
        Largest surface shear stress |p_t| [Pa].
    tau_max_xy : tuple of float
        Its element centre (x, y) [m].
    info : dict
        Solver statistics of the normal and tangential problems.
    """

    x: np.ndarray
    y: np.ndarray
    pn: np.ndarray
    px: np.ndarray
    py: np.ndarray
    state: np.ndarray
    sx: np.ndarray
    sy: np.ndarray
    power: np.ndarray
    Fx: float
    Fy: float
    Mz: float
    N: float
    delta: float
    area: float
    tau_max: float
    tau_max_xy: tuple
    info: dict


def _spacing(v, name):
    v = np.asarray(v, dtype=float)
    if v.ndim != 1 or v.size < 2:
        raise ValueError(f"{name} must be a 1-D array of at least 2 element centres")
    d = np.diff(v)
    if not np.allclose(d, d[0], rtol=1e-9, atol=0.0) or d[0] <= 0.0:
        raise ValueError(f"{name} must be uniformly increasing")
    return v, float(d[0])


def solve_exact(x, y, h, G, nu, mu, xi, eta, phi, N=None, delta=None, V=1.0,
                tol_normal=1e-10, tol_tangential=1e-8, inf=None):
    """Normal and tangential steady rolling contact by Kalker's exact theory.

    Parameters
    ----------
    x, y : ndarray
        Uniformly spaced element centres [m] of the potential contact area,
        along t1 (rolling; material enters at +x) and t2, relative to the
        reference point (spin axis, moment point).
    h : ndarray, shape (len(y), len(x))
        Undeformed gap [m] (:func:`ellipse_grid`, :func:`gap_grid`).
    G, nu : float
        Shear modulus [Pa] and Poisson's ratio [-] of both bodies.
    mu : float
        Coefficient of friction [-].
    xi, eta : float
        Longitudinal and lateral creepage [-].
    phi : float
        Spin creepage [1/m].
    N, delta : float
        Normal force [N] or approach [m] (exactly one).
    V : float
        Rolling speed [m/s], for the frictional power density.
    tol_normal, tol_tangential : float
        Tolerances of :func:`solve_normal`, :func:`solve_tangential`.
    inf : Influence, optional
        Precomputed influence numbers of this grid.

    Returns
    -------
    ExactResult
    """
    x, dx = _spacing(x, "x")
    y, dy = _spacing(y, "y")
    h = np.asarray(h, dtype=float)
    if inf is None:
        inf = influence_coefficients(x.size, y.size, dx, dy, G, nu)
    pn, dlt, inorm = solve_normal(inf, h, N=N, delta=delta, tol=tol_normal)
    px, py, sx, sy, state, itan = solve_tangential(inf, x, y, pn, mu, xi, eta, phi,
                                                   tol=tol_tangential)
    dA = dx * dy
    fx = float(px.sum() * dA)
    fy = float(py.sum() * dA)
    mz = float((x[None, :] * py - y[:, None] * px).sum() * dA)
    power = np.maximum(-(px * sx + py * sy), 0.0) * V
    tau = np.hypot(px, py)
    k = np.unravel_index(np.argmax(tau), tau.shape)
    return ExactResult(x, y, pn, px, py, state, sx, sy, power, fx, fy, mz,
                       float(pn.sum() * dA), dlt, float((pn > 0.0).sum() * dA),
                       float(tau[k]), (float(x[k[1]]), float(y[k[0]])),
                       {"normal": inorm, "tangential": itan})


# --------------------------------------------------------------------------- grids


def _hertz_curvatures(a, b, N, E_star):
    """Curvature sums (A, B) [1/m] whose Hertz ellipse at force N is a x b.

    Johnson (1985) §4.2, eqs. (4.26)-(4.28), solved for the curvatures: with
    the major semi-axis c, minor d, e^2 = 1 - (d/c)^2, the curvature sum along
    the major axis is 3 N (K - E) / (2 pi e^2 c^3 E*) and the ratio of the
    other is [(c/d)^2 E - K] / (K - E) (sphere: R = 4 c^3 E* / (3 N),
    A = B = 1/(2R)).
    """
    from railsim.contact.hertz import ellipke

    major, minor = (a, b) if a >= b else (b, a)
    k = minor / major
    m = 1.0 - k * k
    if m < 1e-12:
        As = 3.0 * N / (8.0 * major**3 * E_star)
        return As, As
    K, E = ellipke(m)
    As = 3.0 * N * (K - E) / (2.0 * np.pi * m * major**3 * E_star)
    Bs = As * (E / (k * k) - K) / (K - E)
    return (As, Bs) if a >= b else (Bs, As)


def ellipse_grid(a, b, N, G, nu, nx, ny=None, margin=0.1):
    """Grid and quadric gap of a Hertz patch with semi-axes a x b at force N.

    Parameters
    ----------
    a, b : float
        Semi-axes [m] along x (rolling) and y.
    N : float
        Normal force [N] for which Hertz gives a x b.
    G, nu : float
        Shear modulus [Pa], Poisson's ratio [-] (E* = G / (1 - nu)).
    nx, ny : int
        Elements along x and y (ny defaults to nx).
    margin : float
        Relative margin: the grid spans (1 + margin) (-a..a) x (1 + margin) (-b..b).

    Returns
    -------
    x, y : ndarray
        Element centres [m].
    h : ndarray, shape (ny, nx)
        Gap A x^2 + B y^2 [m] with the Hertz curvature sums of :func:`_hertz_curvatures`.
    """
    ny = nx if ny is None else ny
    A, B = _hertz_curvatures(a, b, N, G / (1.0 - nu))
    lx = (1.0 + margin) * a
    ly = (1.0 + margin) * b
    dx = 2.0 * lx / nx
    dy = 2.0 * ly / ny
    x = -lx + (np.arange(nx) + 0.5) * dx
    y = -ly + (np.arange(ny) + 0.5) * dy
    h = A * x[None, :] ** 2 + B * y[:, None] ** 2
    return x, y, h


def gap_grid(gap, xlim, ylim, nx, ny):
    """Grid of a general gap function.

    Parameters
    ----------
    gap : callable
        ``gap(X, Y)`` -> undeformed gap [m] on arrays of coordinates [m].
    xlim, ylim : (float, float)
        Extent of the potential contact area [m].
    nx, ny : int
        Elements along x and y.

    Returns
    -------
    x, y, h
        As :func:`ellipse_grid`.
    """
    dx = (xlim[1] - xlim[0]) / nx
    dy = (ylim[1] - ylim[0]) / ny
    x = xlim[0] + (np.arange(nx) + 0.5) * dx
    y = ylim[0] + (np.arange(ny) + 0.5) * dy
    X, Y = np.meshgrid(x, y)
    return x, y, np.asarray(gap(X, Y), dtype=float)
