"""Continuity of the normal force through a split of one wheel's overlap region (S1002 on 60E1, 1:40).

A wheelset is swept laterally in steps of 5 um over 1 mm at a fixed height and roll (a rest pose
lowered by a fixed amount) through a pose where one wheel's overlap splits. The quantity compared is
the wheel's total normal force vector F = sum over slots of FN n (track y, z). Its step-to-step change
dF_i = F_{i+1} - F_i varies smoothly along a sweep, so a jump of size s at step i shows as
J_i = |dF_i - (dF_{i-1} + dF_{i+1}) / 2| ~ s, while a smooth variation gives J_i ~ h^2 |F''| << |dF|.
Criterion: a model is continuous when J stays below half the median step |dF| over the whole sweep.
Truth: a continuous model has J bounded by the smooth variation at every step; the jumps of
Kik-Piotrowski at the same poses (each patch solved on its own) show the measure detects a jump.

Three splits (measured with 20 strips, 41 region samples, eps 0.55):

1. Tread, 50 um below the centred rest, y = -0.3..0.7 mm: the wide conformal tread overlap develops
   a second minimum on its flank at y = 0.080 mm (split) and loses it at 0.325 mm (merge).
   Hertz jumped by J = 78 and 231 median steps (+47 %, -66 % of the force) while each of its
   contacts kept its whole penetration; since a merging contact hands its approach over
   (railsim.contact.search.shared_overlap) it is continuous at the split (J = 0.48) and has a
   kink at the merge (J = 1.44, +1.4 %; J halves with the step). The curved patch stays
   continuous (max J = 0.25 median steps; +0.39 % and +0.49 % across the events, like the
   neighbouring steps), since Sun's strip forces of both patches are solved together (eq. 8 over
   all strips of the wheel). Kik-Piotrowski JUMPS: +26.8 % at the split (J = 45 median steps) and
   -13.1 % at the merge (J = 38): each patch is matched to the displacement at its own deepest
   point without the other patch's pressure, so two patches carry more than the one they were.
2. Flange root on the flank, 200 um below the rest at y = 4.5 mm, y = 3.9..4.9 mm: the flange-root
   minimum emerges inside the joint overlap at y = 4.310 mm. Hertz jumped there (J = 11 median
   steps, +12 %) and is now continuous (max J = 0.46); the curved patch is continuous (max J =
   0.23); Kik-Piotrowski is continuous at the split
   (J = 0.01: the new region's reference depth is its neighbour's, so its overlap is below the
   threshold (1 - eps) d_ref), but its second patch appears at y = 4.41 mm with a square-root onset
   (N ~ sqrt(y - y0): a finite displacement on a vanishing patch; J = 1.4 median steps there).
3. Flange root as a separate contact, 80 um below the rest at y = 4.8 mm, y = 4.3..5.3 mm: the
   flange-root contact appears by itself at y = 4.650 mm and its overlap joins the tread's at 4.725 mm
   (the ridge between them sinks below zero). All models are continuous there (J <= 0.13).

KPEC behaves as Kik-Piotrowski: it jumps at the tread split and merge (J = 55 median steps), has the
square-root onset on the flank (J = 2.9) and is continuous where the flange root joins. Before its
factors were weighted and smoothed along the region (railsim.contact.kik_piotrowski._kpec_factors)
its threshold stepped with the arcs of the profiles and the force jumped by about 100 kN in one 5 um
step on the flank sweep; the flank assertion below guards that.
"""

import numpy as np
import pytest

from railsim.contact import layout as L
from railsim.contact.geometry import WheelsetGeometry
from railsim.contact.models import Material
from railsim.contact.registry import model_params

MAT = Material(E=210e9, nu=0.28)
MODELS = ("hertz", "kik_piotrowski", "kpec", "curved_patch")
SWEEPS = {  # rest pose at y_ref lowered by dz, lateral sweep y0..y1 [m]
    "tread": (0.0, 5e-5, -0.3e-3, 0.7e-3),
    "flank": (4.5e-3, 2e-4, 3.9e-3, 4.9e-3),
    "join": (4.8e-3, 8e-5, 4.3e-3, 5.3e-3),
}
STEP = 5e-6


@pytest.fixture(scope="module")
def geo():
    return WheelsetGeometry("S1002", "60E1")


_CACHE = {}


def sweep(geo, name):
    """Force vectors of the left wheel along the sweep, the slot count and the split events."""
    if name in _CACHE:
        return _CACHE[name]
    y_ref, dz, y0, y1 = SWEEPS[name]
    z, roll, _ = geo.rest(y_ref)
    ys = y0 + STEP * np.arange(int(round((y1 - y0) / STEP)) + 1)
    mps = {m: model_params(MAT, 0.3, m, "kalker_linear",
                           normal_options=None if m == "hertz" else {"restitution": 1.0}) for m in MODELS}
    F = {m: np.zeros((len(ys), 2)) for m in MODELS}
    nact = np.zeros(len(ys), int)
    joined = np.zeros(len(ys), bool)
    for i, y in enumerate(ys):
        for m in MODELS:
            o, reg, _, st = geo.evaluate(y, z - dz, roll, 0.0, mp=mps[m])
            assert (st & L.ST_EDGE) == 0
            a = o[0, :, L.ACTIVE] > 0
            F[m][i] = [(o[0, a, L.FN] * o[0, a, L.NY]).sum(), (o[0, a, L.FN] * o[0, a, L.NZ]).sum()]
        nact[i] = a.sum()
        H = reg[0, :, 0]
        joined[i] = any(min(H[c, L.RH_RIDGE_LO], H[c, L.RH_RIDGE_HI]) < 0 for c in range(L.MAXC) if H[c, L.RH_N] > 0)
    events = sorted(set(np.nonzero(np.diff(nact))[0]) | set(np.nonzero(np.diff(joined.astype(int)))[0]))
    _CACHE[name] = ys, F, nact, joined, events
    return _CACHE[name]


