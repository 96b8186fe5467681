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
from railsim.contact.patch import finish_slot, line_graph, reference_depth, sample_interp
from railsim.contact.strip_integrals import sun_forces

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


@njit(cache=True)
def _segment_normal(qy, qz, m, wyc, wzc):
    """Normal (eq. 3) of the resampled mid-surface on its segment m, oriented towards the wheel.

    The tangent is the chord q_m -> q_m+1 (eq. 4-5: theta from the curve's slope, here
    a central difference at the strip centre); the wheel centre lies at the point minus
    (wyc, wzc), the wheel sample's offset from the centre.
    """
    ty = qy[m + 1] - qy[m]
    tz = qz[m + 1] - qz[m]
    tl = math.sqrt(ty * ty + tz * tz)
    ny = -tz / tl
    nz = ty / tl
    if -(ny * wyc + nz * wzc) < 0.0:
        ny = -ny
        nz = -nz
    return ny, nz


@njit(cache=True)
def _along(cum, n, s):
    """Index i and fraction u of arc length s in the cumulative lengths cum[0..n-1]."""
    if s <= cum[0]:
        return 0, 0.0
    if s >= cum[n - 1]:
        return n - 2, 1.0
    lo = 0
    hi = n - 1
    while hi - lo > 1:
        mid = (lo + hi) // 2
        if cum[mid] <= s:
            lo = mid
        else:
            hi = mid
    d = cum[lo + 1] - cum[lo]
    return lo, (s - cum[lo]) / d if d > 0.0 else 0.0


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
        Scratch, at least 6 * MAXS_REGION + 12 * MAXSTRIP floats.
    """
    if nstrip > L.MAXSTRIP:
        nstrip = L.MAXSTRIP
    if nstrip < 2:
        nstrip = 2
    M = L.MAXS_REGION
    cw = work[0:M]
    cr = work[M:2 * M]
    my = work[2 * M:3 * M]
    mz = work[3 * M:4 * M]
    cm = work[4 * M:5 * M]
    o1 = 5 * M
    Q = L.MAXSTRIP + 1
    qy = work[o1:o1 + Q]
    qz = work[o1 + Q:o1 + 2 * Q]
    o2 = o1 + 2 * Q
    dl = work[o2:o2 + Q]  # penetration at the strip centres of the grid
    o3 = o2 + Q
    NW = L.NSTRIPS_WHEEL
    au = work[o3:o3 + NW]
    aw = work[o3 + NW:o3 + 2 * NW]
    axl = work[o3 + 2 * NW:o3 + 3 * NW]
    ad = work[o3 + 3 * NW:o3 + 4 * NW]
    af = work[o3 + 4 * NW:o3 + 5 * NW]
    ap = work[o3 + 5 * NW:o3 + 6 * NW]
    nall = 0
    for c in range(L.MAXC):
        o = out[k, c]
        o[L.NSTRIP] = 0.0
        if o[L.ACTIVE] == 0.0:
            continue
        R = reg[k, c]
        n = int(R[0, L.RH_N])
        if n < 3:
            o[L.FN] = 0.0
            continue
        # 2. arc lengths of wheel and rail curves across the region (eqs. 1-2)
        cw[0] = 0.0
        cr[0] = 0.0
        for i in range(1, n):
            dy = R[i + 1, L.RG_WY] - R[i, L.RG_WY]
            cw[i] = cw[i - 1] + math.sqrt(dy * dy + (R[i + 1, L.RG_WZ] - R[i, L.RG_WZ]) ** 2)
            cr[i] = cr[i - 1] + math.sqrt(dy * dy + (R[i + 1, L.RG_RZ] - R[i, L.RG_RZ]) ** 2)
        # 3. N_S equal spaces on both; mid points; the mid-surface's arc length
        ns = nstrip
        for m in range(ns + 1):
            iw, uw = _along(cw, n, cw[n - 1] * m / ns)
            ir, ur = _along(cr, n, cr[n - 1] * m / ns)
            wy = (1.0 - uw) * R[iw + 1, L.RG_WY] + uw * R[iw + 2, L.RG_WY]
            wz = (1.0 - uw) * R[iw + 1, L.RG_WZ] + uw * R[iw + 2, L.RG_WZ]
            ry = (1.0 - ur) * R[ir + 1, L.RG_WY] + ur * R[ir + 2, L.RG_WY]
            rz = (1.0 - ur) * R[ir + 1, L.RG_RZ] + ur * R[ir + 2, L.RG_RZ]
            my[m] = 0.5 * (wy + ry)
            mz[m] = 0.5 * (wz + rz)
            cm[m] = 0.0 if m == 0 else cm[m - 1] + math.sqrt((my[m] - my[m - 1]) ** 2 + (mz[m] - mz[m - 1]) ** 2)
        Lm = cm[ns]
        if Lm <= 0.0:
            o[L.FN] = 0.0
            continue
        ds = Lm / ns
        # resampled mid-surface at equal arc length: points q_m at m ds
        for m in range(ns + 1):
            i, u = _along(cm, ns + 1, m * ds)
            qy[m] = (1.0 - u) * my[i] + u * my[i + 1]
            qz[m] = (1.0 - u) * mz[i] + u * mz[i + 1]
        # 4.-5. strip centres, normals and penetrations on the grid
        wyc = R[1, L.RG_WYC]
        wzc = R[1, L.RG_WZC]
        dmax = 0.0
        imax = 0
        for m in range(ns):
            py = 0.5 * (qy[m] + qy[m + 1])
            pz = 0.5 * (qz[m] + qz[m + 1])
            ny, nz = _segment_normal(qy, qz, m, wyc, wzc)
            t_r = line_graph(R, n, L.RG_RZ, L.RG_RSL, py, pz, ny, nz)
            t_w = line_graph(R, n, L.RG_WZ, L.RG_WSL, py, pz, ny, nz)
            dl[m] = t_r - t_w
            if dl[m] > dmax:
                dmax = dl[m]
                imax = m
        if dmax <= 0.0:
            o[L.FN] = 0.0
            continue
        dref = reference_depth(k, c, reg, dmax, p_min)
        thr = (1.0 - eps) * dref
        if dl[imax] <= thr:
            o[L.FN] = 0.0
            continue
        # 6. patch limits around the deepest strip (eq. 6), in mid-surface arc length
        m_lo = imax
        while m_lo > 0 and dl[m_lo - 1] > thr:
            m_lo -= 1
        m_hi = imax
        while m_hi < ns - 1 and dl[m_hi + 1] > thr:
            m_hi += 1
        if m_lo > 0:
            ss = (m_lo - 0.5 + (thr - dl[m_lo - 1]) / (dl[m_lo] - dl[m_lo - 1])) * ds
        else:
            ss = 0.0
        if m_hi < ns - 1:
            se = (m_hi + 0.5 + (dl[m_hi] - thr) / (dl[m_hi] - dl[m_hi + 1])) * ds
        else:
            se = Lm
        mstart = int(ss / ds)
        mend = int(se / ds)
        if mend > ns - 1:
            mend = ns - 1
        S = strips[k, L.STRIP0[c]:L.STRIP0[c] + L.MAXSTRIP]
        cnt = 0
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
            py = (1.0 - u) * qy[i] + u * qy[i + 1]
            pz = (1.0 - u) * qz[i] + u * qz[i + 1]
            ny, nz = _segment_normal(qy, qz, i, wyc, wzc)
            g = sc / ds - 0.5
            j = int(math.floor(g))
            if j < 0:
                j = 0
            if j > ns - 2:
                j = ns - 2
            v = g - j
            dj = (1.0 - v) * dl[j] + v * dl[j + 1]
            pen = dj - thr
            kwx = sample_interp(R, n, L.RG_KWX, py)
            xl = math.sqrt(2.0 * pen / kwx) if pen > 0.0 and kwx > 0.0 else 0.0
            Sj = S[cnt]
            Sj[L.SP_U] = sample_interp(R, n, L.RG_SW, py)
            Sj[L.SP_W] = hi - lo
            Sj[L.SP_XL] = xl
            Sj[L.SP_XC] = sample_interp(R, n, L.RG_WX, py)
            Sj[L.SP_PY] = py
            Sj[L.SP_PZ] = pz
            Sj[L.SP_NY] = ny
            Sj[L.SP_NZ] = nz
            Sj[L.SP_DELTA] = dj
            Sj[L.SP_FX] = 0.0
            Sj[L.SP_FY] = 0.0
            au[nall] = Sj[L.SP_U]
            aw[nall] = hi - lo
            axl[nall] = xl
            ad[nall] = dj
            nall += 1
            cnt += 1
        o[L.NSTRIP] = cnt
        o[L.DELTA] = dmax
    # 8. Sun et al.'s strip forces, all strips of the wheel in one problem (eq. 8)
    if nall > 0:
        sun_forces(nall, au, aw, axl, ad, E, nu, stab, af, ap)
    # 9. vector sum per contact
    j = 0
    for c in range(L.MAXC):
        o = out[k, c]
        cnt = int(o[L.NSTRIP])
        if o[L.ACTIVE] == 0.0 or cnt == 0:
            if o[L.ACTIVE] != 0.0:
                o[L.FN] = 0.0
            continue
        S = strips[k, L.STRIP0[c]:L.STRIP0[c] + L.MAXSTRIP]
        fy = 0.0
        fz = 0.0
        for m in range(cnt):
            S[m, L.SP_FN] = af[j]
            S[m, L.SP_P0] = ap[j]
            fy += af[j] * S[m, L.SP_NY]
            fz += af[j] * S[m, L.SP_NZ]
            j += 1
        R = reg[k, c]
        finish_slot(o, S, cnt, fy, fz, cy, cz, R, int(R[0, L.RH_N]))
