"""Run one scenario: build the vehicle on its track, integrate, stream results, summarise.

:func:`run_scenario` is a plain function a worker process can import (the
batch studies of the roadmap); it returns a flat summary record.
"""

from __future__ import annotations

import json
import math
import platform
import signal
import subprocess
import time
from pathlib import Path

import numpy as np
import yaml
from numba import njit

from railsim.config.base import load_yaml, validation_error_to_input_error
from railsim.config.scenario import ScenarioConfig
from railsim.contact import layout as L
from railsim.errors import RailsimInputError
from railsim.frames import quaternions
from railsim.track.core import COL_KAPPA, interp_column
from railsim.vehicle import coupling as C


def apply_overrides(data: dict, sets: list[str], file: str | None = None) -> dict:
    """Apply ``PATH=VALUE`` overrides to scenario data in place (:mod:`railsim.case` syntax)."""
    from railsim.case import parse_override, set_path

    for item in sets or []:
        parts, value = parse_override(item, file)
        set_path(data, parts, value, ScenarioConfig, item, file)
    return data


def load_scenario_with_overrides(path, sets=None):
    """Scenario config, vehicle config, track config, the scenario dict and the two file paths
    (overrides applied; see :func:`railsim.case.resolve_case`)."""
    from railsim.case import resolve_case

    case = resolve_case(path, sets)
    return (case.scenario, case.vehicle, case.track, case.scenario.model_dump(mode="json"),
            Path(case.vehicle_file), Path(case.track_file))


def _git_revision() -> str:
    try:
        root = Path(__file__).resolve().parents[1]
        r = subprocess.run(["git", "-C", str(root), "rev-parse", "--short", "HEAD"], capture_output=True,
                           text=True, timeout=5)
        dirty = subprocess.run(["git", "-C", str(root), "status", "--porcelain", "--untracked-files=no"],
                               capture_output=True, text=True, timeout=5).stdout.strip()
        return r.stdout.strip() + ("-dirty" if dirty else "") if r.returncode == 0 else "unknown"
    except Exception:
        return "unknown"


def _versions() -> dict:
    import importlib.metadata as md

    out = {"python": platform.python_version()}
    for p in ("railsim", "numpy", "numba", "exudyn", "mcap", "protobuf"):
        try:
            out[p] = md.version(p)
        except Exception:
            out[p] = "?"
    return out


@njit(cache=True)
def _angle_of_attack(ws_state, table, ds, out):
    """Angle of attack in the curving sense (see :mod:`railsim.frames`) per wheelset."""
    for w in range(ws_state.shape[0]):
        kap = interp_column(ws_state[w, C.WS_S], table, ds, COL_KAPPA)
        out[w] = ws_state[w, C.WS_YAW] if kap < 0.0 else -ws_state[w, C.WS_YAW]


def default_start_station(vehicle) -> float:
    """Vehicle-frame origin station with the rearmost wheelset 0.5 m after the track start."""
    return 0.5 - min(w.x for w in vehicle.wheelsets)


#: right-hand sides one DOPRI5 step may take (7 per attempt) before the stall guard acts
_STALL_CALLS = 7 * 12
#: decades the guard may lower DOPRI5's minimum step size for one step
_STALL_DECADES = 3

def run_scenario(path, out_path=None, sets=None, progress=None, floor=False, force=False) -> dict:
    """Run one scenario file; stream results to MCAP; return the summary record.

    Parameters
    ----------
    path : str or Path
        Scenario YAML.
    out_path : str or Path, optional
        MCAP output (default: ``<scenario name>.mcap`` in the working folder).
    sets : list of str
        ``PATH=VALUE`` overrides of the scenario, vehicle and track (:mod:`railsim.case`).
    progress : callable(dict) or None
        Called a few times per wall second with distance, time, real-time factor.
    floor : bool
        Replace the contact kernel by constant static wheel loads (the Exudyn
        floor of the benchmark; no wheel-rail physics).
    """
    from railsim.case import resolve_case

    return run_case(resolve_case(path, sets), out_path, progress=progress, floor=floor, force=force)


