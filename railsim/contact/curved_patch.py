"""The curved contact patch of seed 000 ("Railway dynamics with curved contact patch").

The normal contact of a wheel whose patch lies on a curved surface (conformal
contact at the flange root, worn profiles), where the normal turns across the
patch. Numba kernels on the search's region samples (:mod:`railsim.contact.search`,
layout ``RG_*``).

Steps, with seed 000's equation numbers
    1. Interpenetration region: the limits u_w,lower, u_w,upper on the wheel
       (and the rail points below them) come from the search: zeros of the
       vertical gap along the wheel's trace line, or the ridge to a
       neighbouring minimum.
    2. Arc length of the rail profile across the region, L_r (eq. 1), and of
       the yaw-dependent wheel curve, L_w (eq. 2). The wheel curve is the
       trace line of the wheel of revolution (its points whose normal has no
       component along the rail) projected on the rail's cross-section plane,
       which is the curve eq. 2 parametrises; both lengths are integrated
       numerically along the region samples (chords of the samples; with
       41 samples the chord error is below 1e-7 relative for the S1002/60E1
       curvatures).
    3. Both curves are divided into N_S equal arc-length spaces; the mid points
       of corresponding wheel and rail points trace the mid-surface s of the
       patch (Fig. 2c), which is resampled at equal arc length (the points of
       step 2 are not equally spaced on it).
    4. Per strip i (centre at arc (i + 1/2) ds of the mid-surface) the angle
       theta_i of the mid-surface (eq. 5, from the chord of the resampled
       points around it, a central difference), the normal
       n_i = (-sin theta_i, cos theta_i) and tangent (cos theta_i, sin theta_i)
       (eqs. 3-4) in the track y-z plane, oriented towards the wheel.
    5. Penetration of the strip along its own normal, delta_cp(s_i): the
       distance between the intersections of the normal line through the
       strip centre with the rail and the wheel curves (Newton on their cubic
       Hermite graphs; Fig. 2e).
    6. Patch limits s_s, s_e where delta_cp(s) = (1 - eps) delta_max (eq. 6),
       by linear interpolation between strip centres; the strips keep the
       grid of step 4, the first and last are cut at the limits and so are
       narrower (as the paper says), their centre moved to the middle of the
       part inside.
    7. Strip leading edge x_L(s_i) = sqrt(2 R_w(s_i) [delta_cp(s_i) - (1 - eps)
       delta_max]) with R_w the wheel's radius of curvature in the rolling
       direction at the strip (eq. 7).
    8. Strip forces by Sun et al.'s integral (eq. 8,
       :func:`railsim.contact.strip_integrals.sun_forces`).
    9. The normal force is the VECTOR sum of the strip forces, f_n = sum f_i n_i
       (eq. 9): its magnitude and direction define the contact's normal force
       and normal.
    10. Damping eqs. 10-11 (:func:`damping_factor`), applied by the engine
        with the penetration velocity of the patch.

Choices the paper leaves open (and why)
    * N_S: the number of strips across the WHOLE interpenetration region
      (option ``strips``, default 20): the patch gets the strips between its
      limits, fewer than N_S; a region is far wider than its patch only when
      the penetration is very non-uniform.
    * eps: 0.55, the value of Kik and Piotrowski's virtual penetration
      (the paper's reference [7]); the option ``epsilon`` changes it.
    * delta_max: the largest strip penetration of the region; where two
      regions of one wheel join, the reference depth of
      :mod:`railsim.contact.patch` (continuous through a split).
    * the unrolled lateral coordinate u of eq. 8 (the distance s_i - eta
      between strips): the wheel profile arc length at the strip, common to
      every region of the wheel, so the strips of two patches of one wheel
      (tread and flange) interact in eq. 8 like those of one patch
      (seed 004 §4.6.2: a two-point contact is one coupled problem) and the
      force stays continuous when a patch splits in two.
    * R_w: cos(gamma_w) / r of the wheel of revolution at the strip; the rail
      is straight along the track (its curvature in plan, 1/R, is neglected).
    * eq. 11's damping factor at zero penetration velocity is (1 + c_e) / 2, so
      a statically loaded patch carries that fraction of its elastic force and
      settles a little deeper; v0 (option ``tolerance_velocity``) defaults to
      0.01 m/s, c_e to 0.5.
"""

