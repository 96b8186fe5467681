"""The contact-event test of the implicit solver (:func:`railsim.vehicle.implicit.contact_jump`).

Checked two ways: cases whose answer follows from the definition (a slot swap, a contact split
off at zero load, a point jump, a load step, a loaded contact appearing), and an independent
numpy formulation of the same definition (array-wide, as the solver had it before the kernel)
on random contact states.
"""

import numpy as np
import pytest

from railsim.contact import layout as L
from railsim.vehicle.implicit import contact_jump, remember_contacts

NW = 4
W = 60e3  # static wheel load [N]
TOLS = dict(jump_tol=1e-3, load_tol=np.full(NW, 0.1 * W), appear_tol=np.full(NW, 0.02 * W))


def state(rows):
    """Contacts array with ``rows[(w, s)] = [(y_w, fn), ...]`` active, others inactive."""
    c = np.zeros((NW, 2, L.MAXC, L.NF))
    for (w, s), lst in rows.items():
        for k, (y, f) in enumerate(lst):
            c[w, s, k, L.ACTIVE] = 1.0
            c[w, s, k, L.Y_W] = y
            c[w, s, k, L.FN] = f
    return c


def jumped(before, after):
    states = []
    for c in (after, before):
        act, yw, fn = (np.zeros((NW, 2, L.MAXC), t) for t in (bool, float, float))
        remember_contacts(c, act, yw, fn)
        states += (act, yw, fn)
    return contact_jump(*states, TOLS["jump_tol"], TOLS["load_tol"], TOLS["appear_tol"])


def reference(before, after):
    """The definition in numpy (array-wide)."""
    act0 = before[..., L.ACTIVE] != 0.0
    yw0 = before[..., L.Y_W]
    fn0 = np.where(act0, before[..., L.FN], 0.0)
    act = after[..., L.ACTIVE] != 0.0
    yw = after[..., L.Y_W]
    d = np.abs(yw[..., :, None] - yw0[..., None, :])
    d[~(act[..., :, None] & act0[..., None, :])] = np.inf
    n_new, n_old = act.sum(axis=2), act0.sum(axis=2)
    far = np.where((n_new <= n_old)[..., None], act & (d.min(axis=3) > TOLS["jump_tol"]),
                   act0 & (d.min(axis=2) > TOLS["jump_tol"]))
    if np.any(far & (np.minimum(n_new, n_old) > 0)[..., None]):
        return True
    fn = np.where(act, after[..., L.FN], 0.0)
    lt = TOLS["load_tol"][:, None]
    if np.any(np.abs(fn.sum(axis=2) - fn0.sum(axis=2)) > lt) or np.any(np.abs(fn.max(axis=2) - fn0.max(axis=2)) > lt):
        return True
    changed = n_new != n_old
    small = np.where((n_new > n_old)[..., None], np.where(act, fn, np.inf), np.where(act0, fn0, np.inf)).min(axis=2)
    return bool(np.any(changed & (small > TOLS["appear_tol"][:, None])))


def test_steady_contacts_are_no_event():
    c = state({(0, 0): [(0.0, W)], (0, 1): [(0.001, W)]})
    assert not jumped(c, c)


def test_slot_swap_is_no_event():
    a = state({(1, 0): [(0.000, 0.5 * W), (0.020, 0.5 * W)]})
    b = state({(1, 0): [(0.020, 0.5 * W), (0.000, 0.5 * W)]})
    assert not jumped(a, b)


def test_split_at_zero_load_is_no_event_loaded_appearance_is():
    a = state({(2, 1): [(0.0, W)]})
    b = state({(2, 1): [(0.0, W), (0.004, 0.01 * W)]})
    assert not jumped(a, b) and not jumped(b, a)
    c = state({(2, 1): [(0.0, 0.95 * W), (0.004, 0.05 * W)]})
    assert jumped(a, c) and jumped(c, a)


def test_point_jump_and_load_step_are_events():
    a = state({(3, 0): [(0.0, W)]})
    assert jumped(a, state({(3, 0): [(0.0011, W)]}))
    assert not jumped(a, state({(3, 0): [(0.0009, W)]}))
    assert jumped(a, state({(3, 0): [(0.0, 1.11 * W)]}))
    assert not jumped(a, state({(3, 0): [(0.0, 1.09 * W)]}))


@pytest.mark.parametrize("seed", range(5))
def test_matches_the_array_definition_on_random_states(seed):
    rng = np.random.default_rng(seed)
    n_event = 0
    for _ in range(400):
        before = state({})
        before[..., L.ACTIVE] = rng.random((NW, 2, L.MAXC)) < 0.4
        before[..., L.Y_W] = rng.normal(0.0, 0.01, (NW, 2, L.MAXC))
        before[..., L.FN] = rng.uniform(0.0, W, (NW, 2, L.MAXC))
        after = before.copy()
        # small moves with occasional jumps, load steps, appearing/vanishing slots
        after[..., L.Y_W] += rng.normal(0.0, 2e-4, after.shape[:3]) * (1 + 20 * (rng.random(after.shape[:3]) < 0.01))
        after[..., L.FN] *= 1.0 + rng.normal(0.0, 0.01, after.shape[:3]) * (1 + 30 * (rng.random(after.shape[:3]) < 0.01))
        flip = rng.random(after.shape[:3]) < 0.01
        after[..., L.ACTIVE] = np.where(flip, 1.0 - after[..., L.ACTIVE], after[..., L.ACTIVE])
        after[..., L.FN] = np.where(flip & (rng.random(after.shape[:3]) < 0.5), 1e-3 * W, after[..., L.FN])
        ref = reference(before, after)
        assert jumped(before, after) == ref
        n_event += ref
    assert 40 < n_event < 360  # both outcomes are exercised
