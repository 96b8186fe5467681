"""Implicit integration of the vehicle at low speed: the contact Jacobian and the event-switching solver.

Why
    Creep forces act on every wheelset like viscous dampers of coefficient ~ f/V
    (Kalker: f11 = G a b C11 per wheel). At 10 km/h the wheelset spin mode decays at
    lambda = 2 f11 r0^2 / (V I_y) ~ 1.5e4 1/s and the lateral, longitudinal and yaw
    modes at ~4e3 1/s; an explicit integrator is stable only for h lambda below about
    2.8 (RK44), i.e. steps of about 0.1 ms (:meth:`VehicleModel.creep_stiffness_step`),
    although the motion the run is about (curving: lateral displacement, angle of attack)
    changes over tenths of a second. These modes are overdamped: an A-stable implicit
    integrator follows their slow manifold at any step. Exudyn's Lie-group generalized-alpha
    method (Arnold & Bruls, Multibody Syst. Dyn. 18 (2007) 185-202; Bruls & Cardona, J.
    Comput. Nonlinear Dyn. 5 (2010) 031002) is used with its modified Newton iteration; its
    Newton matrix needs the derivative of the wheel-rail forces: :class:`ContactJacobian`.

Contact events
    The contact forces are smooth between *contact events* and jump at them: two contacts of
    a wheel merging into one, a contact point jumping across the profile (S1002 on 60E1: a
    wheel load drops by ~38 kN within 1e-7 m of lateral shift when a two-point contact
    merges: Kik-Piotrowski; Hertz did before :func:`railsim.contact.search.shared_overlap`).
    Across such a jump an implicit step may not exist at all: the Newton iterates straddle it
    and alternate between its two sides (measured: a residual of 1.4e5 N that no step size,
    down to 1e-8 s, reduces; Exudyn's generalized-alpha alone stops there). Where a
    step does exist, a 1 ms step misplaces the kick the jump gives the wheelset (the wheel
    settles by tens of um through the ~200 Hz wheel-rail vertical mode within ~15 ms, and the
    lateral force follows): a variant with one Newton iteration per step left the leading
    wheelset more than 50 % off in lateral displacement two seconds after such an event.
    :class:`EventSwitchingSolver` therefore integrates the smooth stretches with
    generalized-alpha at ``implicit_step`` and hands every event to the reference method,
    RK44 at its stable step, for ``event_window`` seconds, rolling back the implicit step in
    which the event was found (or in which Newton failed); then generalized-alpha resumes,
    with initial accelerations from the equations of motion. An event is recognised at the end
    of a step (:meth:`EventSwitchingSolver.contact_event`): a contact point moved by more than
    1 mm along the wheel profile, a wheel's total or largest contact load changed by more than
    10 % of the static wheel load, or a contact carrying more than 2 % of it appeared or vanished.

The answer
    On the whole seed-001 track at 10 km/h the lateral displacement and angle of attack of all
    four wheelsets stay within 0.07 % (R = 450 m: 0.041 % and 0.023 %; R = 100 m: 0.068 % and
    0.008 %) of their largest value in the RK44 run at every output sample, with 7.3 and 4.5 times
    less wall time (``benchmarks/bench_low_speed.py``; tested in ``tests/vehicle/test_low_speed.py``).
    Over the first 16 m the deviations (largest on the trailing bogie's sub-micron motion) are
    those between RK44 at its step and at half of it (0.6 %, 0.4 %), and they shrink with
    ``implicit_step``. At 60 km/h the method gains nothing (more events per second; angle of
    attack 1.8 % off): ``solver.method: auto`` keeps RK44 there.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from railsim.contact import layout as L
from railsim.vehicle import coupling as C

#: finite-difference steps: displacement [m], rotation [rad], velocity [m/s], angular velocity [rad/s]
FD_POS = 1e-7
FD_ROT = 1e-7
FD_VEL = 1e-5
FD_OMG = 1e-5
#: ``solver.method: auto`` integrates implicitly when RK44 would need steps below this [s].
#: Measured with ``benchmarks/bench_low_speed.py`` on the whole seed-001 track at 10 km/h with
#: d0 = 660 mm (RK44 step 0.262 ms): the implicit method took 1/1.85 (R = 450 m) and 1/3.22
#: (R = 100 m) of RK44's wall time, within 0.77 % and 0.05 %; at 60 km/h (0.5 ms) it gains nothing.
AUTO_IMPLICIT_BELOW = 3e-4


class ContactJacobian:
    """Finite-difference Jacobian of the vehicle kernel, block-diagonal over the wheelsets.

    The ``jacobianUserFunction`` of the vehicle's ``ObjectGenericODE2``:

    * The force of wheelset ``w`` depends only on the coordinates and velocities of
      wheelset ``w``. The nonlinear suspension elements and the speed holder couple other
      bodies; they are soft and are left out (the Jacobian sets the Newton convergence
      rate, never the converged answer). So one perturbation of coordinate ``j`` of *all*
      wheelsets at once gives column ``j`` of every wheelset's 6x6 block: 12 directions
      (6 coordinates, 6 velocities) for any number of wheelsets, differenced on both sides
      (25 kernel calls).
    * A difference straddling a contact jump gives a derivative of ~1e11 N/m and stalls
      Newton (with Exudyn's own numerical Jacobian, perturbations ~1e-9, ~85 kernel calls each,
      the seed-001 run at 10 km/h stopped at its first contact event, t = 3.7 s). When the
      two one-sided differences of a column disagree (by more than a quarter of the larger),
      the one of smaller norm, the smooth side, is used.
    * It is evaluated on private copies of the kernel's buffers: the results the run logs
      (contacts, wheelset states) are never those of a perturbed state.

    Exudyn calls it whenever its modified Newton method asks for a new Jacobian (kept over
    many steps, renewed when the iteration contracts poorly), with the factors ``f_ODE2``
    and ``f_ODE2_t`` of the integration formula; it returns
    ``f_ODE2 dLHS/dq + f_ODE2_t dLHS/dq_t`` with ``LHS = -f`` (the forces are on the
    right-hand side); Exudyn adds the mass matrix and the other objects' Jacobians.
    Coordinates as Exudyn hands them over (rotation-vector nodes: displacement and rotation
    vector; velocity and body-frame angular velocity).
    """

    def __init__(self, model):
        self.model = model
        self.n = 6 * model.n_nodes
        self.ws_index = np.array([b.index for b in model.bodies if b.is_wheelset], np.int64)
        self.args = model.kernel_args(private=True)
        self._vbuf = self.args[6]
        self._f = self.args[-1]
        #: -df/dq and -df/dq_t (n x n; only the wheelset blocks are filled)
        self.K = np.zeros((self.n, self.n))
        self.D = np.zeros((self.n, self.n))
        self.evaluations = 0
        self.kernel_calls = 0
        #: block columns where a contact jump lay inside the stencil (one-sided difference used)
        self.one_sided = 0
        self._out = np.zeros((self.n, self.n))

    def _forces(self, q, qt):
        C.vehicle_forces(q, qt, *self.args)
        self.kernel_calls += 1
        return self._f.copy()

    def compute(self, q, qt):
        """Fill :attr:`K` and :attr:`D` at the state ``q, qt`` (stacked generic-object coordinates)."""
        q = np.asarray(q, np.float64)
        qt = np.asarray(qt, np.float64)
        self._vbuf[:] = self.model.vbuf  # the track projection starts from the model's stations
        f0 = self._forces(q, qt)
        rows = [slice(6 * i, 6 * i + 6) for i in self.ws_index]
        for level, (target, steps) in enumerate(((self.K, (FD_POS,) * 3 + (FD_ROT,) * 3),
                                                 (self.D, (FD_VEL,) * 3 + (FD_OMG,) * 3))):
            for j in range(6):
                h = steps[j]
                cols = 6 * self.ws_index + j
                fs = []
                for sign in (1.0, -1.0):
                    x = (q if level == 0 else qt).copy()
                    x[cols] += sign * h
                    fs.append(self._forces(x, qt) if level == 0 else self._forces(q, x))
                for r, c in zip(rows, cols):
                    dp = (fs[0][r] - f0[r]) / h
                    dm = (f0[r] - fs[1][r]) / h
                    npl, nmi = np.linalg.norm(dp), np.linalg.norm(dm)
                    if np.linalg.norm(dp - dm) <= 0.25 * max(npl, nmi) + 1e-9:
                        d = 0.5 * (dp + dm)
                    else:  # a jump inside the stencil: the smooth side
                        d = dp if npl < nmi else dm
                        self.one_sided += 1
                    target[r, c] = -d
        self.evaluations += 1

    def user_function(self, mbs, t, itemNumber, q, q_t, fODE2, fODE2_t):
        """Exudyn ``jacobianUserFunction`` of the vehicle's ``ObjectGenericODE2``."""
        self.compute(np.fromiter(q, np.float64, self.n), np.fromiter(q_t, np.float64, self.n))
        np.multiply(self.K, fODE2, out=self._out)
        self._out += fODE2_t * self.D
        return self._out


