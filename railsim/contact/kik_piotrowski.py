"""Kik-Piotrowski normal contact on real profiles, and its KPEC variant (numba kernels).

Kik, W. and Piotrowski, J. (1996) "A fast, approximate method to calculate
normal load at contact between wheel and rail and creep forces during
rolling", 2nd Mini-Conference on Contact Mechanics and Wear of Rail/Wheel
Systems, Budapest; Piotrowski, J. and Kik, W. (2008) "A simplified model of
wheel/rail contact mechanics for non-Hertzian problems and its application in
rail vehicle dynamic simulations", Vehicle System Dynamics 46(1-2), 27-48.
KPEC: Sichani, M. S., Enblom, R. and Berg, M. (2014) "A novel method to model
wheel-rail normal contact in vehicle dynamics simulation", VSD 52(12).

Method (per contact region of one wheel, from the search's region samples)
    * Contact frame at the region's deepest point P0 (common normal n0, lateral
      tangent t2 = n0 x e_x). For every region sample on the wheel, its
      lateral coordinate tau = (W - P0).t2 and the undeformed overlap d(tau)
      along n0 (the wheel sample to the rail surface along n0, by Newton on the
      rail's cubic Hermite graph): the separation of the profiles measured in
      the contact plane, as KP defines it.
    * Virtual penetration: the patch is where d(tau) > (1 - eps) d_ref, with
      eps = 0.55 (Piotrowski & Kik 2008) and d_ref the reference depth of
      :mod:`railsim.contact.patch` (the region's largest overlap unless it
      joins a deeper region). The patch is the contiguous part around the
      deepest point; ``nstrip`` strips of equal width span it.
    * Strip half-length x_f = sqrt(2 R_x (d - (1 - eps) d_ref)) with R_x the
      wheel's radius of curvature in the rolling direction at the strip (the
      rail is straight along x).
    * Pressure p = P sqrt(x_f^2 - x^2) in each strip and the normal force from
      the displacement condition at P0:
      N = pi E d0 / (2 (1 - nu^2)) * sum(pi/2 x_f^2 w) / I(P0), with I the
      influence integral of :mod:`railsim.contact.strip_integrals` and d0 the
      largest overlap (Piotrowski & Kik 2008, eq. for N).

KPEC (choice made here, after Sichani et al.'s ellipse correction)
    eps varies across the patch: at each region sample the local curvature sums
    A = k_wx / 2 (rolling direction; straight rail) and
    B = max((k_wy + k_ry) / 2, b_min) give the Hertz ellipse (a_H, b_H, delta_H)
    of that curvature pair; with eps_y = B b_H^2 / delta_H and
    eps_x = A a_H^2 / delta_H (both depend on B / A only), the patch is where
    d > (1 - eps_y) d_ref and x_f = sqrt(2 R_x (d - (1 - eps_y) d_ref) eps_x / eps_y).
    For two quadric surfaces this gives exactly the Hertz ellipse (a_H, b_H)
    and, through the KP force formula (exact for a Hertzian pressure), the
    Hertz force. On real profiles made of circular arcs the local factors step
    where the arcs join; a threshold that steps inside a region made the patch
    spread suddenly (a force jump of 100 kN in one 5 um step was measured), so
    the threshold uses the overlap-weighted mean eps_y of the region and the
    rolling-direction correction eps_x / eps_y is smoothed along the region
    (:func:`_kpec_factors`): both continuous in the pose, still exact on a quadric.

Known error (literature, and tests/contact/test_kik_piotrowski.py)
    With one eps, KP's patch is an ellipse of semi-axes sqrt(eps d / A),
    sqrt(eps d / B) on a quadric geometry: for a circular contact eps = 0.5
    is exact, eps = 0.55 gives a 10 % larger area and a 4.9 % larger force at
    a given approach; for elongated ellipses the ratio of the semi-axes is
    sqrt(B/A) instead of Hertz's, so the area error grows with the curvature
    ratio (Piotrowski & Kik 2008 report up to about 20-30 % in area, a few %
    in force at a given load). The tests compare KP on a quadric with the
    closed form of that ellipse (the KP force of a Hertzian pressure on it)
    and state the difference from Hertz.
"""

from __future__ import annotations

import math

from numba import njit

from railsim.contact import layout as L
from railsim.contact.hertz import hertz_unit_tabulated
from railsim.contact.patch import finish_slot, line_graph, reference_depth
from railsim.contact.strip_integrals import kp_force

#: Piotrowski & Kik (2008): virtual penetration factor
EPSILON = 0.55


@njit(cache=True)
def _eps_xy(kwx, kwy, kry, bmin, E_star, htab):
    """Hertz factors (eps_x, eps_y) of the local curvature pair (KPEC)."""
    A = 0.5 * kwx
    B = 0.5 * (kwy + kry)
    if B < bmin:
        B = bmin
    if A < bmin:
        A = bmin
    a1, b1, p1, d1 = hertz_unit_tabulated(A, B, E_star, htab)
    return A * a1 * a1 / d1, B * b1 * b1 / d1


