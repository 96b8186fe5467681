"""Online wheel-rail contact search for one wheelset (numba kernel).

Method
------
The rail is a prism along the track x axis, so the gap between a wheel and
its rail is the gap between the rail profile and the wheel's silhouette seen
along x. For a wheel of revolution with axle direction ``a`` the silhouette is
traced by the points whose surface normal has no x component (the "trace
line" or contact locus): on the circle of profile coordinate ``y_w`` with
radius ``r`` and ``dr/du = r'`` (``u`` axial) this is the point
``P = c + u a + r (cos(theta) b1 + sin(theta) b2)`` with
``cos(theta) = r' a_x / sqrt(1 - a_x^2)``, where ``b1`` is the unit vector
normal to ``a`` in the plane of ``a`` and ``e_x`` and ``b2 = a x b1`` points
down. Its x coordinate ``a_x (u + r r')`` is the lead of the contact ahead of
the axle that yaw produces; at a flange (large ``r'``) the contact moves
ahead, as seed 001 eq. (1) and its Fig. 1 describe. This is the exact
common-normal condition of seed 001 eq. (1) for a prismatic rail, not a 2D
section through the axle.

Along the trace line the vertical gap ``g(y_w) = P_z - z_rail(P_y)`` is
scanned on the wheel table grid; every separate local minimum (tread,
flange, ...) that penetrates is a contact; the deepest point is always
reported in slot 0 (inactive when it does not penetrate). Each minimum is
refined by successive parabolic interpolation on the continuous (cubic
Hermite) tables. At a minimum of ``g`` the slopes of silhouette and rail
agree, so it is the common-normal point; the normal gap is ``g cos(gamma)``.

The trace line itself is in :mod:`railsim.contact.trace`, the interpenetration
regions handed to the non-Hertzian models in :mod:`railsim.contact.region`.
The kernel allocates nothing: it writes into ``out`` and uses ``work``.
"""

from __future__ import annotations

import numpy as np
from numba import njit

from railsim.contact import layout as L
from railsim.contact.region import _gap as _gap_at  # trace._gap_at with its table lookups written out
from railsim.contact.region import regions as _regions
from railsim.contact.trace import _rail_lin, _trace_point
from railsim.profiles.profile import table_eval

assert L.MAXC == 3  # shared_overlap keeps the slots in a 3-tuple

# geometry parameter vector gp (see WheelsetGeometry): every scalar the search needs, so a
# wheelset's geometry is three arrays (wheel tables, rail tables, gp)
P_R0 = 0  # nominal radius left, right [m] (indices 0, 1)
P_DTC = 2  # lateral distance of the tape circle from the wheelset centre, left, right [m]
P_HALF_GAUGE = 4  # half gauge: lateral position of the gauge points [m]
P_RAIL_BETA = 5  # rail inclination left, right [rad] (for reporting y_r)
P_RAIL_YG = 7  # gauge point y in the rotated rail profile frame, left, right [m]
P_RAIL_ZTOP = 9  # top-of-rail z in the rotated rail profile frame, left, right [m]
P_STRIDE = 11  # coarse scan stride in wheel grid points
P_PROMINENCE = 12  # ridge height separating two contacts [m]
P_WY0, P_WDY, P_WN = 13, 15, 17  # wheel table first y_w, step [m], valid rows; left, right
P_RY0, P_RDY, P_RN = 19, 21, 23  # rail table first eta, step [m], valid rows; left, right
# the rails at the wheelset's station (written per call by the vehicle coupling; zero for a
# nominal track): displacement of each rail in the track frame, lateral (+ left) and vertical
# (+ up) [m], and their slopes along the track d/ds [-]; left, right
P_RAIL_DY, P_RAIL_DZ, P_RAIL_SY, P_RAIL_SZ = 25, 27, 29, 31
NP = 33

SIDE_SIGN = np.array([1.0, -1.0])