class EventSwitchingSolver:
    """Generalized-alpha between contact events, RK44 across them (see the module doc).

    Parameters
    ----------
    model : railsim.vehicle.model.VehicleModel
    h_implicit, h_explicit : float
        Steps of the generalized-alpha and the RK44 phases [s].
    window : float
        Length of an RK44 phase after an event [s].
    settings : callable(exudyn.SimulationSettings)
        Applies the run's common settings (output files off, ...) to a fresh settings object.
    spectral_radius : float
        Generalized-alpha rho_inf (numerical damping of the unresolved modes).
    newton_absolute, newton_relative : float
        Newton converged when the residual force norm is below ``newton_absolute`` [N] or
        below ``newton_relative`` times the step's initial residual. 10 N of residual change a
        wheelset's velocity by gamma h 10 N / 1813 kg ~ 3e-6 m/s in a 1 ms step: a creepage of
        1e-6 at 10 km/h, two decades below the creepages of curving; Exudyn's Newton needs
        about 2.2 iterations per step then (0.01 N: 3-4).
    jump_tol : float
        A contact point moving along the wheel profile by more than this in one step is an event [m].
    load_jump : float
        A wheel's total or largest contact normal force changing by more than this fraction of
        the static wheel load in one step is an event.
    appear_load : float
        So is a contact appearing or vanishing with more than this fraction of it.
    max_iterations : int
        Newton iterations before a step counts as failed (and is handed to RK44).

    After :meth:`run`, :attr:`stats` counts steps, Newton iterations, Jacobians, events
    and the time integrated with RK44; :attr:`log` lists ``(t, "event" | "newton")`` for
    every hand-over.
    """

    def __init__(self, model, h_implicit, h_explicit, window, settings, spectral_radius=0.8,
                 newton_absolute=10.0, newton_relative=1e-3, jump_tol=1e-3, load_jump=0.1,
                 appear_load=0.02, max_iterations=12):
        import exudyn as exu

        self.exu = exu
        self.model = model
        self.h_implicit = float(h_implicit)
        self.h_explicit = float(h_explicit)
        self.window = float(window)
        self.settings = settings
        self.spectral_radius = float(spectral_radius)
        self.newton_absolute = float(newton_absolute)
        self.newton_relative = float(newton_relative)
        self.jump_tol = float(jump_tol)
        self.max_iterations = int(max_iterations)
        wl = np.array([model.static_wheel_load[n] for n in model.wheelset_names])
        self.load_tol = load_jump * wl
        self.appear_tol = appear_load * wl
        self.jacobian = model.enable_contact_jacobian()
        n2 = len(model.mbs.systemData.GetODE2Coordinates())
        self._q = np.zeros(n2)
        self._v = np.zeros(n2)
        self._t = 0.0
        shape = model.contacts.shape[:3]
        self._act = np.zeros(shape, bool)
        self._yw = np.zeros(shape)
        self._fn = np.zeros(shape)
        self._act1, self._yw1, self._fn1 = np.zeros(shape, bool), np.zeros(shape), np.zeros(shape)  # the state now
        # compile (or load from the cache) the event kernels now: the run's clock and its stall
        # guard start with the integration, when every kernel is compiled
        self._remember_contacts()
        self.contact_event()
        self.stats = {"implicit_steps": 0, "explicit_steps": 0, "newton_iterations": 0, "jacobians": 0,
                      "contact_events": 0, "newton_failures": 0, "explicit_time": 0.0}
        self.log = []
        self.user_stopped = False

    # -- contact events -----------------------------------------------------------------------
    def _remember_contacts(self):
        remember_contacts(self.model.contacts, self._act, self._yw, self._fn)

    def contact_event(self):
        """Have the contacts (of the kernel's last call) jumped since they were remembered?

        An event: a contact point jumping along the wheel profile by more than ``jump_tol`` (a
        contact of the wheel's state with fewer contacts that has none of the other state
        within ``jump_tol``: contacts are matched by position, not by slot, so two contacts
        that trade slots when they pass each other in depth are no event); a wheel's total
        normal force or its largest contact force changing by more than ``load_jump`` of the
        static wheel load (two contacts merging, a loaded contact vanishing); a contact
        carrying more than ``appear_load`` of it appearing or vanishing. A contact appearing or
        vanishing at zero load is no event: its force is continuous (Hertz: delta^1.5; a
        contact that splits off a shared overlap, :func:`railsim.contact.search.shared_overlap`),
        which the implicit integrator handles. The test runs once per implicit step
        (:func:`contact_jump`).
        """
        remember_contacts(self.model.contacts, self._act1, self._yw1, self._fn1)
        return contact_jump(self._act1, self._yw1, self._fn1, self._act, self._yw, self._fn, self.jump_tol,
                            self.load_tol, self.appear_tol)

    # -- Exudyn settings and states --------------------------------------------------------------
    def _settings(self, method, t0, t1, h):
        exu = self.exu
        ss = exu.SimulationSettings()
        self.settings(ss)
        ti = ss.timeIntegration
        ti.startTime = t0
        ti.endTime = t1
        ti.numberOfSteps = max(1, int(np.ceil((t1 - t0) / h - 1e-9)))
        ti.verboseMode = 0
        ti.solverType = method
        if method == exu.DynamicSolverType.GeneralizedAlpha:
            ga = ti.generalizedAlpha
            ga.spectralRadius = self.spectral_radius
            ga.computeInitialAccelerations = True  # consistent restart after an RK44 phase
            nw = ti.newton
            nw.useModifiedNewton = True
            nw.absoluteTolerance = self.newton_absolute
            nw.relativeTolerance = self.newton_relative
            nw.maxIterations = self.max_iterations
            ti.adaptiveStep = False  # a step Newton cannot solve goes to RK44, not to ever smaller steps
        else:
            ti.explicit.computeEndOfStepAccelerations = False
        return ss

    def _initial_state(self):
        sd = self.model.mbs.systemData
        ini = self.exu.ConfigurationType.Initial
        return np.asarray(sd.GetODE2Coordinates(ini)), np.asarray(sd.GetODE2Coordinates_t(ini))

    def _save_current(self, t):
        sd = self.model.mbs.systemData
        cur = self.exu.ConfigurationType.Current
        self._q[:] = sd.GetODE2Coordinates(cur)
        self._v[:] = sd.GetODE2Coordinates_t(cur)
        self._t = t

    def _restore_saved(self):
        sd = self.model.mbs.systemData
        ini = self.exu.ConfigurationType.Initial
        sd.SetODE2Coordinates(self._q.tolist(), ini)
        sd.SetODE2Coordinates_t(self._v.tolist(), ini)
        return self._t

    def _current_to_initial(self):
        sd = self.model.mbs.systemData
        sd.SetSystemState(systemStateList=sd.GetSystemState(), configuration=self.exu.ConfigurationType.Initial)

    # -- the integration ---------------------------------------------------------------------------
    def run(self, t_end, post_step):
        """Integrate from the model's initial state to ``t_end``.

        ``post_step(mbs, t)`` is the run's post-step function (output, stop checks); it sees
        only accepted steps, in order, and returning False ends the run. Raises RuntimeError
        if an RK44 phase fails.
        """
        exu = self.exu
        mbs = self.model.mbs
        idx = self.model._coord_index()
        mode = {"implicit": True, "event": False}

        def step(mbs_, t):
            if mode["implicit"]:
                # the kernel's last call was the converged Newton iterate: the state of this step
                if self.contact_event():
                    mode["event"] = True
                    return False  # rolled back: the run never sees this step
                self._remember_contacts()
            if not post_step(mbs_, t):
                self.user_stopped = True
                return False
            if mode["implicit"]:
                self._save_current(t)
            return True

        mbs.SetPostStepUserFunction(step)
        t = 0.0
        implicit = True
        while t < t_end - 1e-12 and not self.user_stopped:
            if implicit:
                mode["implicit"], mode["event"] = True, False
                q, v = self._initial_state()
                self.model.evaluate(q[idx], v[idx])
                self._remember_contacts()
                self._q[:], self._v[:], self._t = q, v, t
                solver = exu.MainSolverImplicitSecondOrder()
                ok = solver.SolveSystem(mbs, self._settings(exu.DynamicSolverType.GeneralizedAlpha, t, t_end,
                                                            self.h_implicit))
                it = solver.it
                self.stats["implicit_steps"] += max(0, int(it.currentStepIndex) - 1)
                self.stats["newton_iterations"] += int(it.newtonStepsCount)
                self.stats["jacobians"] += int(it.newtonJacobiCount)
                if self.user_stopped:
                    break
                if mode["event"] or not ok:
                    kind = "event" if mode["event"] else "newton"
                    self.stats["contact_events" if mode["event"] else "newton_failures"] += 1
                    t = self._restore_saved()
                    self.log.append((t, kind))
                    implicit = False
                else:
                    t = t_end
            else:
                mode["implicit"] = False
                t1 = min(t + self.window, t_end)
                solver = exu.MainSolverExplicit()
                ok = solver.SolveSystem(mbs, self._settings(exu.DynamicSolverType.RK44, t, t1, self.h_explicit))
                self.stats["explicit_steps"] += max(0, int(solver.it.currentStepIndex) - 1)
                self.stats["explicit_time"] += t1 - t
                if self.user_stopped:
                    break
                if not ok:
                    raise RuntimeError(f"RK44 failed at t = {solver.it.currentTime:.6f} s after a contact event")
                self._current_to_initial()
                t = t1
                implicit = True
        return self.stats


