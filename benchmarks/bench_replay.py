"""Replay benchmark: seconds to turn a 60 s run written at 1 kHz into a Rerun ``.rrd``.

Run:  python benchmarks/bench_replay.py [--seconds 60] [--rate 1000] [--keep DIR] [--readers]

Writes a synthetic run with :class:`railsim.results.RunWriter` (the Manchester
wagon's 7 bodies and 4 wheelsets running at 30 m/s over a 1.9 km track with a
transition and an R = 1200 m curve; lateral and yaw oscillation of every body,
spinning wheelsets, one or two contacts per wheel with forces, patches and
creepages), then times :func:`railsim.replay.replay` to an ``.rrd`` (median of
3; the first replay is run once before, to warm the imports). Prints the
seconds and the split between reading the MCAP and logging to Rerun. ``--readers`` also times
the two readers alone on the same file (median of ``--repeat``): the replay's fast decoder
(:mod:`railsim.replay.decoder`) against the standard :func:`railsim.results.read_run` (the
numbers behind keeping the fast decoder).
"""

from __future__ import annotations

import argparse
import statistics
import tempfile
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
VEHICLE = ROOT / "vehicles" / "manchester_wagon.yaml"
TRACK_YAML = """\
name: bench_replay
description: synthetic track of the replay benchmark
gauge_mm: 1435.0
rail_profile: 60E1
inclination: "1:40"
segments:
  - {type: tangent, length: 200.0}
  - {type: transition, length: 100.0, shape: clothoid}
  - {type: curve, length: 1600.0, radius: 1200.0, direction: left, cant_mm: 100.0}
"""


def _rz(a):
    c, s = np.cos(a), np.sin(a)
    o, i = np.zeros_like(a), np.ones_like(a)
    return np.stack([np.stack([c, -s, o], -1), np.stack([s, c, o], -1), np.stack([o, o, i], -1)], -2)


def _ry(a):
    c, s = np.cos(a), np.sin(a)
    o, i = np.zeros_like(a), np.ones_like(a)
    return np.stack([np.stack([c, o, s], -1), np.stack([o, i, o], -1), np.stack([-s, o, c], -1)], -2)


