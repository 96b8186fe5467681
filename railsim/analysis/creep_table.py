"""Build and check the creep table (``railsim table build`` / ``railsim table check``).

Every node of the table (:mod:`railsim.contact.creep_table`) is one steady
rolling problem of Kalker's exact theory (:func:`railsim.contact.exact.solve_tangential`)
on the double-elliptic region with its prescribed pressure. The problem is
non-dimensional once the inputs are fixed (the outputs do not depend on the
size of the patch, on G, mu or N, only on Poisson's ratio), so the nodes are
solved at b = 4 mm, G = 82 GPa, mu = 0.3, N = 10 kN.

The nodes sharing a semi-axes ratio and a shape number share the grid and its
influence numbers; they form one task for the process pool, solved in order
along tau with the previous tractions as the start.
"""

from __future__ import annotations

import json
import math
import multiprocessing
import os
import time
from concurrent.futures import ProcessPoolExecutor, as_completed
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from railsim.contact import creep_table as CT

#: scale of the solved problems (the outputs are independent of it)
_B = 4e-3
_G = 8.2e10
_MU = 0.3
_N = 1e4
#: combined creepage modulus standing for tau = 1 (full sliding)
_BIG = 1e4


@dataclass
class TableGrid:
    """The five axes of a creep table and the exact solver's settings."""

    # ratios: the force changes fastest between a/b = 3 and 10 (check of the first table: 7 % of mu N
    # in the cell 5..10), hence sqrt(15) and sqrt(50) there
    log_ratio: list = field(default_factory=lambda: [math.log10(r) for r in
                                                     (0.1, 0.2, 0.35, 0.5, 0.7, 1.0, 1.4, 2.0, 3.0, math.sqrt(15.0),
                                                      5.0, math.sqrt(50.0), 10.0)])
    psi: list = field(default_factory=lambda: list(np.linspace(0.0, math.pi, 13)))
    tau: list = field(default_factory=lambda: [0.0, 0.04, 0.08, 0.12, 0.17, 0.23, 0.3, 0.4, 0.5, 0.62, 0.75,
                                               0.88, 1.0])
    # spin share: every 15 deg, and every 7.5 deg within 45 deg of pure creepage, where the force turns
    # fastest near saturation (a small spin share rotates it by up to 30 deg over 15 deg of chi)
    chi: list = field(default_factory=lambda: [math.radians(d) for d in
                                               (-90, -75, -60, -45, -37.5, -30, -22.5, -15, -7.5, 0, 7.5, 15, 22.5,
                                                30, 37.5, 45, 60, 75, 90)])
    shape: list = field(default_factory=lambda: [-0.6, -0.3, 0.0, 0.3, 0.6])
    nx: int = 32  #: elements of the exact solver along x
    ny: int = 32  #: and across
    nu: float = 0.28
    tol: float = 1e-6  #: tangential solver tolerance

    def axes(self):
        return [np.asarray(v, dtype=float) for v in (self.log_ratio, self.psi, self.tau, self.chi, self.shape)]

    @classmethod
    def small(cls) -> "TableGrid":
        """A coarse grid for tests (a few hundred nodes)."""
        return cls(log_ratio=[math.log10(0.5), 0.0, math.log10(2.0)], psi=list(np.linspace(0.0, math.pi, 5)),
                   tau=[0.0, 0.2, 0.5, 1.0], chi=list(np.linspace(-0.5 * math.pi, 0.5 * math.pi, 5)),
                   shape=[-0.4, 0.0, 0.4], nx=20, ny=20)


class _Patch:
    """Grid, pressure and influence numbers of one (ratio, shape) pair."""

    def __init__(self, log_ratio, shape, nx, ny, nu):
        from railsim.contact.exact import influence_coefficients
        from railsim.contact.kalker import kalker_coeffs, load_kalker_table

        self.b = _B
        self.a = a = 10.0 ** log_ratio * _B
        bp, bm = _B * (1.0 + shape), _B * (1.0 - shape)
        dx = 2.0 * a / nx
        dy = (bp + bm) / ny
        self.x = x = -a + (np.arange(nx) + 0.5) * dx
        self.y = y = -bm + (np.arange(ny) + 0.5) * dy
        bb = np.where(y >= 0.0, bp, bm)[:, None]
        q = 1.0 - (x[None, :] / a) ** 2 - (y[:, None] / bb) ** 2
        pn = np.sqrt(np.maximum(q, 0.0))
        self.dA = dx * dy
        self.pn = pn * (_N / (pn.sum() * self.dA))  # the discrete pressure carries N exactly
        self.inf = influence_coefficients(nx, ny, dx, dy, _G, nu)
        self.c11, self.c22, self.c23, _ = kalker_coeffs(a, _B, nu, load_kalker_table(require_c33=True).coef)

    def creepages(self, psi, tau, chi):
        r = _BIG if tau >= 1.0 else tau / (1.0 - tau)
        e = r * math.cos(chi)
        c = r * math.sin(chi)
        q = 3.0 * _MU * _N
        s = e * q / (_G * self.a * self.b)
        xi = s * math.cos(psi) / self.c11
        eta = s * math.sin(psi) / self.c22
        phi = c * q / (_G * (self.a * self.b) ** 1.5 * self.c23)
        return xi, eta, phi

    def solve(self, psi, tau, chi, tol, p_init=None):
        """Normalised outputs (f_par, f_perp, m) at one node, and the tractions."""
        from railsim.contact.exact import solve_tangential

        xi, eta, phi = self.creepages(psi, tau, chi)
        px, py, *_, info = solve_tangential(self.inf, self.x, self.y, self.pn, _MU, xi, eta, phi, tol=tol,
                                            maxit=5000, p_init=p_init)
        fx = px.sum() * self.dA
        fy = py.sum() * self.dA
        mz = (self.x[None, :] * py - self.y[:, None] * px).sum() * self.dA
        return CT.normalise(fx, fy, mz, psi, _MU, _N, self.a, self.b), (px, py), info


