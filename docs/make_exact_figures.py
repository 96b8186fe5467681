"""FASTSIM and Polach against Kalker's exact theory: creep-force sweeps on Hertz ellipses.

Run:  python docs/make_exact_figures.py        (about 2 minutes on one core)

Writes ``docs/fastsim_vs_exact.png`` and prints two tables.

What is compared
    * FASTSIM, Kalker's simplified theory (J. J. Kalker, "A fast algorithm for
      the simplified theory of rolling contact", Vehicle System Dynamics 11
      (1982) 1-13) as :func:`railsim.contact.fastsim.fastsim`, 20 x 20 cells,
      with Kalker's parabolic traction bound (``elliptic_bound=False``) and
      with the Hertzian (elliptic) one (``elliptic_bound=True``);
    * Polach's method (O. Polach, "A fast wheel-rail forces calculation
      computer code", Vehicle System Dynamics 33 Suppl. (1999) 728-739;
      "Creep forces in simulations of traction vehicles running on adhesion
      limit", Wear 258 (2005) 992-1000) as :func:`railsim.contact.polach.polach`
      with kA = kS = 1, A = 1, B = 0 (constant friction) and Kalker's C33 for
      the spin moment;
    * the reference: Kalker's exact theory of steady rolling contact
      (J. J. Kalker, *Three-dimensional elastic bodies in rolling contact*,
      Kluwer 1990) as :mod:`railsim.contact.exact` (boundary elements on a
      rectangular grid, Hertz gap from :func:`~railsim.contact.exact.ellipse_grid`,
      normal problem solved for N, then the steady-rolling tangential
      problem). Its creep forces converge at first order in the element size,
      so the reference is the Richardson extrapolation 2 F(64) - F(32) of the
      64 x 64 and 32 x 32 grids (grid spanning 1.1 a x 1.1 b); at the point
      of each sweep where F(64) - F(32) is largest the script also solves a
      128 x 128 grid and prints 2 F(128) - F(64) as a check of that estimate.

Cases: Hertz ellipses with sqrt(ab) = 5 mm and a/b = 0.5, 1, 2 (a along the
rolling direction), N = 10 kN, G = 82 GPa, nu = 0.28, mu = 0.3; Kalker's
C11, C22, C23, C33 from the table (:func:`railsim.contact.kalker.kalker_coeffs`).
Sweeps: pure xi; pure eta; eta from -2e-3 to 2e-3 at the spin phi = 0.3 1/m
(phi sqrt(ab) = 1.5e-3, so the spin and eta parts of Fy are of the same size
and they aid for eta > 0, oppose for eta < 0), with Fy and the spin moment Mz
(about the contact normal at the patch centre).

Conventions (:mod:`railsim.frames`): creepages wheel minus rail, forces and
moment ON THE WHEEL, hence opposite in sign to the creepages; they are plotted
as they are, normalised by mu N (Mz by mu N sqrt(ab)).

Second table: the 8 x 4 mm patch (a = 4 mm, b = 2 mm), eta = -6.25e-4,
phi = 0.625 1/m, xi = 0: the exact Fy on grids 40 to 160 with first-order
Richardson extrapolations, against FASTSIM at 20 x 20 and 50 x 50.
"""

from __future__ import annotations

import os

# one thread per BLAS/FFT library: with the machine's cores busy, oversubscribed
# threads made the exact solver ~70x slower (measured 60 s instead of 0.9 s at 80 x 80)
for _v in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS", "NUMBA_NUM_THREADS"):
    os.environ.setdefault(_v, "1")

import time  # noqa: E402
from pathlib import Path  # noqa: E402

import matplotlib  # noqa: E402

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from railsim.contact import exact  # noqa: E402
from railsim.contact.fastsim import fastsim  # noqa: E402
from railsim.contact.kalker import kalker_coeffs, load_kalker_table  # noqa: E402
from railsim.contact.polach import polach  # noqa: E402

OUT = Path(__file__).resolve().parent / "fastsim_vs_exact.png"

G = 82e9
NU = 0.28
MU = 0.3
N = 10e3
C = 5e-3                       # sqrt(ab) [m]
RATIOS = (0.5, 1.0, 2.0)       # a/b
PHI = 0.3                      # spin of the third sweep [1/m]
N_COARSE, N_FINE, N_CHECK = 32, 64, 128
N_FS = 20                      # FASTSIM cells per strip and strips

