"""Interpenetration regions of the contacts found by the search (numba kernels).

For every active contact, the part of the wheel's trace line
(:mod:`railsim.contact.trace`) around its gap minimum where the wheel
penetrates the rail: from the minimum outwards to the first zero of the
vertical gap, or to the ridge (largest gap) between it and the nearest other
active minimum when the gap stays negative up to it (the two overlap regions
join). The samples, uniform in the wheel profile coordinate, carry the wheel
and rail points, slopes, arc lengths and curvatures the non-Hertzian normal
models need (layout ``RH_*``/``RG_*`` in :mod:`railsim.contact.layout`).
Called by :func:`railsim.contact.search.search_wheelset` with the coarse scan
of the wheel still in ``work``.
"""

from __future__ import annotations

import numpy as np
from numba import njit

from railsim.contact import layout as L
from railsim.contact.trace import _gap_at, _trace_point
from railsim.profiles.profile import table_eval


@njit(cache=True)
def _zero_between(k, ya, ga, yb, gb, wt, wy0, wdy, rt, ry0, rdy, rn, r0, dtc, hg, cy, cz,
                  ax, ay, az, b1x, b1y, b1z, b2y, b2z, q):
    """Zero of the continuous vertical gap between ya (gap ga) and yb (gap gb) of opposite
    signs, by the Illinois variant of regula falsi (to 1e-9 m in y_w)."""
    side = 0
    yc = ya
    for it in range(40):
        yc = (ya * gb - yb * ga) / (gb - ga)
        if abs(yb - ya) < 1e-9:
            break
        gc = _gap_at(k, yc, wt, wy0, wdy, rt, ry0, rdy, rn, r0, dtc, hg, cy, cz, ax, ay, az, b1x, b1y,
                     b1z, b2y, b2z, q)
        if gc == 0.0:
            break
        if (gc > 0.0) == (gb > 0.0):
            yb, gb = yc, gc
            if side == -1:
                ga *= 0.5
            side = -1
        else:
            ya, ga = yc, gc
            if side == 1:
                gb *= 0.5
            side = 1
        if abs(gc) < 1e-12:
            break
    return yc


@njit(cache=True)
def _ridge_between(k, ya, yb, wt, wy0, wdy, rt, ry0, rdy, rn, r0, dtc, hg, cy, cz,
                   ax, ay, az, b1x, b1y, b1z, b2y, b2z, q):
    """Largest vertical gap on [ya, yb] (the ridge between two minima), by golden-section
    search on a dense start grid; returns (y, gap)."""
    nscan = 16
    best = ya
    gbest = -1e9
    for i in range(nscan + 1):
        yi = ya + (yb - ya) * i / nscan
        gi = _gap_at(k, yi, wt, wy0, wdy, rt, ry0, rdy, rn, r0, dtc, hg, cy, cz, ax, ay, az, b1x, b1y,
                     b1z, b2y, b2z, q)
        if gi > gbest:
            gbest = gi
            best = yi
    h = (yb - ya) / nscan
    lo = max(ya, best - h)
    hi = min(yb, best + h)
    gr = 0.6180339887498949
    x1 = hi - gr * (hi - lo)
    x2 = lo + gr * (hi - lo)
    f1 = _gap_at(k, x1, wt, wy0, wdy, rt, ry0, rdy, rn, r0, dtc, hg, cy, cz, ax, ay, az, b1x, b1y, b1z,
                 b2y, b2z, q)
    f2 = _gap_at(k, x2, wt, wy0, wdy, rt, ry0, rdy, rn, r0, dtc, hg, cy, cz, ax, ay, az, b1x, b1y, b1z,
                 b2y, b2z, q)
    for it in range(30):
        if hi - lo < 1e-8:
            break
        if f1 > f2:
            hi, x2, f2 = x2, x1, f1
            x1 = hi - gr * (hi - lo)
            f1 = _gap_at(k, x1, wt, wy0, wdy, rt, ry0, rdy, rn, r0, dtc, hg, cy, cz, ax, ay, az, b1x, b1y,
                         b1z, b2y, b2z, q)
        else:
            lo, x1, f1 = x1, x2, f2
            x2 = lo + gr * (hi - lo)
            f2 = _gap_at(k, x2, wt, wy0, wdy, rt, ry0, rdy, rn, r0, dtc, hg, cy, cz, ax, ay, az, b1x, b1y,
                         b1z, b2y, b2z, q)
    if f1 > f2:
        return x1, f1
    return x2, f2