@njit(cache=True)
def _kpec_factors(R, n, tau, dd, ey_out, ratio_out, bmin, E_star, htab):
    """KPEC's factors over a region's samples (rows 1..n of R).

    ``ey_out[0]`` receives the overlap-weighted mean of the local eps_y (the patch threshold
    uses it), ``ratio_out[i]`` the local eps_x / eps_y smoothed along tau with a triangular
    kernel of half-width three sample spacings (the rolling-direction correction). Rail
    and wheel profiles are arcs of constant radius, so the local factors step where the
    arcs join; the weighting and smoothing make both continuous in the pose (a sample
    crossing a step enters with zero weight) while keeping them exact on a quadric.
    """
    wsum = 0.0
    esum = 0.0
    for i in range(n):
        exi, eyi = _eps_xy(R[i + 1, L.RG_KWX], R[i + 1, L.RG_KWY], R[i + 1, L.RG_KRY], bmin, E_star, htab)
        ey_out[i] = exi / eyi  # raw ratio, smoothed below
        w = dd[i] if dd[i] > 0.0 else 0.0
        wsum += w
        esum += w * eyi
    hw = 3.0 * abs(tau[n - 1] - tau[0]) / (n - 1)
    for i in range(n):
        num = 0.0
        den = 0.0
        for j in range(max(0, i - 4), min(n, i + 5)):
            w = 1.0 - abs(tau[j] - tau[i]) / hw
            if w > 0.0:
                num += w * ey_out[j]
                den += w
        ratio_out[i] = num / den
    ey_out[0] = esum / wsum if wsum > 0.0 else 0.5