_pos = np.concatenate([np.linspace(5e-5, 6e-4, 12), np.linspace(7e-4, 2e-3, 14)])
SWEEPS = {
    # name: (creepages evaluated by the exact solver, label, component)
    "xi": (_pos, r"$\xi$", "Fx"),
    "eta": (_pos, r"$\eta$", "Fy"),
    "spin": (np.linspace(-2e-3, 2e-3, 33), r"$\eta$", "Fy"),
}
MODELS = ("FASTSIM parabolic", "FASTSIM elliptic", "Polach")
STYLE = {
    "FASTSIM parabolic": dict(color="tab:blue", ls="-"),
    "FASTSIM elliptic": dict(color="tab:orange", ls="--"),
    "Polach": dict(color="tab:green", ls="-."),
}


def creepages(sweep, v):
    """(xi, eta, phi) of sweep ``sweep`` at the swept value v."""
    if sweep == "xi":
        return v, 0.0, 0.0
    if sweep == "eta":
        return 0.0, v, 0.0
    return 0.0, v, PHI


def semi_axes(ratio):
    return C * np.sqrt(ratio), C / np.sqrt(ratio)


def models(a, b, coef, xi, eta, phi):
    """(Fx, Fy, Mz) of the three approximate models."""
    c11, c22, c23, c33 = coef
    return {
        "FASTSIM parabolic": fastsim(a, b, G, c11, c22, c23, MU, N, xi, eta, phi, N_FS, N_FS, False),
        "FASTSIM elliptic": fastsim(a, b, G, c11, c22, c23, MU, N, xi, eta, phi, N_FS, N_FS, True),
        "Polach": polach(a, b, G, c11, c22, c23, MU, N, xi, eta, phi, 1.0, 1.0, 1.0, 1.0, 0.0, c33),
    }


class ExactGrid:
    """Exact solver on one grid of one ellipse: normal problem once, tangential per call."""

    def __init__(self, a, b, n):
        self.x, self.y, h = exact.ellipse_grid(a, b, N, G, NU, n)
        dx, dy = self.x[1] - self.x[0], self.y[1] - self.y[0]
        self.dA = dx * dy
        self.inf = exact.influence_coefficients(n, n, dx, dy, G, NU)
        self.pn, _, _ = exact.solve_normal(self.inf, h, N=N)
        self.p = None                               # warm start along a sweep

    def __call__(self, xi, eta, phi, warm=True):
        if xi == 0.0 and eta == 0.0 and phi == 0.0:
            return 0.0, 0.0, 0.0
        px, py, _, _, _, info = exact.solve_tangential(
            self.inf, self.x, self.y, self.pn, MU, xi, eta, phi,
            p_init=self.p if warm else None)
        if not info["converged"]:
            print(f"  warning: exact solver not converged at ({xi}, {eta}, {phi})")
        if warm:
            self.p = (px, py)
        fx = px.sum() * self.dA
        fy = py.sum() * self.dA
        mz = (self.x[None, :] * py - self.y[:, None] * px).sum() * self.dA
        return fx, fy, mz


def sweep_ellipse(ratio, coef):
    """Exact (two grids) and model results of the three sweeps of one ellipse."""
    a, b = semi_axes(ratio)
    grids = {n: ExactGrid(a, b, n) for n in (N_COARSE, N_FINE)}
    out = {}
    for name, (vals, _, _) in SWEEPS.items():
        ex = {}
        for n, grid in grids.items():
            grid.p = None
            ex[n] = np.array([grid(*creepages(name, v)) for v in vals])
        rich = 2.0 * ex[N_FINE] - ex[N_COARSE]
        mod = {m: np.array([models(a, b, coef, *creepages(name, v))[m] for v in vals])
               for m in MODELS}
        # curves of the models on a fine line
        lo, hi = (0.0, vals[-1]) if name != "spin" else (vals[0], vals[-1])
        line = np.linspace(lo, hi, 161)
        curve = {m: np.array([models(a, b, coef, *creepages(name, v))[m] for v in line])
                 for m in MODELS}
        out[name] = dict(vals=vals, coarse=ex[N_COARSE], fine=ex[N_FINE], rich=rich,
                         models=mod, line=line, curves=curve)
    return a, b, out


