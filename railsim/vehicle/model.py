"""Build the Exudyn model of a vehicle on a track and hold the per-RHS buffers.

* Bodies: ``mbs.CreateRigidBody`` with Lie-group rotation-vector nodes
  (``exu.NodeType.RotationRotationVector``), gravity on every body.
* Linear suspension: Exudyn ``ObjectConnectorRigidBodySpringDamper`` (C++).
  Between two non-spinning bodies the intrinsic formulation is used; where one
  body is a wheelset, the joint frame puts the axle along joint z and the
  Tait-Bryan formulation is used, so the spin is the unbounded third angle and
  its stiffness is zero (see shared/reference/exudyn_notes.md).
* Bearings (axlebox-wheelset): the same connector, stiff in every direction
  except the spin.
* Wheel-rail contacts, bump stops, anti-roll bars, yaw stiffness and the speed
  holder: ONE ``ObjectGenericODE2`` over all nodes whose force user function calls
  :func:`railsim.vehicle.coupling.vehicle_forces` once per RHS evaluation; for the implicit
  integrators its ``jacobianUserFunction`` is the finite-difference Jacobian of that kernel
  (:meth:`VehicleModel.enable_contact_jacobian`, :mod:`railsim.vehicle.implicit`).

Suspension sanity (:meth:`VehicleModel.suspension_deflections`, checked by the run at every output
sample, ``stop.suspension``): every element's deflection from its static position against a range,
its ``deflection_limit`` in the vehicle file or a default: primary elements (to a wheelset, or to an
axlebox on a bearing) 30, 30, 60 mm in x, y, z; secondary 150, 100, 100 mm; bearings 5 mm; bump
stops the end of their table; anti-roll bars 0.1 rad, yaw stiffness 0.35 rad (:data:`PRIMARY_RANGE`
and the constants after it, in :mod:`railsim.vehicle.suspension`).

Initial state (documented choice): the vehicle is placed on the track with
every body's reference frame on the track frame at its own station; the
wheelsets at the rigid rest pose for the initial lateral offset
(:meth:`WheelsetGeometry.rest`), lowered by the Hertz approach of their static
wheel load; every vertical spring is preloaded by its static force from a
load flow (each body's weight plus what rests on it, shared between the
vertical springs below it in proportion to their stiffness). So the vehicle
starts in static equilibrium apart from the small asymmetries of the rest pose.
Wheelsets spin at V / r with r the mean rolling radius of the rest pose.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from railsim.contact import layout as L
from railsim.config.contact import model_options
from railsim.contact.engine import work_size
from railsim.contact.geometry import WheelsetGeometry
from railsim.contact.hertz import hertz
from railsim.contact.kalker import kalker_coeffs
from railsim.contact.models import Material
from railsim.contact.registry import ModelTables, model_params
from railsim.track.alignment import Alignment
from railsim.vehicle.rails import rest_on_rails, section_arrays
from railsim.vehicle.suspension import (_DIRECTIONS, BEARING_RANGE, PRIMARY_RANGE, ROTATION_RANGE,  # noqa: F401
                                        SECONDARY_RANGE, _suspension_deflections)
from railsim.vehicle import coupling as C

G_ACC = 9.81
#: joint frame for connectors to a wheelset: joint x = body x, joint y = body z, joint z = -body y (axle)
R_AXLE_Z = np.array([[1.0, 0.0, 0.0], [0.0, 0.0, -1.0], [0.0, 1.0, 0.0]])
#: reorder body-axis (x, y, z, rx, ry, rz) values into that joint frame
AXLE_Z_ORDER = [0, 2, 1, 3, 5, 4]
#: time constant of the speed holder [s]
DRIVE_TAU = 0.5


@dataclass
class BodyInfo:
    name: str
    node: int  # Exudyn node number
    body: int  # Exudyn object number
    index: int  # position in the GenericODE2 node list
    mass: float
    is_wheelset: bool
    station: float
    pos0: np.ndarray = field(default_factory=lambda: np.zeros(3))
    R0: np.ndarray = field(default_factory=lambda: np.eye(3))


def _track_pose(align: Alignment, s: float):
    p, R = align.frame(s)
    return np.asarray(p, float), np.asarray(R, float)


class VehicleModel:
    """The Exudyn system of one vehicle on one track, ready to integrate.

    Parameters
    ----------
    vehicle : VehicleConfig
    track : TrackConfig
    speed : float
        Running speed [m/s].
    contact : scenario ``Contact`` settings (models, friction, material).
    start_station : float
        Station of the vehicle frame origin [m].
    lateral_offset : float
        Initial lateral offset of every wheelset [m].
    """

    def __init__(self, vehicle, track, speed, contact, start_station, lateral_offset=0.0,
                 floor=False):
        import exudyn as exu
        from exudyn.utilities import RigidBodyInertia

        from railsim.profiles import load_profile

        self.exu = exu
        self.cfg = vehicle
        self.V = float(speed)
        self.align = Alignment.from_config(track)
        self.SC = exu.SystemContainer()
        self.mbs = self.SC.AddSystem()
        mbs = self.mbs
        rail = load_profile(track.rail_profile, "rail", field="rail_profile")
        mat = Material(E=contact.material.youngs_modulus, nu=contact.material.nu)
        self.material = mat
        self.mparams = model_params(mat, contact.friction, contact.normal_model, contact.tangential_model,
                                    model_options(contact, contact.normal_model),
                                    model_options(contact, contact.tangential_model))
        self.tables = ModelTables.for_options(contact.tangential_model, model_options(contact, contact.tangential_model))
        self.kcoef = self.tables.kcoef
        # -- wheelset geometry (one per distinct wheel definition) --------------------
        geos = {}
        self.geometries = []
        for w in vehicle.wheelsets:
            key = (w.wheel_profile, w.nominal_radius, w.back_to_back, w.flange_back)
            if key not in geos:
                wp = load_profile(w.wheel_profile, "wheel", field=f"wheelsets.{w.name}.wheel_profile")
                geos[key] = WheelsetGeometry(wp, rail, r0=w.nominal_radius, back_to_back=w.back_to_back,
                                             gauge=track.gauge_mm / 1e3, inclination=track.inclination,
                                             flange_back=w.flange_back)
            self.geometries.append(geos[key])
        # -- the rails along the track: displacements (irregularities, segment gauge) --------
        from railsim.track.rails import rail_displacements

        g0 = self.geometries[0].gauge
        self.rails = rail_displacements(track, self.align, g0)
        self.rails_ds = float(self.rails[1, 0] - self.rails[0, 0]) if self.rails.shape[0] > 1 else 0.0
        # -- static load flow ------------------------------------------------------------
        allb = {b.name: b for b in vehicle.bodies}
        for w in vehicle.wheelsets:
            allb[w.name] = w
        # height order of the load flow; wheelsets are the lowest bodies (an axlebox sits at the
        # height of its axle but rests on the wheelset through its bearing)
        zc = {b.name: b.cg[2] for b in vehicle.bodies}
        for w in vehicle.wheelsets:
            zc[w.name] = -1.0
        vertical = [e for e in vehicle.elements if e.type in ("spring_damper", "bearing")]
        load = {n: allb[n].mass * G_ACC for n in allb}  # weight carried by each body's supports
        self.element_preload = {}
        for name in sorted(allb, key=lambda n: -zc[n]):
            if name in [w.name for w in vehicle.wheelsets]:
                continue
            below = []
            for e in vertical:
                a, b = e.bodies
                other = b if a == name else a if b == name else None
                if other is None or zc[other] >= zc[name]:
                    continue
                kz = e.stiffness[2] if e.type == "spring_damper" else e.stiffness
                below.append((e, other, kz))
            ktot = sum(k for _, _, k in below)
            if ktot <= 0:
                raise ValueError(f"body '{name}' rests on no vertical spring (vehicle '{vehicle.name}')")
            for e, other, kz in below:
                fz = load[name] * kz / ktot
                self.element_preload[e.name] = fz
                load[other] += fz
        self.static_wheel_load = {w.name: 0.5 * load[w.name] for w in vehicle.wheelsets}
        self.total_mass = sum(allb[n].mass for n in allb)
        # -- bodies ----------------------------------------------------------------------
        self.bodies: list[BodyInfo] = []
        s0 = float(start_station)
        self.ws_rest = []
        axle_z = {}  # each wheelset's axle height at rest, track frame at its station [m]
        for b in vehicle.bodies:
            s = s0 + b.cg[0]
            p, R = _track_pose(self.align, s)
            pos = p + R @ np.array([0.0, b.cg[1], b.cg[2]])
            v0 = self.V * R[:, 0]
            d = mbs.CreateRigidBody(name=b.name, inertia=RigidBodyInertia(mass=b.mass, inertiaTensor=np.diag(b.inertia)),
                                    referencePosition=pos.tolist(), referenceRotationMatrix=R,
                                    initialVelocity=v0.tolist(), nodeType=exu.NodeType.RotationRotationVector,
                                    gravity=[0.0, 0.0, -G_ACC], returnDict=True)
            self.bodies.append(BodyInfo(b.name, d["nodeNumber"], d["bodyNumber"], len(self.bodies), b.mass,
                                        False, s, pos, R))
        for w, geo in zip(vehicle.wheelsets, self.geometries):
            s = s0 + w.x
            p, R = _track_pose(self.align, s)
            y0 = lateral_offset
            if self.rails.shape[0] > 1:
                # at rest on the rails where they are at its station: centred between them
                z, roll, out, y0 = rest_on_rails(geo, self.rails, self.rails_ds, s, lateral_offset)
            else:
                z, roll, out = geo.rest(lateral_offset)
            Q = self.static_wheel_load[w.name]
            drop = 0.0
            for k in range(2):
                c = out[k, 0]
                A = max(0.5 * (c[L.KWX] + c[L.KRX]), 0.1)
                B = max(0.5 * (c[L.KWY] + c[L.KRY]), 0.1)
                N = Q / max(math.cos(c[L.GAMMA]), 0.3)
                _, _, _, delta = hertz(A, B, mat.E_star, N)
                drop += 0.5 * delta / max(math.cos(c[L.GAMMA]), 0.3)
            self.ws_rest.append((z, roll))
            axle_z[w.name] = z - drop
            Rws = R @ np.array([[1, 0, 0], [0, math.cos(roll), -math.sin(roll)], [0, math.sin(roll), math.cos(roll)]])
            pos = p + R @ np.array([0.0, y0, z - drop])
            rr = 0.5 * (out[0, 0, L.R_ROLL] + out[1, 0, L.R_ROLL])
            omega = (self.V / rr) * Rws[:, 1]
            d = mbs.CreateRigidBody(name=w.name, inertia=RigidBodyInertia(mass=w.mass, inertiaTensor=np.diag(w.inertia)),
                                    referencePosition=pos.tolist(), referenceRotationMatrix=Rws,
                                    initialVelocity=(self.V * R[:, 0]).tolist(), initialAngularVelocity=omega.tolist(),
                                    nodeType=exu.NodeType.RotationRotationVector, gravity=[0.0, 0.0, -G_ACC],
                                    returnDict=True)
            self.bodies.append(BodyInfo(w.name, d["nodeNumber"], d["bodyNumber"], len(self.bodies), w.mass,
                                        True, s, pos, Rws))
        self.by_name = {b.name: b for b in self.bodies}
        # -- linear connectors ----------------------------------------------------------
        self.connectors = []
        # suspension sanity checks (suspension_deflections): per check the element, its two body
        # indices, the attachment points in the bodies' frames, the frame body and the limit
        susp = {"elem": [], "a": [], "b": [], "la": [], "lb": [], "frame": [], "limit": [], "label": [],
                "free": []}
        bearing_on_ws = {n for e in vehicle.elements if e.type == "bearing"
                         for n in e.bodies if n not in {w.name for w in vehicle.wheelsets}}
        for e in vehicle.elements:
            if e.type not in ("spring_damper", "bearing"):
                continue
            A_, B_ = (self.by_name[n] for n in e.bodies)
            if e.type == "spring_damper":
                pe = e.position
                ws = B_.name if B_.is_wheelset else A_.name if A_.is_wheelset else None
                if ws is not None:
                    # an element on a wheelset acts on its axle (below): its point is at the axle's
                    # height at rest, so that it starts undeflected whatever the wheel radius (the
                    # vehicle file draws it at the axle height of its own radius, e.g. 0.46 m, which
                    # a radius override moves: 130 mm of primary spring otherwise at r0 = 0.33 m)
                    pe = (pe[0], pe[1], axle_z[ws])
                P = self._vehicle_point(pe, s0)
                K = np.array(e.stiffness, float)
                D = np.array(e.damping, float)
            else:  # bearing: at the wheelset centre
                P = B_.pos0 if B_.is_wheelset else A_.pos0
                K = np.array([e.stiffness] * 3 + [e.tilt_stiffness, 0.0, e.tilt_stiffness])
                D = np.array([e.damping] * 3 + [e.tilt_damping, 0.0, e.tilt_damping])
            spinning = A_.is_wheelset or B_.is_wheelset
            # static preload: body1 (B_) pushed along +z (body frame of A_) when it is the upper body
            F = self.element_preload.get(e.name, 0.0)
            upper_is_b = zc[B_.name] > zc[A_.name]
            fz = F if upper_is_b else -F
            offset = np.zeros(6)
            if K[2] > 0:
                offset[2] = fz / K[2]
            if spinning:
                Rj = R_AXLE_Z
                K = K[AXLE_Z_ORDER]
                D = D[AXLE_Z_ORDER]
                offset = offset[AXLE_Z_ORDER]
            else:
                Rj = np.eye(3)
            from exudyn.utilities import MarkerBodyRigid, ObjectConnectorRigidBodySpringDamper

            la = A_.R0.T @ (P - A_.pos0)
            lb = B_.R0.T @ (P - B_.pos0)
            # on a wheelset the element acts on the axle (through its axlebox and bearing): the point
            # is taken onto the axle line (body y), else it would turn with the wheelset's spin (an
            # axlebox spring drawn at another height than the axle, e.g. a wheel radius changed
            # by an override, then winds the spring up at V / r)
            if A_.is_wheelset:
                la = np.array([0.0, la[1], 0.0])
            if B_.is_wheelset:
                lb = np.array([0.0, lb[1], 0.0])
            # sanity range: x, y, z in the frame of bodies[0] (the other body's if that is a wheelset)
            if e.deflection_limit is not None:
                lim = (e.deflection_limit,) * 3 if e.type == "bearing" else tuple(e.deflection_limit)
                origin = "vehicle file"
            elif e.type == "bearing":
                lim, origin = (BEARING_RANGE,) * 3, "default for a bearing"
            elif spinning or A_.name in bearing_on_ws or B_.name in bearing_on_ws:
                lim, origin = PRIMARY_RANGE, "default for a primary element"
            else:
                lim, origin = SECONDARY_RANGE, "default for a secondary element"
            for k in range(3):
                susp["elem"].append(e.name)
                susp["a"].append(A_.index)
                susp["b"].append(B_.index)
                susp["la"].append(la)
                susp["lb"].append(lb)
                susp["frame"].append(B_.index if A_.is_wheelset and not B_.is_wheelset else A_.index)
                susp["limit"].append(lim[k])
                susp["label"].append((e.name, f"{A_.name}-{B_.name}", _DIRECTIONS[k], "m", origin, k))
                susp["free"].append(e.type == "spring_damper" and e.stiffness[k] == 0.0)
            ma = mbs.AddMarker(MarkerBodyRigid(bodyNumber=A_.body, localHT=exu.HT(rotation=Rj, translation=la)))
            # body B's joint frame must coincide with A's at rest: rotate by R_B^T R_A Rj
            mb = mbs.AddMarker(MarkerBodyRigid(bodyNumber=B_.body,
                                               localHT=exu.HT(rotation=B_.R0.T @ A_.R0 @ Rj, translation=lb)))
            o = mbs.AddObject(ObjectConnectorRigidBodySpringDamper(
                name=e.name, markerNumbers=[ma, mb], stiffness=np.diag(K), damping=np.diag(D),
                offset=offset.tolist(), useIntrinsicFormulation=not spinning))
            self.connectors.append(o)
        # -- nonlinear elements ---------------------------------------------------------
        nl = [e for e in vehicle.elements if e.type in ("bump_stop", "anti_roll_bar", "yaw_stiffness")]
        ne = len(nl)
        nt = max([len(e.table) + 1 for e in nl if e.type == "bump_stop"] + [2])
        self.etype = np.zeros(ne, np.int64)
        self.ea = np.zeros(ne, np.int64)
        self.eb = np.zeros(ne, np.int64)
        self.epa = np.zeros((ne, 3))
        self.epb = np.zeros((ne, 3))
        self.eaxis = np.zeros(ne, np.int64)
        self.epar = np.zeros((ne, 4))
        self.etab = np.zeros((ne, nt, 2))
        self.etab_n = np.zeros(ne, np.int64)
        for k, e in enumerate(nl):
            A_, B_ = (self.by_name[n] for n in e.bodies)
            self.ea[k], self.eb[k] = A_.index, B_.index
            if e.type == "bump_stop":
                self.etype[k] = C.E_BUMP
                P = self._vehicle_point(e.position, s0)
                self.epa[k] = A_.R0.T @ (P - A_.pos0)
                self.epb[k] = B_.R0.T @ (P - B_.pos0)
                self.eaxis[k] = "xyz".index(e.axis)
                tab = [(e.gap, 0.0)] + [tuple(p) for p in e.table if p[0] > e.gap]
                self.etab[k, : len(tab)] = tab
                self.etab_n[k] = len(tab)
            else:
                self.etype[k] = C.E_TORSION
                self.eaxis[k] = 0 if e.type == "anti_roll_bar" else 2
                self.epar[k, 0] = e.stiffness
                self.epar[k, 1] = e.damping
        # nonlinear elements' sanity ranges: a bump stop along its axis, a torsion element about its own
        self._susp_lin = {k: np.array(v, np.int64) for k, v in susp.items() if k in ("a", "b", "frame")}
        self._susp_lin.update({k: np.array(susp[k], float).reshape(-1, 3) for k in ("la", "lb")})
        self._susp_lin["limit"] = np.array(susp["limit"], float)
        labels = list(susp["label"])
        lim_nl = []
        for k, e in enumerate(nl):
            A_, B_ = (self.by_name[n] for n in e.bodies)
            if e.type == "bump_stop":
                lim = e.deflection_limit or e.table[-1][0]
                origin = "vehicle file" if e.deflection_limit else "default: the end of its table"
                labels.append((e.name, f"{A_.name}-{B_.name}", _DIRECTIONS["xyz".index(e.axis)], "m", origin, None))
            else:
                lim = e.deflection_limit or ROTATION_RANGE[e.type]
                origin = "vehicle file" if e.deflection_limit else f"default for {e.type}"
                labels.append((e.name, f"{A_.name}-{B_.name}", "roll" if e.type == "anti_roll_bar" else "yaw", "rad",
                               origin, None))
            lim_nl.append(lim)
        self._susp_nl = len(nl)
        #: per check: (element, "bodyA-bodyB", direction, unit, where the limit comes from, axis)
        self.suspension_labels = labels
        #: per check: the limit [m or rad]
        self.suspension_limits = np.concatenate([self._susp_lin["limit"].reshape(-1), np.array(lim_nl, float)])
        #: per check: True where a spring-damper has no stiffness in that direction
        self.suspension_free = np.array(susp["free"] + [False] * len(nl), bool)
        self._susp_out = np.zeros(self.suspension_limits.size)
        # -- GenericODE2 buffers (a few containers: railsim.vehicle.coupling layouts) ----
        n = len(self.bodies)
        self.n_nodes = n
        p_ref = np.array([np.asarray(mbs.GetNodeParameter(b.node, "referenceCoordinates"), float)
                          for b in self.bodies])
        self.nodes = np.zeros((n, C.NNODE))
        self.nodes[:, C.N_PREF:C.N_PREF + 6] = p_ref
        self.p_ref = p_ref
        self.rot = np.zeros((n, 3, 3))
        wsb = [b for b in self.bodies if b.is_wheelset]
        self.wheelset_names = [b.name for b in wsb]
        nws = len(wsb)
        nw = max(g.wtab.shape[1] for g in self.geometries)
        nr = max(g.rtab.shape[1] for g in self.geometries)
        self.wtab = np.zeros((nws, 2, nw, 4))
        self.rtab = np.zeros((nws, 2, nr, 4))
        self.gparams = np.zeros((nws, self.geometries[0].params.size))
        for w, g in enumerate(self.geometries):
            self.wtab[w, :, : g.wtab.shape[1]] = g.wtab
            self.rtab[w, :, : g.rtab.shape[1]] = g.rtab
            self.gparams[w] = g.params
        # each rail's sections (rail_sections, switch): every wheelset's table of that side is
        # interpolated at its station per call; the side's grid goes into its parameters
        self.ws_station = [b.station for b in wsb]
        self.sec_n, self.sec_s, self.sec_tab, self.rtab = section_arrays(track, self.rtab, self.gparams,
                                                                         self.ws_station)
        drive = vehicle.drive_body or max((b for b in vehicle.bodies), key=lambda b: b.mass).name
        self.drive_node = self.by_name[drive].index
        self.drive_gain = self.total_mass / DRIVE_TAU
        ne = len(self.etype)
        self.vint = np.zeros(C.vint_size(nws, ne), np.int64)
        self.vint[C.VI_NWS], self.vint[C.VI_NE], self.vint[C.VI_DRIVE] = nws, ne, self.drive_node
        self.vint[C.VI_WS0:C.VI_WS0 + nws] = [b.index for b in wsb]
        e0 = C.VI_WS0 + nws
        for k in range(ne):
            self.vint[e0 + 5 * k:e0 + 5 * k + 5] = (self.etype[k], self.ea[k], self.eb[k], self.eaxis[k],
                                                     self.etab_n[k])
        self.vint[e0 + 5 * ne:e0 + 5 * ne + 2] = self.sec_n
        self.velem = np.zeros((ne, C.NVE))
        self.velem[:, C.VE_PA:C.VE_PA + 3] = self.epa
        self.velem[:, C.VE_PB:C.VE_PB + 3] = self.epb
        self.velem[:, C.VE_K] = self.epar[:, 0]
        self.velem[:, C.VE_D] = self.epar[:, 1]
        self.vbuf = np.zeros(C.vbuf_size(nws))
        self.vbuf[C.VB_DS] = self.align.ds
        self.vbuf[C.VB_RAIL_DS] = self.rails_ds
        self.vbuf[C.VB_DRIVE_V] = self.V
        self.vbuf[C.VB_DRIVE_GAIN] = self.drive_gain
        self.vbuf[C.VB_WS_V] = self.V
        self.vbuf[C.VB_DRIVE_S] = self.by_name[drive].station
        self.vbuf[C.VB_SGUESS:C.VB_SGUESS + nws] = [b.station for b in wsb]
        self.vbuf[C.VB_SGUESS + nws:] = -1.0   # no section table interpolated yet
        self.contacts = np.zeros((nws, 2, L.MAXC, L.NF))
        self.regions = np.zeros((nws, 2, L.MAXC, L.MAXS_REGION + 1, L.NRG))
        self.strips = np.zeros((nws, 2, L.NSTRIPS_WHEEL, L.NSP))
        self.ws_state = np.zeros((nws, C.NWS))
        self.work = np.zeros(work_size(nw))
        self.f = np.zeros(6 * n)
        self.calls = 0
        #: called every 64th right-hand side (the run's DOPRI5 stall guard); None: nothing
        self.watch = None
        self.last_status = 0
        #: :class:`railsim.vehicle.implicit.ContactJacobian` once :meth:`enable_contact_jacobian` ran
        self.jacobian = None

        ncoord = 6 * n
        if floor:
            # the benchmark's floor: constant static wheel loads, no kernel
            f_floor = np.zeros(6 * n)
            for b in self.bodies:
                if b.is_wheelset:
                    f_floor[6 * b.index + 2] = 2.0 * self.static_wheel_load[b.name]

            def force(mbs_, t, itemNumber, q, q_t):
                self.calls += 1
                np.fromiter(q, np.float64, ncoord)
                return f_floor
        else:
            # Exudyn hands q and q_t over as Python lists: np.fromiter is the cheapest
            # conversion (1.3 us for 42 values against 2.1 us for np.asarray, measured)
            kernel = C.vehicle_forces
            args = self.kernel_args()
            fvec = self.f

            def force(mbs_, t, itemNumber, q, q_t):
                self.calls += 1
                if self.watch is not None and (self.calls & 63) == 0:
                    self.watch()
                self.last_status |= kernel(np.fromiter(q, np.float64, ncoord), np.fromiter(q_t, np.float64, ncoord),
                                           *args)
                return fvec

        nodes = [b.node for b in self.bodies]
        from exudyn.utilities import ObjectGenericODE2

        self.generic = mbs.AddObject(ObjectGenericODE2(nodeNumbers=nodes, massMatrix=exu.MatrixContainer(np.zeros((6 * n, 6 * n))),
                                                       forceUserFunction=force))
        mbs.Assemble()

    @property
    def pos(self):
        """Node positions (global) [m] at the last call, (n, 3) view."""
        return self.nodes[:, C.N_POS:C.N_POS + 3]

    @property
    def vel(self):
        """Node velocities (global) [m/s] at the last call, (n, 3) view."""
        return self.nodes[:, C.N_VEL:C.N_VEL + 3]

    @property
    def omg(self):
        """Node angular velocities (global) [rad/s] at the last call, (n, 3) view."""
        return self.nodes[:, C.N_OMG:C.N_OMG + 3]

    @property
    def drive_station(self) -> float:
        """Station of the speed-holding body at the last call [m]."""
        return float(self.vbuf[C.VB_DRIVE_S])

    def suspension_deflections(self):
        """Deflection of every suspension check from its static position at the last kernel call.

        Order and limits: :attr:`suspension_labels`, :attr:`suspension_limits`. Linear elements
        (spring-dampers, bearings): the attachment point of bodies[1] relative to that of
        bodies[0], in the frame of bodies[0] (of bodies[1] when bodies[0] is a wheelset), x, y, z
        [m]; bump stops: along their axis [m]; anti-roll bars and yaw stiffness: the relative
        rotation about their axis [rad] (as :func:`railsim.vehicle.coupling.vehicle_forces`).
        """
        sl = self._susp_lin
        _suspension_deflections(self.pos, self.rot, sl["a"], sl["b"], sl["frame"], sl["la"], sl["lb"],
                                self.ea, self.eb, self.eaxis, self.etype, self.epa, self.epb, self._susp_out)
        return self._susp_out

    def _vehicle_point(self, p, s0):
        s = s0 + p[0]
        q, R = _track_pose(self.align, s)
        return q + R @ np.array([0.0, p[1], p[2]])

    def kernel_args(self, private=False) -> tuple:
        """The containers :func:`railsim.vehicle.coupling.vehicle_forces` takes after ``q, q_t``.

        ``private=True``: fresh copies of every buffer the kernel writes (node states, scratch,
        results, forces), so that extra evaluations (the implicit integrator's Jacobian) leave
        the model's own results untouched.
        """
        t = self.tables
        written = (self.nodes, self.rot, self.vbuf, self.rtab, self.gparams, self.contacts, self.regions,
                   self.strips, self.ws_state, self.work, self.f)
        nodes, rot, vbuf, rtab, gparams, contacts, regions, strips, ws_state, work, f = (
            tuple(a.copy() for a in written) if private else written)
        return (nodes, rot, self.vint, self.velem, self.etab, self.align.table, vbuf, self.rails, self.sec_s,
                self.sec_tab, self.wtab, rtab, gparams, self.mparams, t.kcoef, t.htab, t.stab, t.ctab, contacts,
                regions, strips, ws_state, work, f)

    def enable_contact_jacobian(self):
        """Give the generic object the Jacobian of the contact forces (implicit integrators).

        Sets :class:`railsim.vehicle.implicit.ContactJacobian` as the ``jacobianUserFunction``
        of the vehicle's ``ObjectGenericODE2`` (instead of Exudyn's numerical differentiation)
        and assembles again; returns it (its counters tell how often Newton asked for one).
        """
        from railsim.vehicle.implicit import ContactJacobian

        if self.jacobian is None:
            self.jacobian = ContactJacobian(self)
            self.mbs.SetObjectParameter(self.generic, "jacobianUserFunction", self.jacobian.user_function)
            self.mbs.Assemble()
        return self.jacobian

    def evaluate(self, q, q_t):
        """One call of the contact/nonlinear kernel; fills ``self.f``, ``contacts``, ``ws_state``."""
        return C.vehicle_forces(q, q_t, *self.kernel_args())

    def coordinates(self):
        """Current ODE2 coordinates and velocities of the generic object's nodes (stacked)."""
        exu = self.exu
        sd = self.mbs.systemData
        q = np.asarray(sd.GetODE2Coordinates(exu.ConfigurationType.Current))
        qt = np.asarray(sd.GetODE2Coordinates_t(exu.ConfigurationType.Current))
        idx = self._coord_index()
        return q[idx], qt[idx]

    def _coord_index(self):
        if not hasattr(self, "_idx"):
            idx = []
            for b in self.bodies:
                c0 = self.mbs.GetNodeODE2Index(b.node)
                idx.extend(range(c0, c0 + 6))
            self._idx = np.array(idx)
        return self._idx

    def creep_stiffness_step(self):
        """Largest stable RK44 step [s] against the creep damping of the wheelsets.

        Creep forces act like viscous dampers of coefficient ~ f/V (Kalker
        linear f11 = G a b C11, f22 = G a b C22 at the static load); the stiffest
        modes are the wheelset spin (2 f11 r0^2 / (V Iy)) and lateral motion
        (2 f22 / (V m)). RK44 is stable for h * lambda below about 2.8; 2.0 is used.
        """
        lam = 0.0
        for w, g in zip(self.cfg.wheelsets, self.geometries):
            z, roll, out = g.rest(0.0)
            c = out[0, 0]
            A = max(0.5 * (c[L.KWX] + c[L.KRX]), 0.1)
            B = max(0.5 * (c[L.KWY] + c[L.KRY]), 0.1)
            a, b, _, _ = hertz(A, B, self.material.E_star, self.static_wheel_load[w.name])
            c11, c22, _, _ = kalker_coeffs(a, b, self.material.nu, self.kcoef)
            f11 = self.material.G * a * b * c11
            f22 = self.material.G * a * b * c22
            lam = max(lam, 2 * f11 * w.nominal_radius**2 / (self.V * w.inertia[1]), 2 * f22 / (self.V * w.mass))
        return min(5e-4, 2.0 / lam)