from __future__ import annotations

import math

from numba import njit

from railsim.contact import layout as L
from railsim.contact.patch import reference_depth
from railsim.contact.strip_integrals import sun_forces_flat

EPSILON = 0.55


@njit(cache=True)
def damping_factor(delta_dot, restitution, v0):
    """Seed 000 eqs. (10)-(11): factor c_d of the elastic normal force.

    ``delta_dot`` is the penetration velocity [m/s] (positive while the
    penetration grows), ``restitution`` the coefficient c_e, ``v0`` the
    tolerance velocity [m/s]: c_d = c_e for delta_dot <= -v0, 1 for
    delta_dot >= v0, and c_e + (1 - c_e)(3 r^2 - 2 r^3) with
    r = (delta_dot + v0) / (2 v0) between.
    """
    if delta_dot <= -v0:
        return restitution
    if delta_dot >= v0:
        return 1.0
    r = (delta_dot + v0) / (2.0 * v0)
    return restitution + (1.0 - restitution) * (3.0 * r * r - 2.0 * r * r * r)


# scratch layout of curved_patch_wheel's ``work`` (offsets; flat indexing, no array views, whose
# reference counting costs more than the loops they serve here)
_M = L.MAXS_REGION
_Q = L.MAXSTRIP + 1
_NW = L.NSTRIPS_WHEEL
_CW = 0  #: wheel curve arc length at the region samples (M)
_CR = _CW + _M  #: rail curve arc length (M)
_MY = _CR + _M  #: mid points of the equal spaces, y (Q)
_MZ = _MY + _Q  #: ... z (Q)
_CM = _MZ + _Q  #: their arc length (Q)
_QY = _CM + _Q  #: mid-surface resampled at equal arc length, y (Q)
_QZ = _QY + _Q  #: ... z (Q)
_DL = _QZ + _Q  #: penetration at the grid's strip centres (Q)
_GNY = _DL + _Q  #: normal of the grid's segments, y (Q)
_GNZ = _GNY + _Q  #: ... z (Q)
_AU = _GNZ + _Q  #: strips of the wheel for eq. 8: u, w, x_L, delta, f, p0 (NW each)
_AW = _AU + _NW
_AXL = _AW + _NW
_AD = _AXL + _NW
_AF = _AD + _NW
_AP = _AF + _NW
_SW = _AP + _NW  #: scratch of the strip integrals and of _grid_penetrations (4 NW >= 6 Q)
_MO = _SW + 4 * _NW  #: :func:`_monotone` of each slot's region (MAXC), kept for step 9
#: floats of ``work`` curved_patch_wheel uses
WORK_SIZE = _MO + L.MAXC


@njit(cache=True)
def _segment_normal(w, oy, oz, m, wyc, wzc):
    """Normal (eq. 3) of the resampled mid-surface on its segment m, oriented towards the wheel.

    The points are ``w[oy + m]``, ``w[oz + m]``. The tangent is the chord q_m -> q_m+1
    (eq. 4-5: theta from the curve's slope, here a central difference at the strip centre);
    the wheel centre lies at the point minus (wyc, wzc), the wheel sample's offset from the
    centre.
    """
    ty = w[oy + m + 1] - w[oy + m]
    tz = w[oz + m + 1] - w[oz + m]
    tl = math.sqrt(ty * ty + tz * tz)
    ny = -tz / tl
    nz = ty / tl
    if -(ny * wyc + nz * wzc) < 0.0:
        ny = -ny
        nz = -nz
    return ny, nz


