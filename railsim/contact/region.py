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
from railsim.contact.trace import _trace_point
from railsim.profiles.profile import table_at as _table_at
from railsim.profiles.profile import table_cell as _table_cell

#: kinds of a region limit (:func:`_region_limit`): final, zero of the gap in a bracket, ridge
_LIMIT, _ZERO, _RIDGE = 0, 1, 2


@njit(cache=True, inline="always")
def _gap(k, yw, wtab, wy0, wdy, rtab, ry0, rdy, rn, r0, dtc, hg, cy, cz,
         ax, ay, az, b1x, b1y, b1z, b2y, b2z, q):
    """Continuous vertical gap at wheel coordinate yw: :func:`railsim.contact.trace._gap_at`
    with its two table interpolations (:func:`railsim.profiles.profile.table_eval`, here
    :func:`railsim.profiles.profile.table_cell` and ``table_at``, inlined) and the trace point
    (:func:`railsim.contact.trace._trace_point`) written out, the same arithmetic and results.
    No call is left inside, so numba keeps no reference counts on the tables around one: their
    atomic updates cost more than this arithmetic in the root searches that call it in a loop
    (:func:`_zero_between`, the search's Brent minimisation). It is itself inlined into its
    callers (numba IR), which saves passing some forty arguments per evaluation."""
    sig = 1.0 if k == 0 else -1.0
    i, u = _table_cell(wtab.shape[0], wy0, wdy, yw)
    F, dF, d2F, sw = _table_at(wtab, wy0, wdy, yw, i, u)
    # px, py, pz, r = _trace_point(...), written out (px is not needed)
    uu = sig * (dtc + yw)
    r = r0 + F
    rp = sig * dF
    ct = rp * ax / q
    if ct > 1.0:
        ct = 1.0
    elif ct < -1.0:
        ct = -1.0
    st = np.sqrt(1.0 - ct * ct)
    py = cy + uu * ay + r * (ct * b1y + st * b2y)
    pz = cz + uu * az + r * (ct * b1z + st * b2z)
    eta = sig * py - hg
    # rail table at eta: height
    i, u = _table_cell(rtab.shape[0], ry0, rdy, eta)
    zr, dzr, d2zr, sr_ = _table_at(rtab, ry0, rdy, eta, i, u)
    return pz - zr


