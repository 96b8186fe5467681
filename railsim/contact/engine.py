"""Per-wheelset contact evaluation: search, normal model and creep model in one kernel.

:func:`evaluate_wheelset` is what the vehicle simulation calls at every
right-hand-side evaluation for every wheelset, and :func:`contact_forces` is
the part after the search, which ``railsim contact solve`` calls too: what the
command prints is what the vehicle feels. Nothing is allocated: the geometry
(:class:`railsim.contact.geometry.WheelsetGeometry`), the tables
(:class:`railsim.contact.registry.ModelTables`), the model parameter vector
(:func:`railsim.contact.registry.model_params`) and the result buffers are
prepared once.

Inputs in a few containers
    geometry ``wtab, rtab, gp`` (wheel tables, rail tables, every scalar of the
    placement and the tables); models ``mp`` (codes and options, layout
    ``M_*``) and the tables ``kcoef`` (Kalker), ``htab`` (Hertz unit
    solution), ``stab`` (strip influence integrals); results ``out`` (contact
    rows), ``reg`` (regions), ``strips`` (patch strips); scratch ``work``.

Models (codes in :mod:`railsim.contact.layout`)
    * point models on the deepest point of each contact: Hertz (elastic
      penalty), Hunt-Crossley (Hertz stiffness and damping);
    * region models on the interpenetration region: Kik-Piotrowski, KPEC
      (:mod:`~railsim.contact.kik_piotrowski`), the curved patch of seed 000
      (:mod:`~railsim.contact.curved_patch`). Kik-Piotrowski and KPEC are
      damped like Hunt-Crossley (the same factor 1 + 1.5 (1 - e) ddelta/v_ref
      on their elastic force), the curved patch by seed 000's eqs. 10-11;
    * creep: Kalker linear and Polach on the (equivalent) ellipse; FASTSIM on
      the ellipse for point models and strip by strip on the patch for region
      models (:func:`railsim.contact.fastsim.fastsim_strips`, flexibilities of
      the equivalent ellipse).
"""

from __future__ import annotations

import numpy as np
from numba import njit

from railsim.contact import layout as L
from railsim.contact.creep_table import table_creep
from railsim.contact.creepage import creep_speed
from railsim.contact.curved_patch import curved_patch_wheel, damping_factor
from railsim.contact.fastsim import fastsim, fastsim_flexibilities, fastsim_strips
from railsim.contact.hertz import hertz_unit_tabulated, hunt_crossley
from railsim.contact.kalker import kalker_coeffs, kalker_linear
from railsim.contact.kik_piotrowski import kik_piotrowski_wheel
from railsim.contact.polach import polach
from railsim.contact.search import P_PROMINENCE, P_RAIL_DY, search_wheelset

#: the ``rail`` argument of :func:`contact_forces` for rails at their nominal place
NOMINAL_RAIL = np.zeros(8)
NOMINAL_RAIL.setflags(write=False)

#: scratch floats the models use at the end of ``work`` (the search uses its start)
WORK_MODELS = 3000


def work_size(n_wheel_rows: int) -> int:
    """Length of the ``work`` buffer for wheel tables of ``n_wheel_rows`` rows."""
    return int(n_wheel_rows) + WORK_MODELS