@njit(cache=True)
def _walk(w, o, n, s, lo):
    """Index i and fraction u of arc length s in the non-decreasing cumulative lengths
    ``w[o + 0 .. o + n-1]``, searched from the index ``lo`` of the previous (smaller or
    equal) s.

    The same (i, u) as a bisection: i is the unique index with cum[i] <= s < cum[i+1]
    (ends clamped: s <= cum[0] gives (0, 0), s >= cum[n-1] gives (n-2, 1)). Returns (i, u).
    """
    if s <= w[o]:
        return 0, 0.0
    if s >= w[o + n - 1]:
        return n - 2, 1.0
    while lo > 0 and w[o + lo] > s:
        lo -= 1
    while w[o + lo + 1] <= s:
        lo += 1
    d = w[o + lo + 1] - w[o + lo]
    return lo, (s - w[o + lo]) / d if d > 0.0 else 0.0


@njit(cache=True)
def _monotone(R, n):
    """+1 / -1 when the region's sample y (RG_WY, rows 1..n) never decreases / never increases
    in the direction :func:`railsim.contact.patch.graph_eval` takes (up when y_n > y_1), else 0."""
    up = R[n, L.RG_WY] > R[1, L.RG_WY]
    for i in range(1, n):
        d = R[i + 1, L.RG_WY] - R[i, L.RG_WY]
        if (d < 0.0) if up else (d > 0.0):
            return 0
        if d != d:
            return 0
    return 1 if up else -1


@njit(cache=True)
def _locate(R, n, y, lo, mono):
    """Interval row lo (1..n-1) of y among the region's sample y, from the hint lo.

    For monotone samples (``mono`` = +1 up, -1 down, :func:`_monotone`) the interval
    :func:`railsim.contact.patch.graph_eval`'s bisection finds is unique: with its test
    P(i) = (y_i <= y) == up true on a prefix of the rows, the last row of rows 2..n-1 where P
    holds, row 1 when there is none. A walk from any hint with the same test ends on the same
    row. ``mono`` = 0 falls back to the bisection.
    """
    if mono > 0:
        while lo > 1 and not (R[lo, L.RG_WY] <= y):
            lo -= 1
        while lo < n - 1 and R[lo + 1, L.RG_WY] <= y:
            lo += 1
        return lo
    if mono < 0:
        while lo > 1 and R[lo, L.RG_WY] <= y:
            lo -= 1
        while lo < n - 1 and not (R[lo + 1, L.RG_WY] <= y):
            lo += 1
        return lo
    up = R[n, L.RG_WY] > R[1, L.RG_WY]
    lo = 1
    hi = n
    while hi - lo > 1:
        mid = (lo + hi) // 2
        if (R[mid, L.RG_WY] <= y) == up:
            lo = mid
        else:
            hi = mid
    return lo


