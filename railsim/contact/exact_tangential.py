"""The tangential problem of steady rolling with Coulomb friction (railsim's exact solver).

Part of :mod:`railsim.contact.exact` (theory, conventions, references there): a
semismooth Newton method on F(p) = p - Proj_disc(p - rho s) (Alart & Curnier, CMAME 92,
1991) with a backtracking line search on |F|, from FASTSIM-like start tractions; each
Newton step solved inexactly (Eisenstat & Walker, SIAM J. Sci. Comput. 17, 1996) by GMRES
(Saad & Schultz, SIAM J. Sci. Stat. Comput. 7, 1986) with the FFT products of
:mod:`railsim.contact.exact_influence`, preconditioned by a FASTSIM-like march from the
leading edge along each row. The element loops are numba kernels; the cost is the FFT
products (about one per GMRES iteration and one per line-search trial).
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

# --------------------------------------------------------------------------- tangential problem


@njit(cache=True)
def _precond(y, inC, D, rb1, rb2, v):
    """Apply the row-march preconditioner: v = M^-1 y.

    Parameters
    ----------
    y : ndarray, shape (2, ny, nx)
        Vector to precondition (x and y components).
    inC : ndarray of bool, shape (ny, nx)
        Contact set.
    D : ndarray, shape (3, ny, nx)
        Derivative of the projection, (dxx, dxy, dyy) (:func:`_residual`).
    rb1, rb2 : float
        rho B_xx(0), rho B_yy(0).
    v : ndarray, shape (2, ny, nx)
        Output (0 outside the contact set).

    Notes
    -----
    The generalised Jacobian of the Newton step is approximated by its
    nearest-neighbour part along the rolling direction, element I coupled to
    its upstream neighbour I+ only: ``M_I v_I - N_I v_{I+} = y_I`` with
    ``t = v - rho b (v_I - v_{I+})`` and so the 2 x 2 blocks
    ``M = I - D (I - rho b)``, ``N = D rho b`` (b = diag(B_xx(0), B_yy(0)); for
    adhesion ``rho b (v_I - v_{I+})``, the upwind difference of FASTSIM's
    march). Solved by marching every row from the leading edge.
    """
    ny, nx = inC.shape
    ux = np.zeros(ny)
    uy = np.zeros(ny)
    # the rows are independent: march all of them together, one column at a time
    for i in range(nx - 1, -1, -1):
        for j in range(ny):
            if not inC[j, i]:
                v[0, j, i] = 0.0
                v[1, j, i] = 0.0
                ux[j] = 0.0
                uy[j] = 0.0
                continue
            dxx = D[0, j, i]
            dxy = D[1, j, i]
            dyy = D[2, j, i]
            mxx = 1.0 - dxx * (1.0 - rb1)
            mxy = -dxy * (1.0 - rb2)
            myx = -dxy * (1.0 - rb1)
            myy = 1.0 - dyy * (1.0 - rb2)
            rx = y[0, j, i] + dxx * rb1 * ux[j] + dxy * rb2 * uy[j]
            ry = y[1, j, i] + dxy * rb1 * ux[j] + dyy * rb2 * uy[j]
            det = mxx * myy - mxy * myx
            ux[j] = (myy * rx - mxy * ry) / det
            uy[j] = (mxx * ry - myx * rx) / det
            v[0, j, i] = ux[j]
            v[1, j, i] = uy[j]


@njit(cache=True)
def _residual(p, s, rho, bound, inC, f, q, D, slide):
    """Residual F = p - Proj(p - rho s) of Coulomb's law and the derivative of the projection.

    Parameters
    ----------
    p, s : ndarray, shape (2, ny, nx)
        Tractions [Pa] and their micro-slip [-].
    rho : float
        Scale of the slip in the projection argument [Pa].
    bound : ndarray, shape (ny, nx)
        Traction bound mu pn [Pa] (0 outside the contact set).
    inC : ndarray of bool, shape (ny, nx)
        Contact set.
    f, q : ndarray, shape (2, ny, nx)
        Output: F (0 outside the contact set) and Proj(p - rho s), the closest
        point of the disc |q| <= bound.
    D : ndarray, shape (3, ny, nx)
        Output: the derivative of the projection, (dxx, dxy, dyy) of
        ``f (I - n n^T)`` on the sliding elements (n the unit vector of
        p - rho s, f = bound / |p - rho s|), the identity in adhesion.
    slide : ndarray of bool, shape (ny, nx)
        Output: p - rho s outside the disc.

    Returns
    -------
    sumsq, absmax : float
        Sum of squares and largest absolute value of F.
    """
    ny, nx = inC.shape
    sumsq = 0.0
    absmax = 0.0
    for j in range(ny):
        for i in range(nx):
            zx = p[0, j, i] - rho * s[0, j, i]
            zy = p[1, j, i] - rho * s[1, j, i]
            za = math.hypot(zx, zy)
            if za > bound[j, i]:
                c = bound[j, i] / za
                ex = zx / za
                ey = zy / za
                D[0, j, i] = c * (1.0 - ex * ex)
                D[1, j, i] = -c * ex * ey
                D[2, j, i] = c * (1.0 - ey * ey)
                q[0, j, i] = c * zx
                q[1, j, i] = c * zy
                slide[j, i] = True
            else:
                D[0, j, i] = 1.0
                D[1, j, i] = 0.0
                D[2, j, i] = 1.0
                q[0, j, i] = zx
                q[1, j, i] = zy
                slide[j, i] = False
            if inC[j, i]:
                fx = p[0, j, i] - q[0, j, i]
                fy = p[1, j, i] - q[1, j, i]
            else:
                fx = 0.0
                fy = 0.0
            f[0, j, i] = fx
            f[1, j, i] = fy
            sumsq += fx * fx + fy * fy
            absmax = max(absmax, abs(fx), abs(fy))
    return sumsq, absmax


@njit(cache=True)
def _jac_apply(u, bu, rho, D, inC, out):
    """Generalised Jacobian of F times a direction: ``out = u - D (u - rho B u)`` on C, 0 elsewhere.

    Parameters
    ----------
    u, bu : ndarray, shape (2, ny, nx)
        The direction and its micro-slip ``B * u``.
    rho : float
        As in :func:`_residual`.
    D : ndarray, shape (3, ny, nx)
        Derivative of the projection (:func:`_residual`).
    inC : ndarray of bool, shape (ny, nx)
        Contact set.
    out : ndarray, shape (2, ny, nx)
        Output.
    """
    ny, nx = inC.shape
    for j in range(ny):
        for i in range(nx):
            if not inC[j, i]:
                out[0, j, i] = 0.0
                out[1, j, i] = 0.0
                continue
            ux = u[0, j, i]
            uy = u[1, j, i]
            tx = ux - rho * bu[0, j, i]
            ty = uy - rho * bu[1, j, i]
            out[0, j, i] = ux - (D[0, j, i] * tx + D[1, j, i] * ty)
            out[1, j, i] = uy - (D[1, j, i] * tx + D[2, j, i] * ty)


@njit(cache=True)
def _clip(p, d, alpha, bound, out):
    """Trial tractions of the line search: ``p + alpha d`` scaled back into the discs |out| <= bound.

    Parameters
    ----------
    p, d : ndarray, shape (2, ny, nx)
        Tractions [Pa] and the Newton direction.
    alpha : float
        Step length.
    bound : ndarray, shape (ny, nx)
        Traction bound [Pa].
    out : ndarray, shape (2, ny, nx)
        Output.
    """
    ny, nx = bound.shape
    for j in range(ny):
        for i in range(nx):
            tx = p[0, j, i] + alpha * d[0, j, i]
            ty = p[1, j, i] + alpha * d[1, j, i]
            a = math.hypot(tx, ty)
            if a > bound[j, i]:
                c = bound[j, i] / a
                tx *= c
                ty *= c
            out[0, j, i] = tx
            out[1, j, i] = ty


@njit(cache=True)
def _march_guess(w, inC, bound, fx, fy, p):
    """FASTSIM-like tractions: march every row from the leading edge.

    Parameters
    ----------
    w : ndarray, shape (2, ny, nx)
        Rigid slip [-].
    inC : ndarray of bool, shape (ny, nx)
        Contact set.
    bound : ndarray, shape (ny, nx)
        Traction bound [Pa] (inf: no bound).
    fx, fy : float
        Stiffness [Pa]: the traction added per element of adhesion for unit rigid slip.
    p : ndarray, shape (2, ny, nx)
        Output tractions (0 outside the contact set).

    Notes
    -----
    In adhesion the traction grows by ``-w_I f`` per element downstream and
    is cut back to the traction bound (sliding), as in Kalker's FASTSIM
    (J. J. Kalker, "A fast algorithm for the simplified theory of rolling
    contact", Vehicle System Dynamics 11 (1982) 1-13).
    """
    ny, nx = inC.shape
    for j in range(ny):
        ux = 0.0
        uy = 0.0
        for i in range(nx - 1, -1, -1):
            if not inC[j, i]:
                p[0, j, i] = 0.0
                p[1, j, i] = 0.0
                ux = 0.0
                uy = 0.0
                continue
            ux = ux - w[0, j, i] * fx
            uy = uy - w[1, j, i] * fy
            a = math.hypot(ux, uy)
            if a > bound[j, i]:
                ux *= bound[j, i] / a
                uy *= bound[j, i] / a
            p[0, j, i] = ux
            p[1, j, i] = uy


@njit(cache=True)
def _givens(H, cs, sn, g, k):
    """Reduce column k of the Hessenberg matrix H to triangular form (Givens rotations).

    The earlier rotations (cs, sn)[:k] are applied to H[:k+2, k], a new one
    zeroes H[k+1, k] and is applied to the right-hand side g. Returns the
    residual norm estimate |g[k+1]|.
    """
    for i in range(k):
        t = cs[i] * H[i, k] + sn[i] * H[i + 1, k]
        H[i + 1, k] = -sn[i] * H[i, k] + cs[i] * H[i + 1, k]
        H[i, k] = t
    d = math.hypot(H[k, k], H[k + 1, k])
    cs[k] = H[k, k] / d
    sn[k] = H[k + 1, k] / d
    H[k, k] = d
    H[k + 1, k] = 0.0
    g[k + 1] = -sn[k] * g[k]
    g[k] = cs[k] * g[k]
    return abs(g[k + 1])


def _gmres(matvec, prec, b, tol, maxit, restart=30):
    """Right-preconditioned restarted GMRES (Saad & Schultz 1986) on flat vectors.

    Parameters
    ----------
    matvec, prec : callable
        The operator and the preconditioner, ``f(v, out)``: flat vector v in,
        the result written to the flat vector out.
    b : ndarray
        Right-hand side.
    tol : float
        Stop when the residual (2-norm) is below ``tol |b|``.
    maxit : int
        Cap on the iterations (operator products) in all restarts.
    restart : int
        Krylov basis size before a restart.

    Returns
    -------
    x : ndarray
        The approximate solution (x0 = 0).
    its : int
        Iterations done.

    Notes
    -----
    Classical Gram-Schmidt done twice (CGS2: as accurate as modified
    Gram-Schmidt, in matrix products); the true residual is computed only
    when a cycle ends unconverged and a restart follows.
    """
    n = b.size
    x = np.zeros(n)
    bn = math.sqrt(b @ b)
    if bn == 0.0:
        return x, 0
    m = restart
    V = np.empty((m + 1, n))
    Z = np.empty((m, n))
    H = np.zeros((m + 1, m))
    g = np.zeros(m + 1)
    cs = np.zeros(m)
    sn = np.zeros(m)
    w = np.empty(n)
    its = 0
    r = b
    while its < maxit:
        beta = math.sqrt(r @ r)
        if beta <= tol * bn:
            break
        H[:] = 0.0
        g[:] = 0.0
        np.multiply(r, 1.0 / beta, out=V[0])
        g[0] = beta
        k = 0
        done = False
        for k in range(m):
            its += 1
            prec(V[k], Z[k])
            matvec(Z[k], w)
            Vk = V[:k + 1]
            h = Vk @ w
            w -= h @ Vk
            h2 = Vk @ w
            w -= h2 @ Vk
            H[:k + 1, k] = h + h2
            hn = math.sqrt(w @ w)
            H[k + 1, k] = hn
            if hn > 0.0:
                np.multiply(w, 1.0 / hn, out=V[k + 1])
            if _givens(H, cs, sn, g, k) <= tol * bn or hn == 0.0:
                done = True
                break
            if its >= maxit:
                break
        kk = k + 1
        yv = np.linalg.solve(np.triu(H[:kk, :kk]), g[:kk])
        x += yv @ Z[:kk]
        if done:
            break
        matvec(x, w)
        r = b - w
    return x, its


def _start(inf, w, inC, bound, b1, b2):
    """FASTSIM-like start tractions (2, ny, nx) of the Newton iteration.

    Parameters
    ----------
    inf : Influence
        Influence numbers of the grid.
    w : ndarray, shape (2, ny, nx)
        Rigid slip [-].
    inC : ndarray of bool, shape (ny, nx)
        Contact set.
    bound : ndarray, shape (ny, nx)
        Traction bound [Pa].
    b1, b2 : float
        B_xx(0), B_yy(0) [1/Pa].

    Returns
    -------
    ndarray, shape (2, ny, nx)

    Notes
    -----
    The march of :func:`_march_guess` with the stiffness of one element
    (1/b1, 1/b2: the preconditioner's nearest-neighbour model) gives the
    shape q of the full-adhesion tractions; their size, the factor c
    minimising |w + c B q| on the contact set (one product), stands in for
    the long-range compliance (FASTSIM's flexibility L). The tractions are
    then marched again with the stiffness c/b and cut to the traction bound.
    Zero where that fails (no rigid slip).
    """
    ny, nx = inC.shape
    q = np.zeros((2, ny, nx))
    _march_guess(w, inC, np.full((ny, nx), np.inf), 1.0 / b1, 1.0 / b2, q)
    bq = inf.slip_product(q)
    den = float((bq[:, inC] ** 2).sum())
    c = -float((w[:, inC] * bq[:, inC]).sum()) / den if den > 0.0 else 0.0
    if not c > 0.0:
        return np.zeros((2, ny, nx))
    _march_guess(w, inC, bound, c / b1, c / b2, q)
    return q


def _forcing(eta_prev, f2, f2_prev, target, affine):
    """GMRES tolerance of one Newton step: Eisenstat & Walker's choice 2.

    Parameters
    ----------
    eta_prev : float or None
        The previous step's tolerance (None on the first step).
    f2, f2_prev : float
        |F| (2-norm) now and before the previous step (f2_prev None on the first step).
    target : float
        The 2-norm of F that meets the stopping test.
    affine : bool
        No element slides: F is affine near the iterate and one step, solved
        to ``target``, ends the iteration unless elements start to slide.

    Returns
    -------
    float
        ``0.9 (|F_k| / |F_k-1|)^2``, kept from falling faster than the
        previous value allows (safeguard ``0.9 eta_prev^2`` when above 0.1),
        capped at 0.5, 0.3 on the first step; never below the tolerance that
        already gives ``target`` (no oversolving on the last step), and that
        tolerance itself when ``affine``. S. C. Eisenstat and H. F. Walker,
        "Choosing the forcing terms in an inexact Newton method", SIAM J. Sci.
        Comput. 17 (1996) 16-32.
    """
    floor = target / f2
    if affine:
        return floor
    if eta_prev is None or f2_prev is None:
        e = 0.3
    else:
        e = 0.9 * (f2 / f2_prev) ** 2
        if 0.9 * eta_prev**2 > 0.1:
            e = max(e, 0.9 * eta_prev**2)
    return max(min(e, 0.5), floor)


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
    and a backtracking line search on |F| (2-norm) whose trial points are cut
    back to the traction bound (:func:`_clip`). rho = 2 / (B_xx(0) + B_yy(0)).
    The steps are inexact: GMRES stops at the Eisenstat-Walker tolerance of
    :func:`_forcing` (loose while the slip area still moves, tight near the
    solution, never tighter than the stopping test needs). Without
    ``p_init`` the iteration starts from the FASTSIM-like tractions of
    :func:`_start`. Measured (40 x 40 Hertz patch, partial slip): 7 Newton
    steps, 53 GMRES iterations in all, 64 FFT products.
    """
    x = np.asarray(x, dtype=float)
    y = np.asarray(y, dtype=float)
    pn = np.asarray(pn, dtype=float)
    ny, nx = pn.shape
    inC = pn > 0.0
    bound = mu * np.where(inC, pn, 0.0)
    w = np.empty((2, ny, nx))
    w[0] = xi - phi * y[:, None]
    w[1] = eta + phi * x[None, :]
    b1 = inf.bxx[ny - 1, nx - 1]
    b2 = inf.byy[ny - 1, nx - 1]
    rho = 2.0 / (b1 + b2)
    rb1 = rho * b1
    rb2 = rho * b2
    if p_init is not None:
        p = np.stack([np.where(inC, p_init[0], 0.0), np.where(inC, p_init[1], 0.0)])
    else:
        p = _start(inf, w, inC, bound, b1, b2)
    # residual scale: the traction bound, or the traction whose own slip would be the
    # rigid slip (small creepage: the tractions are far below the bound)
    wmax = np.sqrt(w[0] ** 2 + w[1] ** 2)[inC].max() if inC.any() else 0.0
    scale = bound.max()
    if wmax > 0.0:
        scale = min(scale, wmax * rho)
    scale = max(scale, 1e-300)

    def residual(p):
        """F, Proj, D, slip mask, |F| (2-norm) and max |F| / scale at tractions p."""
        f = np.empty((2, ny, nx))
        q = np.empty((2, ny, nx))
        D = np.empty((3, ny, nx))
        slide = np.empty((ny, nx), dtype=np.bool_)
        sumsq, absmax = _residual(p, w + inf.slip_product(p), rho, bound, inC, f, q, D, slide)
        return f, q, D, slide, math.sqrt(sumsq), absmax / scale

    f, q, D, slide, f2, fn = residual(p)
    its = 0
    kry = 0
    eta_k = None
    f2_old = None
    trial = np.empty((2, ny, nx))
    for its in range(1, maxit + 1):
        if fn < tol:
            its -= 1
            break

        def matvec(v, out, D=D):
            u = v.reshape(2, ny, nx)
            _jac_apply(u, inf.slip_product(u), rho, D, inC, out.reshape(2, ny, nx))

        def prec(r, out, D=D):
            _precond(r.reshape(2, ny, nx), inC, D, rb1, rb2, out.reshape(2, ny, nx))

        eta_k = _forcing(eta_k, f2, f2_old, tol * scale, not slide[inC].any())
        d, k = _gmres(matvec, prec, -f.ravel(), eta_k, 300)
        kry += k
        d = d.reshape(2, ny, nx)
        # backtracking on |F| (2-norm), the trial points cut back to the traction bound
        # (closer to the solution, which is within it)
        alpha = 1.0
        for _ in range(12):
            _clip(p, d, alpha, bound, trial)
            new = residual(trial)
            if new[4] < f2 or alpha < 1e-3:
                break
            alpha *= 0.5
        f2_old = f2
        p = trial.copy()
        f, q, D, slide, f2, fn = new
    # return the projected iterate q = Proj(p - rho s) (exactly within the bound; differs
    # from p by |F|)
    px = np.where(inC, q[0], 0.0)
    py = np.where(inC, q[1], 0.0)
    sx, sy = inf.slip(px, py, w[0], w[1])
    state = np.where(inC, np.where(slide, 2, 1), 0).astype(np.int8)
    stick = state != 2
    sx = np.where(stick, 0.0, sx)
    sy = np.where(stick, 0.0, sy)
    return px, py, sx, sy, state, {"iterations": its, "krylov": kry, "residual": float(fn),
                                   "converged": fn < tol}
