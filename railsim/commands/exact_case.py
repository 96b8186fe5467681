"""``railsim contact solve`` with Kalker's exact theory (``normal_model: exact``, ``tangential_model: exact``).

The exact solver (:mod:`railsim.contact.exact`) takes the undeformed gap on a
grid of the potential contact area. This module poses it from a contact case:

* curvature sums or semi-axes: the quadric gap ``A x^2 + B y^2`` on a grid
  ``margin`` times the Hertz ellipse of the given force (Johnson 1985 §4.2);
* two profiles: the search finds the contacts of the chosen wheel with the
  wheelset lowered to a trial approach ``margin^2`` times Hertz's (so the
  rigid overlap, about sqrt(2) x margin x the Hertz patch wide, bounds the
  potential contact area); each contact's gap is taken in its own tangent
  plane from the interpenetration region of the search: along t2 the normal
  separation of the wheel trace curve from the rail profile, along t1 the
  wheel's curvature in the rolling direction (the rail is straight along x),
  ``h(x, s) = g_n(s) + k_x(s) x^2 / 2``. All contacts of the wheel move
  together with the wheelset's height: each one's approach is
  ``dz cos(gamma_c)`` beyond the trial, and ``dz`` is found so that the
  contacts carry the normal force together (or the chosen wheel's deepest
  point is at the given approach). Each patch is solved on its own (no
  elastic interaction between separate patches, as Kalker's CONTACT does for
  separate contact areas).

A patch whose pressure reaches the edge of its grid is refused (raise
``exact.margin``): a truncated potential contact area would change the result.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from railsim.contact import layout as L
from railsim.contact.hertz import hertz
from railsim.contact.models import Material, curvatures_from_semi_axes
from railsim.errors import RailsimInputError


def _quadric(case, mat, file):
    """Grid and gap of a quadric case; returns a list with one patch dict."""
    from railsim.contact.hertz import ellipke

    g = case.geometry
    if g.type == "curvatures":
        A, B = g.A, g.B
        N_h = case.normal_force
        if N_h is None:  # Hertz's force at the given approach sizes the grid
            N_h = _hertz_force(A, B, mat.E_star, case.approach)
    else:
        if case.normal_force is not None:
            N_h = case.normal_force
        else:
            major, minor = max(g.a, g.b), min(g.a, g.b)
            K, _ = ellipke(1 - (minor / major) ** 2)
            N_h = 2 * math.pi * major * mat.E_star * case.approach / (3 * K)
        A, B = curvatures_from_semi_axes(g.a, g.b, mat, N_h)
    a, b, _, _ = hertz(A, B, mat.E_star, N_h)
    o = case.exact
    lx, ly = o.margin * a, o.margin * b
    x = -lx + (np.arange(o.nx) + 0.5) * 2 * lx / o.nx
    y = -ly + (np.arange(o.ny) + 0.5) * 2 * ly / o.ny
    h = A * x[None, :] ** 2 + B * y[:, None] ** 2
    return [{"x": x, "y": y, "h": h, "cos_gamma": 1.0, "row": None}], {"A": A, "B": B}


def _hertz_force(A, B, E_star, delta):
    """Hertz's normal force at approach delta (bisection on :func:`hertz`'s approach)."""
    lo, hi = 0.0, 1.0
    while hertz(A, B, E_star, hi)[3] < delta:
        hi *= 4.0
    for _ in range(200):
        mid = 0.5 * (lo + hi)
        if hertz(A, B, E_star, mid)[3] < delta:
            lo = mid
        else:
            hi = mid
    return 0.5 * (lo + hi)


def _profile_patches(case, mat, file):
    """Patches (grid, gap in the contact plane) of every contact of the chosen wheel."""
    from railsim.commands.contact import build_geometry
    from railsim.contact.search import search_wheelset

    g = case.geometry
    geo = build_geometry(g, file, prefix="geometry.")
    y0, yaw = g.lateral_shift_mm / 1e3, g.yaw_mrad / 1e3
    z0, roll, out0 = geo.rest(y0, yaw)
    k = 0 if g.side == "left" else 1
    gam = out0[k, 0, L.GAMMA]
    o = case.exact
    nsamp = L.MAXS_REGION

    def rows(delta):
        z = z0 - delta / max(math.cos(gam), 0.2)
        out, reg = geo.new_output(), geo.new_regions()
        search_wheelset(np.array([y0, z, roll, yaw]), geo.wtab, geo.rtab, geo.params, out, reg, nsamp, geo.work)
        return out, reg, z

    # Hertz's approach for the force (or the given approach) sizes the trial
    if case.approach is not None:
        d_h = case.approach
    else:
        o0 = out0[k, 0]
        A = max(0.5 * o0[L.KWX], 0.05)
        B = max(0.5 * (o0[L.KWY] + o0[L.KRY]), 0.05)
        d_h = hertz(A, B, mat.E_star, case.normal_force)[3]
    d_t = o.margin ** 2 * d_h
    out, reg, z_t = rows(d_t)
    patches = []
    for c in range(L.MAXC):
        r = out[k, c]
        H = reg[k, c]
        n = int(H[0, L.RH_N])
        if r[L.ACTIVE] <= 0 or n < 3:
            continue
        S = H[1:n + 1]
        t2 = np.array([r[L.T2Y], r[L.T2Z]])
        s = (S[:, L.RG_WY] - r[L.Y]) * t2[0] + (S[:, L.RG_WZ] - r[L.Z]) * t2[1]
        cg = math.cos(r[L.GAMMA])
        # normal separation of the wheel trace from the rail: the vertical gap times the cosine of
        # the local rail slope (the rail profile's normal), in the contact plane of this patch
        gn = S[:, L.RG_GAP] / np.sqrt(1.0 + S[:, L.RG_RSL] ** 2)
        kx = S[:, L.RG_KWX]
        order = np.argsort(s)
        s, gn, kx = s[order], gn[order], kx[order]
        depth = max(-gn.min(), 1e-9)
        lx = math.sqrt(2.0 * depth / max(kx.max(), 1e-3))
        p = {"s": s, "gn": gn, "kx": kx, "cos_gamma": cg, "row": r.copy(), "slot": c}
        _grid(p, (-lx, lx), (s[0], s[-1]), o.nx, o.ny)
        patches.append(p)
    if not patches:
        raise RailsimInputError("the wheel does not touch the rail at this position", file=file, field="geometry")
    return patches, {"wheelset_roll": float(roll), "wheelset_z_rest": float(z0), "trial_approach": d_t}


def _grid(p, xlim, ylim, nx, ny):
    """(Re)build a profile patch's grid over xlim x ylim and its gap from the region samples."""
    x = xlim[0] + (np.arange(nx) + 0.5) * (xlim[1] - xlim[0]) / nx
    y = ylim[0] + (np.arange(ny) + 0.5) * (ylim[1] - ylim[0]) / ny
    # beyond the region (no overlap at the trial) the gap keeps growing with the end slopes
    gy = np.interp(y, p["s"], p["gn"], left=np.inf, right=np.inf)
    gy = np.where(np.isfinite(gy), gy, 1e-3)
    ky = np.interp(y, p["s"], p["kx"])
    p["x"], p["y"] = x, y
    p["h"] = gy[:, None] + 0.5 * ky[:, None] * x[None, :] ** 2