@njit(cache=True)
def _grid_penetrations(R, n, ns, wyc, wzc, mono, w):
    """Steps 4-5 on the grid: normal (eq. 3) and penetration of strip m = 0..ns-1.

    The penetration is the distance between the intersections of the normal line through the
    strip centre with the rail and the wheel graphs: :func:`railsim.contact.patch.line_graph`
    on each, the same Newton steps from t = 0 with the same cubic Hermite arithmetic, so the
    same results. Written out here and run step by step over all 2 ns lines (a Newton step of
    one line does not wait for the previous line's last step); the interval of each evaluation
    is searched (:func:`_locate`) from the interval of the line's previous one, and the first
    step of the two lines of a strip (both at its centre) shares the interval and the Hermite
    basis. Reads the resampled mid-surface and fills the penetrations and normals of
    curved_patch_wheel's ``w`` (layout ``_QY`` ...); returns (largest penetration, its strip).
    """
    # line (m, side) is line q = 2 m + side; its parameter at _SW + 2Q + q, its interval row
    # at _SW + 4Q + q (0 once converged); the strip centres at _SW, _SW + Q
    oc = _SW
    ot = _SW + 2 * _Q
    ol = _SW + 4 * _Q
    for m in range(ns):
        w[oc + m] = 0.5 * (w[_QY + m] + w[_QY + m + 1])
        w[oc + _Q + m] = 0.5 * (w[_QZ + m] + w[_QZ + m + 1])
        ny, nz = _segment_normal(w, _QY, _QZ, m, wyc, wzc)
        w[_GNY + m] = ny
        w[_GNZ + m] = nz
    lo = 1
    for m in range(ns):
        py = w[oc + m]
        pz = w[oc + _Q + m]
        ny = w[_GNY + m]
        nz = w[_GNZ + m]
        # the first Newton step of both lines: t = 0, y = py, one interval and one set of
        # Hermite basis values for the rail and the wheel graph
        if mono > 0:
            while lo > 1 and not (R[lo, L.RG_WY] <= py):
                lo -= 1
            while lo < n - 1 and R[lo + 1, L.RG_WY] <= py:
                lo += 1
        elif mono < 0:
            while lo > 1 and R[lo, L.RG_WY] <= py:
                lo -= 1
            while lo < n - 1 and not (R[lo + 1, L.RG_WY] <= py):
                lo += 1
        else:
            lo = _locate(R, n, py, lo, mono)
        hi = lo + 1
        ya = R[lo, L.RG_WY]
        yb = R[hi, L.RG_WY]
        h = yb - ya
        u = 0.0
        b0 = b1 = b2 = b3 = d0 = d1 = d2 = d3 = 0.0
        if h != 0.0:
            u = (py - ya) / h
            u2 = u * u
            u3 = u2 * u
            b0 = 2 * u3 - 3 * u2 + 1
            b1 = u3 - 2 * u2 + u
            b2 = -2 * u3 + 3 * u2
            b3 = u3 - u2
            d0 = 6 * u2 - 6 * u
            d1 = 3 * u2 - 4 * u + 1
            d2 = -6 * u2 + 6 * u
            d3 = 3 * u2 - 2 * u
        for side in range(2):
            q = 2 * m + side
            if side == 0:
                zcol = L.RG_RZ
                scol = L.RG_RSL
            else:
                zcol = L.RG_WZ
                scol = L.RG_WSL
            if h == 0.0:
                z = R[lo, zcol]
                sl = R[lo, scol]
            elif u < 0.0:
                z = R[lo, zcol] + R[lo, scol] * (py - ya)
                sl = R[lo, scol]
            elif u > 1.0:
                z = R[hi, zcol] + R[hi, scol] * (py - yb)
                sl = R[hi, scol]
            else:
                za = R[lo, zcol]
                zb = R[hi, zcol]
                ma = R[lo, scol] * h
                mb = R[hi, scol] * h
                z = b0 * za + b1 * ma + b2 * zb + b3 * mb
                sl = (d0 * za + d1 * ma + d2 * zb + d3 * mb) / h
            t = 0.0
            f = z - (pz + t * nz)
            d = sl * ny - nz
            w[ot + q] = t
            w[ol + q] = 0.0
            if d != 0.0:
                step = f / d
                w[ot + q] = t - step
                if not (abs(step) < 1e-9):
                    w[ol + q] = lo
    for it in range(1, 8):
        nact = 0
        for q in range(2 * ns):
            lo = int(w[ol + q])
            if lo == 0:
                continue
            m = q >> 1
            if q & 1:
                zcol = L.RG_WZ
                scol = L.RG_WSL
            else:
                zcol = L.RG_RZ
                scol = L.RG_RSL
            py = w[oc + m]
            ny = w[_GNY + m]
            nz = w[_GNZ + m]
            t = w[ot + q]
            y = py + t * ny
            if mono > 0:
                while lo > 1 and not (R[lo, L.RG_WY] <= y):
                    lo -= 1
                while lo < n - 1 and R[lo + 1, L.RG_WY] <= y:
                    lo += 1
            elif mono < 0:
                while lo > 1 and R[lo, L.RG_WY] <= y:
                    lo -= 1
                while lo < n - 1 and not (R[lo + 1, L.RG_WY] <= y):
                    lo += 1
            else:
                lo = _locate(R, n, y, lo, mono)
            hi = lo + 1
            ya = R[lo, L.RG_WY]
            yb = R[hi, L.RG_WY]
            h = yb - ya
            if h == 0.0:
                z = R[lo, zcol]
                sl = R[lo, scol]
            else:
                u = (y - ya) / h
                if u < 0.0:
                    z = R[lo, zcol] + R[lo, scol] * (y - ya)
                    sl = R[lo, scol]
                elif u > 1.0:
                    z = R[hi, zcol] + R[hi, scol] * (y - yb)
                    sl = R[hi, scol]
                else:
                    za = R[lo, zcol]
                    zb = R[hi, zcol]
                    ma = R[lo, scol] * h
                    mb = R[hi, scol] * h
                    u2 = u * u
                    u3 = u2 * u
                    z = ((2 * u3 - 3 * u2 + 1) * za + (u3 - 2 * u2 + u) * ma + (-2 * u3 + 3 * u2) * zb
                         + (u3 - u2) * mb)
                    sl = ((6 * u2 - 6 * u) * za + (3 * u2 - 4 * u + 1) * ma + (-6 * u2 + 6 * u) * zb
                          + (3 * u2 - 2 * u) * mb) / h
            f = z - (w[oc + _Q + m] + t * nz)
            d = sl * ny - nz
            if d == 0.0:
                w[ol + q] = 0.0
                continue
            step = f / d
            w[ot + q] = t - step
            if abs(step) < 1e-9:
                w[ol + q] = 0.0
            else:
                w[ol + q] = lo
                nact += 1
        if nact == 0:
            break
    dmax = 0.0
    imax = 0
    for m in range(ns):
        dm = w[ot + 2 * m] - w[ot + 2 * m + 1]
        w[_DL + m] = dm
        if dm > dmax:
            dmax = dm
            imax = m
    return dmax, imax