@njit(cache=True)
def _brent_min(k, a, x0, b, tol, wt, wy0, wdy, rt, ry0, rdy, rn, r0, dtc, hg, cy, cz,
               ax, ay, az, b1x, b1y, b1z, b2y, b2z, q):
    """Minimum of the continuous vertical gap on [a, b] by Brent's method (parabolic steps
    with golden-section safeguard; R. P. Brent, *Algorithms for Minimization without
    Derivatives*, 1973, ch. 5), to an absolute tolerance ``tol`` [m] in y_w."""
    cgold = 0.3819660112501051
    x = w = v = x0
    fx = _gap_at(k, x, wt, wy0, wdy, rt, ry0, rdy, rn, r0, dtc, hg, cy, cz, ax, ay, az, b1x, b1y, b1z,
                 b2y, b2z, q)
    fw = fv = fx
    d = 0.0
    e = 0.0
    for it in range(60):
        xm = 0.5 * (a + b)
        tol1 = tol + 1e-12 * abs(x)
        tol2 = 2.0 * tol1
        if abs(x - xm) <= tol2 - 0.5 * (b - a):
            break
        use_golden = True
        if abs(e) > tol1:
            r = (x - w) * (fx - fv)
            qq = (x - v) * (fx - fw)
            p = (x - v) * qq - (x - w) * r
            qq = 2.0 * (qq - r)
            if qq > 0.0:
                p = -p
            qq = abs(qq)
            etemp = e
            e = d
            if not (abs(p) >= abs(0.5 * qq * etemp) or p <= qq * (a - x) or p >= qq * (b - x)):
                d = p / qq
                u = x + d
                if u - a < tol2 or b - u < tol2:
                    d = tol1 if xm >= x else -tol1
                use_golden = False
        if use_golden:
            e = (a - x) if x >= xm else (b - x)
            d = cgold * e
        u = x + d if abs(d) >= tol1 else (x + tol1 if d >= 0 else x - tol1)
        fu = _gap_at(k, u, wt, wy0, wdy, rt, ry0, rdy, rn, r0, dtc, hg, cy, cz, ax, ay, az, b1x, b1y,
                     b1z, b2y, b2z, q)
        if fu <= fx:
            if u >= x:
                a = x
            else:
                b = x
            v, fv = w, fw
            w, fw = x, fx
            x, fx = u, fu
        else:
            if u < x:
                a = u
            else:
                b = u
            if fu <= fw or w == x:
                v, fv = w, fw
                w, fw = u, fu
            elif fu <= fv or v == x or v == w:
                v, fv = u, fu
    # polish: one Newton step on g'(x) = 0 from central differences. Near a minimum the gap
    # is flat (g ~ g'' dx^2 / 2), so function values alone locate it only to about
    # sqrt(2 eps_g / g''), tens of nanometres with the gap's round-off; the derivative
    # locates it to about eps_g / (h g''), a nanometre.
    hp = 1e-6
    if x - hp > a - 1e-5 and x + hp < b + 1e-5:
        gm = _gap_at(k, x - hp, wt, wy0, wdy, rt, ry0, rdy, rn, r0, dtc, hg, cy, cz, ax, ay, az, b1x, b1y,
                     b1z, b2y, b2z, q)
        gp = _gap_at(k, x + hp, wt, wy0, wdy, rt, ry0, rdy, rn, r0, dtc, hg, cy, cz, ax, ay, az, b1x, b1y,
                     b1z, b2y, b2z, q)
        curv = (gp - 2.0 * fx + gm) / (hp * hp)
        if curv > 0.0:
            dx = -(gp - gm) / (2.0 * hp) / curv
            if abs(dx) < hp:
                xn = x + dx
                fn = _gap_at(k, xn, wt, wy0, wdy, rt, ry0, rdy, rn, r0, dtc, hg, cy, cz, ax, ay, az, b1x,
                             b1y, b1z, b2y, b2z, q)
                if fn <= fx + 1e-15:
                    x, fx = xn, fn
    return x, fx


@njit(cache=True, inline="always")
def _coarse_ridge(work, ja, jb):
    """Largest coarse gap in ``work`` between the scan indices ja and jb (both included): the
    ridge between two minima, for the search's separation test and :func:`shared_overlap`."""
    lo, hi = (ja, jb) if ja < jb else (jb, ja)
    ridge = -1e9
    for m in range(lo, hi + 1):
        if work[m] > ridge:
            ridge = work[m]
    return ridge