def _refit(patches, normals, margin, nx, ny):
    """Second pass: each profile patch's grid fitted to margin times its contact area.

    The trial's overlap bounds the potential contact area of every patch; a patch that carries
    a small part of the load (the second contact of a dual contact) then covers a few elements
    only. Returns True if a grid changed.
    """
    changed = False
    for p, (pn, _, _) in zip(patches, normals):
        on = pn > 0
        if not on.any():
            continue
        x, y = p["x"], p["y"]
        dx, dy = x[1] - x[0], y[1] - y[0]
        xs = np.abs(x[on.any(axis=0)]).max() + dx
        yon = y[on.any(axis=1)]
        yc, hy = 0.5 * (yon.max() + yon.min()), 0.5 * (yon.max() - yon.min()) + dy
        if 2 * xs * margin < 0.7 * (x[-1] - x[0] + dx) or 2 * hy * margin < 0.7 * (y[-1] - y[0] + dy):
            _grid(p, (-margin * xs, margin * xs), (yc - margin * hy, yc + margin * hy), nx, ny)
            changed = True
    return changed


def solve_exact_case(case, file: str | None = None) -> dict:
    """Solve a contact case with Kalker's exact theory; the flat dict of ``solve_case`` plus fields.

    Returns
    -------
    dict
        As :func:`railsim.commands.contact.solve_case` (SI units; the flat keys describe the
        contact carrying the largest force), with per contact ``contacts`` (profiles) and, in
        ``_fields``, the :class:`railsim.contact.exact.ExactResult` of each patch (for plots;
        not part of the JSON output).
    """
    from railsim.contact.exact import exact_result, influence_coefficients, solve_normal, solve_tangential

    mat = Material(E=case.material.youngs_modulus, nu=case.material.nu)
    o = case.exact
    if case.geometry.type == "profiles":
        patches, extra = _profile_patches(case, mat, file)
    else:
        patches, extra = _quadric(case, mat, file)
    for p in patches:
        p["inf"] = influence_coefficients(o.nx, o.ny, p["x"][1] - p["x"][0], p["y"][1] - p["y"][0], mat.G, mat.nu)

    def normal(dz):
        res = []
        for p in patches:
            dlt = dz * p["cos_gamma"]
            if dlt + (-p["h"].min()) <= 0.0:  # no overlap: no pressure
                res.append((np.zeros_like(p["h"]), dlt, {"iterations": 0, "converged": True}))
                continue
            res.append(solve_normal(p["inf"], p["h"], delta=dlt, tol=o.tolerance, maxit=o.max_iter))
        return res

    def total(res):
        dA = [(p["x"][1] - p["x"][0]) * (p["y"][1] - p["y"][0]) for p in patches]
        return sum(float(r[0].sum()) * a for r, a in zip(res, dA))

    if len(patches) == 1 and case.geometry.type != "profiles":
        p = patches[0]
        pn, dlt, inorm = solve_normal(p["inf"], p["h"], N=case.normal_force, delta=case.approach,
                                      tol=o.tolerance, maxit=o.max_iter)
        normals = [(pn, dlt, inorm)]
    elif case.approach is not None:
        # the chosen wheel's deepest point at the given approach: dz beyond the trial
        main = max(patches, key=lambda p: -p["h"].min())
        dz = (case.approach - extra["trial_approach"]) / max(main["cos_gamma"], 0.2)
        normals = normal(dz)
    else:
        normals = _secant_dz(normal, total, case.normal_force, file)
    if case.geometry.type == "profiles" and _refit(patches, normals, o.margin, o.nx, o.ny):
        for p in patches:
            p["inf"] = influence_coefficients(o.nx, o.ny, p["x"][1] - p["x"][0], p["y"][1] - p["y"][0],
                                              mat.G, mat.nu)
        if case.approach is not None:
            normals = normal(dz)
        else:
            normals = _secant_dz(normal, total, case.normal_force, file)
    if case.geometry.type == "profiles" and max(n[1] for n in normals) > 0.0:
        # lowered beyond the trial: the region of the search no longer bounds the contact
        raise RailsimInputError("the contact needs a deeper approach than the exact solver's trial: "
                                "raise exact.margin", file=file, field="exact.margin")
    results = []
    for p, (pn, dlt, inorm) in zip(patches, normals):
        if not inorm.get("converged", True):
            raise RailsimInputError(f"the exact normal solver did not converge in exact.max_iter = {o.max_iter} "
                                    "iterations", file=file, field="exact.max_iter")
        _check_edges(pn, file)
        px, py, sx, sy, state, itan = solve_tangential(p["inf"], p["x"], p["y"], pn, case.friction,
                                                       case.creepage.xi, case.creepage.eta, case.creepage.phi,
                                                       tol=o.tolerance ** 0.5, maxit=o.max_iter)
        if not itan.get("converged", True):
            raise RailsimInputError(f"the exact tangential solver did not converge in exact.max_iter = {o.max_iter} "
                                    "sweeps", file=file, field="exact.max_iter")
        results.append(exact_result(p["x"], p["y"], pn, dlt, px, py, sx, sy, state, case.speed,
                                    {"normal": inorm, "tangential": itan}))
    contacts = []
    for p, r, (_, dlt, _) in zip(patches, results, normals):
        d = _summary(r)
        # this patch's approach: the overlap of its deepest point along its normal
        d["approach"] = float(max(dlt - p["h"].min(), 0.0))
        if p["row"] is not None:
            row = p["row"]
            cg = p["cos_gamma"]
            d.update({"slot": p["slot"], "contact_angle": float(row[L.GAMMA]), "y_wheel": float(row[L.Y_W]),
                      "y_rail": float(row[L.Y_R]), "rolling_radius": float(row[L.R_ROLL]), "x": float(row[L.X]),
                      "vertical_approach": d["approach"] / cg, "vertical_force": d["normal_force"] * cg})
        contacts.append(d)
    main = max(range(len(contacts)), key=lambda i: contacts[i]["normal_force"])
    m = contacts[main]
    # the approach of the deepest point: the trial's plus the lowering beyond it (profiles)
    approach = float(normals[main][1]) + extra.get("trial_approach", 0.0)
    res = {"a": m["a"], "b": m["b"], "p_max": m["p_max"], "approach": approach,
           "area": m["area"], "N": m["normal_force"], "N_total": float(sum(c["normal_force"] for c in contacts)),
           "Fx": m["Fx"], "Fy": m["Fy"], "Mz": m["Mz"], "normal_model": "exact", "tangential_model": "exact",
           "xi": case.creepage.xi, "eta": case.creepage.eta, "phi": case.creepage.phi, "mu": case.friction,
           "n_contacts": len(contacts), "n_strips": 0,
           "grid": [o.nx, o.ny], "adhesion_area": m["adhesion_area"], "slip_area": m["slip_area"],
           "tau_max": m["tau_max"], "tau_max_x": m["tau_max_x"], "tau_max_y": m["tau_max_y"],
           "power": m["power"], "power_density_max": m["power_density_max"]}
    if case.geometry.type == "profiles" and len(contacts) >= 2:
        # seed 002 eq. 10: F1/F2 = (delta1/delta2)^1.5 with the vertical penetrations (equal
        # stiffness of the contacts assumed), against the split the exact solution gives
        c1, c2 = sorted(contacts, key=lambda c: -c["vertical_force"])[:2]
        res["load_split"] = c1["vertical_force"] / c2["vertical_force"] if c2["vertical_force"] > 0 else math.inf
        res["load_split_rule"] = ((c1["vertical_approach"] / c2["vertical_approach"]) ** 1.5
                                  if c2["vertical_approach"] > 0 else math.inf)
    if case.geometry.type == "profiles":
        res.update({k: m[k] for k in ("contact_angle", "rolling_radius", "y_wheel", "y_rail")})
        res["x_lead"] = m["x"]
        res["contacts"] = contacts
    res.update(extra)
    res["E"], res["G"], res["nu"] = mat.E, mat.G, mat.nu
    res["speed"] = case.speed
    res["_fields"] = results
    return res