@njit(cache=True)
def _finish_patch(out, k, c, strips, r0, n, fy_sum, fz_sum, cy, cz, R, nsamp, mono):
    """:func:`railsim.contact.patch.finish_slot` for slot c of wheel k (its strips at rows
    r0 .. r0 + n - 1), the same arithmetic: resultant, force-weighted point, equivalent ellipse,
    double-elliptic shape and the profile coordinates of the point. Written with direct
    indexing (no array views) and one interval search (:func:`_locate`) for the three region
    columns read at the point (finish_slot's three ``sample_interp``)."""
    fn = math.sqrt(fy_sum * fy_sum + fz_sum * fz_sum)
    ftot = 0.0
    xc = 0.0
    yc = 0.0
    zc = 0.0
    area = 0.0
    width = 0.0
    pmax = 0.0
    for j in range(r0, r0 + n):
        f = strips[k, j, L.SP_FN]
        ftot += f
        xc += f * strips[k, j, L.SP_XC]
        yc += f * strips[k, j, L.SP_PY]
        zc += f * strips[k, j, L.SP_PZ]
        area += 2.0 * strips[k, j, L.SP_XL] * strips[k, j, L.SP_W]
        width += strips[k, j, L.SP_W]
        if strips[k, j, L.SP_P0] > pmax:
            pmax = strips[k, j, L.SP_P0]
    out[k, c, L.NSTRIP] = n
    if ftot <= 0.0 or fn <= 0.0:
        out[k, c, L.FN] = 0.0
        out[k, c, L.A] = 0.0
        out[k, c, L.B] = 0.0
        out[k, c, L.PMAX] = 0.0
        return
    xc /= ftot
    yc /= ftot
    zc /= ftot
    # double-elliptic shape around the longest strip (strips run along increasing u)
    jmax = r0
    for j in range(r0, r0 + n):
        if strips[k, j, L.SP_XL] > strips[k, jmax, L.SP_XL]:
            jmax = j
    jl = r0 + n - 1
    ulo = strips[k, r0, L.SP_U] - 0.5 * strips[k, r0, L.SP_W]
    uhi = strips[k, jl, L.SP_U] + 0.5 * strips[k, jl, L.SP_W]
    if ulo > uhi:
        ulo, uhi = uhi, ulo
    out[k, c, L.AMAX] = strips[k, jmax, L.SP_XL]
    out[k, c, L.B1] = strips[k, jmax, L.SP_U] - ulo
    out[k, c, L.B2] = uhi - strips[k, jmax, L.SP_U]
    # profile coordinates at the force-weighted point
    sig_ = 1.0 if out[k, c, L.Y] >= 0.0 else -1.0
    if nsamp >= 3:
        out[k, c, L.Y_R] += sig_ * (yc - out[k, c, L.Y])
        i = _locate(R, nsamp, yc, 1, mono)
        h = R[i + 1, L.RG_WY] - R[i, L.RG_WY]
        t = 0.0
        if h != 0.0:
            t = (yc - R[i, L.RG_WY]) / h
            if t < 0.0:
                t = 0.0
            elif t > 1.0:
                t = 1.0
        out[k, c, L.Y_W] = (1.0 - t) * R[i, L.RG_YW] + t * R[i + 1, L.RG_YW]
        out[k, c, L.S_W] = (1.0 - t) * R[i, L.RG_SW] + t * R[i + 1, L.RG_SW]
        out[k, c, L.S_R] = (1.0 - t) * R[i, L.RG_SR] + t * R[i + 1, L.RG_SR]
    ny = fy_sum / fn
    nz = fz_sum / fn
    out[k, c, L.FN] = fn
    out[k, c, L.NX] = 0.0
    out[k, c, L.NY] = ny
    out[k, c, L.NZ] = nz
    out[k, c, L.T1X] = 1.0
    out[k, c, L.T1Y] = 0.0
    out[k, c, L.T1Z] = 0.0
    out[k, c, L.T2X] = 0.0
    out[k, c, L.T2Y] = nz
    out[k, c, L.T2Z] = -ny
    # contact angle: + when the normal tilts towards the track centre (frames.py); the
    # search's convention: n_y = -sig sin(gamma) for the wheel on side sig
    sig = 1.0 if out[k, c, L.Y] >= 0.0 else -1.0
    out[k, c, L.GAMMA] = math.atan2(-sig * ny, nz)
    out[k, c, L.X] = xc
    out[k, c, L.Y] = yc
    out[k, c, L.Z] = zc
    out[k, c, L.RX] = xc
    out[k, c, L.RY] = yc - cy
    out[k, c, L.RZ] = zc - cz
    b = 0.5 * width
    out[k, c, L.B] = b
    out[k, c, L.A] = area / (math.pi * b) if b > 0.0 else 0.0
    out[k, c, L.PMAX] = pmax