@njit(cache=True)
def _region_limit(k, c, dirn, out, work, ncoarse, y_first, h, wt, wy0, wdy, nw, rt, ry0, rdy, rn, r0,
                  dtc, hg, cy, cz, ax, ay, az, b1x, b1y, b1z, b2y, b2z, q):
    """One end of slot c's region in direction dirn (-1: towards smaller y_w).

    Returns (y_w of the limit, vertical gap there, neighbour slot across a ridge or -1,
    ST_EDGE when the scanned range ended first)."""
    yc = out[k, c, L.Y_W]
    gc = out[k, c, L.GAP_V]
    ylo_tab = wy0
    yhi_tab = wy0 + wdy * (nw - 1)
    # nearest other active minimum in this direction
    ynb = 1e9 * dirn
    nb = -1
    for c2 in range(L.MAXC):
        if c2 == c or out[k, c2, L.ACTIVE] == 0.0:
            continue
        y2 = out[k, c2, L.Y_W]
        if (y2 - yc) * dirn > 0.0 and abs(y2 - yc) < abs(ynb - yc):
            ynb = y2
            nb = c2
    # walk the coarse samples from the minimum outwards
    j = int(np.floor((yc - y_first) / h))
    if dirn > 0.0:
        j += 1
    step = 1 if dirn > 0.0 else -1
    yprev = yc
    gprev = gc
    known = True  # gprev is the continuous gap at yprev (else only the coarse sample's sign)
    while 0 <= j < ncoarse:
        yj = y_first + h * j
        if (yj - yc) * dirn <= 0.0:
            j += step
            continue
        if nb >= 0 and (yj - ynb) * dirn >= 0.0:
            break  # reached the neighbour's minimum with the gap still negative
        outside = work[j] >= 1e8  # beyond the rail table: the continuous gap extrapolates the rail
        # the coarse samples (linear rail) tell the sign away from a crossing; the continuous gap
        # is evaluated only near one (coarse gap above -2 um)
        if not outside and work[j] < -2e-6:
            yprev = yj
            known = False
            j += step
            continue
        gj = _gap_at(k, yj, wt, wy0, wdy, rt, ry0, rdy, rn, r0, dtc, hg, cy, cz, ax, ay, az,
                     b1x, b1y, b1z, b2y, b2z, q)
        if gj >= 0.0:
            if not known:
                gprev = _gap_at(k, yprev, wt, wy0, wdy, rt, ry0, rdy, rn, r0, dtc, hg, cy, cz, ax, ay, az,
                                b1x, b1y, b1z, b2y, b2z, q)
            yz = _zero_between(k, yprev, gprev, yj, gj, wt, wy0, wdy, rt, ry0, rdy, rn, r0, dtc, hg, cy,
                               cz, ax, ay, az, b1x, b1y, b1z, b2y, b2z, q)
            return yz, 0.0, -1, 0
        if outside:  # still penetrating beyond the rail table: the region runs off the rail
            return yj, gj, -1, L.ST_EDGE
        yprev = yj
        gprev = gj
        known = True
        j += step
    if not known:
        gprev = _gap_at(k, yprev, wt, wy0, wdy, rt, ry0, rdy, rn, r0, dtc, hg, cy, cz, ax, ay, az,
                        b1x, b1y, b1z, b2y, b2z, q)
    if nb >= 0 and abs(ynb - yc) < 1e8:
        a_, b_ = (ynb, yc) if dirn < 0.0 else (yc, ynb)
        yr, gr = _ridge_between(k, a_, b_, wt, wy0, wdy, rt, ry0, rdy, rn, r0, dtc, hg, cy, cz,
                                ax, ay, az, b1x, b1y, b1z, b2y, b2z, q)
        if gr >= 0.0:  # the coarse samples missed a positive ridge: the zero before it
            yz = _zero_between(k, yc, gc, yr, gr, wt, wy0, wdy, rt, ry0, rdy, rn, r0, dtc, hg, cy, cz,
                               ax, ay, az, b1x, b1y, b1z, b2y, b2z, q)
            return yz, 0.0, -1, 0
        return yr, gr, nb, 0
    # end of the scanned range with the gap still negative
    return min(max(yprev, ylo_tab), yhi_tab), gprev, -1, L.ST_EDGE


