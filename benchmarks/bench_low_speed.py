"""Low-speed benchmark (issue 10 section 3): RK44 against the implicit method, in the same run.

Run:  python benchmarks/bench_low_speed.py [--speeds 10 60] [--distance M] [--scenario FILE ...] [--set PATH=VALUE]

The Manchester wagon on the seed-001 track (default: R = 450 m, the whole track) with Hertz +
FASTSIM 10x10, output 200 Hz to MCAP, once with ``solver.method: RK44`` (its automatic,
creep-limited step: 0.12 ms at 10 km/h, 0.5 ms at 60 km/h) and once with ``implicit``
(generalized-alpha at 1 ms between contact events, RK44 across them); ``(= auto)`` marks the
method ``solver.method: auto`` picks at that speed. Printed per case: simulated time, wall seconds per simulated second, real-time
factor, kernel calls, the ratio of wall times to the RK44 run of the same speed, and how far the
lateral displacement and the angle of attack of the wheelsets get from the RK44 run along the run
(largest deviation over the run, relative to the largest value, worst wheelset).
Target (issue 10): real-time factor >= 1 at 10 km/h, measured as the ratio to RK44 in this run
(RK44's real-time factor here times the speed-up). Every method is warmed up (JIT) first.
"""

from __future__ import annotations

import argparse
import tempfile
from pathlib import Path

import numpy as np

from railsim.results import read_run
from railsim.simulate import run_scenario

ROOT = Path(__file__).resolve().parents[1]


def deviation(ref, run):
    """Largest |run - ref| relative to the largest |ref| (worst wheelset): lateral, angle of attack."""
    keep = ref.t <= run.t[-1] + 1e-9
    out = []
    for col in (1, 2):
        a = ref.wheelsets[keep, :, col]
        b = np.stack([np.interp(ref.t[keep], run.t, run.wheelsets[:, w, col]) for w in range(a.shape[1])], axis=1)
        out.append(float((np.abs(a - b).max(axis=0) / np.maximum(np.abs(a).max(axis=0), 1e-300)).max()))
    return out


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--speeds", type=float, nargs="+", default=[10.0, 60.0], help="km/h")
    ap.add_argument("--distance", type=float, default=None, help="run distance [m] (default: the whole track)")
    ap.add_argument("--scenario", nargs="+", default=["seed001_R450.yaml"], help="scenario files in scenarios/")
    ap.add_argument("--set", dest="sets", action="append", default=[], metavar="PATH=VALUE",
                    help="override for every run, e.g. vehicle.wheelsets.*.nominal_radius=0.33 (repeatable)")
    args = ap.parse_args(argv)
    with tempfile.TemporaryDirectory() as d:
        scen0 = ROOT / "scenarios" / args.scenario[0]
        for method in ("RK44", "implicit"):  # JIT warm-up
            run_scenario(scen0, Path(d) / "warm.mcap", ["speed.value=10", "distance=0.3", f"solver.method={method}"])
        print(f"{'case':34s} {'method':9s} {'sim s':>6s} {'wall s/sim s':>13s} {'RTF':>6s} {'kernel calls':>13s} "
              f"{'x RK44':>7s} {'lat dev %':>9s} {'aoa dev %':>9s}  notes")
        for scen in args.scenario:
            for v in args.speeds:
                sets = [f"speed.value={v:g}"] + ([f"distance={args.distance:g}"] if args.distance else []) + args.sets
                rows = {}
                for method in ("RK44", "implicit"):
                    out = Path(d) / f"{method}.mcap"
                    s = run_scenario(ROOT / "scenarios" / scen, out, sets + [f"solver.method={method}"])
                    rows[method] = (s, read_run(out))
                auto = run_scenario(ROOT / "scenarios" / scen, Path(d) / "auto.mcap",
                                    [f"speed.value={v:g}", "distance=0.3", "solver.method=auto"] + args.sets
                                    )["solver_method"]
                ref_s, ref = rows["RK44"]
                for method, (s, run) in rows.items():
                    calls = s["rhs_calls"] + s.get("contact_jacobian_kernel_calls", 0)
                    lat, aoa = deviation(ref, run) if method != "RK44" else (0.0, 0.0)
                    note = f"h {s['time_step'] * 1e3:.3f} ms" if s["solver_method"] == "RK44" else (
                        f"GA {s['implicit_step'] * 1e3:g} ms, {s['contact_events']} events + "
                        f"{s['newton_failures']} Newton failures -> RK44 {s['explicit_time']:.2f} s, "
                        f"{s['newton_iterations'] / max(1, s['implicit_steps']):.2f} Newton it/step, "
                        f"{s['jacobians']} Jacobians")
                    if method == auto:
                        note = "(= auto) " + note
                    print(f"{scen[:-5] + f' {v:g} km/h':34s} {method:9s} {s['simulated_time']:6.2f} "
                          f"{s['wall_per_simulated_second']:13.3f} {s['real_time_factor']:6.2f} {calls:13d} "
                          f"{ref_s['wall_time'] / s['wall_time']:7.2f} {100 * lat:9.3f} {100 * aoa:9.3f}  {note}",
                          flush=True)


if __name__ == "__main__":
    main()