def grid_check(a, b, res):
    """Richardson 64/128 at the point of each sweep where F(64) - F(32) is largest."""
    grid = ExactGrid(a, b, N_CHECK)
    rows = []
    for name, r in res.items():
        comps = [0 if SWEEPS[name][2] == "Fx" else 1] + ([2] if name == "spin" else [])
        for k in comps:
            d = np.abs(r["fine"][:, k] - r["coarse"][:, k])
            i = int(np.argmax(d))
            f128 = grid(*creepages(name, r["vals"][i]), warm=False)[k]
            r2 = 2.0 * f128 - r["fine"][i, k]
            scale = MU * N * (C if k == 2 else 1.0)
            rows.append((name, "Mz" if k == 2 else SWEEPS[name][2], r["vals"][i],
                         r["fine"][i, k] / scale, r["rich"][i, k] / scale, f128 / scale,
                         r2 / scale))
    return rows


def table(all_res):
    print("\nLargest difference from exact (Richardson 32/64), in % of mu N "
          "(Mz: of mu N sqrt(ab)), and where")
    head = f"{'a/b':>4} {'sweep':>9}" + "".join(f" | {m:>24}" for m in MODELS)
    print(head)
    print("-" * len(head))
    summary = []
    for ratio, (_, _, res) in all_res.items():
        for name, r in res.items():
            comps = [(SWEEPS[name][2], 0 if SWEEPS[name][2] == "Fx" else 1, 1.0)]
            if name == "spin":
                comps.append(("Mz", 2, C))
            for comp, k, sc in comps:
                line = f"{ratio:4.1f} {name + ' ' + comp:>9}"
                for m in MODELS:
                    d = (r["models"][m][:, k] - r["rich"][:, k]) / (MU * N * sc) * 100.0
                    i = int(np.argmax(np.abs(d)))
                    line += f" | {d[i]:+7.2f} % at {r['vals'][i]:+9.2e}"
                    summary.append((ratio, name, comp, m, d[i], r["vals"][i]))
                print(line)
    return summary


def figure(all_res):
    fig, axes = plt.subplots(len(RATIOS), 4, figsize=(11.0, 8.2), dpi=100,
                             sharex="col", layout="constrained")
    cols = [("xi", 0, 1.0, r"$F_x/\mu N$"), ("eta", 1, 1.0, r"$F_y/\mu N$"),
            ("spin", 1, 1.0, r"$F_y/\mu N$"), ("spin", 2, C, r"$M_z/(\mu N\sqrt{ab})$")]
    for i, (ratio, (a, b, res)) in enumerate(all_res.items()):
        for j, (name, k, sc, ylabel) in enumerate(cols):
            ax = axes[i, j]
            r = res[name]
            s = 1e3
            for m in MODELS:
                ax.plot(r["line"] * s, r["curves"][m][:, k] / (MU * N * sc), lw=1.3,
                        label=m, **STYLE[m])
            ax.plot(r["vals"] * s, r["rich"][:, k] / (MU * N * sc), "k.", ms=5,
                    label="exact (Richardson 32/64)")
            ax.axhline(0.0, color="0.8", lw=0.6, zorder=0)
            ax.grid(alpha=0.3)
            ax.tick_params(labelsize=8)
            ax.set_ylabel(ylabel, fontsize=9)
            if i == 0:
                title = {0: r"pure $\xi$", 1: r"pure $\eta$",
                         2: r"$\eta$ with spin $\varphi$ = %.1f 1/m" % PHI,
                         3: r"spin moment, $\varphi$ = %.1f 1/m" % PHI}[j]
                ax.set_title(title, fontsize=10)
            if i == len(RATIOS) - 1:
                ax.set_xlabel(SWEEPS[name][1] + r"  [$10^{-3}$]", fontsize=9)
            if j == 0:
                ax.text(0.97, 0.95, f"a/b = {ratio:g}\n{a * 1e3:.2f} x {b * 1e3:.2f} mm",
                        transform=ax.transAxes, ha="right", va="top", fontsize=8)
    axes[0, 0].legend(fontsize=7, loc="lower left")
    fig.suptitle(f"Creep forces on the wheel: FASTSIM ({N_FS}x{N_FS}) and Polach against "
                 f"Kalker's exact theory (N = {N / 1e3:g} kN, $\\mu$ = {MU}, "
                 f"$\\sqrt{{ab}}$ = {C * 1e3:g} mm)", fontsize=10)
    fig.savefig(OUT, dpi=100)
    plt.close(fig)
    print(f"\nwrote {OUT} ({OUT.stat().st_size / 1024:.0f} KB)")


