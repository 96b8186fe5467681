"""Geometry of the replay: track frames, rail and wheel meshes, strip-patch surfaces.

Pure numpy (no Rerun): everything here is in metres, in the track frame of
:mod:`railsim.frames` or in a body frame, and is tested without a viewer.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from railsim.contact import layout as L

class TrackFrames:
    """Track frames on a station grid, linearly interpolated (pos (…,3), R (…,3,3))."""

    def __init__(self, alignment, step: float = 0.05):
        L_ = alignment.length
        n = int(min(max(np.ceil(L_ / step), 2), 100_000)) + 1
        self.s = np.linspace(0.0, L_, n)
        fr = [alignment.frame(s) for s in self.s]
        self.P = np.array([f[0] for f in fr])
        self.R = np.array([f[1] for f in fr]).reshape(n, 9)

    def __call__(self, s):
        s = np.asarray(s, float)
        flat = s.ravel()
        i = np.clip(np.searchsorted(self.s, flat) - 1, 0, len(self.s) - 2)
        w = ((flat - self.s[i]) / (self.s[i + 1] - self.s[i]))[:, None]   # linear, extrapolates at the ends
        P = self.P[i] * (1 - w) + self.P[i + 1] * w
        R = self.R[i] * (1 - w) + self.R[i + 1] * w
        return P.reshape(s.shape + (3,)), R.reshape(s.shape + (3, 3))


def rail_section(rail_name: str, inclination: float, gauge: float, n_head: int = 40) -> np.ndarray:
    """Closed cross-section of the LEFT rail in the track frame (m, 2): y, z.

    The head is the rail profile (inclined, gauge point at gauge/2 and 14 mm below
    the top); web and foot are schematic (60E1-like: 172 mm high, 150 mm foot).
    """
    from railsim.contact.geometry import place_rail
    from railsim.profiles import load_profile

    prof = load_profile(rail_name, "rail")
    _, _, _, place = place_rail(prof, inclination)
    y, z = np.asarray(prof.y), np.asarray(prof.z)
    idx = np.unique(np.linspace(0, len(y) - 1, n_head).round().astype(int))
    y, z = y[idx], z[idx]
    c, s = np.cos(place.inclination), np.sin(place.inclination)
    yr, zr = c * y - s * z, s * y + c * z
    eta = yr - place.y_gauge                      # outwards from the gauge point
    h = zr - place.z_top                          # height above the top of rail
    head_w = float(eta.max() - eta.min())
    mid = 0.5 * (eta.max() + eta.min())
    bottom = min(float(h.min()), -0.03)
    web, foot, height = 0.0165 / 2, 0.150 / 2, max(0.172, -bottom + 0.11)
    ext = [(mid + 0.35 * head_w, bottom - 0.008), (mid + web, bottom - 0.02), (mid + web, -height + 0.03),
           (mid + foot, -height + 0.012), (mid + foot, -height), (mid - foot, -height), (mid - foot, -height + 0.012),
           (mid - web, -height + 0.03), (mid - web, bottom - 0.02), (mid - 0.35 * head_w, bottom - 0.008)]
    # profile runs from gauge side (eta min) to field side (eta max); close below it
    sec = np.vstack([np.c_[eta, h], np.array(ext)])
    return np.c_[0.5 * gauge + sec[:, 0], sec[:, 1]]


def sweep(section_yz: np.ndarray, P: np.ndarray, R: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Mesh of a closed (m, 2) track-frame section swept along frames (k, 3), (k, 3, 3)."""
    m = section_yz.shape[0]
    loc = np.c_[np.zeros(m), section_yz]                    # (m, 3)
    verts = P[:, None, :] + np.einsum("kij,mj->kmi", R, loc)  # (k, m, 3)
    k = P.shape[0]
    a = (np.arange(k - 1)[:, None] * m + np.arange(m)[None, :])
    b = (np.arange(k - 1)[:, None] * m + (np.arange(m)[None, :] + 1) % m)
    tri = np.concatenate([np.stack([a, b, a + m], -1), np.stack([b, b + m, a + m], -1)], 0).reshape(-1, 3)
    return verts.reshape(-1, 3), tri