def _secant_dz(normal, total, target, file):
    """Common lowering dz beyond the trial so that the patches carry ``target`` together."""
    n0 = total(normal(0.0))
    if n0 <= 0.0:
        raise RailsimInputError("no contact pressure at the trial approach", file=file, field="geometry")
    # N ~ (d_t + dz)^1.5 for Hertz-like patches: start from that, then secant on N^(2/3)
    d0, f0 = 0.0, n0 ** (2.0 / 3.0)
    d1 = 1e-7
    res = normal(d1)
    f1 = total(res) ** (2.0 / 3.0)
    t = target ** (2.0 / 3.0)
    for _ in range(60):
        if f1 == f0:
            break
        d2 = d1 + (t - f1) * (d1 - d0) / (f1 - f0)
        d0, f0 = d1, f1
        d1 = d2
        res = normal(d1)
        n1 = total(res)
        f1 = max(n1, 0.0) ** (2.0 / 3.0)
        if abs(n1 - target) <= 1e-9 * target:
            return res
    if abs(total(res) - target) > 1e-6 * target:
        raise RailsimInputError(f"the exact normal problem could not carry normal_force = {target:g} N",
                                file=file, field="normal_force")
    return res


def _check_edges(pn, file):
    edge = np.concatenate([pn[0], pn[-1], pn[:, 0], pn[:, -1]])
    if edge.max() > 1e-3 * pn.max():
        raise RailsimInputError("the exact solver's contact area reaches the edge of its grid (potential contact "
                                "area): raise exact.margin", file=file, field="exact.margin")