@njit(cache=True)
def curved_patch_wheel(k, out, reg, strips, E, nu, eps, nstrip, p_min, cy, cz, stab, work):
    """Curved contact patches of every active contact of wheel k (seed 000).

    Parameters
    ----------
    k : int
        Wheel (0 left, 1 right).
    out, reg, strips : ndarray
        Contact rows, regions and strip rows of the wheelset
        (:mod:`railsim.contact.layout`). Active slots get FN (elastic, eq. 9),
        the resultant normal, the force-weighted contact point, the equivalent
        ellipse and their strips.
    E, nu : float
        Young's modulus [Pa] and Poisson's ratio.
    eps : float
        Correction factor of eq. 6.
    nstrip : int
        N_S, strips across the interpenetration region (<= MAXSTRIP).
    p_min : float
        The search's smallest separating ridge [m].
    cy, cz : float
        Wheelset centre, track frame [m].
    stab : ndarray
        Influence table (:func:`railsim.contact.strip_integrals.influence_table`).
    work : ndarray
        Scratch, at least :data:`WORK_SIZE` floats.
    """
    if nstrip > L.MAXSTRIP:
        nstrip = L.MAXSTRIP
    if nstrip < 2:
        nstrip = 2
    w = work
    nall = 0
    for c in range(L.MAXC):
        out[k, c, L.NSTRIP] = 0.0
        if out[k, c, L.ACTIVE] == 0.0:
            continue
        R = reg[k, c]
        n = int(R[0, L.RH_N])
        if n < 3:
            out[k, c, L.FN] = 0.0
            continue
        # 2. arc lengths of wheel and rail curves across the region (eqs. 1-2)
        sw_ = 0.0
        sr_ = 0.0
        w[_CW] = 0.0
        w[_CR] = 0.0
        for i in range(1, n):
            dy = R[i + 1, L.RG_WY] - R[i, L.RG_WY]
            sw_ = sw_ + math.sqrt(dy * dy + (R[i + 1, L.RG_WZ] - R[i, L.RG_WZ]) ** 2)
            sr_ = sr_ + math.sqrt(dy * dy + (R[i + 1, L.RG_RZ] - R[i, L.RG_RZ]) ** 2)
            w[_CW + i] = sw_
            w[_CR + i] = sr_
        # 3. N_S equal spaces on both; mid points; the mid-surface's arc length
        ns = nstrip
        iw = 0
        ir = 0
        cm = 0.0
        for m in range(ns + 1):
            iw, uw = _walk(w, _CW, n, sw_ * m / ns, iw)
            ir, ur = _walk(w, _CR, n, sr_ * m / ns, ir)
            wy = (1.0 - uw) * R[iw + 1, L.RG_WY] + uw * R[iw + 2, L.RG_WY]
            wz = (1.0 - uw) * R[iw + 1, L.RG_WZ] + uw * R[iw + 2, L.RG_WZ]
            ry = (1.0 - ur) * R[ir + 1, L.RG_WY] + ur * R[ir + 2, L.RG_WY]
            rz = (1.0 - ur) * R[ir + 1, L.RG_RZ] + ur * R[ir + 2, L.RG_RZ]
            my = 0.5 * (wy + ry)
            mz = 0.5 * (wz + rz)
            if m > 0:
                cm = cm + math.sqrt((my - w[_MY + m - 1]) ** 2 + (mz - w[_MZ + m - 1]) ** 2)
            w[_MY + m] = my
            w[_MZ + m] = mz
            w[_CM + m] = cm
        Lm = cm
        if Lm <= 0.0:
            out[k, c, L.FN] = 0.0
            continue
        ds = Lm / ns
        # resampled mid-surface at equal arc length: points q_m at m ds
        i = 0
        for m in range(ns + 1):
            i, u = _walk(w, _CM, ns + 1, m * ds, i)
            w[_QY + m] = (1.0 - u) * w[_MY + i] + u * w[_MY + i + 1]
            w[_QZ + m] = (1.0 - u) * w[_MZ + i] + u * w[_MZ + i + 1]
        # 4.-5. strip centres, normals and penetrations on the grid
        wyc = R[1, L.RG_WYC]
        wzc = R[1, L.RG_WZC]
        mono = _monotone(R, n)
        w[_MO + c] = mono
        dmax, imax = _grid_penetrations(R, n, ns, wyc, wzc, mono, w)
        if dmax <= 0.0:
            out[k, c, L.FN] = 0.0
            continue
        dref = reference_depth(k, c, reg, dmax, p_min)
        thr = (1.0 - eps) * dref
        if w[_DL + imax] <= thr:
            out[k, c, L.FN] = 0.0
            continue
        # 6. patch limits around the deepest strip (eq. 6), in mid-surface arc length
        m_lo = imax
        while m_lo > 0 and w[_DL + m_lo - 1] > thr:
            m_lo -= 1
        m_hi = imax
        while m_hi < ns - 1 and w[_DL + m_hi + 1] > thr:
            m_hi += 1
        if m_lo > 0:
            ss = (m_lo - 0.5 + (thr - w[_DL + m_lo - 1]) / (w[_DL + m_lo] - w[_DL + m_lo - 1])) * ds
        else:
            ss = 0.0
        if m_hi < ns - 1:
            se = (m_hi + 0.5 + (w[_DL + m_hi] - thr) / (w[_DL + m_hi] - w[_DL + m_hi + 1])) * ds
        else:
            se = Lm
        mstart = int(ss / ds)
        mend = int(se / ds)
        if mend > ns - 1:
            mend = ns - 1
        r0 = L.STRIP0[c]
        cnt = 0
        ls = 1
        for m in range(mstart, mend + 1):
            lo = max(m * ds, ss)
            hi = min((m + 1) * ds, se)
            if hi <= lo:
                continue
            sc = 0.5 * (lo + hi)
            # position and normal at sc on the resampled mid-surface; penetration by
            # linear interpolation between the grid's strip centres
            i = int(sc / ds)
            u = sc / ds - i
            if i > ns - 1:
                i = ns - 1
                u = 1.0
            py = (1.0 - u) * w[_QY + i] + u * w[_QY + i + 1]
            pz = (1.0 - u) * w[_QZ + i] + u * w[_QZ + i + 1]
            ny = w[_GNY + i]
            nz = w[_GNZ + i]
            g = sc / ds - 0.5
            j = int(math.floor(g))
            if j < 0:
                j = 0
            if j > ns - 2:
                j = ns - 2
            v = g - j
            dj = (1.0 - v) * w[_DL + j] + v * w[_DL + j + 1]
            pen = dj - thr
            # region columns at py, linear between the samples (patch.sample_interp)
            if mono > 0:
                while ls > 1 and not (R[ls, L.RG_WY] <= py):
                    ls -= 1
                while ls < n - 1 and R[ls + 1, L.RG_WY] <= py:
                    ls += 1
            elif mono < 0:
                while ls > 1 and R[ls, L.RG_WY] <= py:
                    ls -= 1
                while ls < n - 1 and not (R[ls + 1, L.RG_WY] <= py):
                    ls += 1
            else:
                ls = _locate(R, n, py, ls, mono)
            hs = R[ls + 1, L.RG_WY] - R[ls, L.RG_WY]
            tf = 0.0
            if hs != 0.0:
                tf = (py - R[ls, L.RG_WY]) / hs
                if tf < 0.0:
                    tf = 0.0
                elif tf > 1.0:
                    tf = 1.0
            kwx = (1.0 - tf) * R[ls, L.RG_KWX] + tf * R[ls + 1, L.RG_KWX]
            xl = math.sqrt(2.0 * pen / kwx) if pen > 0.0 and kwx > 0.0 else 0.0
            su = (1.0 - tf) * R[ls, L.RG_SW] + tf * R[ls + 1, L.RG_SW]
            row = r0 + cnt
            strips[k, row, L.SP_U] = su
            strips[k, row, L.SP_W] = hi - lo
            strips[k, row, L.SP_XL] = xl
            strips[k, row, L.SP_XC] = (1.0 - tf) * R[ls, L.RG_WX] + tf * R[ls + 1, L.RG_WX]
            strips[k, row, L.SP_PY] = py
            strips[k, row, L.SP_PZ] = pz
            strips[k, row, L.SP_NY] = ny
            strips[k, row, L.SP_NZ] = nz
            strips[k, row, L.SP_DELTA] = dj
            strips[k, row, L.SP_FX] = 0.0
            strips[k, row, L.SP_FY] = 0.0
            w[_AU + nall] = su
            w[_AW + nall] = hi - lo
            w[_AXL + nall] = xl
            w[_AD + nall] = dj
            nall += 1
            cnt += 1
        out[k, c, L.NSTRIP] = cnt
        out[k, c, L.DELTA] = dmax
    # 8. Sun et al.'s strip forces, all strips of the wheel in one problem (eq. 8)
    if nall > 0:
        sun_forces_flat(nall, w, _AU, _AW, _AXL, _AD, _AF, _AP, _SW, E, nu, stab)
    # 9. vector sum per contact
    j = 0
    for c in range(L.MAXC):
        cnt = int(out[k, c, L.NSTRIP])
        if out[k, c, L.ACTIVE] == 0.0 or cnt == 0:
            if out[k, c, L.ACTIVE] != 0.0:
                out[k, c, L.FN] = 0.0
            continue
        r0 = L.STRIP0[c]
        fy = 0.0
        fz = 0.0
        for m in range(cnt):
            f = w[_AF + j]
            strips[k, r0 + m, L.SP_FN] = f
            strips[k, r0 + m, L.SP_P0] = w[_AP + j]
            fy += f * strips[k, r0 + m, L.SP_NY]
            fz += f * strips[k, r0 + m, L.SP_NZ]
            j += 1
        R = reg[k, c]
        nr = int(R[0, L.RH_N])
        # a slot with strips went through step 4, which stored its region's _monotone
        _finish_patch(out, k, c, strips, r0, cnt, fy, fz, cy, cz, R, nr, int(w[_MO + c]))