@njit(cache=True)
def evaluate_wheelset(pose, vel, V, wtab, rtab, gp, mp, kcoef, htab, stab, ctab, out, reg, strips, work):
    """Contacts and contact forces of one wheelset.

    Parameters
    ----------
    pose : ndarray (4,)
        Wheelset pose relative to the track frame (y, z, roll, yaw) [m, m, rad, rad].
    vel : ndarray (6,)
        Velocity of the wheelset centre (3) and angular velocity (3), both in
        the track frame [m/s, rad/s]; the rails are at rest.
    V : float
        Rolling (forward) speed used to normalise the creepages [m/s].
    wtab, rtab, gp : ndarray
        Geometry (:meth:`WheelsetGeometry.kernel_args`).
    mp : ndarray (NM,)
        Model codes and parameters (:func:`railsim.contact.registry.model_params`).
    kcoef, htab, stab : ndarray
        Kalker coefficients, Hertz unit table, strip influence table.
    out : ndarray (2, MAXC, NF)
        Contact results, forces included (:mod:`railsim.contact.layout`).
    reg : ndarray (2, MAXC, MAXS_REGION + 1, NRG)
        Interpenetration regions (filled when the normal model needs them).
    strips : ndarray (2, NSTRIPS_WHEEL, NSP)
        Patch strips of the region models.
    work : ndarray
        Scratch (:func:`work_size`).

    Returns
    -------
    int
        Search status bits (``layout.ST_*``).
    """
    nsamp = int(mp[L.M_NSAMP]) if mp[L.M_REGIONS] > 0.5 else 0
    status = search_wheelset(pose, wtab, rtab, gp, out, reg, nsamp, work)
    rail = gp[P_RAIL_DY:P_RAIL_DY + 8]
    contact_forces(pose[1], vel, V, gp[P_PROMINENCE], mp, kcoef, htab, stab, ctab, out, reg, strips, work, False,
                   True, rail)
    rail_offsets_to_track(rail, out, reg, strips, nsamp)
    return status


@njit(cache=True)
def rail_offsets_to_track(rail, out, reg, strips, nsamp):
    """Move the contact rows, regions and strips of each side from its displaced-rail frame
    back to the track frame.

    The search and the models work, side by side, in the track frame translated by that
    side's rail displacement ``(dy, dz)`` (``rail[k]``, ``rail[2 + k]``, track frame [m]): the
    rail there is the nominal one. Positions relative to the wheelset centre (``RX, RY, RZ``),
    directions and forces are the same in both frames; the absolute track-frame positions
    (``Y, Z`` of the rows, the region samples' ``RG_WY, RG_WZ, RG_RZ`` and limits, the strips'
    ``SP_PY, SP_PZ``) get the displacement added. Nothing happens on a nominal track.
    """
    for k in range(2):
        dy = rail[k]
        dz = rail[2 + k]
        if dy == 0.0 and dz == 0.0:
            continue
        for c in range(L.MAXC):
            o = out[k, c]
            if o[L.ACTIVE] == 0.0 and o[L.GAP] == 0.0:
                continue
            o[L.Y] += dy
            o[L.Z] += dz
            if nsamp > 0:
                n = int(reg[k, c, 0, L.RH_N])
                if n > 0:
                    reg[k, c, 0, L.RH_Y_LO] += dy
                    reg[k, c, 0, L.RH_Y_HI] += dy
                    for i in range(1, n + 1):
                        reg[k, c, i, L.RG_WY] += dy
                        reg[k, c, i, L.RG_WZ] += dz
                        reg[k, c, i, L.RG_RZ] += dz
            ns = int(o[L.NSTRIP])
            j0 = L.STRIP0[c]
            for j in range(j0, j0 + ns):
                strips[k, j, L.SP_PY] += dy
                strips[k, j, L.SP_PZ] += dz