def _task(args):
    """One (ratio, shape) pair: values of shape (n_psi, n_tau, n_chi, 3).

    ``known`` holds values already solved (from a base table) and NaN where a node is to be solved.
    """
    i0, i4, lr, sh, psi, tau, chi, nx, ny, nu, tol, known = args
    out = known.copy()
    worst = 0
    if not np.isnan(out).any():
        return i0, i4, out, worst
    p = _Patch(lr, sh, nx, ny, nu)
    for j1, ps in enumerate(psi):
        for j3, om in enumerate(chi):
            start = None
            for j2, ta in enumerate(tau):
                if not np.isnan(out[j1, j2, j3, 0]):
                    start = None
                    continue
                v, start, info = p.solve(ps, ta, om, tol, start)
                worst = max(worst, int(not info.get("converged", True)))
                out[j1, j2, j3] = v
    return i0, i4, out, worst


def _reuse(axes, grid: TableGrid, base) -> tuple[np.ndarray, int]:
    """Values of ``base``'s nodes that are nodes of ``axes`` too (NaN elsewhere) and their count.

    A node is reused when each of its five inputs equals one of the base table's axis values to 1e-9
    and the base was solved with the same settings (nx, ny, nu, tol).
    """
    values = np.full(tuple(a.size for a in axes) + (3,), np.nan)
    if base is None:
        return values, 0
    btab, bmeta = base
    bs = bmeta.get("solver", {})
    for key, mine in (("nx", grid.nx), ("ny", grid.ny), ("nu", grid.nu), ("tol", grid.tol)):
        if bs.get(key) is None or not math.isclose(float(bs[key]), float(mine), rel_tol=1e-12):
            raise ValueError(f"base table solved with {key} = {bs.get(key)}, this grid has {mine}: "
                             "its nodes cannot be reused")
    baxes, bvals, _ = CT.unpack_table(btab)
    pos = []
    for a, b in zip(axes, baxes):
        j = np.array([int(np.argmin(np.abs(b - v))) for v in a])
        hit = np.abs(b[j] - a) <= 1e-9
        pos.append((np.flatnonzero(hit), j[hit]))
    mine = np.ix_(*(p[0] for p in pos))
    theirs = np.ix_(*(p[1] for p in pos))
    values[mine] = bvals[theirs]
    return values, int(np.prod([p[0].size for p in pos]))