def write_synthetic_run(path, seconds: float = 60.0, rate_hz: float = 1000.0, speed: float = 30.0) -> int:
    """Write the synthetic run to ``path``; returns the number of steps."""
    import yaml

    from railsim.config.track import TrackConfig
    from railsim.config.vehicle import VehicleConfig
    from railsim.contact import layout as L
    from railsim.frames import quaternions_of
    from railsim.results import RunWriter
    from railsim.track.alignment import Alignment

    vtext = VEHICLE.read_text()
    veh = VehicleConfig.model_validate(yaml.safe_load(vtext))
    al = Alignment.from_config(TrackConfig.model_validate(yaml.safe_load(TRACK_YAML)))
    names = [b.name for b in veh.bodies] + [w.name for w in veh.wheelsets]
    xs = np.array([b.cg[0] for b in veh.bodies] + [w.x for w in veh.wheelsets])
    zs = np.array([b.cg[2] for b in veh.bodies] + [w.nominal_radius for w in veh.wheelsets])
    nb, nw = len(names), len(veh.wheelsets)
    n = int(round(seconds * rate_hz))
    t = np.arange(n) / rate_hz
    s0 = 0.5 - min(w.x for w in veh.wheelsets)
    dist = speed * t
    st = s0 + xs[None, :] + dist[:, None]                          # (n, nb) stations
    grid = np.arange(0.0, al.length + 0.05, 0.05)
    frames = [al.frame(s) for s in grid]
    P = np.array([f[0] for f in frames])
    Rg = np.array([f[1] for f in frames]).reshape(len(grid), 9)
    pos = np.stack([np.interp(st, grid, P[:, k]) for k in range(3)], -1)      # (n, nb, 3)
    R = np.stack([np.interp(st, grid, Rg[:, k]) for k in range(9)], -1).reshape(n, nb, 3, 3)
    phase = 2 * np.pi * 1.2 * t[:, None] - 0.4 * np.arange(nb)[None, :]
    lat = 0.004 * np.sin(phase)                                    # lateral displacement [m]
    yaw = 0.002 * np.cos(phase)                                    # yaw relative to the track [rad]
    spin = np.zeros((n, nb))
    spin[:, len(veh.bodies):] = speed * t[:, None] / 0.46
    Rb = R @ _rz(yaw) @ _ry(spin)
    ey, ez = R[..., :, 1], R[..., :, 2]
    xyz = pos + lat[..., None] * ey + zs[None, :, None] * ez
    quat = quaternions_of(Rb)                                      # (n, nb, 4) w, x, y, z
    pose = np.concatenate([xyz, quat], -1)
    vel = np.zeros((n, nb, 6))
    vel[..., :3] = speed * R[..., :, 0]

    iw = np.arange(len(veh.bodies), nb)
    ws = np.zeros((n, nw, 10))
    ws[..., 0] = st[:, iw]
    ws[..., 1] = lat[:, iw]
    ws[..., 2] = -yaw[:, iw]
    Q = 60e3 + 8e3 * np.sin(phase[:, iw])[..., None] * np.array([1.0, -1.0])
    Y = 5e3 * np.sin(phase[:, iw] + 0.3)[..., None] * np.array([1.0, 1.0])
    ws[..., 3], ws[..., 4], ws[..., 5], ws[..., 6] = Y[..., 0], Q[..., 0], Y[..., 1], Q[..., 1]
    ws[..., 7], ws[..., 8] = Y[..., 0] / Q[..., 0], Y[..., 1] / Q[..., 1]

    con = np.zeros((n, nw, 2, L.MAXC, L.NF))
    for side, sg in ((0, 1.0), (1, -1.0)):
        gam = 0.02 + 0.03 * (1 + sg * np.sin(phase[:, iw]))         # (n, nw)
        c = con[:, :, side, 0]
        c[..., L.ACTIVE] = 1.0
        c[..., L.Y_W] = sg * lat[:, iw]
        c[..., L.X], c[..., L.Y], c[..., L.Z] = 0.0, sg * 0.75 + lat[:, iw], 0.0
        c[..., L.GAMMA], c[..., L.R_ROLL] = gam, 0.46 + 0.02 * gam
        c[..., L.NX], c[..., L.NY], c[..., L.NZ] = 0.0, -sg * np.sin(gam), np.cos(gam)
        c[..., L.FN] = Q[..., side] / np.cos(gam)
        c[..., L.A], c[..., L.B], c[..., L.PMAX] = 0.006, 0.004, 1.0e9
        c[..., L.XI], c[..., L.ETA], c[..., L.PHI] = 1e-3 * np.sin(phase[:, iw]), 2e-3 * np.cos(phase[:, iw]), 0.05
        c[..., L.FX], c[..., L.FY], c[..., L.MZ] = -8e3 * np.sin(phase[:, iw]), -4e3 * np.cos(phase[:, iw]), 5.0
        c[..., L.DELTA] = 8e-5
        # a second (flange) contact on the leading wheel now and then
        two = np.sin(phase[:, iw]) * sg > 0.8
        c2 = con[:, :, side, 1]
        c2[...] = c
        c2[..., L.ACTIVE] = two
        c2[..., L.Y] = sg * 0.72 + lat[:, iw]
        c2[..., L.Z] = -0.012
        g2 = np.full_like(gam, 1.1)
        c2[..., L.GAMMA], c2[..., L.NY], c2[..., L.NZ] = g2, -sg * np.sin(g2), np.cos(g2)
        c2[..., L.FN] = 15e3
    meta = {"scenario": "name: bench_replay\n", "vehicle": vtext, "track": TRACK_YAML,
            "vehicle_file": str(VEHICLE), "track_file": "bench_replay.yaml"}
    with RunWriter(path, metadata=meta, body_names=names, wheelset_names=[w.name for w in veh.wheelsets]) as w:
        for k in range(n):
            w.write_step(t[k], dist[k], pose[k], vel[k], con[k], ws[k])
        w.summary = {"scenario": "bench_replay", "simulated_time": float(t[-1])}
    return n


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seconds", type=float, default=60.0)
    ap.add_argument("--rate", type=float, default=1000.0)
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--keep", type=Path, default=None, help="keep the .mcap and .rrd in this folder")
    ap.add_argument("--readers", action="store_true", help="also time the fast decoder and read_run alone")
    a = ap.parse_args()

    from railsim.replay import replay

    with tempfile.TemporaryDirectory() as d:
        folder = a.keep or Path(d)
        folder.mkdir(parents=True, exist_ok=True)
        mcap = folder / "bench_replay.mcap"
        t0 = time.perf_counter()
        n = write_synthetic_run(mcap, a.seconds, a.rate)
        print(f"wrote {mcap} ({n} steps, {mcap.stat().st_size / 1e6:.1f} MB) in {time.perf_counter() - t0:.1f} s")
        replay(mcap, save=folder / "warm.rrd")  # warm the imports and caches
        times, reps = [], []
        for k in range(a.repeat):
            t0 = time.perf_counter()
            rep = replay(mcap, save=folder / "bench_replay.rrd")
            times.append(time.perf_counter() - t0)
            reps.append(rep)
        rep = reps[-1]
        rrd = folder / "bench_replay.rrd"
        print(f"replay of {a.seconds:g} s at {a.rate:g} Hz ({rep.frames} frames, 7 bodies, 4 wheelsets) to "
              f".rrd ({rrd.stat().st_size / 1e6:.1f} MB): median {statistics.median(times):.2f} s of "
              f"{', '.join(f'{x:.2f}' for x in times)} (read {rep.read_seconds:.2f} s, "
              f"log {rep.log_seconds:.2f} s)")
        if a.readers:
            from railsim.replay import read_for_replay

            for how in ("fast", "read_run"):
                tt = []
                for k in range(a.repeat):
                    t0 = time.perf_counter()
                    read_for_replay(mcap, reader=how)
                    tt.append(time.perf_counter() - t0)
                print(f"reader {how}: median {statistics.median(tt):.2f} s of {', '.join(f'{x:.2f}' for x in tt)}")


if __name__ == "__main__":
    main()