#: ridge heights (above the search's limit, in prominences) over which a contact that is about to
#: merge into its neighbour hands its load over (:func:`shared_overlap`)
SHARE_BAND = 5.0


@njit(cache=True)
def shared_overlap(k, out, work, prom):
    """Approach [m] each active contact of wheel k hands over to its neighbours as it merges.

    Two gap minima are separate contacts while the ridge between them rises at least ``prom``
    above the shallower one (the search's test, on the coarse vertical gaps in ``work``). On a
    nearly conformal tread the ridge can lie deep inside the overlap, so the second minimum
    comes and goes with almost the penetration of the first, and two Hertz contacts make the
    wheel load jump: 20-27 % of the static wheel load at every split and merge on the seed-001
    R = 100 m curve (46 + 21 kN with the second contact, 54 kN without). With the ridge height
    above the limit ``q_i = ridge - g_i - prom`` (``q_i >= 0`` while the pair is separate), a
    contact within ``Q = SHARE_BAND prom`` of merging fades out:

        s_ij = clip(1 - q_i / Q, 0, 1),  w_ij = q_j / (q_i + q_j),
        DELTA_RED_i = delta_i min(1, sum over the other contacts j of s_ij w_ij)

    so a contact carries nothing when it merges (``q_i -> 0``: ``s = w = 1``), its neighbour
    (``w_ji -> 0``) keeps its whole approach and goes on alone, and two contacts that pass
    each other in depth share the fade evenly. Contacts whose ridge stands more than ``Q``
    above the limit are untouched: the tread and flange contacts of ordinary two-point
    contact, and joined overlaps whose ridge stands well above the shallower minimum. The band
    is a choice (the papers treat each Hertz contact on its own). A wider one changes more
    contacts: taking the shared overlap off both contacts everywhere set a flange root and
    flank oscillating at 7 Hz on the R = 100 m curve. A narrower one makes the fade steeper:
    at 10 um its largest 5 um step on the tread sweep of ``tests/contact/test_multipoint.py``
    is 3.2 times the sweep's median step. The non-Hertzian models make their own patches
    continuous where overlaps join (:mod:`railsim.contact.patch`) and ignore it.

    On entry ``DELTA_RED`` (layout) holds each slot's index in the coarse scan; on return
    the reduction (0.0 for inactive slots).
    """
    js = (int(out[k, 0, L.DELTA_RED]), int(out[k, 1, L.DELTA_RED]), int(out[k, 2, L.DELTA_RED]))
    band = SHARE_BAND * prom
    for c in range(L.MAXC):
        if out[k, c, L.ACTIVE] == 0.0:
            out[k, c, L.DELTA_RED] = 0.0
            continue
        f = 0.0
        for c2 in range(L.MAXC):
            if c2 == c or out[k, c2, L.ACTIVE] == 0.0:
                continue
            ja, jb = js[c], js[c2]
            ridge = _coarse_ridge(work, ja, jb)
            qi = max(ridge - work[ja] - prom, 0.0)
            if qi >= band:
                continue
            qj = max(ridge - work[jb] - prom, 0.0)
            den = qi + qj
            f += (1.0 - qi / band) * (qj / den if den > 0.0 else 0.5)
        out[k, c, L.DELTA_RED] = out[k, c, L.DELTA] * min(f, 1.0)


