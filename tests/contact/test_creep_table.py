"""The creep table: its interpolator, its builder, and the shipped table against the exact solver."""

import math

import numpy as np
import pytest
from numpy.testing import assert_allclose

from railsim.analysis.creep_table import TableGrid, _Patch, build_table, check_table, default_table_path, load_table
from railsim.contact import creep_table as CT
from railsim.contact.kalker import kalker_coeffs, load_kalker_table

KC = load_kalker_table(require_c33=True).coef


def _linear_table():
    """A table whose values are linear in the inputs: multilinear interpolation is exact there."""
    axes = [np.array([-1.0, 0.0, 0.5, 1.0]), np.linspace(0.0, math.pi, 7), np.array([0.0, 0.3, 1.0]),
            np.array([-1.0, -0.2, 0.0, 0.4, 1.0]), np.array([-0.5, 0.0, 0.5])]
    grids = np.meshgrid(*axes, indexing="ij")
    coef = [(1.0, -2.0, 0.5, 3.0, -1.0), (0.2, 0.1, -0.3, 0.0, 2.0), (-1.0, 0.5, 0.0, 1.5, 0.3)]
    vals = np.stack([sum(c * g for c, g in zip(cs, grids)) + k for k, cs in enumerate(coef)], axis=-1)
    return CT.pack_table(axes, vals, 0.28), axes, coef


def test_pack_unpack_and_multilinear_interpolation_is_exact_on_linear_data():
    tab, axes, coef = _linear_table()
    ax2, vals, nu = CT.unpack_table(tab)
    assert nu == 0.28 and all(np.array_equal(a, b) for a, b in zip(axes, ax2))
    rng = np.random.default_rng(1)
    for _ in range(200):
        u = [rng.uniform(a[0], a[-1]) for a in axes]
        got = CT.table_lookup(tab, *u)
        want = [sum(c * x for c, x in zip(cs, u)) + k for k, cs in enumerate(coef)]
        assert_allclose(got, want, rtol=1e-12, atol=1e-12)
    # clamped outside the range: the end values
    assert_allclose(CT.table_lookup(tab, 5.0, 0.0, 0.0, 0.0, 0.0), CT.table_lookup(tab, 1.0, 0.0, 0.0, 0.0, 0.0))


def test_cubic_axes_reproduce_quadratics_in_their_inner_cells():
    """Along tau and chi the lookup is cubic Hermite with three-point slopes: exact for quadratics away
    from the axis ends (and linear along the other inputs), on non-uniform nodes."""
    assert CT.CUBIC == (False, False, True, True, False)
    axes = [np.array([-1.0, 0.0, 1.0]), np.array([0.0, 1.0, 3.0]), np.array([0.0, 0.1, 0.25, 0.5, 0.6, 1.0]),
            np.array([-1.5, -0.9, -0.2, 0.0, 0.3, 1.1, 1.5]), np.array([-0.5, 0.5])]

    def f(u):
        return np.array([1.0 + 0.3 * u[0] + 2.0 * u[2] ** 2 - u[2] * 0.7 + 0.5 * u[3] ** 2 + u[2] * u[3],
                         -0.2 * u[1] + 3.0 * u[3] ** 2 - u[2] ** 2 + 0.1 * u[4],
                         u[2] * u[3] - 4.0 * u[2] ** 2 + u[4] * u[0]])

    grids = np.meshgrid(*axes, indexing="ij")
    vals = np.moveaxis(f(grids), 0, -1)
    tab = CT.pack_table(axes, vals, 0.28)
    rng = np.random.default_rng(3)
    for _ in range(300):
        u = [rng.uniform(axes[0][0], axes[0][-1]), rng.uniform(axes[1][0], axes[1][-1]),
             rng.uniform(axes[2][1], axes[2][-2]), rng.uniform(axes[3][1], axes[3][-2]),
             rng.uniform(axes[4][0], axes[4][-1])]
        # the data are linear in u0, u1, u4 but the cross term u4*u0 is bilinear: exact for the tensor rule
        assert_allclose(CT.table_lookup(tab, *u), f(u), rtol=1e-12, atol=1e-12)
    # at the nodes: the node values
    assert_allclose(CT.table_lookup(tab, 0.0, 1.0, 0.25, -0.2, 0.5), vals[1, 1, 2, 2, 1], rtol=0, atol=1e-14)
    # a quadratic in tau is not reproduced in the end cells (one-sided slopes): the rule is not exact there
    u = [0.0, 1.0, 0.05, 0.0, 0.5]
    assert abs(CT.table_lookup(tab, *u)[0] - f(u)[0]) > 1e-4


