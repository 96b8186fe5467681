"""Contact engine micro-benchmarks: microseconds per call, median of batches after JIT warm-up.

Run:  python benchmarks/bench_contact.py

Each kernel is timed inside a compiled loop (what the per-RHS path costs once
inside numba) and, for the wheelset kernels, also called from Python (what a
Python callback such as Exudyn's user function pays per call). The machine is
noisy: compare numbers from the same run only.
"""

from __future__ import annotations

import time

import numpy as np
from numba import njit

from railsim.contact import layout as L
from railsim.contact.creep_table import table_creep
from railsim.contact.engine import evaluate_wheelset, work_size
from railsim.contact.fastsim import fastsim
from railsim.contact.geometry import WheelsetGeometry
from railsim.contact.hertz import hertz, hertz_unit_tabulated, unit_table
from railsim.contact.kalker import kalker_coeffs
from railsim.contact.models import Material
from railsim.contact.polach import polach
from railsim.contact.registry import ModelTables, model_params
from railsim.contact.search import search_wheelset

BATCHES, CALLS = 15, 2000


@njit(cache=False)  # benchmark loops: compiled fresh, never stale
def _loop_search(n, pose, wtab, rtab, gp, out, reg, nsamp, work):
    s = 0
    y0 = pose[0]
    for i in range(n):
        pose[0] = y0 + 1e-8 * (i % 100)  # vary the pose so nothing is hoisted
        s += search_wheelset(pose, wtab, rtab, gp, out, reg, nsamp, work)
    pose[0] = y0
    return s


@njit(cache=False)  # benchmark loops: compiled fresh, never stale
def _loop_engine(n, pose, vel, V, wtab, rtab, gp, mp, kc, ht, st, ct, out, reg, strips, work):
    s = 0
    y0 = pose[0]
    for i in range(n):
        pose[0] = y0 + 1e-8 * (i % 100)
        s += evaluate_wheelset(pose, vel, V, wtab, rtab, gp, mp, kc, ht, st, ct, out, reg, strips, work)
    pose[0] = y0
    return s


@njit(cache=False)  # benchmark loops: compiled fresh, never stale
def _loop_hertz(n, A, B, Es, N):
    s = 0.0
    for i in range(n):
        a, b, p, d = hertz(A, B + 1e-6 * (i % 100), Es, N)
        s += a
    return s


@njit(cache=False)  # benchmark loops: compiled fresh, never stale
def _loop_hertz_tab(n, A, B, Es, tab):
    s = 0.0
    for i in range(n):
        a, b, p, d = hertz_unit_tabulated(A, B + 1e-6 * (i % 100), Es, tab)
        s += a
    return s


@njit(cache=False)  # benchmark loops: compiled fresh, never stale
def _loop_fastsim(n, a, b, G, c11, c22, c23, mu, N, xi, eta, phi, nx, ny):
    s = 0.0
    for i in range(n):
        fx, fy, mz = fastsim(a, b, G, c11, c22, c23, mu, N, xi + 1e-9 * (i % 100), eta, phi, nx, ny, False)
        s += fx
    return s


@njit(cache=False)  # benchmark loops: compiled fresh, never stale
def _loop_polach(n, a, b, G, c11, c22, c23, mu, N, xi, eta, phi, V, c33):
    s = 0.0
    for i in range(n):
        fx, fy, mz = polach(a, b, G, c11, c22, c23, mu, N, xi + 1e-9 * (i % 100), eta, phi, V,
                            1.0, 0.4, 0.4, 0.6, c33)
        s += fx
    return s


@njit(cache=False)
def _loop_table(n, tab, a, b, G, c11, c22, c23, mu, N, xi, eta, phi, shape):
    s = 0.0
    for i in range(n):
        fx, fy, mz = table_creep(tab, a, b, G, c11, c22, c23, mu, N, xi + 1e-9 * (i % 100), eta, phi, shape)
        s += fx
    return s


def _median_us(fn, *args):
    fn(10, *args)  # JIT warm-up
    t = []
    for _ in range(BATCHES):
        t0 = time.perf_counter()
        fn(CALLS, *args)
        t.append((time.perf_counter() - t0) / CALLS)
    return 1e6 * float(np.median(t))