def build_table(grid: TableGrid | None = None, workers: int = 1, progress=None,
                base: tuple[np.ndarray, dict] | None = None) -> tuple[np.ndarray, dict]:
    """Solve every node of ``grid`` with the exact solver.

    Parameters
    ----------
    grid : TableGrid
        Axes and solver settings (default: the shipped table's).
    workers : int
        Processes (1: in this process).
    progress : callable, optional
        ``progress(done, total)`` after each (ratio, shape) task.
    base : (table, meta), optional
        A table built with the same solver settings: its nodes that are nodes of ``grid`` too are
        copied, not solved again (to refine a table).

    Returns
    -------
    (table, meta) : (ndarray, dict)
        The packed table (:func:`railsim.contact.creep_table.pack_table`) and its metadata
        (grid, solver settings, package version, build time).
    """
    import railsim

    grid = grid or TableGrid()
    axes = grid.axes()
    values, reused = _reuse(axes, grid, base)
    tasks = [(i0, i4, float(lr), float(sh), axes[1], axes[2], axes[3], grid.nx, grid.ny, grid.nu, grid.tol,
              values[i0, :, :, :, i4])
             for i0, lr in enumerate(axes[0]) for i4, sh in enumerate(axes[4])]
    t0 = time.perf_counter()
    unconverged = 0
    if workers <= 1:
        for k, t in enumerate(tasks):
            i0, i4, out, bad = _task(t)
            values[i0, :, :, :, i4] = out
            unconverged += bad
            if progress:
                progress(k + 1, len(tasks))
    else:
        # one BLAS/OpenMP thread per worker: numpy's threads of several processes on a few cores
        # slowed the exact solver down 70 times (measured); fresh (spawned) workers read these
        # variables when they import numpy
        for var in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS", "NUMBA_NUM_THREADS"):
            os.environ.setdefault(var, "1")
        with ProcessPoolExecutor(max_workers=workers, mp_context=multiprocessing.get_context("spawn")) as ex:
            futs = [ex.submit(_task, t) for t in tasks]
            for k, f in enumerate(as_completed(futs)):
                i0, i4, out, bad = f.result()
                values[i0, :, :, :, i4] = out
                unconverged += bad
                if progress:
                    progress(k + 1, len(tasks))
    meta = {"axes": {"log10_ratio": list(map(float, axes[0])), "psi_rad": list(map(float, axes[1])),
                     "tau": list(map(float, axes[2])), "chi_rad": list(map(float, axes[3])),
                     "shape": list(map(float, axes[4]))},
            "solver": {"model": "railsim.contact.exact (Kalker's exact theory, steady rolling)", "nx": grid.nx,
                       "ny": grid.ny, "tol": grid.tol, "nu": grid.nu, "region": "double-elliptic, prescribed "
                       "pressure p0 sqrt(1 - x^2/a^2 - y^2/b_pm^2)"},
            "nodes": int(values.size // 3), "unconverged_tasks": unconverged,
            "build_seconds": time.perf_counter() - t0, "workers": workers,
            "reused_nodes": reused,
            "base_build_seconds": float(base[1].get("build_seconds", 0.0)
                                        + base[1].get("base_build_seconds", 0.0)) if base else 0.0,
            "railsim_version": getattr(railsim, "__version__", "unknown"),
            "built": time.strftime("%Y-%m-%dT%H:%M:%SZ", time.gmtime())}
    return CT.pack_table(axes, values, grid.nu), meta


def save_table(path: Path, table: np.ndarray, meta: dict) -> None:
    """Write a table file (.npz: the packed table and its metadata as JSON)."""
    path = Path(path)
    tmp = path.with_name(path.name + ".part.npz")
    np.savez_compressed(tmp, table=table, meta=np.array(json.dumps(meta)))
    tmp.replace(path)


def load_table(path: Path) -> tuple[np.ndarray, dict]:
    """Read a table file; returns (packed table, metadata)."""
    with np.load(Path(path), allow_pickle=False) as z:
        tab = np.ascontiguousarray(z["table"], dtype=np.float64)
        meta = json.loads(str(z["meta"]))
    if tab.size < CT.HEAD or int(tab[0]) != CT.NDIM:
        raise ValueError(f"{path}: not a railsim creep table")
    return tab, meta


def default_table_path() -> Path:
    """The table shipped with the package."""
    return Path(__file__).resolve().parents[1] / "contact" / "data" / "creep_table.npz"


def check_table(table: np.ndarray, points: int = 200, seed: int = 0, nx: int | None = None,
                ny: int | None = None, tol: float = 1e-6) -> dict:
    """Interpolation error of a table against the exact solver at random points off the grid.

    The points are uniform in each input over the table's range. The error of a point is
    |F_table - F_exact| / (mu N) for the tangential force vector, and
    |Mz_table - Mz_exact| / (mu N sqrt(a b)) for the spin moment.

    Returns
    -------
    dict
        ``force_pct`` and ``moment_pct``: median, p95 and max in % of mu N; the points.
    """
    axes, _, nu = CT.unpack_table(table)
    rng = np.random.default_rng(seed)
    lo = [a[0] for a in axes]
    hi = [a[-1] for a in axes]
    nx = nx or 32
    ny = ny or 32
    ef, em, rows = [], [], []
    for _ in range(points):
        u = [rng.uniform(lo[k], hi[k]) for k in range(CT.NDIM)]
        p = _Patch(u[0], u[4], nx, ny, nu)
        (fpar, fperp, m), _, _ = p.solve(u[1], u[2], u[3], tol)
        tp, tq, tm = CT.table_lookup(table, *u)
        ef.append(100.0 * math.hypot(tp - fpar, tq - fperp))
        em.append(100.0 * abs(tm - m))
        rows.append(u + [fpar, fperp, m, tp, tq, tm])
    ef, em = np.array(ef), np.array(em)

    def stats(e):
        return {"median": float(np.median(e)), "p95": float(np.percentile(e, 95)), "max": float(e.max())}

    return {"points": points, "seed": seed, "force_pct": stats(ef), "moment_pct": stats(em), "rows": rows}
