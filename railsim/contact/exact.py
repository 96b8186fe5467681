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
    GMRES 3-20 iterations per Newton step; inexact steps (Eisenstat-Walker
    forcing) from FASTSIM-like start tractions. See :func:`solve_tangential`.

Accuracy: the steady-state upwind difference is first order in dx, so the
creep forces converge as O(dx) (see tests/contact/test_exact.py); the normal
problem converges as O(h) in the contact radius and faster in force.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numba import njit

from railsim.contact.exact_influence import Influence, influence_coefficients  # noqa: F401 (API)
from railsim.contact.exact_tangential import solve_tangential  # noqa: F401 (API)

__all__ = ["ExactResult", "Influence", "influence_coefficients", "solve_normal", "exact_result",
           "solve_tangential", "solve_exact", "ellipse_grid", "gap_grid"]


# --------------------------------------------------------------------------- normal problem


@njit(cache=True)
def _cg_direction(g, p, t, load, delta, conjugate, G_old):
    """Gap and search direction of one Polonsky-Keer iteration, on S = {p > 0}.

    Parameters
    ----------
    g : ndarray, shape (ny, nx)
        h + A_nn * p on entry; the gap with the approach removed on return
        (minus its mean over S for load control, minus ``delta`` otherwise).
    p : ndarray
        Pressure [Pa].
    t : ndarray
        Search direction, updated in place: g + (G / G_old) t on S
        (``conjugate``), g on S otherwise, 0 off S.
    load : bool
        Load control.
    delta : float
        Approach [m] (displacement control).
    conjugate : bool
        Conjugate to the previous direction.
    G_old : float
        Previous sum of g^2 over S.

    Returns
    -------
    G : float
        Sum of g^2 over S.
    nS : int
        Elements in S (0: nothing done).
    """
    ny, nx = p.shape
    nS = 0
    gsum = 0.0
    for j in range(ny):
        for i in range(nx):
            if p[j, i] > 0.0:
                nS += 1
                gsum += g[j, i]
    if nS == 0:
        return 0.0, 0
    shift = gsum / nS if load else delta
    G = 0.0
    for j in range(ny):
        for i in range(nx):
            g[j, i] -= shift
            if p[j, i] > 0.0:
                G += g[j, i] * g[j, i]
    ratio = G / G_old
    for j in range(ny):
        for i in range(nx):
            if p[j, i] > 0.0:
                t[j, i] = g[j, i] + ratio * t[j, i] if conjugate else g[j, i]
            else:
                t[j, i] = 0.0
    return G, nS


@njit(cache=True)
def _cg_update(r, t, g, p, load, N, dA):
    """Step along t of one Polonsky-Keer iteration, in place on p.

    Parameters
    ----------
    r : ndarray, shape (ny, nx)
        A_nn * t (its mean over S is removed for load control).
    t, g : ndarray
        Search direction and gap (:func:`_cg_direction`).
    p : ndarray
        Pressure [Pa]: ``p - tau t`` on S = {p > 0}, cut at 0; where p = 0 and
        the gap is negative (overlap) ``-tau g`` enters the contact set;
        scaled to the force ``N`` (load control).
    load : bool
        Load control.
    N, dA : float
        Normal force [N] and element area [m^2].

    Returns
    -------
    status : int
        0 done, 1 no step (t orthogonal to r on S, p untouched), 2 no
        pressure left (p not scaled).
    entered : bool
        Some element entered the contact set (restart the conjugation).
    err : float
        sum |p - p_prev| / sum p (status 0).
    """
    ny, nx = p.shape
    if load:
        nS = 0
        rsum = 0.0
        for j in range(ny):
            for i in range(nx):
                if p[j, i] > 0.0:
                    nS += 1
                    rsum += r[j, i]
        rbar = rsum / nS
        for j in range(ny):
            for i in range(nx):
                r[j, i] -= rbar
    denom = 0.0
    num = 0.0
    for j in range(ny):
        for i in range(nx):
            if p[j, i] > 0.0:
                denom += r[j, i] * t[j, i]
                num += g[j, i] * t[j, i]
    if denom == 0.0:
        return 1, False, 0.0
    tau = num / denom
    p_old = p.copy()
    entered = False
    for j in range(ny):
        for i in range(nx):
            v = p[j, i]
            if v > 0.0:
                v -= tau * t[j, i]
                if v < 0.0:
                    v = 0.0
            if v == 0.0 and g[j, i] < 0.0:
                entered = True
                v -= tau * g[j, i]
            p[j, i] = v
    if load:
        P = p.sum() * dA
        if P <= 0.0:
            return 2, entered, 0.0
        c = N / P
        for j in range(ny):
            for i in range(nx):
                p[j, i] *= c
    tot = p.sum()
    err = np.abs(p - p_old).sum() / tot if tot > 0.0 else 0.0
    return 0, entered, err


def solve_normal(inf, h, N=None, delta=None, tol=1e-10, maxit=1000, p_init=None):
    """Frictionless normal contact: pressure from the undeformed gap.

    Polonsky & Keer (1999) conjugate-gradient active-set method, with the
    convolution by FFT (:class:`Influence`) and the element loops of each
    iteration in :func:`_cg_direction` and :func:`_cg_update`.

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
        G_new, nS = _cg_direction(g, p, t, load, 0.0 if load else float(delta), flag, G_old)
        if nS == 0:
            break
        G_old = G_new
        status, entered, e = _cg_update(conv(t), t, g, p, load, float(N) if load else 0.0, dA)
        if status:
            break
        flag = not entered
        err = e
        if err < tol:
            break
    if load:
        S = p > 0.0
        delta = float((conv(p) + h)[S].mean()) if S.any() else float(h.min())
    return p, float(delta), {"iterations": it, "error": float(err), "converged": err < tol}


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
    return exact_result(x, y, pn, dlt, px, py, sx, sy, state, V, {"normal": inorm, "tangential": itan})


def exact_result(x, y, pn, delta, px, py, sx, sy, state, V, info):
    """The :class:`ExactResult` of solved fields: forces, Mz about the grid origin, area,
    frictional power density -p_t . s V [W/m^2], the largest shear stress and where."""
    dA = (x[1] - x[0]) * (y[1] - y[0])
    fx = float(px.sum() * dA)
    fy = float(py.sum() * dA)
    mz = float((x[None, :] * py - y[:, None] * px).sum() * dA)
    power = np.maximum(-(px * sx + py * sy), 0.0) * V
    tau = np.hypot(px, py)
    k = np.unravel_index(np.argmax(tau), tau.shape)
    return ExactResult(x, y, pn, px, py, state, sx, sy, power, fx, fy, mz,
                       float(pn.sum() * dA), float(delta), float((pn > 0.0).sum() * dA),
                       float(tau[k]), (float(x[k[1]]), float(y[k[0]])), info)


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