def case_8x4(tab):
    """The 8 x 4 mm patch at eta = -6.25e-4, phi = 0.625 1/m."""
    a, b, eta, phi = 4e-3, 2e-3, -6.25e-4, 0.625
    coef = kalker_coeffs(a, b, NU, tab)
    print(f"\n8 x 4 mm patch (a = 4, b = 2 mm), xi = 0, eta = {eta}, phi = {phi} 1/m, "
          f"mu = {MU}, N = {N / 1e3:g} kN (mu N = {MU * N:.0f} N)")
    fy = {}
    for n in (40, 60, 80, 100, 120, 160):
        t = time.perf_counter()
        g = ExactGrid(a, b, n)
        fx_, fy[n], mz = g(0.0, eta, phi, warm=False)
        print(f"  exact {n:3d} x {n:<3d}: Fy = {fy[n]:8.1f} N, Mz = {mz:6.3f} N m "
              f"({time.perf_counter() - t:.1f} s)")
    ns = sorted(fy)
    for n1, n2 in zip(ns[:-1], ns[1:]):
        r = (n2 * fy[n2] - n1 * fy[n1]) / (n2 - n1)
        print(f"  Richardson (first order) {n1:3d}/{n2:<3d}: Fy = {r:8.1f} N")
    print(f"  Richardson (first order)  40/80 : Fy = {2 * fy[80] - fy[40]:8.1f} N")
    print(f"  Richardson (first order)  80/160: Fy = {2 * fy[160] - fy[80]:8.1f} N")
    big = [n for n in ns if n >= 80]
    A = np.column_stack([np.ones(len(big)), 1.0 / np.array(big, float)])
    (finf, slope), *_ = np.linalg.lstsq(A, np.array([fy[n] for n in big]), rcond=None)
    print(f"  fit Fy = F* + c/n over n >= 80: F* = {finf:8.1f} N")
    for eb, name in ((False, "parabolic"), (True, "elliptic")):
        for n in (20, 50):
            f = fastsim(a, b, G, coef[0], coef[1], coef[2], MU, N, 0.0, eta, phi, n, n, eb)
            print(f"  FASTSIM {name:9s} {n:2d} x {n:<2d}: Fy = {f[1]:8.1f} N, Mz = {f[2]:6.3f} N m")
    f = polach(a, b, G, coef[0], coef[1], coef[2], MU, N, 0.0, eta, phi, 1.0, 1.0, 1.0,
               1.0, 0.0, coef[3])
    print(f"  Polach                  : Fy = {f[1]:8.1f} N, Mz = {f[2]:6.3f} N m")


def main():
    t0 = time.perf_counter()
    tab = load_kalker_table(require_c33=True).coef
    all_res = {}
    checks = {}
    for ratio in RATIOS:
        t = time.perf_counter()
        a, b = semi_axes(ratio)
        coef = kalker_coeffs(a, b, NU, tab)
        all_res[ratio] = sweep_ellipse(ratio, coef)
        checks[ratio] = grid_check(a, b, all_res[ratio][2])
        print(f"a/b = {ratio:g}: a = {a * 1e3:.3f} mm, b = {b * 1e3:.3f} mm, "
              f"C11, C22, C23, C33 = {', '.join(f'{c:.3f}' for c in coef)} "
              f"({time.perf_counter() - t:.1f} s)", flush=True)
    print("\nGrid convergence of the exact solver (normalised; at the sweep point where "
          "F(64) - F(32) is largest)")
    print(f"{'a/b':>4} {'sweep':>9} {'at':>9} {'F(64)':>8} {'R(32,64)':>9} {'F(128)':>8} "
          f"{'R(64,128)':>9} {'R diff %':>8}")
    for ratio, rows in checks.items():
        for name, comp, v, f64, r1, f128, r2 in rows:
            print(f"{ratio:4.1f} {name + ' ' + comp:>9} {v:+9.2e} {f64:8.4f} {r1:9.4f} "
                  f"{f128:8.4f} {r2:9.4f} {100 * (r1 - r2):+8.2f}")
    table(all_res)
    figure(all_res)
    case_8x4(tab)
    print(f"\ntotal {time.perf_counter() - t0:.0f} s")


if __name__ == "__main__":
    main()