def test_mirror_symmetry_of_the_lookup():
    """(eta, phi, shape) -> (-eta, -phi, -shape) gives (Fx, -Fy, -Mz) (t2 -> -t2)."""
    tab, _, _ = _linear_table()
    a, b, G, mu, N = 5e-3, 4e-3, 8.2e10, 0.3, 1e4
    c11, c22, c23, _ = kalker_coeffs(a, b, 0.28, KC)
    f1 = CT.table_creep(tab, a, b, G, c11, c22, c23, mu, N, 1e-3, 4e-4, 0.3, 0.2)
    f2 = CT.table_creep(tab, a, b, G, c11, c22, c23, mu, N, 1e-3, -4e-4, -0.3, -0.2)
    assert_allclose(f2, [f1[0], -f1[1], -f1[2]], rtol=1e-12)


@pytest.fixture(scope="module")
def small():
    return TableGrid.small(), build_table(TableGrid.small(), workers=1)


def test_builder_puts_each_exact_solution_at_its_node(small):
    """At the nodes the table returns what a fresh exact solve of that node gives."""
    g, (tab, meta) = small
    assert meta["nodes"] == 3 * 5 * 4 * 5 * 3 and meta["unconverged_tasks"] == 0
    axes = g.axes()
    for i0, i1, i2, i3, i4 in [(0, 1, 1, 2, 0), (2, 3, 2, 1, 2), (1, 4, 3, 4, 1), (1, 0, 0, 2, 1)]:
        u = [axes[0][i0], axes[1][i1], axes[2][i2], axes[3][i3], axes[4][i4]]
        p = _Patch(u[0], u[4], g.nx, g.ny, g.nu)
        want, _, _ = p.solve(u[1], u[2], u[3], g.tol)
        assert_allclose(CT.table_lookup(tab, *u), want, atol=2e-4)


def test_a_refined_build_reuses_the_base_tables_nodes():
    """Nodes shared with a base table are copied; the new nodes are solved; the result equals a fresh build."""
    g1 = TableGrid(log_ratio=[0.0, 0.3], psi=[0.0, 1.0], tau=[0.0, 0.3, 1.0], chi=[-0.5, 0.5], shape=[0.0, 0.3],
                   nx=12, ny=12)
    g2 = TableGrid(log_ratio=[0.0, 0.2, 0.3], psi=[0.0, 0.5, 1.0], tau=[0.0, 0.3, 1.0], chi=[-0.5, 0.0, 0.5],
                   shape=[0.0, 0.3], nx=12, ny=12)
    base = build_table(g1)
    tab, meta = build_table(g2, base=base)
    fresh, _ = build_table(g2)
    assert meta["reused_nodes"] == 2 * 2 * 3 * 2 * 2 and meta["nodes"] == 3 * 3 * 3 * 3 * 2
    assert meta["base_build_seconds"] == base[1]["build_seconds"]
    assert_allclose(CT.unpack_table(tab)[1], CT.unpack_table(fresh)[1], rtol=0, atol=1e-12)
    g3 = TableGrid(log_ratio=[0.0, 0.3], psi=[0.0, 1.0], tau=[0.0, 0.3, 1.0], chi=[-0.5, 0.5], shape=[0.0, 0.3],
                   nx=16, ny=16)
    with pytest.raises(ValueError, match="nx"):
        build_table(g3, base=base)


def test_node_limits(small):
    """No creepage: no force; full sliding without spin: |F| = mu N opposite to the slip (xi, eta)."""
    g, (tab, _) = small
    assert_allclose(CT.table_lookup(tab, 0.0, 0.7, 0.0, 0.0, 0.0), 0.0, atol=1e-12)
    p = _Patch(0.0, 0.0, g.nx, g.ny, g.nu)
    for psi in (0.0, 0.7, 2.0):
        (fpar, fperp, m), _, _ = p.solve(psi, 1.0, 0.0, g.tol)
        assert math.hypot(fpar, fperp) == pytest.approx(1.0, abs=3e-3)
        xi, eta, _ = p.creepages(psi, 1.0, 0.0)
        fx = -fpar * math.cos(psi) - fperp * math.sin(psi)
        fy = -fpar * math.sin(psi) + fperp * math.cos(psi)
        cos = -(fx * xi + fy * eta) / (math.hypot(fx, fy) * math.hypot(xi, eta))
        assert cos > math.cos(math.radians(0.5))


@pytest.mark.skipif(not default_table_path().is_file(), reason="no shipped table")
def test_shipped_table_against_the_exact_solver():
    """Issue 9's target: the interpolation error is at most 2 % of mu N at the 95th percentile of
    random points off the grid (the exact solver at the table's own grid as the truth)."""
    tab, meta = load_table(default_table_path())
    assert meta["railsim_version"] and meta["solver"]["nx"] >= 24 and meta["nodes"] > 10000
    r = check_table(tab, points=40, seed=7, nx=meta["solver"]["nx"], ny=meta["solver"]["ny"])
    assert r["force_pct"]["median"] <= 1.5, r["force_pct"]
    assert r["force_pct"]["p95"] <= 2.0, r["force_pct"]
