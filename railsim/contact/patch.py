"""Shared pieces of the non-Hertzian (strip) normal models: curves, reference depth, patch rows.

Pure numba kernels on the region samples of :mod:`railsim.contact.search`
(layout ``RG_*``/``RH_*``) and the strip rows of :mod:`railsim.contact.layout`
(``SP_*``). Used by :mod:`railsim.contact.kik_piotrowski` and
:mod:`railsim.contact.curved_patch`.

Curves
    In a region both surfaces are graphs over the track-frame lateral
    coordinate y at the same samples: the wheel trace curve projected on the
    track y-z plane, ``z_w(y)`` (``RG_WZ``, slope ``RG_WSL``), and the rail
    head, ``z_r(y)`` (``RG_RZ``, slope ``RG_RSL``). They are interpolated by
    cubic Hermite polynomials between the samples.

Reference depth of a region (a choice the papers leave open)
    The virtual-penetration models cut the patch where the rigid overlap
    exceeds ``(1 - eps) d_ref``. Kik and Piotrowski and seed 000 take
    ``d_ref`` as the region's own largest overlap. Where two overlap regions
    of one wheel join (tread and flange root), the search splits them at the
    ridge between their minima; giving each its own largest overlap would make
    the patch jump when the ridge rises through zero or a new minimum appears
    on a flank. So a region j whose ridge towards a deeper neighbour p still
    overlaps by ``r > 0`` uses

        d_ref,j = d_j + (d_ref,p - d_j) * clip(r / (dv_j - p_min), 0, 1)

    with ``d_j`` its own largest overlap, ``dv_j`` its largest VERTICAL
    overlap (the ridge ``r`` is vertical too) and ``p_min`` the search's
    smallest separating ridge height: ``d_ref,j = d_j`` when the regions are
    separate (r <= 0), ``d_ref,p`` when the minimum has just appeared on the
    neighbour's flank (r = dv_j - p_min). The reference depth is continuous
    in the wheelset pose through a split.
"""

from __future__ import annotations

import math

from numba import njit

from railsim.contact import layout as L


@njit(cache=True)
def graph_eval(R, n, zcol, scol, y):
    """Cubic Hermite interpolation of the sampled graph z(y) of region rows 1..n.

    ``R`` is one region (``reg[side, slot]``), ``zcol``/``scol`` the columns
    of the height and slope (``RG_WZ``/``RG_WSL`` or ``RG_RZ``/``RG_RSL``).
    The sample y's (``RG_WY``) may run up or down. Outside the samples the
    end tangent is extrapolated. Returns (z [m], dz/dy [-], row i of the
    interval start, fraction u in it).
    """
    y0 = R[1, L.RG_WY]
    y1 = R[n, L.RG_WY]
    up = y1 > y0
    # binary search for the interval [i, i+1] (1-based rows) containing y
    lo = 1
    hi = n
    while hi - lo > 1:
        mid = (lo + hi) // 2
        ym = R[mid, L.RG_WY]
        if (ym <= y) == up:
            lo = mid
        else:
            hi = mid
    ya = R[lo, L.RG_WY]
    yb = R[hi, L.RG_WY]
    h = yb - ya
    if h == 0.0:
        return R[lo, zcol], R[lo, scol], lo, 0.0
    t = (y - ya) / h
    if t < 0.0:
        return R[lo, zcol] + R[lo, scol] * (y - ya), R[lo, scol], lo, 0.0
    if t > 1.0:
        return R[hi, zcol] + R[hi, scol] * (y - yb), R[hi, scol], lo, 1.0
    za = R[lo, zcol]
    zb = R[hi, zcol]
    ma = R[lo, scol] * h
    mb = R[hi, scol] * h
    t2 = t * t
    t3 = t2 * t
    z = (2 * t3 - 3 * t2 + 1) * za + (t3 - 2 * t2 + t) * ma + (-2 * t3 + 3 * t2) * zb + (t3 - t2) * mb
    dz = ((6 * t2 - 6 * t) * za + (3 * t2 - 4 * t + 1) * ma + (-6 * t2 + 6 * t) * zb
          + (3 * t2 - 2 * t) * mb) / h
    return z, dz, lo, t


@njit(cache=True)
def sample_interp(R, n, col, y):
    """Linear interpolation of region column ``col`` at track-frame y (rows 1..n)."""
    _, _, i, t = graph_eval(R, n, L.RG_WZ, L.RG_WSL, y)
    j = i + 1 if i < n else n
    return (1.0 - t) * R[i, col] + t * R[j, col]


@njit(cache=True)
def line_graph(R, n, zcol, scol, py, pz, dy, dz):
    """Parameter t where the line (py, pz) + t (dy, dz) meets the graph z(y) [m].

    Newton's method on ``z(py + t dy) - (pz + t dz)`` from t = 0 (the lines
    used cross the graph within a few penetrations of their origin); at most
    8 steps, stopped after a step below 1e-9 m: Newton's error after it is
    about (f''/2f') * step^2, below 1e-15 m for these profiles (curvatures up
    to 1e3 1/m on steep flanks).
    """
    t = 0.0
    for it in range(8):
        y = py + t * dy
        z, s, _, _ = graph_eval(R, n, zcol, scol, y)
        f = z - (pz + t * dz)
        d = s * dy - dz
        if d == 0.0:
            break
        step = f / d
        t -= step
        if abs(step) < 1e-9:
            break
    return t


