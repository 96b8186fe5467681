"""Vehicle benchmark: wall seconds per simulated second, against the Exudyn floor in the same run.

Run:  python benchmarks/bench_vehicle.py [--rounds N] [CASE ...]

With CASE arguments only the cases whose name contains one of them (case-insensitive) run,
plus the floor, e.g. ``python benchmarks/bench_vehicle.py "hertz + creep" "curved patch 20 + creep"``.

The Manchester wagon on the seed-001 R = 450 m track at 60 km/h (RK44,
0.5 ms, output 200 Hz to MCAP), with Hertz + FASTSIM 10x10, Hertz + Polach,
Kik-Piotrowski + FASTSIM, the curved patch (20 strips) + FASTSIM, Hertz and the curved
patch with the creep table (issue 9), and the same
vehicle with a zero-cost contact kernel (constant static wheel loads, the
Python callback still called: the Exudyn floor). The cases run in turn, N rounds (default 3);
printed: the medians, and the ratio to the floor of the same round (median, min-max).
Targets: Hertz + FASTSIM <= 2 x floor, curved patch + FASTSIM <= 4 x floor (issue 7); curved
patch + creep table <= 4 x floor (issue 9).
"""

from __future__ import annotations

import statistics
import sys
import tempfile
import time
from pathlib import Path

from railsim.simulate import run_scenario

ROOT = Path(__file__).resolve().parents[1]
SCEN = ROOT / "scenarios" / "seed001_R450.yaml"
SETS = ["contact.normal_model=hertz", "contact.tangential_model=fastsim", "solver.step=0.0005", "distance=60"]


CASES = (("Hertz + FASTSIM 10x10", False, []),
         ("Hertz + Polach", False, ["contact.tangential_model=polach"]),
         ("Exudyn floor (zero-cost contact)", True, []),
         ("Hertz + FASTSIM, output 50 Hz", False, ["output.rate_hz=50"]),
         ("Kik-Piotrowski + FASTSIM 10", False, ["contact.normal_model=kik_piotrowski"]),
         ("curved patch 20 + FASTSIM 10", False, ["contact.normal_model=curved_patch"]),
         ("Hertz + creep table", False, ["contact.tangential_model=table"]),
         ("curved patch 20 + creep table", False, ["contact.normal_model=curved_patch",
                                                   "contact.tangential_model=table"]),
         # the rails along the track (issue 13): the same straight with ideal rails and with
         # ERRI-low irregularities; the switch track (sections interpolated per RHS) with the
         # curved patch against the curved patch on the R = 450 m track above
         ("Hertz + FASTSIM, straight, ideal rails", False, [f"track={ROOT / 'tracks' / 'straight.yaml'}"]),
         ("Hertz + FASTSIM, straight, ERRI-low irregularities", False,
          [f"track={ROOT / 'tracks' / 'erri_low_straight.yaml'}", "ride_safety.enabled=false"]),
         ("curved patch 20 + FASTSIM 10, switch (sections)", False,
          [f"track={ROOT / 'tracks' / 'seed002_switch.yaml'}", "contact.normal_model=curved_patch", "distance=50"]))


def main(select=(), rounds=3):
    select = [s.lower() for s in select]
    cases = [c for c in CASES if c[1] or not select or any(s in c[0].lower() for s in select)]
    fname = "Exudyn floor (zero-cost contact)"
    wall = {c[0]: [] for c in cases}
    cpu = {c[0]: [] for c in cases}
    info = {}
    cpu_short = {}
    with tempfile.TemporaryDirectory() as d:
        for name, floor, extra in cases:  # JIT warm-up, and the setup's CPU time (a 2 m run)
            run_scenario(SCEN, Path(d) / "warm.mcap", SETS + extra + ["distance=2"], floor=floor)
            c0 = time.thread_time()
            s2 = run_scenario(SCEN, Path(d) / "short.mcap", SETS + extra + ["distance=2"], floor=floor)
            cpu_short[name] = (time.thread_time() - c0, s2["simulated_time"])
        # rounds of every case in turn: each case's ratio is taken to the floor of its own round,
        # so that a slow spell of the machine (it is shared) moves both alike
        for k in range(rounds):
            for name, floor, extra in cases:
                c0 = time.thread_time()
                s = run_scenario(SCEN, Path(d) / f"{k}.mcap", SETS + extra, floor=floor)
                # CPU time of the main thread per simulated second: the full run less the 2 m run
                # (the setup), which other jobs on the machine disturb less than the wall time
                c_short, t_short = cpu_short[name]
                cpu[name].append((time.thread_time() - c0 - c_short) / (s["simulated_time"] - t_short))
                wall[name].append(s["wall_per_simulated_second"])
                info[name] = (s["calls_per_step"], s["simulated_time"])
    med = statistics.median
    print(f"Manchester wagon, seed-001 R = 450 m, 60 km/h, RK44 0.5 ms, {rounds} rounds of every case in turn "
          f"(medians; x floor: median over the rounds of the ratio to that round's floor)")
    print(f"{'case':36s} {'wall s / sim s':>15s} {'real-time factor':>17s} {'x floor':>8s} {'(min-max)':>11s}"
          f" {'RHS calls/step':>15s} {'CPU s / sim s':>14s} {'x floor (CPU)':>14s}")
    for name in wall:
        r = [w / f for w, f in zip(wall[name], wall[fname])]
        rc = [c / f for c, f in zip(cpu[name], cpu[fname])]
        cps, T = info[name]
        print(f"{name:36s} {med(wall[name]):15.3f} {1 / med(wall[name]):17.2f} {med(r):8.2f} "
              f"{f'{min(r):.2f}-{max(r):.2f}':>11s} {cps:15.2f} {med(cpu[name]):14.3f} {med(rc):14.2f}")
    print(f"(simulated {T:.2f} s per run; CPU: the main thread's CPU time per simulated second, a run less "
          f"a 2 m run, which other jobs on the machine disturb less than the wall time)")


if __name__ == "__main__":
    args = sys.argv[1:]
    n = 3
    if "--rounds" in args:
        i = args.index("--rounds")
        n = int(args[i + 1])
        del args[i:i + 2]
    main(args, rounds=n)
