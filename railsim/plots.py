"""Figures of run files (``railsim plot``): contact patches of one wheel, comparisons of runs.

matplotlib only, through its Agg canvas (no pyplot, no global backend, no Rerun):

* :func:`plot_patches` (seed 000, Fig. 4): (a) where the contacts of one wheel sit on the
  wheel profile over the run, (b, c, ...) the patch shapes at chosen instants: strip patches
  (non-elliptic normal models) strip by strip, elliptic (Hertz) patches as their ellipses.
* :func:`plot_runs` (seed 001, Figs. 3-4): angle of attack and flange-contact lead of one
  wheelset against its station along the track, several runs in one figure.

Runs are read with the replay's fast decoder (:func:`railsim.replay.read_for_replay`), which
falls back to :func:`railsim.results.read_run` for cut or damaged files. Bad input raises
:class:`railsim.errors.RailsimInputError` naming the file and the command-line option.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from railsim.contact import layout as L
from railsim.errors import RailsimInputError

SIDES = ("left", "right")
#: contacts with a contact angle above this are flange contacts [deg]
FLANGE_ANGLE_DEG = 30.0
_SLOT_MARKERS = ("o", "s", "^")
_PATCH_COLOURS = ("tab:blue", "tab:orange", "tab:green")
_RUN_COLOURS = ("tab:blue", "tab:red", "tab:green", "tab:purple", "tab:orange", "tab:brown", "tab:pink",
                "tab:gray", "tab:olive", "tab:cyan")


# ---------------------------------------------------------------------- input
def load_run(path):
    """RunData of ``path`` (fast decoder; read_run for cut or damaged files)."""
    from railsim.replay import read_for_replay

    return read_for_replay(str(path))[0]


def parse_times(text: str) -> list[float]:
    """'1,6,20,36.4' -> [1.0, 6.0, 20.0, 36.4] (option ``--times``)."""
    out = []
    for part in str(text).split(","):
        part = part.strip()
        if not part:
            continue
        try:
            v = float(part)
        except ValueError:
            raise RailsimInputError(f"'{part}' is not a time in seconds (expected e.g. 1,6,20.5)",
                                    field="--times") from None
        if not math.isfinite(v):
            raise RailsimInputError(f"'{part}' is not a finite time", field="--times")
        out.append(v)
    if not out:
        raise RailsimInputError("no times given (expected e.g. 1,6,20.5)", field="--times")
    return out


def parse_labels(text: str | None, n: int) -> list[str] | None:
    if text is None:
        return None
    labels = [s.strip() for s in str(text).split(",")]
    if len(labels) != n:
        raise RailsimInputError(f"{len(labels)} label(s) for {n} run file(s): give one label per file",
                                field="--labels")
    return labels


def _wheelset_index(run, name: str, path) -> int:
    if name not in run.wheelset_names:
        known = ", ".join(run.wheelset_names) or "none"
        raise RailsimInputError(f"no wheelset '{name}' in the run (wheelsets: {known})", file=str(path),
                                field="--wheelset")
    return run.wheelset(name)


def _side_index(side: str) -> int:
    if side not in SIDES:
        raise RailsimInputError(f"'{side}' is not a side (left or right)", field="--side")
    return SIDES.index(side)


def _need_steps(run, path) -> None:
    if run.n_steps == 0:
        raise RailsimInputError("the run has no readable steps" + (f" ({run.note})" if run.note else ""),
                                file=str(path))


def _save(fig, path: Path) -> Path:
    from matplotlib.backends.backend_agg import FigureCanvasAgg

    FigureCanvasAgg(fig)
    fig.savefig(path, dpi=130)
    return path


def _figure(w: float, h: float):
    from matplotlib.figure import Figure

    return Figure(figsize=(w, h), layout="constrained")


# ---------------------------------------------------------------------- patch geometry
def patch_outline(run, step: int, j: int, side: int, slot: int) -> dict:
    """Shape of one contact's patch at one step, in mm, for plotting.

    Returns ``kind`` ("strips" or "ellipse"), ``u`` (lateral coordinate along the wheel
    profile, wheel profile arc length [mm]), ``lo``/``hi`` (trailing/leading edge x [mm], track
    frame at the station: x of the strip centre line -/+ half-length), ``u_centre`` (force-
    weighted centre [mm]), ``x_centre`` [mm], ``normal_force`` [N]. Strips give a staircase
    (each strip over its width), ellipses 73 points.
    """
    c = run.contacts
    fn = float(c["normal_force"][step, j, side, slot])
    rows = run.strips.of(step, j, side, slot)
    if rows.shape[0]:
        u, w = rows[:, L.SP_U] * 1e3, rows[:, L.SP_W] * 1e3
        xc, xl = rows[:, L.SP_XC] * 1e3, rows[:, L.SP_XL] * 1e3
        order = np.argsort(u, kind="stable")
        u, w, xc, xl = u[order], w[order], xc[order], xl[order]
        uu = np.stack([u - 0.5 * w, u + 0.5 * w], -1).ravel()
        f = rows[order, L.SP_FN]
        wsum = float(np.sum(f))
        uc = float(np.sum(f * u) / wsum) if wsum > 0 else float(np.mean(u))
        xcen = float(np.sum(f * xc) / wsum) if wsum > 0 else float(np.mean(xc))
        return {"kind": "strips", "u": uu, "lo": np.repeat(xc - xl, 2), "hi": np.repeat(xc + xl, 2),
                "u_centre": uc, "x_centre": xcen, "normal_force": fn, "n_strips": int(rows.shape[0])}
    a = float(c["a"][step, j, side, slot]) * 1e3
    b = float(c["b"][step, j, side, slot]) * 1e3
    u0 = float(c["s_wheel"][step, j, side, slot]) * 1e3
    x0 = float(c["x"][step, j, side, slot]) * 1e3
    th = np.linspace(0.0, np.pi, 37)
    uu = u0 - b * np.cos(th)
    half = a * np.sin(th)
    return {"kind": "ellipse", "u": uu, "lo": x0 - half, "hi": x0 + half, "u_centre": u0, "x_centre": x0,
            "normal_force": fn, "n_strips": 0}


def _wheel_profile(run, wheelset: str):
    """(y_w [mm], r - r0 [mm]) of the wheelset's wheel profile from the run's vehicle description."""
    try:
        import yaml

        from railsim.config.vehicle import VehicleConfig
        from railsim.profiles import load_profile

        veh = VehicleConfig.model_validate(yaml.safe_load(run.metadata["vehicle"]))
        ws = {w.name: w for w in veh.wheelsets}[wheelset]
        tab = load_profile(ws.wheel_profile, "wheel").lateral_table(dy=2e-4)
        return np.asarray(tab.y) * 1e3, np.asarray(tab.data[:, 0]) * 1e3, ws.wheel_profile
    except Exception:  # noqa: BLE001 - the profile panel is optional
        return None


# ---------------------------------------------------------------------- railsim plot patches
def plot_patches(path, wheelset: str = "ws1", side: str = "right", times=(), out_dir=None) -> list[Path]:
    """Seed 000's Fig. 4 for one wheel of a run: contact location over time and patch shapes.

    Writes ``<run>_<ws>_<side>_a_location.png`` and one ``<run>_<ws>_<side>_<letter>_t<time>s.png``
    per time into ``out_dir`` (default: the run's folder); returns the paths.
    ``times`` [s] must lie within the run (error naming ``--times`` otherwise); each is drawn
    at the nearest output step.
    """
    path = Path(path)
    s = _side_index(side)
    if isinstance(times, str):
        times = parse_times(times)
    times = [float(t) for t in times]
    run = load_run(path)
    j = _wheelset_index(run, wheelset, path)
    _need_steps(run, path)
    t = run.t
    dt = float(np.median(np.diff(t))) if t.shape[0] > 1 else 0.0
    t0, t1 = float(t[0]), float(t[-1])
    bad = [x for x in times if x < t0 - 0.5 * dt - 1e-9 or x > t1 + 0.5 * dt + 1e-9]
    if bad:
        raise RailsimInputError(
            f"time(s) {', '.join(f'{x:g}' for x in bad)} s outside the run, which covers {t0:g} to {t1:.6g} s"
            + (" (the file is cut)" if run.truncated else ""), file=str(path), field="--times")
    out_dir = Path(out_dir) if out_dir is not None else path.parent
    try:
        out_dir.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise RailsimInputError(f"cannot create the output folder ({exc.strerror or exc})", file=str(out_dir),
                                field="--out-dir") from None
    prefix = f"{path.stem}_{wheelset}_{side}"
    steps = [int(np.argmin(np.abs(t - x))) for x in times]
    letters = "bcdefghijklmnopqrstuvwxyz"
    written = [_save(_location_figure(run, j, s, wheelset, side, steps, letters, path),
                     out_dir / f"{prefix}_a_location.png")]
    for i, k in enumerate(steps):
        letter = letters[i % len(letters)]
        fig = _patch_figure(run, k, j, s, wheelset, side, letter)
        written.append(_save(fig, out_dir / f"{prefix}_{letter}_t{t[k]:.3f}s.png"))
    return written


def _location_figure(run, j, s, wheelset, side, steps, letters, path):
    c = run.contacts
    act = c["active"][:, j, s]
    yw = c["y_wheel"][:, j, s] * 1e3
    prof = _wheel_profile(run, wheelset)
    fig = _figure(11.0 if prof else 7.5, 4.6)
    axes = fig.subplots(1, 2, width_ratios=[3, 2]) if prof else [fig.subplots()]
    ax = axes[0]
    model = run.metadata.get("normal_model", "")
    n = run.n_steps
    every = max(1, n // 4000)  # at most ~4000 markers per slot
    for k in range(L.MAXC):
        m = act[:, k]
        if not np.any(m):
            continue
        idx = np.nonzero(m)[0][::every]
        ax.plot(run.t[idx], yw[idx, k], _SLOT_MARKERS[k], ms=2.5, color=_PATCH_COLOURS[k], ls="none",
                label=f"slot {k}")
    for i, k in enumerate(steps):
        ax.axvline(run.t[k], color="0.5", lw=0.8, ls="--")
        ax.annotate(f"({letters[i % len(letters)]})", (run.t[k], 1.0), xycoords=("data", "axes fraction"),
                    xytext=(2, -12), textcoords="offset points", fontsize=8, color="0.3")
    ax.set_xlabel("time t [s]")
    ax.set_ylabel("contact position on the wheel profile y_w [mm]\n(from the tape circle, + field side)")
    ax.set_title(f"(a) contact points, {wheelset} {side} wheel" + (f" ({model})" if model else ""))
    ax.grid(True, lw=0.4, alpha=0.6)
    if np.any(act):
        ax.legend(loc="best", fontsize=8, markerscale=2.5, framealpha=0.8)
    if prof:
        y, dr, name = prof
        ax2 = axes[1]
        ax2.plot(y, dr, color="0.2", lw=1.0, label=f"wheel profile {name}")
        allk = np.nonzero(act)
        for k in range(L.MAXC):
            m = act[:, k]
            if not np.any(m):
                continue
            yy = yw[m, k][::every]
            ax2.plot(yy, np.interp(yy, y, dr), _SLOT_MARKERS[k], ms=3, color=_PATCH_COLOURS[k], ls="none",
                     alpha=0.5, label=f"slot {k}")
        if allk[0].size:
            lo, hi = np.nanmin(yw[act]), np.nanmax(yw[act])
            pad = max(8.0, 0.3 * (hi - lo))
            ax2.set_xlim(lo - pad, hi + pad)
            sel = (y >= lo - pad) & (y <= hi + pad)
            if np.any(sel):
                r_lo, r_hi = float(dr[sel].min()), float(dr[sel].max())
                ax2.set_ylim(r_hi + 0.1 * (r_hi - r_lo) + 0.5, r_lo - 0.1 * (r_hi - r_lo) - 0.5)
        else:
            ax2.invert_yaxis()
        ax2.set_xlabel("lateral wheel coordinate y_w [mm] (+ field side)")
        ax2.set_ylabel("wheel radius above the tape circle r - r0 [mm]\n(axis down: flange below)")
        ax2.set_title("contact points on the wheel profile")
        ax2.grid(True, lw=0.4, alpha=0.6)
        ax2.legend(loc="best", fontsize=8, markerscale=2, framealpha=0.8)
    return fig


def _patch_figure(run, k, j, s, wheelset, side, letter):
    c = run.contacts
    slots = [q for q in range(L.MAXC) if c["active"][k, j, s, q]]
    fig = _figure(7.0, 4.8)
    ax = fig.subplots()
    shapes = {q: patch_outline(run, k, j, s, q) for q in slots}
    # patches numbered by decreasing normal force; patch 1 is the reference of both axes
    slots.sort(key=lambda q: -np.nan_to_num(shapes[q]["normal_force"]))
    if shapes:
        u_ref, x_ref = shapes[slots[0]]["u_centre"], shapes[slots[0]]["x_centre"]
    else:
        u_ref = x_ref = 0.0
    parts = []
    for i, q in enumerate(slots):
        sh = shapes[q]
        col = _PATCH_COLOURS[q % len(_PATCH_COLOURS)]
        u = sh["u"] - u_ref
        lo, hi = sh["lo"] - x_ref, sh["hi"] - x_ref
        what = f"{sh['n_strips']} strips" if sh["kind"] == "strips" else "Hertz ellipse"
        fn = sh["normal_force"] * 1e-3
        gam = math.degrees(float(c["contact_angle"][k, j, s, q]))
        ax.fill_between(u, lo, hi, color=col, alpha=0.45, lw=0)
        ax.plot(np.r_[u, u[::-1], u[:1]], np.r_[hi, lo[::-1], hi[:1]], color=col, lw=1.0,
                label=f"patch {i + 1} (slot {q}): N = {fn:.1f} kN, {what}, contact angle {gam:.1f} deg")
        parts.append(f"N{i + 1} = {fn:.1f} kN")
    ax.axhline(0.0, color="0.6", lw=0.6)
    ax.set_aspect("equal", adjustable="datalim")
    ax.set_xlabel("lateral coordinate along the wheel profile u - u1 [mm]\n"
                  "(wheel profile arc length from the centre of patch 1, + field side)")
    ax.set_ylabel("rolling direction x - x1 [mm] (leading edge +)")
    yw = c["y_wheel"][k, j, s, slots[0]] * 1e3 if slots else float("nan")
    title = f"({letter}) {wheelset} {side} wheel, t = {run.t[k]:.3f} s"
    if slots:
        title += f", patch 1 at y_w = {yw:.1f} mm\n" + ", ".join(parts)
    else:
        title += "\nno contact (wheel lifted)"
    ax.set_title(title, fontsize=10)
    ax.grid(True, lw=0.4, alpha=0.6)
    if slots:
        ax.legend(loc="upper center", bbox_to_anchor=(0.5, -0.2), fontsize=8, framealpha=0.9)
    return fig


# ---------------------------------------------------------------------- railsim plot runs
def _curvature(run, j: int) -> np.ndarray:
    """Plan curvature [1/m] (+ left) at the station of wheelset ``j``, per step (0 without a track)."""
    try:
        import yaml

        from railsim.config.track import TrackConfig
        from railsim.track.alignment import Alignment

        al = Alignment.from_config(TrackConfig.model_validate(yaml.safe_load(run.metadata["track"])))
    except Exception:  # noqa: BLE001 - no (valid) track description in the file
        return np.zeros(run.n_steps)
    grid = np.linspace(0.0, al.length, int(min(max(al.length / 0.5, 2), 20000)) + 1)
    return np.interp(np.nan_to_num(run.wheelsets[:, j, 0]), grid, al.curvature(grid))


def _outer_side(run, j: int, kappa: np.ndarray | None = None) -> np.ndarray:
    """Outer wheel (0 left, 1 right) of wheelset ``j`` at each step: from the plan curvature at
    its station (left curve: the right wheel); on tangent track (or without a track description)
    the wheel with the larger contact angle."""
    kappa = _curvature(run, j) if kappa is None else kappa
    gam = np.where(run.contacts["active"][:, j], run.contacts["contact_angle"][:, j], -np.inf)
    by_angle = np.argmax(gam.max(axis=2), axis=1)  # (n,) side with the largest contact angle
    return np.where(kappa > 1e-6, 1, np.where(kappa < -1e-6, 0, by_angle))


def flange_lead(run, j: int, relative_to: str = "axle") -> np.ndarray:
    """Flange-contact lead of wheelset ``j`` [m] per step, of the contact with the largest contact
    angle on the outer wheel; NaN when that angle is below :data:`FLANGE_ANGLE_DEG`.

    ``relative_to="axle"``: distance ahead of the (yawed) axle line in the track's rolling
    direction, ``x + tan(yaw) (y - y_c)`` (``y_c`` the wheelset's lateral displacement, yaw
    from the angle of attack: ``-aoa`` in left curves and on tangent track, ``+aoa`` in right
    curves, as :mod:`railsim.simulate` defines it); a tread contact has about 0.
    ``relative_to="track"``: the contact's track-frame x itself (it also holds the axle's own
    offset ``-tan(yaw) (y - y_c)`` at the wheel, about 4 mm per 5 mrad).
    """
    if relative_to not in ("axle", "track"):
        raise RailsimInputError(f"'{relative_to}' is not a lead reference (axle or track)", field="--lead")
    n = run.n_steps
    kappa = _curvature(run, j)
    outer = _outer_side(run, j, kappa)
    rows = np.arange(n)
    act = run.contacts["active"][rows, j, outer]                 # (n, MAXC)
    gam = np.where(act, run.contacts["contact_angle"][rows, j, outer], -np.inf)
    q = np.argmax(gam, axis=1)
    g = gam[rows, q]
    x = run.contacts["x"][rows, j, outer][rows, q]
    if relative_to == "axle":
        aoa = run.wheelsets[:, j, 2]
        yaw = np.where(kappa < 0.0, aoa, -aoa)
        y = run.contacts["y"][rows, j, outer][rows, q]
        x = x + np.tan(yaw) * (y - run.wheelsets[:, j, 1])
    return np.where(g >= math.radians(FLANGE_ANGLE_DEG), x, np.nan)


def plot_runs(paths, wheelset: str = "ws1", labels=None, out=None, lead: str = "axle") -> Path:
    """Angle of attack [mrad] and flange-contact lead [mm] of one wheelset against its station
    along the track [m], all runs in one figure (seed 001, Figs. 3-4). Returns the PNG path
    (default ``runs_<wheelset>.png`` next to the first run). ``lead``: see :func:`flange_lead`."""
    if lead not in ("axle", "track"):
        raise RailsimInputError(f"'{lead}' is not a lead reference (axle or track)", field="--lead")
    paths = [Path(p) for p in paths]
    if not paths:
        raise RailsimInputError("no run files given")
    if isinstance(labels, str):
        labels = parse_labels(labels, len(paths))
    if labels is not None and len(labels) != len(paths):
        raise RailsimInputError(f"{len(labels)} label(s) for {len(paths)} run file(s): give one label per file",
                                field="--labels")
    runs = []
    for p in paths:
        r = load_run(p)
        j = _wheelset_index(r, wheelset, p)
        _need_steps(r, p)
        runs.append((r, j))
    if labels is None:
        labels = [p.stem for p in paths]
    out = Path(out) if out is not None else paths[0].parent / f"runs_{wheelset}.png"
    if out.parent and not out.parent.exists():
        raise RailsimInputError("the folder of the output file does not exist", file=str(out), field="--out")
    fig = _figure(9.0, 6.6)
    ax1, ax2 = fig.subplots(2, 1, sharex=True)
    any_flange = False
    for i, ((r, j), lab) in enumerate(zip(runs, labels)):
        col = _RUN_COLOURS[i % len(_RUN_COLOURS)]
        st = r.wheelsets[:, j, 0]
        ax1.plot(st, r.wheelsets[:, j, 2] * 1e3, color=col, lw=1.2, label=lab)
        x = flange_lead(r, j, lead) * 1e3
        if np.any(np.isfinite(x)):
            any_flange = True
        ax2.plot(st, x, color=col, lw=1.2, label=lab)
    ax1.set_ylabel("angle of attack [mrad]\n(+ yawed towards the outer rail)")
    ax1.set_title(f"{wheelset}: angle of attack and flange-contact lead")
    what = "ahead of the axle" if lead == "axle" else "track-frame x"
    ax2.set_ylabel(f"flange-contact lead [mm], {what}\n(outer wheel, contact angle > {FLANGE_ANGLE_DEG:g} deg)")
    ax2.set_xlabel(f"station of {wheelset} along the track [m]")
    if not any_flange:
        ax2.text(0.5, 0.5, f"no flange contact (contact angle > {FLANGE_ANGLE_DEG:g} deg) in any run",
                 transform=ax2.transAxes, ha="center", va="center", color="0.4")
    for ax in (ax1, ax2):
        ax.grid(True, lw=0.4, alpha=0.6)
    ax1.legend(loc="best", fontsize=8, framealpha=0.85)
    return _save(fig, out)


# ---------------------------------------------------------------------- railsim plot study
def _label(path: str, value) -> str:
    """Short legend text of a swept value: the last part of its path; a file by its stem."""
    if isinstance(value, str) and value.endswith((".yaml", ".yml")):
        return Path(value).stem
    name = {"speed.value": "V", "contact.friction": "mu", "vehicle.wheelsets.*.nominal_radius": "r0"}.get(
        path, path.split(".")[-1])
    if path == "vehicle.wheelsets.*.nominal_radius" and isinstance(value, (int, float)):
        return f"d0 = {2000 * value:.0f} mm"
    return f"{name} = {value:g}" if isinstance(value, float) else f"{name} = {value}"


def plot_study(folder, wheelset: str = "ws1", lead: str = "axle") -> list[Path]:
    """The seed-001 figures of a batch study: for each combination of the study's ``cross`` values
    and each factor (one factor at a time: the base run and the factor's runs; grid or zip: all runs),
    one PNG of the angle of attack and the flange-contact lead of ``wheelset`` against its station
    (:func:`plot_runs`). Returns the PNG paths, written to ``FOLDER/plots/``."""
    import json

    import pyarrow.parquet as pq

    folder = Path(folder)
    table = folder / "results.parquet"
    if not table.is_file():
        raise RailsimInputError("no results.parquet: not a railsim batch folder", file=str(folder))
    t = pq.read_table(table)
    rows = t.to_pylist()
    meta = t.schema.metadata or {}
    try:
        import yaml

        study = yaml.safe_load(meta[b"railsim.study"].decode())
        factors, cross, design = list(study["factors"]), list(study.get("cross") or {}), study.get("design", "grid")
    except Exception:  # noqa: BLE001 - a table without its study: every run in one figure
        factors, cross, design = [], [], "grid"
    missing = [r["run_id"] for r in rows if not r.get("mcap") or not (folder / r["mcap"]).is_file()]
    if missing:
        raise RailsimInputError(f"{len(missing)} run(s) without their MCAP file (e.g. {missing[0]}): the figures "
                                "need the runs (study field 'mcap: true')", file=str(table))
    out_dir = folder / "plots"
    out_dir.mkdir(exist_ok=True)
    groups: dict[tuple, list[dict]] = {}
    for r in rows:
        ckey = tuple(json.dumps(r.get(c)) for c in cross)
        if design == "one_at_a_time":
            facs = factors if r["factor"] == "base" else [r["factor"]]
        else:
            facs = ["all"]
        for f in facs:
            groups.setdefault((ckey, f), []).append(r)
    paths = []
    for (ckey, fac), rs in sorted(groups.items()):
        if fac != "all":
            rs = sorted(rs, key=lambda r: (r[fac] if isinstance(r[fac], (int, float)) else str(r[fac])))
            labels = [_label(fac, r[fac]) for r in rs]
        else:
            labels = [", ".join(_label(f, r[f]) for f in factors) or r["run_id"] for r in rs]
        cname = "_".join(_label(c, json.loads(v)).replace(" ", "") for c, v in zip(cross, ckey))
        stem = "_".join(x for x in (cname, fac.split(".")[-1] if fac != "all" else "all") if x)
        safe = "".join(ch if ch.isalnum() or ch in "-_=." else "_" for ch in stem)
        paths.append(plot_runs([folder / r["mcap"] for r in rs], wheelset=wheelset, labels=labels,
                               out=out_dir / f"{safe}.png", lead=lead))
    return paths


__all__ = ["FLANGE_ANGLE_DEG", "flange_lead", "load_run", "parse_labels", "parse_times", "patch_outline",
           "plot_patches", "plot_runs", "plot_study"]