def default_output(case) -> Path:
    """``<scenario name>.mcap`` in the working folder, the name reduced to one safe file name
    (a name like ``../x`` cannot write outside the folder)."""
    name = "".join(ch if ch.isalnum() or ch in "-_.=+" else "_" for ch in Path(str(case.scenario.name)).name)
    return Path((name.strip(".") or "run") + ".mcap")


def check_output(out_path, case, force: bool = False) -> Path:
    """The output file of a run, checked before anything is written.

    Refused: one of the run's input files (scenario, vehicle, track, profile or creep-table file),
    and an existing file that is not an MCAP file unless ``force``. An existing MCAP file is
    replaced when the new run's file is closed (it is written as ``OUT.partial`` until then).
    """
    out_path = Path(out_path) if out_path else default_output(case)
    target = out_path.resolve()
    inputs = [case.scenario_file, case.vehicle_file, case.track_file, case.track.rail_profile,
              case.scenario.contact.table.file] + [w.wheel_profile for w in case.vehicle.wheelsets]
    if case.track.irregularities is not None:
        inputs += [f.path for f in case.track.irregularities.files]
    for f in inputs:
        if f and Path(f).is_file() and Path(f).resolve() == target:
            raise RailsimInputError("the output is one of the run's input files: choose another -o",
                                    file=str(out_path), field="-o")
    if target.is_dir():
        raise RailsimInputError("the output is a folder: give a file name", file=str(out_path), field="-o")
    if target.exists() and not force:
        with open(target, "rb") as fh:
            magic = fh.read(8)
        if magic != b"\x89MCAP0\r\n":
            raise RailsimInputError("exists and is not an MCAP file: choose another -o, or give --force to "
                                    "replace it", file=str(out_path), field="-o")
    try:
        out_path.parent.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise RailsimInputError(f"cannot create the output folder: {exc.strerror}", file=str(out_path)) from None
    return out_path


def run_span(case) -> tuple[float, float, float, float, float]:
    """Where and how long a case runs: ``s0, length, front, T, T_track``.

    The start station of the vehicle's reference ``s0`` [m], the track's length [m], the station of
    the leading wheelset at the start ``front`` [m], the asked simulated time ``T`` [s] (the
    duration, or the distance at the speed) and the time at which the leading wheelset reaches
    0.5 m before the end of the track ``T_track`` [s]; a run stops at the smaller of the two.
    """
    from railsim.track.alignment import Alignment

    sc, veh = case.scenario, case.vehicle
    V = sc.speed.si
    s0 = sc.start_station if sc.start_station is not None else default_start_station(veh)
    length = Alignment.from_config(case.track).length
    front = s0 + max(w.x for w in veh.wheelsets)
    T = sc.duration if sc.duration is not None else sc.distance / V
    return s0, length, front, T, (length - 0.5 - front) / V


