"""Suspension sanity: the default ranges of the suspension elements and their deflections.

:meth:`railsim.vehicle.model.VehicleModel.suspension_deflections` measures every element's
deflection from its static position (:func:`_suspension_deflections`, a numba kernel on the node
states of the last kernel call); the run checks it against the element's ``deflection_limit`` or
the defaults here at every output sample (``stop.suspension``).
"""

from __future__ import annotations

from numba import njit

from railsim.vehicle import coupling as C

#: default sanity ranges of the suspension elements (``deflection_limit`` in the vehicle file): the
#: deflection from the static position beyond which a run stops (``stop.suspension``) [m, rad].
#: Primary (an element to a wheelset, or to an axlebox that has a bearing on one): x, y, z in the
#: frame of bodies[0]; an axlebox guide allows a few mm, a primary lateral stop some 10-20 mm, a
#: vertical spring its static deflection (~40 mm) again.
PRIMARY_RANGE = (0.030, 0.030, 0.060)
#: secondary (between sprung bodies): the longitudinal shear of a side spring in a 100 m curve is
#: about 95 mm (bogie yaw 0.095 rad at 1 m); lateral and vertical: beyond the stops of a coach
SECONDARY_RANGE = (0.150, 0.100, 0.100)
#: a bearing (penalty stiffness, yields well under 1 mm): x, y, z
BEARING_RANGE = 0.005
#: relative rotation of the torsion elements [rad] (a bogie's yaw in a 35 m curve is ~0.27 rad)
ROTATION_RANGE = {"anti_roll_bar": 0.10, "yaw_stiffness": 0.35}
_DIRECTIONS = ("longitudinal (x)", "lateral (y)", "vertical (z)")


@njit(cache=True)
def _suspension_deflections(pos, rot, ia, ib, iframe, la, lb, ea, eb, eaxis, etype, epa, epb, out):
    """:meth:`VehicleModel.suspension_deflections` into ``out`` (linear checks: three rows per
    element, x, y, z; then one per nonlinear element)."""
    n = ia.shape[0]
    for r in range(n):
        a, b, f, k = ia[r], ib[r], iframe[r], r % 3
        d = 0.0
        for m in range(3):
            pa = pos[a, m] + rot[a, m, 0] * la[r, 0] + rot[a, m, 1] * la[r, 1] + rot[a, m, 2] * la[r, 2]
            pb = pos[b, m] + rot[b, m, 0] * lb[r, 0] + rot[b, m, 1] * lb[r, 1] + rot[b, m, 2] * lb[r, 2]
            d += rot[f, m, k] * (pb - pa)
        out[r] = d
    for e in range(ea.shape[0]):
        a, b, ax = ea[e], eb[e], eaxis[e]
        d = 0.0
        if etype[e] == C.E_BUMP:
            for m in range(3):
                pa = pos[a, m] + rot[a, m, 0] * epa[e, 0] + rot[a, m, 1] * epa[e, 1] + rot[a, m, 2] * epa[e, 2]
                pb = pos[b, m] + rot[b, m, 0] * epb[e, 0] + rot[b, m, 1] * epb[e, 1] + rot[b, m, 2] * epb[e, 2]
                d += rot[a, m, ax] * (pb - pa)
        else:  # the small-angle relative rotation of vehicle_forces
            i1 = (ax + 1) % 3
            i2 = (ax + 2) % 3
            for m in range(3):
                d += 0.5 * (rot[a, m, i2] * rot[b, m, i1] - rot[a, m, i1] * rot[b, m, i2])
        out[n + e] = d