def jumps(F):
    """J_i (module docstring) for every step i (0 at the ends) and the median step |dF|."""
    d = np.diff(F, axis=0)
    J = np.zeros(len(d))
    J[1:-1] = np.linalg.norm(d[1:-1] - 0.5 * (d[:-2] + d[2:]), axis=1)
    return J, np.median(np.linalg.norm(d, axis=1))


def at_event(J, i):
    return J[max(i - 1, 1):i + 2].max()


def change(F, i):
    """Relative change of |F| across step i."""
    return np.linalg.norm(F[i + 1]) / np.linalg.norm(F[i]) - 1.0


def test_tread_split_and_merge(geo):
    ys, F, nact, joined, ev = sweep(geo, "tread")
    assert len(ev) == 2
    i_split, i_merge = ev
    assert (nact[i_split], nact[i_split + 1], joined[i_split + 1]) == (1, 2, True)  # new minimum on the flank
    assert (nact[i_merge], nact[i_merge + 1]) == (2, 1)
    assert 0.05e-3 < ys[i_split] < 0.1e-3 and 0.3e-3 < ys[i_merge] < 0.35e-3
    # the curved patch is continuous along the whole sweep
    J, med = jumps(F["curved_patch"])
    assert J.max() < 0.5 * med
    # the Hertz point model: the new contact starts at zero load, and the merging one hands its
    # approach over before it goes (railsim.contact.search.shared_overlap); what is left at the
    # merge is a kink, not a jump: its J falls with the step (test_hertz_merge_is_a_kink)
    J, med = jumps(F["hertz"])
    assert at_event(J, i_split) < 0.5 * med and at_event(J, i_merge) < 2 * med
    assert abs(change(F["hertz"], i_split)) < 0.02 and abs(change(F["hertz"], i_merge)) < 0.02
    # Kik-Piotrowski jumps: up at the split (two independent patches), down at the merge
    J, med = jumps(F["kik_piotrowski"])
    assert at_event(J, i_split) > 20 * med and at_event(J, i_merge) > 20 * med
    assert change(F["kik_piotrowski"], i_split) > 0.15
    assert change(F["kik_piotrowski"], i_merge) < -0.05


def test_flange_root_emerging_on_the_flank(geo):
    ys, F, nact, joined, ev = sweep(geo, "flank")
    assert len(ev) == 1
    i = ev[0]
    assert (nact[i], nact[i + 1], joined[i + 1]) == (1, 2, True)
    J, med = jumps(F["curved_patch"])
    assert J.max() < 0.5 * med
    J, med = jumps(F["hertz"])
    assert J.max() < 0.5 * med
    # Kik-Piotrowski: continuous at the split itself (reference depth of the deeper neighbour); its
    # second patch appears later with a steep (square-root) onset, not asserted
    J, med = jumps(F["kik_piotrowski"])
    assert at_event(J, i) < 0.5 * med
    # KPEC: no step larger than the onset of its second patch (a few median steps)
    J, med = jumps(F["kpec"])
    assert J.max() < 5 * med


def test_flange_root_separate_then_joined(geo):
    ys, F, nact, joined, ev = sweep(geo, "join")
    assert len(ev) == 2
    i_new, i_join = ev
    assert (nact[i_new], nact[i_new + 1]) == (1, 2) and not joined[i_new + 1]
    assert (nact[i_join + 1], joined[i_join], joined[i_join + 1]) == (2, False, True)
    for m in MODELS:
        J, med = jumps(F[m])
        assert J.max() < 0.5 * med, m


def test_hertz_merge_is_a_kink(geo):
    """Where the tread's second contact merges, the Hertz force has a kink, no jump: J (a second
    difference) scales with the step at a kink (halves with it) and with its square where the
    force is smooth, while J of a jump of size s stays s (ratio 1); the same holds for the
    largest step |dF| itself. Halving the step must at least nearly halve both (ratio below
    0.65). The fade is steep, not sudden: its largest step is about 3 times the sweep's
    median step at 5 um."""
    ys, F, nact, joined, ev = sweep(geo, "tread")
    i_merge = ev[1]
    y_ref, dz, _, _ = SWEEPS["tread"]
    z, roll, _ = geo.rest(y_ref)
    mp = model_params(MAT, 0.3, "hertz", "kalker_linear")
    Jm, dm = [], []
    for h in (STEP, STEP / 2):
        yy = ys[i_merge] + h * np.arange(-8, 10)
        Fh = np.zeros((len(yy), 2))
        n = np.zeros(len(yy), int)
        for i, y in enumerate(yy):
            o, _, _, _ = geo.evaluate(y, z - dz, roll, 0.0, mp=mp)
            a = o[0, :, L.ACTIVE] > 0
            n[i] = a.sum()
            Fh[i] = [(o[0, a, L.FN] * o[0, a, L.NY]).sum(), (o[0, a, L.FN] * o[0, a, L.NZ]).sum()]
        assert n[0] == 2 and n[-1] == 1  # the merge is inside the window
        J, _ = jumps(Fh)
        Jm.append(J.max())
        dm.append(np.linalg.norm(np.diff(Fh, axis=0), axis=1).max())
    assert Jm[1] / Jm[0] < 0.65 and dm[1] / dm[0] < 0.65, (Jm, dm)
