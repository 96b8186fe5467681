"""Kalker's exact theory (railsim.contact.exact): milliseconds per case and grid convergence.

Run:  python benchmarks/bench_exact.py

Manchester-benchmark-like Hertz patch: a = 6 mm, b = 5 mm, N = 10 kN, G = 82 GPa,
nu = 0.28, mu = 0.3, xi = -1e-3, eta = 1e-3, phi = 0.5 1/m (mostly sliding), and the same patch
in partial slip (xi = -2e-4, eta = 1e-4, phi = 0.1 1/m), where the grid matters more. One case = normal
problem (load controlled) + tangential problem, influence numbers precomputed per
grid (timed separately); the tangential problem alone is timed too (ms tang).
Median of repeated calls after JIT warm-up; the machine is noisy, compare numbers
from the same run only.
"""

from __future__ import annotations

import time

import numpy as np

from railsim.contact import exact as ex
from railsim.contact.exact_influence import _CACHE

A, B, N, G, NU, MU = 6e-3, 5e-3, 10e3, 82e9, 0.28, 0.3
XI, ETA, PHI = -1e-3, 1e-3, 0.5
GRIDS = (20, 30, 40, 60)
FINEST = 100


def _case(n, XI=XI, ETA=ETA, PHI=PHI):
    x, y, h = ex.ellipse_grid(A, B, N, G, NU, n, margin=0.05)
    t0 = time.perf_counter()
    _CACHE.clear()
    inf = ex.influence_coefficients(n, n, x[1] - x[0], y[1] - y[0], G, NU)
    t_inf = time.perf_counter() - t0
    ex.solve_exact(x, y, h, G, NU, MU, XI, ETA, PHI, N=N, inf=inf, tol_normal=1e-8)  # warm-up
    times = []
    t_tan = []
    reps = 5 if n <= 60 else 1
    for _ in range(reps):
        t0 = time.perf_counter()
        r = ex.solve_exact(x, y, h, G, NU, MU, XI, ETA, PHI, N=N, inf=inf, tol_normal=1e-8)
        times.append(time.perf_counter() - t0)
        t0 = time.perf_counter()
        ex.solve_tangential(inf, x, y, r.pn, MU, XI, ETA, PHI)
        t_tan.append(time.perf_counter() - t0)
    return r, float(np.median(times)), t_inf, float(np.median(t_tan))


def _table(title, XI, ETA, PHI):
    ref, t_ref, _, _ = _case(FINEST, XI, ETA, PHI)
    print(f"{title}: xi = {XI:g}, eta = {ETA:g}, phi = {PHI:g} 1/m; reference grid {FINEST}x{FINEST}: "
          f"Fx = {ref.Fx:.2f} N, Fy = {ref.Fy:.2f} N, Mz = {ref.Mz:.4f} N m ({t_ref * 1e3:.0f} ms)")
    print(f"{'grid':>7} {'ms/case':>8} {'ms tang':>8} {'ms infl':>8} {'Fx [N]':>9} {'Fy [N]':>9} "
          f"{'dFx %':>7} {'dFy %':>7} {'Newton':>6} {'GMRES':>6} {'CG':>4}")
    conv = None
    for n in GRIDS:
        r, t, ti, tt = _case(n, XI, ETA, PHI)
        ex_ = 100 * (r.Fx / ref.Fx - 1)
        ey_ = 100 * (r.Fy / ref.Fy - 1)
        it = r.info["tangential"]
        print(f"{n:>3}x{n:<3} {t * 1e3:8.1f} {tt * 1e3:8.1f} {ti * 1e3:8.1f} {r.Fx:9.2f} {r.Fy:9.2f} "
              f"{ex_:7.2f} {ey_:7.2f} {it['iterations']:6d} {it['krylov']:6d} "
              f"{r.info['normal']['iterations']:4d}")
        if conv is None and abs(ex_) <= 1.0 and abs(ey_) <= 1.0:
            conv = (n, t)
    if conv:
        print(f"Fx, Fy within 1 % of the {FINEST}x{FINEST} grid from {conv[0]}x{conv[0]}: "
              f"{conv[1] * 1e3:.1f} ms per case")
    else:
        print("no grid of", GRIDS, "within 1 %")
    print()


def main():
    _table("mostly sliding", XI, ETA, PHI)
    _table("partial slip", -2e-4, 1e-4, 0.1)


if __name__ == "__main__":
    main()