@njit(cache=True)
def kik_piotrowski_wheel(k, out, reg, strips, E, nu, eps, nstrip, kpec, bmin, p_min, cy, cz, stab, htab,
                         work):
    """Kik-Piotrowski (``kpec=False``) or KPEC patches of every active contact of wheel k.

    Parameters
    ----------
    k : int
        Wheel (0 left, 1 right).
    out, reg, strips : ndarray
        Contact rows (2, MAXC, NF), regions and strip rows of the wheelset
        (:mod:`railsim.contact.layout`); the rows of active slots get FN (elastic),
        the normal and contact point of the patch, the equivalent ellipse and
        the strips.
    E, nu : float
        Young's modulus [Pa] and Poisson's ratio of wheel and rail.
    eps : float
        Virtual penetration factor (KP; unused by KPEC).
    nstrip : int
        Strips per patch (<= MAXSTRIP).
    bmin : float
        Smallest curvature sum in KPEC's Hertz factors [1/m].
    p_min : float
        The search's smallest separating ridge [m] (reference-depth blending).
    cy, cz : float
        Wheelset centre, track frame [m].
    stab, htab : ndarray
        Influence table (:func:`railsim.contact.strip_integrals.influence_table`) and
        Hertz unit table (:func:`railsim.contact.hertz.unit_table`).
    work : ndarray
        Scratch, at least 4 * MAXS_REGION + 4 * MAXSTRIP floats.
    """
    E_star = E / (2.0 * (1.0 - nu * nu))
    ns_max = L.MAXS_REGION
    tau = work[0:ns_max]
    dd = work[ns_max:2 * ns_max]
    thr = work[2 * ns_max:3 * ns_max]
    ex = work[3 * ns_max:4 * ns_max]
    o0 = 4 * ns_max
    su = work[o0:o0 + L.MAXSTRIP]
    sw = work[o0 + L.MAXSTRIP:o0 + 2 * L.MAXSTRIP]
    sxl = work[o0 + 2 * L.MAXSTRIP:o0 + 3 * L.MAXSTRIP]
    if nstrip > L.MAXSTRIP:
        nstrip = L.MAXSTRIP
    if nstrip < 2:
        nstrip = 2
    for c in range(L.MAXC):
        o = out[k, c]
        if o[L.ACTIVE] == 0.0:
            continue
        R = reg[k, c]
        n = int(R[0, L.RH_N])
        S = strips[k, L.STRIP0[c]:L.STRIP0[c] + L.MAXSTRIP]
        o[L.NSTRIP] = 0.0
        if n < 3:
            o[L.FN] = 0.0
            continue
        py0, pz0 = o[L.Y], o[L.Z]
        ny0, nz0 = o[L.NY], o[L.NZ]
        t2y, t2z = nz0, -ny0
        # overlap along n0 at each wheel sample
        dmax = 0.0
        imax = 0
        for i in range(n):
            wy = R[i + 1, L.RG_WY]
            wz = R[i + 1, L.RG_WZ]
            tau[i] = (wy - py0) * t2y + (wz - pz0) * t2z
            t_r = line_graph(R, n, L.RG_RZ, L.RG_RSL, wy, wz, ny0, nz0)
            dd[i] = t_r  # rail surface lies t_r along +n0 from the wheel sample
            if t_r > dmax:
                dmax = t_r
                imax = i
        if o[L.DELTA] > dmax:
            dmax = o[L.DELTA]
        dref = reference_depth(k, c, reg, dmax, p_min)
        if kpec:
            _kpec_factors(R, n, tau, dd, thr, ex, bmin, E_star, htab)
            ey_mean = thr[0]
            for i in range(n):
                thr[i] = (1.0 - ey_mean) * dref
        else:
            for i in range(n):
                ex[i] = 1.0
                thr[i] = (1.0 - eps) * dref
        if dd[imax] <= thr[imax]:
            o[L.FN] = 0.0
            continue
        # contiguous patch around the deepest sample; crossings by linear interpolation
        i_lo = imax
        while i_lo > 0 and dd[i_lo - 1] > thr[i_lo - 1]:
            i_lo -= 1
        i_hi = imax
        while i_hi < n - 1 and dd[i_hi + 1] > thr[i_hi + 1]:
            i_hi += 1
        if i_lo > 0:
            f0 = dd[i_lo - 1] - thr[i_lo - 1]
            f1 = dd[i_lo] - thr[i_lo]
            ta = tau[i_lo - 1] + (tau[i_lo] - tau[i_lo - 1]) * f0 / (f0 - f1)
        else:
            ta = tau[0]
        if i_hi < n - 1:
            f0 = dd[i_hi] - thr[i_hi]
            f1 = dd[i_hi + 1] - thr[i_hi + 1]
            tb = tau[i_hi] + (tau[i_hi + 1] - tau[i_hi]) * f0 / (f0 - f1)
        else:
            tb = tau[n - 1]
        # strips of equal width between ta and tb (tau runs up or down the samples)
        wstrip = (tb - ta) / nstrip
        j0 = 0 if imax == 0 else imax - 1
        vsum = 0.0
        for j in range(nstrip):
            tj = ta + (j + 0.5) * wstrip
            # locate tj in the (monotone) tau samples
            m = j0
            if wstrip > 0.0:
                while m < n - 2 and tau[m + 1] < tj:
                    m += 1
                while m > 0 and tau[m] > tj:
                    m -= 1
            else:
                while m < n - 2 and tau[m + 1] > tj:
                    m += 1
                while m > 0 and tau[m] < tj:
                    m -= 1
            den = tau[m + 1] - tau[m]
            u = (tj - tau[m]) / den if den != 0.0 else 0.0
            if u < 0.0:
                u = 0.0
            elif u > 1.0:
                u = 1.0
            dj = (1.0 - u) * dd[m] + u * dd[m + 1]
            thj = (1.0 - u) * thr[m] + u * thr[m + 1]
            exj = (1.0 - u) * ex[m] + u * ex[m + 1]
            kwx = (1.0 - u) * R[m + 1, L.RG_KWX] + u * R[m + 2, L.RG_KWX]
            xlead = (1.0 - u) * R[m + 1, L.RG_WX] + u * R[m + 2, L.RG_WX]
            swj = (1.0 - u) * R[m + 1, L.RG_SW] + u * R[m + 2, L.RG_SW]
            pen = dj - thj
            xl = math.sqrt(2.0 * pen * exj / kwx) if pen > 0.0 and kwx > 0.0 else 0.0
            su[j] = tj
            sw[j] = abs(wstrip)
            sxl[j] = xl
            vsum += 0.5 * math.pi * xl * xl * abs(wstrip)
            Sj = S[j]
            Sj[L.SP_U] = swj
            Sj[L.SP_W] = abs(wstrip)
            Sj[L.SP_XL] = xl
            Sj[L.SP_XC] = xlead
            Sj[L.SP_PY] = py0 + tj * t2y
            Sj[L.SP_PZ] = pz0 + tj * t2z
            Sj[L.SP_NY] = ny0
            Sj[L.SP_NZ] = nz0
            Sj[L.SP_DELTA] = dj
            Sj[L.SP_FX] = 0.0
            Sj[L.SP_FY] = 0.0
        # displacement condition at the deepest point P0 (tau = 0) with the largest overlap
        # d0 = dmax (the search's refined penetration, or a deeper sample): the deepest SAMPLE
        # would move u0 by up to a sample spacing as the samples slide with the pose, and on a
        # flat overlap (wide conformal tread patch) I(u0) and so N jump by up to 1 % there
        N, P = kp_force(nstrip, su, sw, sxl, 0.0, dmax, E, nu, stab)
        fy = 0.0
        fz = 0.0
        for j in range(nstrip):
            Sj = S[j]
            Sj[L.SP_P0] = P * sxl[j]
            f = P * 0.5 * math.pi * sxl[j] * sxl[j] * sw[j]
            Sj[L.SP_FN] = f
            fy += f * ny0
            fz += f * nz0
        o[L.DELTA] = dmax
        finish_slot(o, S, nstrip, fy, fz, cy, cz, R, n)