@njit(cache=True)
def remember_contacts(contacts, act, yw, fn):
    """Copy the contacts' activity, wheel-profile abscissa y_w [m] and normal force [N].

    ``contacts`` (n_wheelsets, 2, MAXC, NF) in :mod:`railsim.contact.layout`; ``act``,
    ``yw``, ``fn`` (n_wheelsets, 2, MAXC), written (the force of an inactive slot as 0).
    """
    for w in range(contacts.shape[0]):
        for s in range(2):
            for k in range(contacts.shape[2]):
                a = contacts[w, s, k, L.ACTIVE] != 0.0
                act[w, s, k] = a
                yw[w, s, k] = contacts[w, s, k, L.Y_W]
                fn[w, s, k] = contacts[w, s, k, L.FN] if a else 0.0


@njit(cache=True)
def _sum_max(fn, w, s):
    """Total and largest contact load of wheel (w, s) [N] (inactive slots hold 0; NaN if any is)."""
    tot = 0.0
    big = -math.inf
    for k in range(fn.shape[2]):
        f = fn[w, s, k]
        if f != f:
            return math.nan, math.nan
        tot += f
        big = max(big, f)
    return tot, big


@njit(cache=True)
def _nearest(y, act, yw, w, s):
    """Distance from y to the nearest active contact of wheel (w, s) [m] (inf: none; NaN if any is)."""
    near = math.inf
    for m in range(act.shape[2]):
        if act[w, s, m]:
            d = abs(y - yw[w, s, m])
            if d != d:
                return math.nan
            near = min(near, d)
    return near


