"""The tangential problem of steady rolling with Coulomb friction (railsim's exact solver).

Part of :mod:`railsim.contact.exact` (theory, conventions, references there): a
semismooth Newton method on F(p) = p - Proj_disc(p - rho s) (Alart & Curnier, CMAME 92,
1991) with a backtracking line search; each Newton step solved by GMRES (Saad & Schultz,
SIAM J. Sci. Stat. Comput. 7, 1986) with the FFT products of
:mod:`railsim.contact.exact_influence`, preconditioned by a FASTSIM-like march from the
leading edge along each row.
"""

from __future__ import annotations

import numpy as np
from numba import njit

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