@njit(cache=True)
def contact_forces(cz, vel, V, p_min, mp, kcoef, htab, stab, ctab, out, reg, strips, work, given_creepage, damped,
                   rail):
    """Normal and tangential models on the contacts found by the search.

    ``cz`` is the wheelset centre's height (track frame) [m]; the lateral
    position is implied by the rows (``Y - RY``). With ``given_creepage`` the
    creepages are read from the rows (``XI, ETA, PHI``) and the penetration
    velocity is zero (``railsim contact solve``); otherwise both come from the
    wheelset velocity ``vel`` (track frame, centre velocity and angular
    velocity). ``damped`` applies the normal models' damping (the dynamics);
    a static problem (``contact solve``, the wheelset case) has none, and
    Hunt-Crossley is then Hertz.

    ``rail`` (8,): each side's rail displacement in the track frame and its slopes along the
    track, ``dy_left, dy_right, dz_left, dz_right`` [m], ``dy'_left, dy'_right, dz'_left,
    dz'_right`` [-] (:data:`railsim.contact.search.P_RAIL_DY` ...; zeros: nominal rails). The
    rows of side k are in the track frame translated by ``(dy_k, dz_k)`` (the search's frame,
    see :func:`rail_offsets_to_track`), so the wheelset centre is at ``cz - dz_k`` there. The
    rail material is at rest, so the creepages are the wheel's material velocity as on a
    nominal rail; the penetration rate also has the rail surface rising under the contact
    that runs along it at ``v_x``: ``ddot = -(u - v_x (0, dy'_k, dz'_k)) . n``.
    """
    Es = mp[L.M_ESTAR]
    E = mp[L.M_E]
    G = mp[L.M_G]
    nu = mp[L.M_NU]
    mu = mp[L.M_MU]
    tcode = int(mp[L.M_TANGENTIAL])
    ncode = int(mp[L.M_NORMAL])
    bmin = mp[L.M_BMIN]
    n0 = L.M_N0
    t0 = L.M_T0
    Ve = creep_speed(V)
    vx, vy, vz = vel[0], vel[1], vel[2]
    wx, wy, wz = vel[3], vel[4], vel[5]
    mw = work[work.shape[0] - WORK_MODELS:]
    # region models: patches of each wheel (elastic force, strips, equivalent ellipse)
    if ncode >= L.N_KIK_PIOTROWSKI:
        for k in range(2):
            cy = 0.0
            for c in range(L.MAXC):
                if out[k, c, L.ACTIVE] != 0.0:
                    cy = out[k, c, L.Y] - out[k, c, L.RY]
                    break
            czk = cz - rail[2 + k]
            if ncode == L.N_CURVED_PATCH:
                curved_patch_wheel(k, out, reg, strips, E, nu, mp[n0 + 2], int(mp[n0 + 3]), p_min, cy, czk,
                                   stab, mw)
            else:
                kik_piotrowski_wheel(k, out, reg, strips, E, nu, mp[n0 + 2], int(mp[n0 + 3]),
                                     ncode == L.N_KPEC, bmin, p_min, cy, czk, stab, htab, mw)
    sg = 1.0 if V >= 0.0 else -1.0
    for k in range(2):
        # the rail surface's velocity under a contact running along it at v_x (track frame)
        ury = vx * rail[4 + k]
        urz = vx * rail[6 + k]
        for c in range(L.MAXC):
            o = out[k, c]
            if o[L.ACTIVE] == 0.0:
                continue
            delta = o[L.DELTA]
            d1 = 1.0
            if ncode < L.N_KIK_PIOTROWSKI:
                delta -= o[L.DELTA_RED]  # handed over as the contact merges (search.shared_overlap)
                if delta < 0.0:
                    delta = 0.0
                A = 0.5 * (o[L.KWX] + o[L.KRX])
                B = 0.5 * (o[L.KWY] + o[L.KRY])
                if A < bmin:
                    A = bmin
                if B < bmin:
                    B = bmin  # conformal or concave: Hertz does not apply; keep a finite patch
                a1, b1, p1, d1 = hertz_unit_tabulated(A, B, Es, htab)
                N = (delta / d1) ** 1.5
                s3 = N ** (1.0 / 3.0)
                a = a1 * s3
                b = b1 * s3
                o[L.PMAX] = p1 * s3
                o[L.NSTRIP] = 0.0
            else:
                N = o[L.FN]
                a = o[L.A]
                b = o[L.B]
            nx_, ny_, nz_ = o[L.NX], o[L.NY], o[L.NZ]
            # material velocity of the wheel at the contact point
            rx, ry, rz = o[L.RX], o[L.RY], o[L.RZ]
            if given_creepage:
                xi = o[L.XI]
                eta = o[L.ETA]
                phi = o[L.PHI]
                ddot = 0.0
            else:
                ux = vx + wy * rz - wz * ry
                uy = vy + wz * rx - wx * rz
                uz = vz + wx * ry - wy * rx
                ddot = -(ux * nx_ + (uy - ury) * ny_ + (uz - urz) * nz_)
                xi = (ux * o[L.T1X] + uy * o[L.T1Y] + uz * o[L.T1Z]) / Ve
                eta = (ux * o[L.T2X] + uy * o[L.T2Y] + uz * o[L.T2Z]) / Ve
                phi = (wx * nx_ + wy * ny_ + wz * nz_) / Ve
            # damping of the normal force
            fac = 1.0
            if not damped:
                pass
            elif ncode == L.N_HUNT_CROSSLEY:
                N = hunt_crossley(delta, ddot, d1 ** -1.5, mp[n0], mp[n0 + 1])
            elif ncode == L.N_KIK_PIOTROWSKI or ncode == L.N_KPEC:
                fac = 1.0 + 1.5 * (1.0 - mp[n0]) * ddot / mp[n0 + 1]
                if fac < 0.0:
                    fac = 0.0
            elif ncode == L.N_CURVED_PATCH:
                fac = damping_factor(ddot, mp[n0], mp[n0 + 1])
            ns = int(o[L.NSTRIP])
            if fac != 1.0:
                N *= fac
                S = strips[k, L.STRIP0[c]:L.STRIP0[c] + ns]
                for j in range(ns):
                    S[j, L.SP_FN] *= fac
                    S[j, L.SP_P0] *= fac
            fx = 0.0
            fy = 0.0
            mz = 0.0
            if N > 0.0 and a > 0.0 and b > 0.0:
                # the table on a strip patch takes the coefficients of its own mean semi-axis
                # (below): the ellipse's are not needed then
                bt = b
                shp = 0.0
                if tcode == L.T_TABLE and ns > 0:
                    bt, shp = _strip_shape(k, c, o, strips, ns, sg)
                    if bt <= 0.0:
                        bt = b
                c11, c22, c23, c33 = kalker_coeffs(a, bt if tcode == L.T_TABLE else b, nu, kcoef)
                # the creep models assume the patch's leading edge at +a along t1: running
                # backwards (V < 0) they are applied in the contact frame turned by pi about n
                # (t1, t2 -> -t1, -t2) and their forces turned back
                xm = sg * xi
                em = sg * eta
                if tcode == L.T_FASTSIM and ns > 0:
                    fx, fy, mz = _fastsim_patch(k, c, o, strips, ns, G, a, b, c11, c22, c23, mu, xm, em, phi,
                                                sg, int(mp[t0]), vel, Ve, given_creepage, mw)
                elif tcode == L.T_KALKER_LINEAR:
                    fx, fy, mz = kalker_linear(a, b, G, c11, c22, c23, c33, xm, em, phi)
                elif tcode == L.T_FASTSIM:
                    fx, fy, mz = fastsim(a, b, G, c11, c22, c23, mu, N, xm, em, phi,
                                         int(mp[t0]), int(mp[t0 + 1]), mp[t0 + 2] > 0.5)
                elif tcode == L.T_TABLE:
                    fx, fy, mz = table_creep(ctab, a, bt, G, c11, c22, c23, mu, N, xm, em, phi, shp)
                else:
                    fx, fy, mz = polach(a, b, G, c11, c22, c23, mu, N, xm, em, phi, V,
                                        mp[t0], mp[t0 + 1], mp[t0 + 2], mp[t0 + 3], c33)
                fx *= sg
                fy *= sg
            o[L.FN] = N
            o[L.A] = a
            o[L.B] = b
            o[L.XI] = xi
            o[L.ETA] = eta
            o[L.PHI] = phi
            o[L.FX] = fx
            o[L.FY] = fy
            o[L.MZ] = mz