@njit(cache=True)
def regions(k, out, reg, nsamp, work, ncoarse, i0, stride, wt, wy0, wdy, nw, rt, ry0, rdy, rn, r0, dtc,
             hg, cy, cz, ax, ay, az, b1x, b1y, b1z, b2y, b2z, q):
    """Interpenetration region of every active contact of wheel k (layout ``RH_*``, ``RG_*``).

    The region of slot c runs from its gap minimum outwards in both directions to the first
    zero of the vertical gap, or to the ridge (largest gap) between it and the nearest other
    active minimum when the gap stays negative up to that minimum (the two overlap regions
    join; the ridge is where they are split). Brackets come from the coarse scan in ``work``
    (still holding the scan of this wheel), zeros and ridges are refined on the continuous
    tables. The samples are uniform in y_w between the limits. Returns ST_EDGE when a region
    reaches the end of the scanned range.
    """
    sig = 1.0 if k == 0 else -1.0
    st = 0
    h = wdy * stride
    y_first = wy0 + wdy * stride * i0  # y_w of coarse sample 0
    ns = nsamp
    if ns > L.MAXS_REGION:
        ns = L.MAXS_REGION
    if ns < 3:
        ns = 3
    for c in range(L.MAXC):
        o = out[k, c]
        if o[L.ACTIVE] == 0.0:
            continue
        ylo_, rlo, nblo, e1 = _region_limit(k, c, -1.0, out, work, ncoarse, y_first, h, wt, wy0, wdy, nw,
                                            rt, ry0, rdy, rn, r0, dtc, hg, cy, cz, ax, ay, az, b1x, b1y,
                                            b1z, b2y, b2z, q)
        yhi_, rhi, nbhi, e2 = _region_limit(k, c, 1.0, out, work, ncoarse, y_first, h, wt, wy0, wdy, nw,
                                            rt, ry0, rdy, rn, r0, dtc, hg, cy, cz, ax, ay, az, b1x, b1y,
                                            b1z, b2y, b2z, q)
        st |= e1 | e2
        # samples
        R = reg[k, c]
        R[0, L.RH_N] = ns
        R[0, L.RH_YW_LO] = ylo_
        R[0, L.RH_YW_HI] = yhi_
        R[0, L.RH_RIDGE_LO] = rlo
        R[0, L.RH_RIDGE_HI] = rhi
        R[0, L.RH_NB_LO] = nblo
        R[0, L.RH_NB_HI] = nbhi
        R[0, L.RH_DREF] = 0.0
        dmax = 0.0
        imax = 1
        for i in range(ns):
            yw = ylo_ + (yhi_ - ylo_) * i / (ns - 1)
            F, dF, d2F, sw = table_eval(wt, wy0, wdy, yw)
            px, py, pz, r = _trace_point(sig, yw, F, dF, r0, dtc, cy, cz, ax, ay, az, b1x, b1y, b1z, b2y,
                                         b2z, q)
            eta = sig * py - hg
            zr, dzr, d2zr, sr_ = table_eval(rt, ry0, rdy, eta)
            cg = 1.0 / np.sqrt(1.0 + dzr * dzr)
            S = R[i + 1]
            S[L.RG_YW] = yw
            S[L.RG_WX] = px
            S[L.RG_WY] = py
            S[L.RG_WZ] = pz
            S[L.RG_RZ] = zr
            S[L.RG_RSL] = sig * dzr
            S[L.RG_GAP] = pz - zr
            S[L.RG_SW] = sw
            S[L.RG_SR] = sr_
            q1 = 1.0 + dF * dF
            sq1 = np.sqrt(q1)
            S[L.RG_KWX] = 1.0 / (r * sq1)
            S[L.RG_KWY] = -d2F / (q1 * sq1)
            S[L.RG_KRY] = -d2zr * cg * cg * cg
            S[L.RG_R] = r
            S[L.RG_WYC] = py - cy
            S[L.RG_WZC] = pz - cz
            if zr - pz > dmax:
                dmax = zr - pz
                imax = i + 1
        # slope of the projected wheel curve dz/dy by differences of the samples (second order,
        # one-sided at the ends)
        for i in range(ns):
            if i == 0:
                dyy = -3.0 * R[1, L.RG_WY] + 4.0 * R[2, L.RG_WY] - R[3, L.RG_WY]
                dzz = -3.0 * R[1, L.RG_WZ] + 4.0 * R[2, L.RG_WZ] - R[3, L.RG_WZ]
            elif i == ns - 1:
                dyy = 3.0 * R[ns, L.RG_WY] - 4.0 * R[ns - 1, L.RG_WY] + R[ns - 2, L.RG_WY]
                dzz = 3.0 * R[ns, L.RG_WZ] - 4.0 * R[ns - 1, L.RG_WZ] + R[ns - 2, L.RG_WZ]
            else:
                dyy = R[i + 2, L.RG_WY] - R[i, L.RG_WY]
                dzz = R[i + 2, L.RG_WZ] - R[i, L.RG_WZ]
            R[i + 1, L.RG_WSL] = dzz / dyy if dyy != 0.0 else 0.0
        R[0, L.RH_Y_LO] = R[1, L.RG_WY]
        R[0, L.RH_Y_HI] = R[ns, L.RG_WY]
        R[0, L.RH_IMAX] = imax
        R[0, L.RH_DMAX] = dmax
    return st