def run_case(case, out_path=None, progress=None, floor=False, force=False) -> dict:
    """Run one resolved case (:class:`railsim.case.Case`); stream results to MCAP; return the summary.

    The case carries everything the run needs (absolute paths); nothing is read from the working
    folder and only ``out_path`` is written (:func:`check_output`; ``force`` replaces a file that
    is not an MCAP file). SIGINT, SIGTERM and SIGHUP stop the run like Ctrl-C: stop reason
    ``interrupted``, summary, file closed. Other parameters: :func:`run_scenario`.
    """
    import exudyn as exu

    from railsim.results import RunWriter
    from railsim.vehicle.model import VehicleModel

    sc, veh, trk = case.scenario, case.vehicle, case.track
    path, vpath = case.scenario_file, case.vehicle_file
    data = sc.model_dump(mode="json")
    V = sc.speed.si
    s0, length, front, T, T_track = run_span(case)
    if s0 + min(w.x for w in veh.wheelsets) < 0 or front > length:
        raise RailsimInputError(f"the vehicle does not fit on the track at start station {s0:.2f} m "
                                f"(track length {length:.1f} m)", file=str(path), field="start_station")
    try:
        model = VehicleModel(veh, trk, V, sc.contact, s0, sc.initial_lateral_offset, floor=floor)
    except RailsimInputError as exc:  # a ValueError too: pass it on with its own file and field
        if exc.file is None and (exc.field or "").split(".")[0] in ("rail_sections", "switch", "irregularities"):
            raise RailsimInputError(exc.message, file=str(case.track_file), field=exc.field) from None
        raise
    except ValueError as exc:
        raise RailsimInputError(str(exc), file=str(vpath)) from None
    if sc.ride_safety.body is not None and sc.ride_safety.body not in model.by_name:
        raise RailsimInputError(f"no body '{sc.ride_safety.body}' in the vehicle (its bodies: "
                                f"{', '.join(b.name for b in model.bodies)})", file=str(path), field="ride_safety.body")
    h = model.creep_stiffness_step() if sc.solver.step == "auto" else float(sc.solver.step)
    out_path = check_output(out_path, case, force)
    meta = {"scenario": yaml.safe_dump(data, sort_keys=False), "scenario_file": str(path),
            "vehicle_file": str(vpath), "track_file": str(case.track_file),
            "vehicle": yaml.safe_dump(veh.model_dump(mode="json"), sort_keys=False),
            "track": yaml.safe_dump(trk.model_dump(mode="json"), sort_keys=False),
            "overrides": json.dumps(case.overrides), "case_key": case.key(),
            "git_revision": _git_revision(), "versions": json.dumps(_versions()),
            "time_step": repr(h), "solver": sc.solver.method, "speed_m_s": repr(V),
            "normal_model": sc.contact.normal_model, "tangential_model": sc.contact.tangential_model,
            "friction": repr(sc.contact.friction)}
    body_names = [b.name for b in model.bodies]
    # written as OUT.partial and renamed when closed: an existing OUT stays until then, and a killed
    # run leaves OUT.partial (readable up to its last complete chunk)
    writer = RunWriter(out_path, metadata=meta, body_names=body_names, wheelset_names=model.wheelset_names,
                       channels=sc.output.channels, partial=True)
    nb, nws = len(body_names), len(model.wheelset_names)
    pose = np.zeros((nb, 7))
    bvel = np.zeros((nb, 6))
    quat = np.zeros((nb, 4))
    wsa = np.zeros((nws, 10))
    aoa = np.zeros(nws)
    dt_out = 1.0 / sc.output.rate_hz
    state = {"next_out": 0.0, "stop": None, "message": "", "wall0": time.perf_counter(), "last_prog": 0.0,
             "steps": 0, "t": 0.0, "calls_at_step": 0, "floor_lowered": 0, "floor_events": 0,
             "integrating": False, "wall_step": 0.0}
    max_aoa = np.zeros(nws)
    max_lat = np.zeros(nws)
    max_yq = np.zeros(nws)
    r_nominal = np.array([w.nominal_radius for w in veh.wheelsets])
    drive = model.bodies[model.drive_node]
    s_drive0 = drive.station
    # suspension sanity (stop.suspension): deflections against their ranges at every output sample
    susp_limits = model.suspension_limits
    susp_peak = {"ratio": 0.0, "k": -1, "value": 0.0, "t": 0.0}
    susp_warned: dict = {}  # (element, direction) -> the first warning's text
    stall = sc.stop.stall

    def suspension_text(k, value, t, ws_station):
        name, pair, direction, unit, origin, axis = model.suspension_labels[k]
        lim = susp_limits[k]
        if unit == "m":
            what = f"{1e3 * value:+.1f} mm, beyond its range of +/-{1e3 * lim:.4g} mm"
        else:
            what = f"{value:+.4f} rad, beyond its range of +/-{lim:.4g} rad"
        free = " (it has no stiffness in that direction)" if model.suspension_free[k] else ""
        return (f"element {name} ({pair}): {direction} deflection {what}{free} ({origin}: "
                f"vehicle.elements.{name}.deflection_limit) at t = {t:.3f} s, {drive.name} at station "
                f"{ws_station:.2f} m")

    def check_suspension(t):
        """False when the run stops (stop.suspension: stop)."""
        d = model.suspension_deflections()
        if d.size == 0:  # a vehicle without suspension (a free wheelset)
            return True
        ratio = np.abs(d) / susp_limits
        k = int(np.argmax(ratio))
        if ratio[k] > susp_peak["ratio"]:
            susp_peak.update(ratio=float(ratio[k]), k=k, value=float(d[k]), t=t)
        if ratio[k] <= 1.0:
            return True
        station = float(model.drive_station)
        if sc.stop.suspension == "stop":
            state["stop"] = "suspension out of range"
            state["message"] = (suspension_text(k, d[k], t, station)
                                + "; stop.suspension: warn lets the run go on")
            return False
        for j in np.nonzero(ratio > 1.0)[0]:
            key = model.suspension_labels[j][:3]
            if key not in susp_warned and len(susp_warned) < 100:
                susp_warned[key] = suspension_text(int(j), d[j], t, station)
        return True

    def sample(t):
        q, qt = model.coordinates()
        if not (np.all(np.isfinite(q)) and np.all(np.isfinite(qt))):
            state["stop"] = "diverged"
            state["message"] = f"non-finite coordinates at t = {t:.4f} s"
            return False
        st = model.evaluate(q, qt)
        pose[:, :3] = model.pos
        quaternions(model.rot, quat)
        pose[:, 3:] = quat
        bvel[:, :3] = model.vel
        bvel[:, 3:] = model.omg
        ws = model.ws_state
        wsa[:, 0] = ws[:, C.WS_S]
        wsa[:, 1] = ws[:, C.WS_LAT]
        # angle of attack: positive when the wheelset is yawed towards the outer rail
        # (curving sense): -yaw in left curves and on tangent track, +yaw in right curves
        _angle_of_attack(ws, model.align.table, model.align.ds, aoa)
        wsa[:, 2] = aoa
        wsa[:, 3] = ws[:, C.WS_YL]
        wsa[:, 4] = ws[:, C.WS_QL]
        wsa[:, 5] = ws[:, C.WS_YR]
        wsa[:, 6] = ws[:, C.WS_QR]
        wsa[:, 9] = ws[:, C.WS_YAW_RATE]
        with np.errstate(divide="ignore", invalid="ignore"):
            wsa[:, 7] = np.where(ws[:, C.WS_QL] > 1.0, ws[:, C.WS_YL] / ws[:, C.WS_QL], 0.0)
            wsa[:, 8] = np.where(ws[:, C.WS_QR] > 1.0, ws[:, C.WS_YR] / ws[:, C.WS_QR], 0.0)
        dist = model.drive_station - s_drive0
        writer.write_step(t, dist, pose, bvel, model.contacts, wsa, model.strips)
        state["steps"] += 1
        np.maximum(max_aoa, np.abs(wsa[:, 2]), out=max_aoa)
        np.maximum(max_lat, np.abs(wsa[:, 1]), out=max_lat)
        np.maximum(max_yq, np.maximum(wsa[:, 7], wsa[:, 8]), out=max_yq)
        # a blown-up integration (step too large for the contact stiffness) shows as wheelsets
        # thrown off the rails within a few steps: heights or speeds no running vehicle reaches
        dz = np.abs(ws[:, C.WS_VERT] - r_nominal)
        fast = np.abs(model.vel).max() > 3.0 * V + 10.0  # any body far faster than the train
        if np.any(dz > 0.05) or fast:
            state["stop"] = "diverged"
            w = int(np.argmax(dz))
            state["message"] = (f"the integration blew up at t = {t:.4f} s: wheelset {model.wheelset_names[w]} "
                                f"{1e3 * (ws[w, C.WS_VERT] - r_nominal[w]):+.0f} mm from its rolling height; "
                                "reduce solver.step")
            return False
        if st & L.ST_EDGE or np.any(np.abs(wsa[:, 1]) > sc.stop.max_lateral):
            state["stop"] = "derailment"
            w = int(np.argmax(np.abs(wsa[:, 1])))
            state["message"] = (f"wheelset {model.wheelset_names[w]} at lateral displacement "
                                f"{1e3 * wsa[w, 1]:.1f} mm, station {wsa[w, 0]:.2f} m, t = {t:.3f} s"
                                + (" (contact at the edge of the profiles)" if st & L.ST_EDGE else ""))
            return False
        if sc.stop.suspension != "off" and not check_suspension(t):
            return False
        return True

    interrupted = {"flag": False, "name": "Ctrl-C"}

    def on_signal(signum, frame):
        interrupted["flag"] = True
        interrupted["name"] = "Ctrl-C" if signum == signal.SIGINT else signal.Signals(signum).name

    # stall guard (stop.stall): (wall, t) checkpoints a twentieth of the window apart; the progress over
    # the window is measured from the newest checkpoint at least a window old (so over a window to
    # 1.05 windows: never less than the progress over exactly one window)
    marks = [(0.0, 0.0)]  # set when the integration starts
    recent_steps = np.zeros(100)  # DOPRI5: the last 100 accepted steps (a ring)
    ring = {"n": 0}

    def stalled(wall, t, in_step):
        """The stall message, or None (stop.stall.min_progress over stop.stall.window)."""
        if stall.min_progress <= 0.0 or wall - marks[0][0] < stall.window:
            return None
        while len(marks) > 1 and marks[1][0] <= wall - stall.window:
            del marks[0]
        done = t - marks[0][1]
        if done >= stall.min_progress:
            return None
        hung = wall - state["wall_step"]
        where = (f"the step after t = {t:.6f} s has run {hung:.3g} s wall without ending"
                 if in_step and hung > 0.5 * stall.window else f"t = {t:.6f} s")
        return (f"the simulation advanced {done:.3g} s in the last {wall - marks[0][0]:.3g} s wall, less than "
                f"stop.stall.min_progress = {stall.min_progress:g} s per stop.stall.window = {stall.window:g} s "
                f"({where}; solver.method {method}): use a larger solver.step or a cheaper contact model, or lower "
                "stop.stall.min_progress (0 turns the guard off)")

    def post_step(mbs, t):
        h_acc = t - state["t"]
        state["t"] = t
        state["calls_at_step"] = model.calls
        if state["floor_lowered"]:
            # the step was accepted below the floor: restore it for the next one
            mbs.sys["dynamicSolver"].it.minStepSize = sc.solver.dopri_min_step
            state["floor_lowered"] = 0
        if t + 1e-12 >= state["next_out"]:
            state["next_out"] += dt_out
            if not sample(t):
                return False
        if interrupted["flag"]:
            state["stop"] = "interrupted"
            state["message"] = f"{interrupted['name']} at t = {t:.3f} s"
            return False
        wall = time.perf_counter() - state["wall0"]
        if sc.stop.wall_time is not None and wall > sc.stop.wall_time:
            state["stop"] = "wall-time limit"
            state["message"] = f"{wall:.1f} s wall at t = {t:.3f} s"
            return False
        state["wall_step"] = wall
        if wall - marks[-1][0] >= 0.05 * stall.window:
            marks.append((wall, t))
        msg = stalled(wall, t, False)
        if msg is None and method == "DOPRI5" and stall.min_step > 0.0:
            recent_steps[ring["n"] % 100] = h_acc
            ring["n"] += 1
            if ring["n"] >= 100 and recent_steps.mean() < stall.min_step:
                msg = (f"DOPRI5's accepted step averaged {recent_steps.mean():.2e} s over the last 100 steps at "
                       f"t = {t:.6f} s, below stop.stall.min_step = {stall.min_step:g} s: raise "
                       f"solver.dopri_tolerance ({sc.solver.dopri_tolerance:g}) or solver.dopri_min_step "
                       f"({sc.solver.dopri_min_step:g} s), use solver.method: RK44, or lower stop.stall.min_step "
                       "(0 turns it off)")
        if msg is not None:
            state["stop"], state["message"] = "stalled", msg
            return False
        if progress is not None and wall - state["last_prog"] > 0.2:
            state["last_prog"] = wall
            progress({"t": t, "T": T_end, "distance": model.drive_station - s_drive0, "rtf": t / max(wall, 1e-9)})
        return True

    def watch():
        """Called every 64th right-hand side: the stall guard within a step that does not end (a
        RuntimeError ends the solver; the run keeps the stop reason ``stalled``), then DOPRI5's
        guard at its minimum step."""
        if state["integrating"]:
            msg = stalled(time.perf_counter() - state["wall0"], state["t"], True)
            if msg is not None:
                state["stop"], state["message"] = "stalled", msg
                raise RuntimeError(msg)
        if method == "DOPRI5":
            dopri_watch()

    def dopri_watch():
        """Guard against Exudyn's DOPRI5 retrying one step forever at its minimum step size.

        Exudyn 1.13 (``CSolverExplicit::Newton``) accepts a step whose error
        exceeds the tolerance at ``minimumStepSize`` only the first time (the
        same flag gates its warning); from then on such a step is rejected and
        retried with the same step size, without end. When one step has taken
        more than ``_STALL_CALLS`` right-hand sides, the floor is lowered ten
        times for that step (restored when it is accepted), at most
        ``_STALL_DECADES`` times; then the run stops with a solver error.
        """
        if model.calls - state["calls_at_step"] < _STALL_CALLS:
            return
        it = model.mbs.sys["dynamicSolver"].it
        if it.currentStepSize > it.minStepSize * (1.0 + 1e-9):
            return  # ordinary rejections above the floor
        if state["floor_lowered"] >= _STALL_DECADES:
            state["stall"] = (
                f"DOPRI5 cannot meet solver.dopri_tolerance = {sc.solver.dopri_tolerance:g} at t = "
                f"{it.currentTime:.6f} s even with the step {it.currentStepSize:.1e} s "
                f"(solver.dopri_min_step = {sc.solver.dopri_min_step:g} s lowered "
                f"{_STALL_DECADES} decades): raise the tolerance or use solver.method: RK44")
            raise RuntimeError(state["stall"])
        it.minStepSize *= 0.1
        state["floor_lowered"] += 1
        state["floor_events"] += 1
        state["calls_at_step"] = model.calls

    T_end = min(T, T_track)
    ss = exu.SimulationSettings()
    ti = ss.timeIntegration
    ti.endTime = T_end
    ti.numberOfSteps = max(1, int(math.ceil(T_end / h)))
    ti.verboseMode = 0
    ss.solution.file.write = False
    ss.solution.sensors.writePeriod = 1e9
    ti.explicit.computeEndOfStepAccelerations = False  # one RHS call per step saved (exudyn_notes.md)
    method = sc.solver.method
    if method == "auto":
        # creep damping limits RK44 to the creep-stiffness step; well below 0.5 ms the implicit method wins
        from railsim.vehicle.implicit import AUTO_IMPLICIT_BELOW

        method = "implicit" if model.creep_stiffness_step() < AUTO_IMPLICIT_BELOW else "RK44"
    solver = {"RK44": exu.DynamicSolverType.RK44, "DOPRI5": exu.DynamicSolverType.DOPRI5,
              "GeneralizedAlpha": exu.DynamicSolverType.GeneralizedAlpha, "implicit": None}[method]
    driver = None  # method implicit: railsim.vehicle.implicit.EventSwitchingSolver
    if method == "DOPRI5":
        ti.automaticStepSize = True
        ti.relativeTolerance = sc.solver.dopri_tolerance
        ti.absoluteTolerance = sc.solver.dopri_tolerance * 1e-3
        ti.initialStepSize = h
        # the contact forces are only piecewise smooth (contact jumps between tread and flange):
        # without a floor the error control shrinks the step without end
        ti.minimumStepSize = sc.solver.dopri_min_step
    if method == "GeneralizedAlpha":
        if sc.solver.jacobian == "contact":
            model.enable_contact_jacobian()
        ti.newton.absoluteTolerance = sc.solver.newton_tolerance
        ti.newton.relativeTolerance = 1e-6
        ti.generalizedAlpha.spectralRadius = 0.8
    if method == "implicit":
        from railsim.vehicle.implicit import EventSwitchingSolver

        def common_settings(s):
            s.solution.file.write = False
            s.solution.sensors.writePeriod = 1e9

        # h: the RK44 step across contact events (the creep-stiffness step when solver.step is auto)
        driver = EventSwitchingSolver(model, sc.solver.implicit_step, h, sc.solver.event_window, common_settings,
                                      newton_absolute=sc.solver.implicit_newton_tolerance)
    model.mbs.SetPostStepUserFunction(post_step)
    model.watch = watch
    # SIGTERM and SIGHUP (a closed terminal, a scheduler's kill) end the run like Ctrl-C
    stops = [sig for sig in (signal.SIGINT, getattr(signal, "SIGTERM", None), getattr(signal, "SIGHUP", None))
             if sig is not None]
    old = {sig: signal.signal(sig, on_signal) for sig in stops} if _main_thread() else {}
    wall0 = time.perf_counter()
    state["wall0"] = wall0
    error = None
    try:
        sample(0.0)
        state["next_out"] = dt_out
        if state["stop"] is None:
            # the stall window starts with the integration (the kernels are compiled by now)
            marks[0] = (time.perf_counter() - wall0, 0.0)
            state["wall_step"] = marks[0][0]
            state["integrating"] = True
            if driver is not None:
                driver.run(T_end, post_step)
            else:
                model.mbs.SolveDynamic(ss, solverType=solver)
    except KeyboardInterrupt:
        state["stop"], state["message"] = "interrupted", "KeyboardInterrupt"
    except Exception as exc:  # the solver failed: keep what was written
        error = exc
        if state["stop"] != "stalled":  # the stall guard's own stop (raised within a step)
            state["stop"] = "solver error"
            # the DOPRI5 guard's own message, not Exudyn's wrapping of it
            state["message"] = state.get("stall") or f"{type(exc).__name__}: {exc}"
    finally:
        state["integrating"] = False
        for sig, handler in old.items():
            signal.signal(sig, handler)
    wall = time.perf_counter() - wall0
    t_end = state["t"]
    if state["stop"] is None:
        q, qt = model.coordinates()
        if not np.all(np.isfinite(q)):
            state["stop"], state["message"] = "diverged", "non-finite coordinates at the end"
        elif T_end < T - 1e-9:
            state["stop"], state["message"] = "end of track", f"leading wheelset at the end of the track at t = {t_end:.3f} s"
        else:
            state["stop"] = "completed"
    summary = {"scenario": sc.name, "stop_reason": state["stop"], "stop_message": state["message"],
               "simulated_time": t_end, "distance": float(model.drive_station - s_drive0), "wall_time": wall,
               "real_time_factor": t_end / wall if wall > 0 else 0.0,
               "wall_per_simulated_second": wall / t_end if t_end > 0 else float("nan"),
               "time_step": h, "rhs_calls": model.calls,
               "dopri_floor_lowered": state["floor_events"] if method == "DOPRI5" else None,
               "calls_per_step": model.calls / max(1, round(t_end / h)) if method == "RK44" else None,
               "output": str(out_path), "speed_m_s": V, "solver_method": method}
    if driver is not None:  # implicit: steps of both phases, Newton work, contact events, time in RK44
        summary.update(driver.stats)
        summary["implicit_step"] = sc.solver.implicit_step
    if method == "GeneralizedAlpha" and "dynamicSolver" in model.mbs.sys:
        it = model.mbs.sys["dynamicSolver"].it
        summary["newton_iterations"] = int(it.newtonStepsCount)
        summary["jacobians"] = int(it.newtonJacobiCount)
    if model.jacobian is not None:
        summary["contact_jacobian_kernel_calls"] = model.jacobian.kernel_calls
    if susp_peak["k"] >= 0:  # the element closest to (or furthest beyond) its range
        name, pair, direction, unit, _, _ = model.suspension_labels[susp_peak["k"]]
        scale, u = (1e3, "mm") if unit == "m" else (1.0, "rad")
        summary["suspension_peak"] = (f"{name} ({pair}) {direction}: {scale * susp_peak['value']:+.4g} {u} of "
                                      f"{scale * susp_limits[susp_peak['k']]:.4g} {u} at t = {susp_peak['t']:.3f} s")
        summary["suspension_peak_ratio"] = susp_peak["ratio"]
    if susp_warned:
        summary["suspension_warnings"] = list(susp_warned.values())
    for i, n in enumerate(model.wheelset_names):
        summary[f"max_aoa_mrad.{n}"] = float(1e3 * max_aoa[i])
        summary[f"max_lateral_mm.{n}"] = float(1e3 * max_lat[i])
        summary[f"max_YQ.{n}"] = float(max_yq[i])
    if _ride_safety_enabled(sc, trk) and writer.n_steps > 1:
        summary.update(_ride_safety(writer, sc, model))
    writer.close(state["stop"], summary, state["message"])
    if error is not None and not isinstance(error, (RuntimeError, ValueError)):
        raise error
    return summary