def vertex_normals(v: np.ndarray, tri: np.ndarray) -> np.ndarray:
    fn = np.cross(v[tri[:, 1]] - v[tri[:, 0]], v[tri[:, 2]] - v[tri[:, 0]])
    n = np.zeros_like(v)
    for c in range(3):
        np.add.at(n, tri[:, c], fn)
    ln = np.linalg.norm(n, axis=1, keepdims=True)
    return n / np.where(ln > 0, ln, 1.0)


def wheelset_geometry(ws_cfg, track_cfg):
    """The contact geometry of a wheelset of the vehicle description on the track of the run
    (:class:`railsim.contact.geometry.WheelsetGeometry`; a 60E1 track of 1435 mm, rails 1:40 without one)."""
    from railsim.contact.geometry import WheelsetGeometry

    kw = dict(wheel=ws_cfg.wheel_profile, rail=track_cfg.rail_profile if track_cfg else "60E1",
              r0=ws_cfg.nominal_radius, back_to_back=ws_cfg.back_to_back,
              gauge=(track_cfg.gauge_mm * 1e-3) if track_cfg else 1.435,
              inclination=float(track_cfg.inclination) if track_cfg else float(np.arctan(1 / 40)),
              flange_back=ws_cfg.flange_back)
    key = tuple(sorted((k, str(v)) for k, v in kw.items()))
    if key not in _GEOMETRIES:  # the tables take a while: the four wheelsets of a wagon share one
        _GEOMETRIES[key] = WheelsetGeometry(**kw)
    return _GEOMETRIES[key]


_GEOMETRIES: dict = {}