def _median_us_python(call):
    call()
    t = []
    for _ in range(BATCHES):
        t0 = time.perf_counter()
        for _ in range(CALLS // 4):
            call()
        t.append((time.perf_counter() - t0) / (CALLS // 4))
    return 1e6 * float(np.median(t))


def main():
    geo = WheelsetGeometry("S1002", "60E1")
    mat = Material()
    tabs = ModelTables.shared()
    kc, ht, st, ct = tabs.args()
    V = 16.67
    z, roll, out = geo.rest(0.003)
    pose = np.array([0.003, z - 5e-5, roll, 0.002])
    vel = np.array([V, 0.01, 0.0, 0.0, V / 0.46, 0.0])
    wtab, rtab, gp = geo.kernel_args()
    out = geo.new_output()
    reg = geo.new_regions()
    strips = np.zeros((2, L.NSTRIPS_WHEEL, L.NSP))
    work = np.zeros(work_size(wtab.shape[1]))
    a, b, N = 6.5e-3, 4.0e-3, 7.0e4
    c11, c22, c23, c33 = kalker_coeffs(a, b, mat.nu, kc)
    rows = []
    t_search = _median_us(_loop_search, pose, wtab, rtab, gp, out, reg, 0, work)
    rows.append(("contact search, one wheelset (both wheels)", t_search, None, 2))
    rows.append(("search + interpenetration regions (41 samples), one wheelset",
                 _median_us(_loop_search, pose, wtab, rtab, gp, out, reg, 41, work), None, 2))
    rows.append(("Hertz (elliptic integrals), one contact",
                 _median_us(_loop_hertz, 1.087, 3.0, mat.E_star, N), None, 1))
    rows.append(("Hertz, tabulated unit solution (the per-RHS path)",
                 _median_us(_loop_hertz_tab, 1.087, 3.0, mat.E_star, unit_table()), None, 1))
    for n in (10, 20):
        rows.append((f"FASTSIM {n}x{n}, one contact",
                     _median_us(_loop_fastsim, a, b, mat.G, c11, c22, c23, 0.3, N, 1e-3, 5e-4, 0.1, n, n),
                     10.0 if n == 20 else None, 1))
    rows.append(("Polach, one contact",
                 _median_us(_loop_polach, a, b, mat.G, c11, c22, c23, 0.3, N, 1e-3, 5e-4, 0.1, V, c33), None, 1))
    rows.append(("creep table lookup, one contact",
                 _median_us(_loop_table, ct, a, b, mat.G, c11, c22, c23, 0.3, N, 1e-3, 5e-4, 0.1, 0.2), 1.0, 1))
    cases = [("hertz", "polach", {}, {}, 20.0), ("hertz", "table", {}, {}, None),
             ("curved_patch", "table", {"strips": 20}, {}, None), ("hertz", "fastsim", {}, {"nx": 10, "ny": 10}, None),
             ("hertz", "fastsim", {}, {}, None),
             ("kik_piotrowski", "polach", {}, {}, None), ("kik_piotrowski", "fastsim", {}, {"nx": 10}, None),
             ("kpec", "polach", {}, {}, None),
             ("curved_patch", "polach", {"strips": 20}, {}, None),
             ("curved_patch", "polach", {"strips": 40}, {}, None),
             ("curved_patch", "fastsim", {"strips": 20}, {"nx": 10}, None),
             ("curved_patch", "fastsim", {"strips": 40}, {"nx": 10}, None)]
    engine_rows = []
    for nm, tm, nopt, topt, target in cases:
        mp = model_params(mat, 0.3, nm, tm, nopt, topt)
        us = _median_us(_loop_engine, pose, vel, V, wtab, rtab, gp, mp, kc, ht, st, ct, out, reg, strips, work)
        label = f"search + {nm}{' ' + str(nopt.get('strips')) + ' strips' if nopt else ''} + {tm}" \
                f"{' ' + str(topt.get('nx')) + ' cells' if topt else ''}, one wheelset"
        engine_rows.append((label, us, target, 2))
    rows += engine_rows
    mp = model_params(mat, 0.3, "hertz", "polach")
    rows.append(("search + Hertz + polach, one wheelset, called from Python",
                 _median_us_python(lambda: evaluate_wheelset(pose, vel, V, wtab, rtab, gp, mp, kc, ht, st, ct, out, reg,
                                                             strips, work)), None, 2))
    n_act = int(out[:, :, 0].sum())
    print(f"railsim contact benchmarks (median of {BATCHES} batches of {CALLS} calls; "
          f"{n_act} active contacts in the wheelset cases; 'per wheel' = per call / 2)")
    print(f"{'case':70s} {'us/call':>9s} {'us/wheel':>9s} {'x search':>9s}  target")
    for name, us, target, per in rows:
        tgt = "" if target is None else f"<= {target:g} us {'ok' if us <= target else 'MISSED'}"
        print(f"{name:70s} {us:9.2f} {us / per:9.2f} {us / t_search:9.2f}  {tgt}")


if __name__ == "__main__":
    main()