@njit(cache=True)
def _smallest(act, fn, w, s):
    """Smallest load of the active contacts of wheel (w, s) [N] (inf: none; NaN if any is)."""
    small = math.inf
    for k in range(act.shape[2]):
        if act[w, s, k]:
            f = fn[w, s, k]
            if f != f:
                return math.nan
            small = min(small, f)
    return small


@njit(cache=True)
def contact_jump(act1, yw1, fn1, act0, yw0, fn0, jump_tol, load_tol, appear_tol):
    """The contact-event test of :class:`EventSwitchingSolver` (see its ``contact_event``).

    Parameters
    ----------
    act1, yw1, fn1 : ndarray (n_wheelsets, 2, MAXC)
        The contacts now, as :func:`remember_contacts` copies them: active, y_w [m], normal
        force [N] (0 for an inactive slot).
    act0, yw0, fn0 : ndarray (n_wheelsets, 2, MAXC)
        The remembered contacts, the same way.
    jump_tol : float
        Largest move of a contact point along the wheel profile that is no event [m].
    load_tol, appear_tol : ndarray (n_wheelsets,)
        Largest change of a wheel's total or largest contact load, and largest load of a
        contact appearing or vanishing, that are no event [N].

    Returns
    -------
    bool
        True at an event. A NaN compares as no event (as in numpy: the run's own checks stop
        a diverged state).
    """
    nw, _, mc = act0.shape
    for w in range(nw):
        for s in range(2):
            n1 = 0
            n0 = 0
            for k in range(mc):
                n1 += act1[w, s, k]
                n0 += act0[w, s, k]
            # a contact point jumping: a contact of the state with fewer contacts (the new one
            # when equal) that has no contact of the other state within jump_tol
            if n1 > 0 and n0 > 0:
                for k in range(mc):
                    if n1 <= n0:
                        far = act1[w, s, k] and _nearest(yw1[w, s, k], act0, yw0, w, s) > jump_tol
                    else:
                        far = act0[w, s, k] and _nearest(yw0[w, s, k], act1, yw1, w, s) > jump_tol
                    if far:
                        return True
            # a wheel's total or largest contact load changing
            tot1, big1 = _sum_max(fn1, w, s)
            tot0, big0 = _sum_max(fn0, w, s)
            if abs(tot1 - tot0) > load_tol[w] or abs(big1 - big0) > load_tol[w]:
                return True
    # a contact appearing or vanishing with a load: the smallest contact load of the wheel in
    # its state with more contacts
    for w in range(nw):
        for s in range(2):
            n1 = 0
            n0 = 0
            for k in range(mc):
                n1 += act1[w, s, k]
                n0 += act0[w, s, k]
            if n1 > n0 and _smallest(act1, fn1, w, s) > appear_tol[w]:
                return True
            if n0 > n1 and _smallest(act0, fn0, w, s) > appear_tol[w]:
                return True
    return False