@njit(cache=True)
def reference_depth(k, c, reg, dmax, p_min):
    """Reference overlap d_ref of slot c's region (module docstring); stores RH_DREF.

    ``dmax`` is the region's own largest overlap in the model's measure [m]
    (normal or strip-wise); slots are processed deepest first (the search sorts
    them), so a deeper neighbour's d_ref is known.
    """
    H = reg[k, c, 0]
    dref = dmax
    dv = H[L.RH_DMAX]
    for side in range(2):
        nb = int(H[L.RH_NB_LO] if side == 0 else H[L.RH_NB_HI])
        if nb < 0 or nb >= c:
            continue  # no ridge neighbour, or a shallower one (it blends towards us)
        ridge = H[L.RH_RIDGE_LO] if side == 0 else H[L.RH_RIDGE_HI]
        r = -ridge
        if r <= 0.0:
            continue
        den = dv - p_min
        rho = 1.0 if den <= 0.0 else min(r / den, 1.0)
        dp = reg[k, nb, 0, L.RH_DREF]
        cand = dmax + (dp - dmax) * rho
        if cand > dref:
            dref = cand
    H[L.RH_DREF] = dref
    return dref


@njit(cache=True)
def finish_slot(o, S, n, fy_sum, fz_sum, cy, cz, R, nsamp):
    """Write the contact row of a strip patch: resultant, point, equivalent ellipse, shape.

    ``S`` holds the slot's ``n`` strips with SP_FN set; ``fy_sum``, ``fz_sum``
    is the vector sum of the strip forces (track y, z) [N] (seed 000 eq. (9));
    ``cy``, ``cz`` the wheelset centre (track frame) [m].

    * normal force FN = |sum f_i n_i|, normal n along it, contact angle from it;
    * contact point: strip centres weighted by their forces (on the patch);
    * equivalent ellipse with the patch's area and lateral extent:
      b = (sum of strip widths) / 2, a = area / (pi b), area = sum 2 x_L w
      (exact for an elliptic patch cut in strips); p_max the largest strip peak;
    * the double-elliptic shape (AMAX, B1, B2: the longest strip's half-length and the
      lateral extents on either side of it);
    * the profile coordinates of the contact point (Y_W, S_W, S_R, Y_R) moved from the
      search's deepest point to the force-weighted point, from the region ``R``
      (``nsamp`` samples), so every field of the row describes the same point.
    """
    fn = math.sqrt(fy_sum * fy_sum + fz_sum * fz_sum)
    ftot = 0.0
    xc = 0.0
    yc = 0.0
    zc = 0.0
    area = 0.0
    width = 0.0
    pmax = 0.0
    for j in range(n):
        f = S[j, L.SP_FN]
        ftot += f
        xc += f * S[j, L.SP_XC]
        yc += f * S[j, L.SP_PY]
        zc += f * S[j, L.SP_PZ]
        area += 2.0 * S[j, L.SP_XL] * S[j, L.SP_W]
        width += S[j, L.SP_W]
        if S[j, L.SP_P0] > pmax:
            pmax = S[j, L.SP_P0]
    o[L.NSTRIP] = n
    if ftot <= 0.0 or fn <= 0.0:
        o[L.FN] = 0.0
        o[L.A] = 0.0
        o[L.B] = 0.0
        o[L.PMAX] = 0.0
        return
    xc /= ftot
    yc /= ftot
    zc /= ftot
    # double-elliptic shape around the longest strip (strips run along increasing u)
    jmax = 0
    for j in range(n):
        if S[j, L.SP_XL] > S[jmax, L.SP_XL]:
            jmax = j
    ulo = S[0, L.SP_U] - 0.5 * S[0, L.SP_W]
    uhi = S[n - 1, L.SP_U] + 0.5 * S[n - 1, L.SP_W]
    if ulo > uhi:
        ulo, uhi = uhi, ulo
    o[L.AMAX] = S[jmax, L.SP_XL]
    o[L.B1] = S[jmax, L.SP_U] - ulo
    o[L.B2] = uhi - S[jmax, L.SP_U]
    # profile coordinates at the force-weighted point
    sig_ = 1.0 if o[L.Y] >= 0.0 else -1.0
    if nsamp >= 3:
        o[L.Y_R] += sig_ * (yc - o[L.Y])
        o[L.Y_W] = sample_interp(R, nsamp, L.RG_YW, yc)
        o[L.S_W] = sample_interp(R, nsamp, L.RG_SW, yc)
        o[L.S_R] = sample_interp(R, nsamp, L.RG_SR, yc)
    ny = fy_sum / fn
    nz = fz_sum / fn
    o[L.FN] = fn
    o[L.NX] = 0.0
    o[L.NY] = ny
    o[L.NZ] = nz
    o[L.T1X], o[L.T1Y], o[L.T1Z] = 1.0, 0.0, 0.0
    o[L.T2X], o[L.T2Y], o[L.T2Z] = 0.0, nz, -ny
    # contact angle: + when the normal tilts towards the track centre (frames.py); the
    # search's convention: n_y = -sig sin(gamma) for the wheel on side sig
    sig = 1.0 if o[L.Y] >= 0.0 else -1.0
    o[L.GAMMA] = math.atan2(-sig * ny, nz)
    o[L.X] = xc
    o[L.Y] = yc
    o[L.Z] = zc
    o[L.RX] = xc
    o[L.RY] = yc - cy
    o[L.RZ] = zc - cz
    b = 0.5 * width
    o[L.B] = b
    o[L.A] = area / (math.pi * b) if b > 0.0 else 0.0
    o[L.PMAX] = pmax