def wheelset_mesh(ws_cfg, track_cfg, color=(90, 90, 95), mark=(230, 60, 40), n_theta: int = 48, n_prof: int = 60):
    """Wheels as meshes of revolution of the wheel profile (body frame: axle = y).

    Returns (vertices, triangles, vertex colours, y of the inner faces, hub radius); ``mark``
    colours a sector of each wheel so that the spin shows."""
    g = wheelset_geometry(ws_cfg, track_cfg)
    wt = g.wheel_tables[0]
    idx = np.unique(np.linspace(0, wt.n - 1, n_prof).round().astype(int))
    yw = wt.y[idx]
    r = ws_cfg.nominal_radius + wt.data[idx, 0]
    hub = 0.6 * ws_cfg.nominal_radius
    dtc = g.tape_circle_half_distance
    # left wheel cross-section (y, r), closed: inner face (flange back) -> tread -> outer face
    yy = np.r_[yw[0], yw, yw[-1]] + dtc
    rr_ = np.r_[hub, r, hub]
    th = np.linspace(0.0, 2 * np.pi, n_theta, endpoint=False)
    verts, tris, cols = [], [], []
    base = 0
    for side in (1.0, -1.0):
        y = side * yy
        V = np.stack([np.outer(np.cos(th), rr_), np.broadcast_to(y, (n_theta, len(y))),
                      np.outer(np.sin(th), rr_)], -1).reshape(-1, 3)
        m = len(y)
        j = np.arange(n_theta)[:, None]
        i = np.arange(m - 1)[None, :]
        a = j * m + i
        b = ((j + 1) % n_theta) * m + i
        t = np.concatenate([np.stack([a, b, a + 1], -1), np.stack([b, b + 1, a + 1], -1)], 0).reshape(-1, 3)
        if side < 0:
            t = t[:, ::-1]
        c = np.tile(np.array(color, np.uint8), (V.shape[0], 1))
        c[(np.arange(V.shape[0]) // m) < max(n_theta // 12, 1)] = mark  # marks the spin
        verts.append(V)
        tris.append(t + base)
        cols.append(c)
        base += V.shape[0]
    v = np.vstack(verts)
    tri = np.vstack(tris)
    return v, tri, np.vstack(cols), float(dtc + yw[0]), float(hub)


# ---------------------------------------------------------------------------- strip patches
#: strip patches are drawn this far [m] above the undeformed rail surface (see :func:`strip_patches`):
#: the rail mesh is swept in chords (``_TRACK_STEP``), which stand up to step^2 / (8 R) (0.07 mm
#: at R 450 m) off the true rail on the gauge side of the outer rail, and a patch on the true
#: surface would be hidden in the mesh (the head's polygon lies inside the convex profile)
PATCH_LIFT = 1.5e-4
#: colour stops of the strip pressure (viridis-like, 0 -> pressure_scale of the run)
_PRESSURE_STOPS = np.array([(68, 1, 84), (59, 82, 139), (33, 145, 140), (94, 201, 98), (253, 231, 37)], float)


def pressure_colors(p: np.ndarray, p_ref: float) -> np.ndarray:
    """RGB (uint8) of pressures ``p`` on the scale 0 .. ``p_ref``."""
    u = np.clip(np.nan_to_num(p / max(p_ref, 1.0)), 0.0, 1.0) * (len(_PRESSURE_STOPS) - 1)
    i = np.minimum(u.astype(np.int64), len(_PRESSURE_STOPS) - 2)
    w = (u - i)[:, None]
    return np.round(_PRESSURE_STOPS[i] * (1 - w) + _PRESSURE_STOPS[i + 1] * w).astype(np.uint8)


def pressure_scale(strips) -> float:
    """Top of the pressure colour scale [Pa]: the 99th percentile of the contacts' peak strip
    pressures (0: no strips). Not the largest: one sliver contact of a few strips can peak at
    several times the rest of the run and would leave every other patch dark violet."""
    mask = strips.count > 0
    if not np.any(mask):
        return 0.0
    rows, _ = strips.rows(mask)
    c = strips.count[mask]
    peaks = np.maximum.reduceat(np.nan_to_num(rows[:, L.SP_P0]), np.cumsum(c) - c)
    return float(np.percentile(peaks, 99.0))


@dataclass
class StripPatches:
    """Track-frame geometry of the strip patches of one wheel, all steps (see :func:`strip_patches`)."""

    vertices: np.ndarray         #: (Nv, 3) track frame at the contact's station [m]
    pressure: np.ndarray         #: (Nv,) pressure at the vertex [Pa] (strip peak on the centre line, 0 at edges)
    vertex_contact: np.ndarray   #: (Nv,) contact number of each vertex
    triangles: np.ndarray        #: (Nt, 3) uint32, vertex indices local to the step, grouped by step
    vertices_per_step: np.ndarray   #: (n,) int64
    triangles_per_step: np.ndarray  #: (n,) int64
    outline: np.ndarray          #: (No,) indices into ``vertices``: closed outline of each contact in turn
    outline_lengths: np.ndarray  #: (C,) points of each contact's outline (2 m + 3)
    contacts_per_step: np.ndarray   #: (n,) int64


def strip_patches(rows: np.ndarray, cid: np.ndarray, cnt: np.ndarray, step: np.ndarray, n: int,
                  lift: float | None = None) -> StripPatches:
    """Patch surfaces and outlines of strip contacts, vectorised over all contacts of one wheel.

    ``rows`` (M, NSP) strips of C contacts in turn (``cid`` (M,) their contact numbers, ``cnt``
    (C,) strips per contact), ``step`` (C,) the step of each contact (non-decreasing), ``n`` steps.
    Per contact with m strips: vertices ``end0, (trail, centre, lead) * m, end1`` (trail / lead
    at x = XC -/+ XL, ends half a strip width beyond the first and last strip centres along the
    strip tangent (0, n_z, -n_y)); 4 m triangles; the outline runs end0, the leading edge,
    end1, the trailing edge back, end0.

    ``lift`` (None: the strips where they are): move each vertex along its strip's normal
    (rail -> wheel) by half the strip's penetration plus ``lift`` [m], from the mid-surface of
    the overlap (where the curved-patch strips lie, half inside the rail) to just above the
    undeformed rail surface, so that a drawn rail does not hide the patch.
    """
    C = cnt.shape[0]
    cnt = cnt.astype(np.int64)
    first = np.cumsum(cnt) - cnt                          # first strip row of each contact
    last = first + cnt - 1
    rank = np.arange(rows.shape[0]) - first[cid]
    nv = 3 * cnt + 2
    vo = np.cumsum(nv) - nv                               # first vertex of each contact
    V = np.zeros((int(nv.sum()), 3))
    P = np.zeros(V.shape[0])
    xc, xl = rows[:, L.SP_XC], rows[:, L.SP_XL]
    py, pz = rows[:, L.SP_PY], rows[:, L.SP_PZ]
    base = vo[cid] + 1 + 3 * rank
    V[base] = np.stack([xc - xl, py, pz], -1)
    V[base + 1] = np.stack([xc, py, pz], -1)
    V[base + 2] = np.stack([xc + xl, py, pz], -1)
    P[base + 1] = rows[:, L.SP_P0]
    # the ends: half a strip width beyond the end strips, along the tangent pointing outwards
    ty, tz = rows[:, L.SP_NZ], -rows[:, L.SP_NY]
    f, l_ = first, last
    d = (py[l_] - py[f]) * ty[f] + (pz[l_] - pz[f]) * tz[f]
    sgn = np.where(d < 0.0, -1.0, 1.0)
    h0 = 0.5 * rows[f, L.SP_W] * sgn
    h1 = 0.5 * rows[l_, L.SP_W] * sgn
    V[vo] = np.stack([xc[f], py[f] - h0 * ty[f], pz[f] - h0 * tz[f]], -1)
    V[vo + nv - 1] = np.stack([xc[l_], py[l_] + h1 * ty[l_], pz[l_] + h1 * tz[l_]], -1)
    if lift is not None:
        # per vertex: the strip it belongs to (ends: the end strips), shifted along its normal
        vs = np.zeros(V.shape[0], np.int64)
        r = np.arange(rows.shape[0])
        vs[base], vs[base + 1], vs[base + 2] = r, r, r
        vs[vo], vs[vo + nv - 1] = f, l_
        d = 0.5 * np.maximum(np.nan_to_num(rows[vs, L.SP_DELTA]), 0.0) + lift
        V[:, 1] += d * rows[vs, L.SP_NY]
        V[:, 2] += d * rows[vs, L.SP_NZ]
    vc = np.repeat(np.arange(C), nv)
    # step-local vertex offsets
    vps = np.bincount(step, weights=nv, minlength=n).astype(np.int64)[:n]
    vstart = np.cumsum(vps) - vps
    lo = vo - vstart[step]                                # contact's first vertex, step-local
    b = lo[cid] + 1 + 3 * rank                            # trail vertex of each strip, step-local
    mid = rank < (cnt[cid] - 1)
    bm = b[mid]
    t_mid = np.stack([np.stack([bm, bm + 3, bm + 1], -1), np.stack([bm + 1, bm + 3, bm + 4], -1),
                      np.stack([bm + 1, bm + 4, bm + 2], -1), np.stack([bm + 2, bm + 4, bm + 5], -1)], 1)
    e0 = lo
    t_e0 = np.stack([np.stack([e0, e0 + 1, e0 + 2], -1), np.stack([e0, e0 + 2, e0 + 3], -1)], 1)
    e1 = lo + nv - 1
    tl = e1 - 3
    t_e1 = np.stack([np.stack([e1, tl + 1, tl], -1), np.stack([e1, tl + 2, tl + 1], -1)], 1)
    tris = np.concatenate([t_e0.reshape(-1, 3), t_mid.reshape(-1, 3), t_e1.reshape(-1, 3)])
    tstep = np.concatenate([np.repeat(step, 2), np.repeat(step[cid[mid]], 4), np.repeat(step, 2)])
    order = np.argsort(tstep, kind="stable")
    tris = tris[order].astype(np.uint32)
    tps = np.bincount(tstep, minlength=n).astype(np.int64)[:n]
    # outline: end0, lead 0..m-1, end1, trail m-1..0, end0
    no = 2 * cnt + 3
    oo = np.cumsum(no) - no
    out = np.zeros(int(no.sum()), np.int64)
    out[oo] = vo
    out[oo + no - 1] = vo
    out[oo + 1 + cnt] = vo + nv - 1
    out[oo[cid] + 1 + rank] = vo[cid] + 3 + 3 * rank                       # lead
    out[oo[cid] + 2 + cnt[cid] + (cnt[cid] - 1 - rank)] = vo[cid] + 1 + 3 * rank  # trail, reversed
    cps = np.bincount(step, minlength=n).astype(np.int64)[:n]
    return StripPatches(V, P, vc, tris, vps, tps, out, no, cps)