@njit(cache=True)
def search_wheelset(pose, wtab, rtab, params, out, reg, nsamp, work):
    """Find all contacts of both wheels of a wheelset on its rails.

    Parameters
    ----------
    pose : ndarray (4,)
        Wheelset pose relative to the track frame: lateral shift y [m],
        height of the axle centre above the top-of-rail plane z [m], roll
        [rad], yaw [rad] (:mod:`railsim.frames`).
    wtab : ndarray (2, nw, 4)
        Wheel lateral tables (F, dF/dy, d2F/dy2, s) per side, padded.
    rtab : ndarray (2, nr, 4)
        Rail tables in the rail-mount frame: lateral coordinate eta outwards
        from the gauge point, height zeta above the top-of-rail plane.
    params : ndarray (NP,)
        Geometry parameters (see the ``P_*`` indices), including each table's
        first coordinate, step and number of valid rows.
    out : ndarray (2, MAXC, NF)
        Filled with the contacts (:mod:`railsim.contact.layout`).
    reg : ndarray (2, MAXC, MAXS_REGION + 1, NRG)
        Filled with the interpenetration region of every active contact
        (:mod:`railsim.contact.layout`, ``RH_*``/``RG_*``) when ``nsamp > 0``.
    nsamp : int
        Samples per region (0: regions are not computed).
    work : ndarray (max(wn),)
        Scratch buffer for the gap scan.

    Returns
    -------
    int
        Status bits (``layout.ST_*``).
    """
    status = 0
    for k in range(2):
        for c in range(L.MAXC):
            for f in range(L.NF):
                out[k, c, f] = 0.0
    y, z, roll, yaw = pose[0], pose[1], pose[2], pose[3]
    if not (np.isfinite(y) and np.isfinite(z) and np.isfinite(roll) and np.isfinite(yaw)):
        return L.ST_NAN | L.ST_LIFT_LEFT | L.ST_LIFT_RIGHT
    cr, sr = np.cos(roll), np.sin(roll)
    cyw, syw = np.cos(yaw), np.sin(yaw)
    ax, ay, az = -syw * cr, cyw * cr, sr
    q = np.sqrt(1.0 - ax * ax)
    b1x, b1y, b1z = (1.0 - ax * ax) / q, -ax * ay / q, -ax * az / q
    # b2 = a x b1, oriented downwards
    b2x = ay * b1z - az * b1y
    b2y = az * b1x - ax * b1z
    b2z = ax * b1y - ay * b1x
    if b2z > 0.0:
        b2x, b2y, b2z = -b2x, -b2y, -b2z
    if nsamp > 0:
        for k in range(2):
            for c in range(L.MAXC):
                reg[k, c, 0, L.RH_N] = 0.0
    hg = params[P_HALF_GAUGE]
    stride = int(params[P_STRIDE])
    prom = params[P_PROMINENCE]
    for k in range(2):
        sig = 1.0 if k == 0 else -1.0
        # the rail of this side displaced by (dy, dz) in the track frame (irregularity, gauge):
        # the same as the wheelset displaced by (-dy, -dz); the rows stay in this side's
        # displaced frame until evaluate_wheelset moves them back (rail_offsets_to_track)
        yk = y - params[P_RAIL_DY + k]
        zk = z - params[P_RAIL_DZ + k]
        r0 = params[P_R0 + k]
        dtc = params[P_DTC + k]
        nw = int(params[P_WN + k])
        rnk = int(params[P_RN + k])
        wy0k = params[P_WY0 + k]
        wdyk = params[P_WDY + k]
        ry0k = params[P_RY0 + k]
        rdyk = params[P_RDY + k]
        wt = wtab[k]
        rt = rtab[k]
        # coarse scan on the wheel grid, restricted to the wheel points above the rail
        # table. eta(i) of the bottom line (theta term left out) is nearly linear in i; the
        # trace-line term r cos(theta) b1y moves eta by at most r |r'| a_x^2 / (1 - a_x^2),
        # which the margin covers (|dF/dy| <= 10 in the tables).
        px0, py0, pz0, r_ = _trace_point(sig, wy0k, wt[0, 0], 0.0, r0, dtc, yk, zk, ax, ay, az,
                                         b1x, b1y, b1z, b2y, b2z, q)
        px1, py1, pz1, r_ = _trace_point(sig, wy0k + wdyk * (nw - 1), wt[nw - 1, 0], 0.0,
                                         r0, dtc, yk, zk, ax, ay, az, b1x, b1y, b1z, b2y, b2z, q)
        e0 = sig * py0 - hg
        e1 = sig * py1 - hg
        i_lo = 0
        i_hi = nw - 1
        if e1 > e0:
            deta = (e1 - e0) / (nw - 1)
            extra = (r0 + 0.05) * 10.0 * ax * ax / (1.0 - ax * ax)
            margin = (2e-3 + extra) / deta + stride
            i_lo = int(max(0.0, (ry0k - e0) / deta - margin))
            i_hi = int(min(nw - 1.0, (ry0k + rdyk * (rnk - 1) - e0) / deta + margin))
            i_lo -= i_lo % stride
        ncoarse = 0
        i0 = i_lo // stride
        nscan = len(range(i_lo, i_hi + 1, stride))
        if 3 * nscan <= work.shape[0]:
            # two passes (trace points, then the rail below them), the same arithmetic as one:
            # short dependency chains, so the processor overlaps the samples. The trace points'
            # eta and z wait in work[nscan:3 nscan], above the scan.
            for i in range(i_lo, i_hi + 1, stride):
                yw = wy0k + wdyk * i
                px, py, pz, r = _trace_point(sig, yw, wt[i, 0], wt[i, 1], r0, dtc, yk, zk, ax, ay, az,
                                             b1x, b1y, b1z, b2y, b2z, q)
                work[nscan + ncoarse] = sig * py - hg
                work[2 * nscan + ncoarse] = pz
                ncoarse += 1
            for j in range(ncoarse):
                zr, inside = _rail_lin(rt, ry0k, rdyk, rnk, work[nscan + j])
                work[j] = work[2 * nscan + j] - zr if inside else 1e9
        else:
            for i in range(i_lo, i_hi + 1, stride):
                yw = wy0k + wdyk * i
                px, py, pz, r = _trace_point(sig, yw, wt[i, 0], wt[i, 1], r0, dtc, yk, zk, ax, ay, az,
                                             b1x, b1y, b1z, b2y, b2z, q)
                zr, inside = _rail_lin(rt, ry0k, rdyk, rnk, sig * py - hg)
                work[ncoarse] = pz - zr if inside else 1e9
                ncoarse += 1
        # local minima, deepest first, separated by a ridge of at least `prom`; beyond the
        # deepest, minima whose coarse gap is below `gthresh` are refined too (the coarse
        # samples overestimate a sharp minimum by a few micrometres)
        gthresh = 2e-5
        nfound = 0
        # the local minima of the scan, in order (the tests that do not change between the
        # passes below; the list waits in work above the scan when it fits)
        listed = 2 * ncoarse <= work.shape[0]
        ncand = 0
        if listed:
            for j in range(ncoarse):
                gj = work[j]
                if gj >= 1e8:
                    continue
                left_ok = j == 0 or work[j - 1] >= gj
                right_ok = j == ncoarse - 1 or work[j + 1] > gj
                if left_ok and right_ok:
                    work[ncoarse + ncand] = j
                    ncand += 1
        for rep in range(L.MAXC):
            best = -1
            gbest = 1e9
            for jj in range(ncand if listed else ncoarse):
                if listed:
                    j = int(work[ncoarse + jj])
                    gj = work[j]
                else:
                    j = jj
                    gj = work[j]
                    if gj >= 1e8:
                        continue
                    left_ok = j == 0 or work[j - 1] >= gj
                    right_ok = j == ncoarse - 1 or work[j + 1] > gj
                    if not (left_ok and right_ok):
                        continue
                if gj >= gbest:
                    continue
                if nfound > 0 and gj >= gthresh:
                    continue
                separate = True
                for c in range(nfound):
                    jc = int(out[k, c, L.GAP_V])  # temporary: coarse index of accepted minima
                    ridge = _coarse_ridge(work, j, jc)
                    if ridge < max(gj, work[jc]) + prom:
                        separate = False
                        break
                if separate:
                    best = j
                    gbest = gj
            if best < 0:
                break
            out[k, nfound, L.GAP_V] = best
            nfound += 1
        if nfound == 0:
            status |= L.ST_LIFT_LEFT if k == 0 else L.ST_LIFT_RIGHT
            continue
        any_active = False
        ylo = wy0k
        yhi = wy0k + wdyk * (nw - 1)
        for c in range(nfound):
            j = int(out[k, c, L.GAP_V])
            out[k, c, L.DELTA_RED] = j  # the coarse index, until shared_overlap below
            if (j == 0 and i_lo > 0) or (j == ncoarse - 1 and i_hi < nw - 1):
                status |= L.ST_EDGE  # the minimum sits at the end of the scanned range
            h = wdyk * stride
            yc0 = wy0k + wdyk * stride * (j + i0)
            yc, g0 = _brent_min(k, max(yc0 - h, ylo), yc0, min(yc0 + h, yhi), 1e-8, wt, wy0k, wdyk,
                                rt, ry0k, rdyk, rnk, r0, dtc, hg, yk, zk, ax, ay, az, b1x, b1y, b1z,
                                b2y, b2z, q)
            # contact quantities at yc
            F, dF, d2F, sw = table_eval(wt, wy0k, wdyk, yc)
            px, py, pz, r = _trace_point(sig, yc, F, dF, r0, dtc, yk, zk, ax, ay, az,
                                         b1x, b1y, b1z, b2y, b2z, q)
            eta = sig * py - hg
            zr, dzr, d2zr, sr_ = table_eval(rt, ry0k, rdyk, eta)
            gv = pz - zr
            cg = 1.0 / np.sqrt(1.0 + dzr * dzr)
            gamma = np.arctan(dzr)
            gapn = gv * cg
            edge = (yc <= ylo + wdyk or yc >= yhi - wdyk or eta <= ry0k + rdyk
                    or eta >= ry0k + rdyk * (rnk - 2))
            if edge:
                status |= L.ST_EDGE
            out[k, c, L.ACTIVE] = 1.0 if gapn < 0.0 else 0.0
            if gapn < 0.0:
                any_active = True
            out[k, c, L.Y_W] = yc
            beta = params[P_RAIL_BETA + k]
            yrot = eta + params[P_RAIL_YG + k]
            zrot = zr + params[P_RAIL_ZTOP + k]
            out[k, c, L.Y_R] = np.cos(beta) * yrot + np.sin(beta) * zrot
            out[k, c, L.S_W] = sw
            out[k, c, L.S_R] = sr_
            out[k, c, L.X] = px
            out[k, c, L.Y] = sig * (hg + eta)
            out[k, c, L.Z] = zr
            out[k, c, L.GAMMA] = gamma
            out[k, c, L.R_ROLL] = r
            out[k, c, L.KWX] = 1.0 / (r * np.sqrt(1.0 + dF * dF))
            out[k, c, L.KWY] = -d2F / (1.0 + dF * dF) ** 1.5
            out[k, c, L.KRX] = 0.0
            out[k, c, L.KRY] = -d2zr * cg * cg * cg
            out[k, c, L.GAP] = gapn
            out[k, c, L.DELTA] = -gapn if gapn < 0.0 else 0.0
            # normal rail -> wheel: (-dzeta/deta, 1) in (eta, z); eta = sig*y - hg
            out[k, c, L.NX] = 0.0
            out[k, c, L.NY] = -sig * dzr * cg
            out[k, c, L.NZ] = cg
            out[k, c, L.T1X] = 1.0
            out[k, c, L.T1Y] = 0.0
            out[k, c, L.T1Z] = 0.0
            # t2 = n x t1 = (0, n_z, -n_y)
            out[k, c, L.T2X] = 0.0
            out[k, c, L.T2Y] = out[k, c, L.NZ]
            out[k, c, L.T2Z] = -out[k, c, L.NY]
            out[k, c, L.RX] = px
            out[k, c, L.RY] = py - yk
            out[k, c, L.RZ] = pz - zk
            out[k, c, L.GAP_V] = gv
        # order the slots by refined gap (slot 0 = deepest point); extra slots that do not
        # penetrate are cleared
        for c1 in range(1, nfound):
            c2 = c1
            while c2 > 0 and out[k, c2, L.GAP] < out[k, c2 - 1, L.GAP]:
                for f in range(L.NF):
                    tmp = out[k, c2, f]
                    out[k, c2, f] = out[k, c2 - 1, f]
                    out[k, c2 - 1, f] = tmp
                c2 -= 1
        for c in range(1, nfound):
            if out[k, c, L.GAP] >= 0.0:
                for f in range(L.NF):
                    out[k, c, f] = 0.0
        shared_overlap(k, out, work, prom)
        if not any_active:
            status |= L.ST_LIFT_LEFT if k == 0 else L.ST_LIFT_RIGHT
        elif nsamp > 0:
            status |= _regions(k, out, reg, nsamp, work, ncoarse, i0, stride, wt, wy0k, wdyk, nw, rt,
                               ry0k, rdyk, rnk, r0, dtc, hg, yk, zk, ax, ay, az, b1x, b1y, b1z, b2y, b2z, q)
    return status