def _ride_safety_enabled(sc, trk) -> bool:
    """``ride_safety.enabled``: true, false, or (auto) when the track has irregularities."""
    mode = sc.ride_safety.enabled
    if mode == "auto":
        irr = trk.irregularities
        return irr is not None and not irr.is_empty
    return bool(mode)


def _ride_safety(writer, sc, model) -> dict:
    """Ride comfort and running safety of the run so far, read back from its own file.

    The writer's last chunk is flushed first, so the file holds every step written; the keys
    get the prefixes ``ride.`` and ``safety.`` (:mod:`railsim.analysis.ride`,
    :mod:`railsim.analysis.safety`). A failure is reported in ``ride_safety_error`` instead of
    losing the run's summary.
    """
    from railsim.analysis.ride import ride_summary
    from railsim.analysis.safety import safety_summary
    from railsim.results.reader import read_run

    rs = sc.ride_safety
    out = {}
    try:
        writer.flush()
        run = read_run(writer.path)
        body = rs.body or model.bodies[model.drive_node].name
        ride = ride_summary(run, body=body, point_body=tuple(rs.floor_point_m), skip_s=rs.skip_s)
        out.update({f"ride.{k}": v for k, v in ride.items()})
        out["ride.body"] = body
        q0 = np.array([model.static_wheel_load[n] for n in run.wheelset_names])
        safe = safety_summary(run, alpha=rs.sum_y_alpha, q0=q0, skip_s=rs.skip_s)
        out.update({f"safety.{k}": v for k, v in safe.items()})
    except Exception as exc:  # noqa: BLE001 - the run's own summary must still be written
        out["ride_safety_error"] = f"{type(exc).__name__}: {exc}"
    return out


def _main_thread() -> bool:
    import threading

    return threading.current_thread() is threading.main_thread()