@njit(cache=True, inline="always")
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
        gc = _gap(k, yc, wt, wy0, wdy, rt, ry0, rdy, rn, r0, dtc, hg, cy, cz, ax, ay, az, b1x, b1y,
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


@njit(cache=True, inline="always")
def _zero_pair(k, ya1, ga1, yb1, gb1, ya2, ga2, yb2, gb2, wt, wy0, wdy, rt, ry0, rdy, rn, r0, dtc, hg, cy,
               cz, ax, ay, az, b1x, b1y, b1z, b2y, b2z, q):
    """:func:`_zero_between` on two brackets at once (the two ends of a region): each search
    takes exactly the steps it takes alone, step by step together, so the processor overlaps
    the two gap evaluations of a step (a search alone waits on one after the other).
    Returns (zero of bracket 1, zero of bracket 2)."""
    side1 = 0
    side2 = 0
    yc1 = ya1
    yc2 = ya2
    run1 = True
    run2 = True
    for it in range(40):
        if run1:
            yc1 = (ya1 * gb1 - yb1 * ga1) / (gb1 - ga1)
            if abs(yb1 - ya1) < 1e-9:
                run1 = False
        if run2:
            yc2 = (ya2 * gb2 - yb2 * ga2) / (gb2 - ga2)
            if abs(yb2 - ya2) < 1e-9:
                run2 = False
        if not (run1 or run2):
            break
        gc1 = 0.0
        gc2 = 0.0
        if run1:
            gc1 = _gap(k, yc1, wt, wy0, wdy, rt, ry0, rdy, rn, r0, dtc, hg, cy, cz, ax, ay, az, b1x, b1y,
                       b1z, b2y, b2z, q)
        if run2:
            gc2 = _gap(k, yc2, wt, wy0, wdy, rt, ry0, rdy, rn, r0, dtc, hg, cy, cz, ax, ay, az, b1x, b1y,
                       b1z, b2y, b2z, q)
        if run1:
            if gc1 == 0.0:
                run1 = False
            else:
                if (gc1 > 0.0) == (gb1 > 0.0):
                    yb1, gb1 = yc1, gc1
                    if side1 == -1:
                        ga1 *= 0.5
                    side1 = -1
                else:
                    ya1, ga1 = yc1, gc1
                    if side1 == 1:
                        gb1 *= 0.5
                    side1 = 1
                if abs(gc1) < 1e-12:
                    run1 = False
        if run2:
            if gc2 == 0.0:
                run2 = False
            else:
                if (gc2 > 0.0) == (gb2 > 0.0):
                    yb2, gb2 = yc2, gc2
                    if side2 == -1:
                        ga2 *= 0.5
                    side2 = -1
                else:
                    ya2, ga2 = yc2, gc2
                    if side2 == 1:
                        gb2 *= 0.5
                    side2 = 1
                if abs(gc2) < 1e-12:
                    run2 = False
    return yc1, yc2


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
        gi = _gap(k, yi, wt, wy0, wdy, rt, ry0, rdy, rn, r0, dtc, hg, cy, cz, ax, ay, az, b1x, b1y,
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
    f1 = _gap(k, x1, wt, wy0, wdy, rt, ry0, rdy, rn, r0, dtc, hg, cy, cz, ax, ay, az, b1x, b1y, b1z,
              b2y, b2z, q)
    f2 = _gap(k, x2, wt, wy0, wdy, rt, ry0, rdy, rn, r0, dtc, hg, cy, cz, ax, ay, az, b1x, b1y, b1z,
              b2y, b2z, q)
    # golden-section steps, two at a time: after a step the bracket of the next one is known up
    # to the comparison that waits for the new value, so the new point and both candidates of
    # the next step are evaluated together (the processor overlaps the three evaluations) and
    # the next step then takes the candidate its comparison picks (the same points,
    # comparisons and results as one step at a time)
    it = 0
    while it < 30:
        if hi - lo < 1e-8:
            break
        if f1 > f2:
            hi, x2, f2 = x2, x1, f1
            x1 = hi - gr * (hi - lo)
            slot = 1
            p = x1
        else:
            lo, x1, f1 = x1, x2, f2
            x2 = lo + gr * (hi - lo)
            slot = 2
            p = x2
        it += 1
        if it >= 30 or hi - lo < 1e-8:  # no further step: the new point only
            fp = _gap(k, p, wt, wy0, wdy, rt, ry0, rdy, rn, r0, dtc, hg, cy, cz, ax, ay, az, b1x, b1y,
                      b1z, b2y, b2z, q)
            if slot == 1:
                f1 = fp
            else:
                f2 = fp
            break
        xa = x2 - gr * (x2 - lo)  # the next step's new x1 if f1 > f2
        xb = x1 + gr * (hi - x1)  # its new x2 otherwise
        fp = _gap(k, p, wt, wy0, wdy, rt, ry0, rdy, rn, r0, dtc, hg, cy, cz, ax, ay, az, b1x, b1y,
                  b1z, b2y, b2z, q)
        fa = _gap(k, xa, wt, wy0, wdy, rt, ry0, rdy, rn, r0, dtc, hg, cy, cz, ax, ay, az, b1x, b1y,
                  b1z, b2y, b2z, q)
        fb = _gap(k, xb, wt, wy0, wdy, rt, ry0, rdy, rn, r0, dtc, hg, cy, cz, ax, ay, az, b1x, b1y,
                  b1z, b2y, b2z, q)
        if slot == 1:
            f1 = fp
        else:
            f2 = fp
        if f1 > f2:
            hi, x2, f2 = x2, x1, f1
            x1 = xa
            f1 = fa
        else:
            lo, x1, f1 = x1, x2, f2
            x2 = xb
            f2 = fb
        it += 1
    if f1 > f2:
        return x1, f1
    return x2, f2


@njit(cache=True)
def _region_limit(k, c, dirn, out, work, ncoarse, y_first, h, wt, wy0, wdy, nw, rt, ry0, rdy, rn, r0,
                  dtc, hg, cy, cz, ax, ay, az, b1x, b1y, b1z, b2y, b2z, q):
    """One end of slot c's region in direction dirn (-1: towards smaller y_w).

    Returns (y_w of the limit, vertical gap there, neighbour slot across a ridge or -1,
    ST_EDGE when the scanned range ended first, kind, ya, ga, yb, gb). ``kind`` is
    :data:`_LIMIT` when y and the gap are the limit, :data:`_ZERO` when the limit is the zero
    of the gap in the bracket (ya, ga), (yb, gb), for the caller to find
    (:func:`_zero_between`, or :func:`_zero_pair` for both ends at once), and :data:`_RIDGE`
    when the gap stays negative up to the neighbour's minimum: the limit then comes from the
    ridge between ya < yb (the two minima; :func:`_ridge_limit`). y, the gap (and ga, gb of a
    ridge) are then 0.0."""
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
        gj = _gap(k, yj, wt, wy0, wdy, rt, ry0, rdy, rn, r0, dtc, hg, cy, cz, ax, ay, az,
                  b1x, b1y, b1z, b2y, b2z, q)
        if gj >= 0.0:
            if not known:
                gprev = _gap(k, yprev, wt, wy0, wdy, rt, ry0, rdy, rn, r0, dtc, hg, cy, cz, ax, ay, az,
                             b1x, b1y, b1z, b2y, b2z, q)
            return 0.0, 0.0, -1, 0, _ZERO, yprev, gprev, yj, gj
        if outside:  # still penetrating beyond the rail table: the region runs off the rail
            return yj, gj, -1, L.ST_EDGE, _LIMIT, 0.0, 0.0, 0.0, 0.0
        yprev = yj
        gprev = gj
        known = True
        j += step
    if nb >= 0 and abs(ynb - yc) < 1e8:
        a_, b_ = (ynb, yc) if dirn < 0.0 else (yc, ynb)
        return 0.0, 0.0, nb, 0, _RIDGE, a_, 0.0, b_, 0.0
    # end of the scanned range with the gap still negative
    if not known:
        gprev = _gap(k, yprev, wt, wy0, wdy, rt, ry0, rdy, rn, r0, dtc, hg, cy, cz, ax, ay, az,
                     b1x, b1y, b1z, b2y, b2z, q)
    return min(max(yprev, ylo_tab), yhi_tab), gprev, -1, L.ST_EDGE, _LIMIT, 0.0, 0.0, 0.0, 0.0


@njit(cache=True)
def _ridge_limit(k, c, out, nb, ya, yb, memo, wt, wy0, wdy, rt, ry0, rdy, rn, r0, dtc, hg, cy, cz,
                 ax, ay, az, b1x, b1y, b1z, b2y, b2z, q):
    """The limit of slot c's region on its side towards the neighbour slot nb when
    :func:`_region_limit` reported :data:`_RIDGE`: the ridge between the minima ya < yb
    (:func:`_ridge_between`), or the zero before it when the coarse samples missed a positive
    ridge.

    ``memo`` is (ya, yb, y, gap) of the last ridge found in this wheel's regions: the
    neighbour's region has the same ridge on its side towards c (the same minima), so it is
    searched once. Returns the limit as :func:`_region_limit` does (y, gap, neighbour, kind,
    ya, ga, yb, gb; no ST_EDGE), then the updated memo.
    """
    ma, mb, yr, gr = memo
    if ya != ma or yb != mb:
        yr, gr = _ridge_between(k, ya, yb, wt, wy0, wdy, rt, ry0, rdy, rn, r0, dtc, hg, cy, cz,
                                ax, ay, az, b1x, b1y, b1z, b2y, b2z, q)
    memo = (ya, yb, yr, gr)
    if gr >= 0.0:  # the coarse samples missed a positive ridge: the zero before it
        return 0.0, 0.0, -1, _ZERO, out[k, c, L.Y_W], out[k, c, L.GAP_V], yr, gr, memo
    return yr, gr, nb, _LIMIT, 0.0, 0.0, 0.0, 0.0, memo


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
    memo = (np.nan, np.nan, 0.0, 0.0)  # the last ridge (_ridge_limit)
    for c in range(L.MAXC):
        if out[k, c, L.ACTIVE] == 0.0:
            continue
        ylo_, rlo, nblo, e1, m1, a1, ga1, b1_, gb1 = _region_limit(
            k, c, -1.0, out, work, ncoarse, y_first, h, wt, wy0, wdy, nw, rt, ry0, rdy, rn, r0, dtc, hg, cy,
            cz, ax, ay, az, b1x, b1y, b1z, b2y, b2z, q)
        yhi_, rhi, nbhi, e2, m2, a2, ga2, b2_, gb2 = _region_limit(
            k, c, 1.0, out, work, ncoarse, y_first, h, wt, wy0, wdy, nw, rt, ry0, rdy, rn, r0, dtc, hg, cy,
            cz, ax, ay, az, b1x, b1y, b1z, b2y, b2z, q)
        if m1 == _RIDGE:
            ylo_, rlo, nblo, m1, a1, ga1, b1_, gb1, memo = _ridge_limit(
                k, c, out, nblo, a1, b1_, memo, wt, wy0, wdy, rt, ry0, rdy, rn, r0, dtc, hg, cy, cz, ax, ay,
                az, b1x, b1y, b1z, b2y, b2z, q)
        if m2 == _RIDGE:
            yhi_, rhi, nbhi, m2, a2, ga2, b2_, gb2, memo = _ridge_limit(
                k, c, out, nbhi, a2, b2_, memo, wt, wy0, wdy, rt, ry0, rdy, rn, r0, dtc, hg, cy, cz, ax, ay,
                az, b1x, b1y, b1z, b2y, b2z, q)
        z1 = m1 == _ZERO
        z2 = m2 == _ZERO
        if z1 and z2:
            ylo_, yhi_ = _zero_pair(k, a1, ga1, b1_, gb1, a2, ga2, b2_, gb2, wt, wy0, wdy, rt, ry0, rdy, rn, r0,
                                    dtc, hg, cy, cz, ax, ay, az, b1x, b1y, b1z, b2y, b2z, q)
        elif z1:
            ylo_ = _zero_between(k, a1, ga1, b1_, gb1, wt, wy0, wdy, rt, ry0, rdy, rn, r0, dtc, hg, cy, cz,
                                 ax, ay, az, b1x, b1y, b1z, b2y, b2z, q)
        elif z2:
            yhi_ = _zero_between(k, a2, ga2, b2_, gb2, wt, wy0, wdy, rt, ry0, rdy, rn, r0, dtc, hg, cy, cz,
                                 ax, ay, az, b1x, b1y, b1z, b2y, b2z, q)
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
        # the samples in two passes (wheel points, then the rail below them): each pass has a
        # shorter dependency chain per sample than both together, so the processor overlaps
        # samples. Until the second pass, RG_KWX and RG_KWY hold the wheel slope and second
        # derivative.
        nwt = wt.shape[0]
        for i in range(ns):
            row = i + 1
            yw = ylo_ + (yhi_ - ylo_) * i / (ns - 1)
            it, u = _table_cell(nwt, wy0, wdy, yw)
            F, dF, d2F, sw = _table_at(wt, wy0, wdy, yw, it, u)
            px, py, pz, r = _trace_point(sig, yw, F, dF, r0, dtc, cy, cz, ax, ay, az, b1x, b1y, b1z, b2y,
                                         b2z, q)
            R[row, L.RG_YW] = yw
            R[row, L.RG_WX] = px
            R[row, L.RG_WY] = py
            R[row, L.RG_WZ] = pz
            R[row, L.RG_SW] = sw
            R[row, L.RG_R] = r
            R[row, L.RG_WYC] = py - cy
            R[row, L.RG_WZC] = pz - cz
            R[row, L.RG_KWX] = dF
            R[row, L.RG_KWY] = d2F
        nrt = rt.shape[0]
        for i in range(ns):
            row = i + 1
            pz = R[row, L.RG_WZ]
            r = R[row, L.RG_R]
            dF = R[row, L.RG_KWX]
            d2F = R[row, L.RG_KWY]
            eta = sig * R[row, L.RG_WY] - hg
            it, u = _table_cell(nrt, ry0, rdy, eta)
            zr, dzr, d2zr, sr_ = _table_at(rt, ry0, rdy, eta, it, u)
            cg = 1.0 / np.sqrt(1.0 + dzr * dzr)
            R[row, L.RG_RZ] = zr
            R[row, L.RG_RSL] = sig * dzr
            R[row, L.RG_GAP] = pz - zr
            R[row, L.RG_SR] = sr_
            q1 = 1.0 + dF * dF
            sq1 = np.sqrt(q1)
            R[row, L.RG_KWX] = 1.0 / (r * sq1)
            R[row, L.RG_KWY] = -d2F / (q1 * sq1)
            R[row, L.RG_KRY] = -d2zr * cg * cg * cg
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