def _summary(r) -> dict:
    """Scalar results of one patch (SI units)."""
    dA = (r.x[1] - r.x[0]) * (r.y[1] - r.y[0])
    inside = r.pn > 0
    xs = np.broadcast_to(r.x[None, :], r.pn.shape)[inside]
    ys = np.broadcast_to(r.y[:, None], r.pn.shape)[inside]
    half = 0.5 * (r.x[1] - r.x[0]), 0.5 * (r.y[1] - r.y[0])
    return {"normal_force": r.N, "Fx": r.Fx, "Fy": r.Fy, "Mz": r.Mz, "area": r.area,
            "a": float(0.5 * (xs.max() - xs.min()) + half[0]) if xs.size else 0.0,
            "b": float(0.5 * (ys.max() - ys.min()) + half[1]) if ys.size else 0.0,
            "p_max": float(r.pn.max()), "adhesion_area": float((r.state == 1).sum() * dA),
            "slip_area": float((r.state == 2).sum() * dA), "tau_max": r.tau_max,
            "tau_max_x": r.tau_max_xy[0], "tau_max_y": r.tau_max_xy[1],
            "power": float(r.power.sum() * dA), "power_density_max": float(r.power.max()),
            "n_strips": 0}


def write_plots(res: dict, out_dir: Path, stem: str) -> list[Path]:
    """PNGs of each patch: pressure, traction vectors, adhesion/slip map, frictional power density.

    As the figures of seed 004 §4 (contour maps over the contact patch, x rolling direction,
    material entering at +x, which is drawn on the right).
    """
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.colors import ListedColormap

    out_dir.mkdir(parents=True, exist_ok=True)
    paths = []
    for i, r in enumerate(res["_fields"]):
        X, Y = np.meshgrid(r.x * 1e3, r.y * 1e3)
        inside = r.pn > 0
        plt.rcParams["axes.titlesize"] = 9
        fig, axs = plt.subplots(2, 2, figsize=(12, 9), constrained_layout=True)
        ax = axs[0, 0]
        cs = ax.contourf(X, Y, np.where(inside, r.pn * 1e-6, np.nan), levels=20, cmap="viridis")
        fig.colorbar(cs, ax=ax, label="normal pressure [MPa]")
        ax.set_title(f"pressure: N = {r.N / 1e3:.2f} kN, max {r.pn.max() / 1e6:.0f} MPa")
        ax = axs[0, 1]
        step = max(1, int(round(max(r.x.size, r.y.size) / 24)))
        sl = (slice(None, None, step), slice(None, None, step))
        tq = np.hypot(r.px, r.py)
        ax.contourf(X, Y, np.where(inside, tq * 1e-6, np.nan), levels=20, cmap="magma_r", alpha=0.6)
        # the largest traction drawn as long as 1/15 of the patch's larger extent
        ext = max(np.ptp(X[inside]) if inside.any() else 1.0, np.ptp(Y[inside]) if inside.any() else 1.0)
        m = np.where(inside[sl])
        ax.quiver(X[sl][m], Y[sl][m], r.px[sl][m], r.py[sl][m], angles="xy", scale_units="xy",
                  scale=max(r.tau_max, 1e-30) / (ext / 15.0), pivot="middle", width=0.003)
        ax.plot([r.tau_max_xy[0] * 1e3], [r.tau_max_xy[1] * 1e3], "c*", ms=12,
                label=f"max |p_t| = {r.tau_max / 1e6:.0f} MPa")
        ax.legend(loc="lower left", fontsize=8)
        ax.set_title(f"tractions on the wheel: Fx = {r.Fx:.0f} N, Fy = {r.Fy:.0f} N, Mz = {r.Mz:.2f} N m")
        ax = axs[1, 0]
        cmap = ListedColormap(["#f4f4f4", "#4c72b0", "#dd8452"])
        ax.pcolormesh(X, Y, r.state, cmap=cmap, vmin=-0.5, vmax=2.5, shading="nearest")
        dA = (r.x[1] - r.x[0]) * (r.y[1] - r.y[0])
        ax.set_title(f"adhesion (blue, {100 * (r.state == 1).sum() * dA / max(r.area, 1e-30):.0f} % of the area) "
                     "and slip (orange)")
        ax = axs[1, 1]
        cs = ax.contourf(X, Y, np.where(inside, r.power * 1e-6, np.nan), levels=20, cmap="inferno")
        fig.colorbar(cs, ax=ax, label="frictional power density [MW/m²]")
        ax.set_title(f"frictional power density (V = {res.get('speed', 0.0) or 0.0:g} m/s), "
                     f"total {r.power.sum() * dA:.1f} W")
        for ax in axs.ravel():
            ax.set_aspect("equal")
            ax.set_xlabel("x [mm] (rolling direction; material enters at +x)")
            ax.set_ylabel("y [mm] (t2)")
        fig.suptitle(f"{stem}: Kalker's exact theory, contact {i + 1} of {len(res['_fields'])}, "
                     f"{r.x.size} x {r.y.size} elements; xi = {res['xi']:g}, eta = {res['eta']:g}, "
                     f"phi = {res['phi']:g} 1/m, mu = {res['mu']:g}")
        path = out_dir / f"{stem}_contact{i + 1}.png"
        fig.savefig(path, dpi=100)
        plt.close(fig)
        paths.append(path)
    return paths
