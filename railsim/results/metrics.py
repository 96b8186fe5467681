"""Curving quantities of one run, for the rows of a batch study (``railsim batch``).

Every quantity is computed from the run file (:class:`railsim.results.reader.RunData`), so
that what the table says can be checked against the MCAP it came from.

Definitions (per wheelset ``w``; ``left``/``right`` per wheel)
    steady curving window
        The steps where the wheelset's station lies in the track's circular curve (the longest
        stretch of constant, non-zero plan curvature), at least ``settle`` metres past its start
        (default 5 m: the entry transient of the 10-60 km/h seed-001 runs has decayed by then)
        and before its end. NaN where a wheelset never reaches it (a run that stopped early).
    ``aoa_mrad.w``, ``lateral_mm.w``
        Mean angle of attack [mrad] (positive yawed towards the outer rail) and lateral
        displacement [mm] (positive left) over the window.
    ``lead_mm.w``
        Flange-contact lead Delta s_1r of seed 001 [mm]: how far the outer wheel's flange contact
        (contact angle above :data:`railsim.plots.FLANGE_ANGLE_DEG`) lies ahead of the yawed axle
        line, mean over the window steps with flange contact (NaN without flange contact).
    ``max_YQ.w``
        Largest Y/Q of either wheel over the whole run.
    ``nadal_margin.w``
        Nadal's limit (tan g - mu) / (1 + mu tan g) (Nadal 1908; EN 14363 uses the same
        quotient) with g the largest flange angle of the wheelset's wheel profile and mu the
        run's friction, minus ``max_YQ.w``: positive is safe.
    ``Tgamma_N.w.left`` / ``.right``
        Wear number T gamma = sum over the wheel's contacts of |Fx xi| + |Fy eta| + |Mz phi| [N]
        (creep forces times creepages, the frictional power per distance rolled), mean over
        the window.
    ``flange_contact``
        True when any wheel had a contact with a contact angle above the flange threshold at
        any step.
"""

from __future__ import annotations

import math

import numpy as np

#: metres past the start of the circular curve before the window opens
SETTLE_M = 5.0


def curve_window(stations: np.ndarray, alignment, settle: float = SETTLE_M) -> np.ndarray:
    """Boolean mask of stations inside the circular curve, ``settle`` metres past its start.

    The curve is the longest run of constant non-zero plan curvature of ``alignment``
    (:class:`railsim.track.alignment.Alignment`), sampled every 0.1 m.
    """
    grid = np.arange(0.0, alignment.length + 0.05, 0.1)
    k = np.abs(alignment.curvature(grid))
    kmax = k.max() if k.size else 0.0
    if kmax <= 0.0:
        return np.zeros_like(stations, dtype=bool)
    flat = (k > 0.999 * kmax).astype(int)
    # the longest run of samples at the largest curvature
    edges = np.flatnonzero(np.diff(np.concatenate([[0], flat, [0]])))
    starts, ends = edges[::2], edges[1::2]
    j = int(np.argmax(ends - starts))
    s0, s1 = grid[starts[j]], grid[min(ends[j], grid.size) - 1]
    with np.errstate(invalid="ignore"):
        return (stations >= s0 + settle) & (stations <= s1)


def flange_angle(profile) -> float:
    """Largest flange angle [rad] of a wheel profile (:class:`railsim.profiles.profile.Profile`):
    the steepest point between the tape circle (y = 0) and the flange tip."""
    y0, y1 = profile.y_range
    y = np.linspace(y0, y1, 4001)
    z, slope, _ = profile.at_y(y)
    z0 = float(profile.at_y(np.array([0.0]))[0][0])
    tip = y[int(np.argmax(np.abs(z - z0)))]
    lo, hi = sorted((0.0, tip))
    m = (y >= lo) & (y <= hi)
    return float(np.arctan(np.abs(slope[m]).max())) if m.any() else float("nan")


def nadal_limit(gamma: float, mu: float) -> float:
    """Nadal's flange-climb limit of Y/Q for flange angle ``gamma`` [rad] and friction ``mu``."""
    t = math.tan(gamma)
    return (t - mu) / (1.0 + mu * t)


def _mean(x: np.ndarray) -> float:
    x = x[np.isfinite(x)]
    return float(x.mean()) if x.size else float("nan")


def run_metrics(run, alignment, friction: float, flange_angles: dict[str, float],
                settle: float = SETTLE_M) -> dict:
    """The batch row's curving quantities of one run (module docstring).

    Parameters
    ----------
    run : RunData
        The run file, read back.
    alignment : Alignment
        The run's track alignment (its curve defines the steady window).
    friction : float
        The run's coefficient of friction [-] (Nadal's limit).
    flange_angles : dict
        Wheelset name -> largest flange angle of its wheel profile [rad].
    """
    from railsim.plots import FLANGE_ANGLE_DEG, flange_lead

    out: dict = {}
    n = run.n_steps
    active = run.contacts["active"] if n else np.zeros((0, len(run.wheelset_names), 2, 1), bool)
    gam = np.where(active, run.contacts["contact_angle"], -np.inf) if n else active
    out["flange_contact"] = bool(n and np.any(gam >= math.radians(FLANGE_ANGLE_DEG)))
    for j, name in enumerate(run.wheelset_names):
        if n == 0:
            for k in ("aoa_mrad", "lateral_mm", "lead_mm", "max_YQ", "nadal_margin"):
                out[f"{k}.{name}"] = float("nan")
            out[f"Tgamma_N.{name}.left"] = out[f"Tgamma_N.{name}.right"] = float("nan")
            continue
        ws = run.wheelsets[:, j]
        win = curve_window(ws[:, 0], alignment, settle)
        out[f"aoa_mrad.{name}"] = _mean(1e3 * ws[win, 2])
        out[f"lateral_mm.{name}"] = _mean(1e3 * ws[win, 1])
        lead = flange_lead(run, j, "axle")
        out[f"lead_mm.{name}"] = _mean(1e3 * lead[win])
        yq = float(np.nanmax(np.abs(ws[:, 7:9]))) if np.isfinite(ws[:, 7:9]).any() else float("nan")
        out[f"max_YQ.{name}"] = yq
        g = flange_angles.get(name, float("nan"))
        out[f"nadal_margin.{name}"] = nadal_limit(g, friction) - yq if math.isfinite(g) else float("nan")
        c = run.contacts
        tg = (np.abs(c["Fx"][:, j] * c["xi"][:, j]) + np.abs(c["Fy"][:, j] * c["eta"][:, j])
              + np.abs(c["Mz"][:, j] * c["phi"][:, j]))
        tg = np.where(c["active"][:, j], tg, 0.0).sum(axis=2)  # (n, 2): per wheel
        for side, label in ((0, "left"), (1, "right")):
            out[f"Tgamma_N.{name}.{label}"] = _mean(tg[win, side])
    return out


__all__ = ["SETTLE_M", "curve_window", "flange_angle", "nadal_limit", "run_metrics"]