@njit(cache=True)
def _strip_shape(k, c, o, strips, ns, sg):
    """Mean lateral semi-axis b = (b_plus + b_minus) / 2 [m] and shape number
    (b_plus - b_minus) / (b_plus + b_minus) of a strip patch about its contact point (the
    double-elliptic region of :mod:`railsim.contact.creep_table`), in the creep models' frame
    (t2 times ``sg``)."""
    S = strips[k, L.STRIP0[c]:L.STRIP0[c] + ns]
    t2y, t2z = o[L.T2Y], o[L.T2Z]
    py, pz = o[L.Y], o[L.Z]
    bp = 0.0
    bm = 0.0
    for j in range(ns):
        if S[j, L.SP_XL] <= 0.0 or S[j, L.SP_W] <= 0.0:
            continue
        yj = sg * ((S[j, L.SP_PY] - py) * t2y + (S[j, L.SP_PZ] - pz) * t2z)
        hw = 0.5 * S[j, L.SP_W]
        if yj + hw > bp:
            bp = yj + hw
        if hw - yj > bm:
            bm = hw - yj
    if bp + bm <= 0.0:
        return 0.0, 0.0
    return 0.5 * (bp + bm), (bp - bm) / (bp + bm)


@njit(cache=True)
def _fastsim_patch(k, c, o, strips, ns, G, a, b, c11, c22, c23, mu, xi, eta, phi, sg, nx, vel, Ve,
                   given_creepage, mw):
    """FASTSIM strip by strip on a region model's patch (contact frame of the resultant).

    Lateral strip positions are their offsets from the contact point along t2
    (times ``sg``: the frame turned by pi when running backwards). The extra
    longitudinal creepage of each strip, dxi = xi_j - xi + phi y_j, is the part
    of the rigid slip at the strip that a flat patch's spin does not give (the
    rolling radius and normal varying across a curved patch); zero with given
    creepages. Strip forces go to SP_FX, SP_FY; the spin moment includes the
    strips' lead (x_c) from yaw.
    """
    S = strips[k, L.STRIP0[c]:L.STRIP0[c] + ns]
    M = L.MAXSTRIP
    y = mw[0:M]
    w = mw[M:2 * M]
    xl = mw[2 * M:3 * M]
    p0 = mw[3 * M:4 * M]
    dxi = mw[4 * M:5 * M]
    fxs = mw[5 * M:6 * M]
    fys = mw[6 * M:7 * M]
    t2y, t2z = o[L.T2Y], o[L.T2Z]
    py, pz = o[L.Y], o[L.Z]
    vx, wy, wz = vel[0], vel[4], vel[5]
    cyc = o[L.Y] - o[L.RY]
    czc = o[L.Z] - o[L.RZ]
    for j in range(ns):
        Sj = S[j]
        yj = (Sj[L.SP_PY] - py) * t2y + (Sj[L.SP_PZ] - pz) * t2z
        y[j] = sg * yj
        w[j] = Sj[L.SP_W]
        xl[j] = Sj[L.SP_XL]
        p0[j] = Sj[L.SP_P0]
        if given_creepage:
            dxi[j] = 0.0
        else:
            ry = Sj[L.SP_PY] - cyc
            rz = Sj[L.SP_PZ] - czc
            ux = vx + wy * rz - wz * ry  # rolling-direction velocity of the wheel at the strip
            xij = sg * ux / Ve
            dxi[j] = xij - xi + phi * y[j]
    l1, l2, l3 = fastsim_flexibilities(a, b, G, c11, c22, c23)
    fx, fy, mz = fastsim_strips(ns, y, w, xl, p0, xi, eta, phi, dxi, l1, l2, l3, mu, nx, fxs, fys)
    x0 = o[L.X]
    for j in range(ns):
        S[j, L.SP_FX] = sg * fxs[j]
        S[j, L.SP_FY] = sg * fys[j]
        mz += sg * (S[j, L.SP_XC] - x0) * fys[j]
    return fx, fy, mz
