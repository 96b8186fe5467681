"""The wheel's trace line on a prismatic rail and the vertical gap along it (numba kernels).

For a wheel of revolution with axle direction ``a`` the silhouette seen along
the rail (track x) is traced by the points whose surface normal has no x
component: on the circle of profile coordinate ``y_w`` with radius ``r`` and
``dr/du = r'`` (``u`` axial) the point ``P = c + u a + r (cos(theta) b1 +
sin(theta) b2)`` with ``cos(theta) = r' a_x / sqrt(1 - a_x^2)`` (seed 001
eq. 1 for a rail along x); see :mod:`railsim.contact.search`. Shared by the
point search and the region sampling (:mod:`railsim.contact.region`).
"""

from __future__ import annotations

import numpy as np
from numba import njit

from railsim.profiles.profile import table_eval


@njit(cache=True)
def _rail_lin(rtab, ry0, rdy, rn, eta):
    """Linear interpolation of the rail height at eta [m]; returns (z, inside)."""
    t = (eta - ry0) / rdy
    if t < 0.0 or t > rn - 1:
        return 0.0, False
    i = int(t)
    if i > rn - 2:
        i = rn - 2
    u = t - i
    return (1.0 - u) * rtab[i, 0] + u * rtab[i + 1, 0], True


@njit(cache=True)
def _trace_point(sig, yw, F, dF, r0, dtc, cy, cz, ax, ay, az, b1x, b1y, b1z, b2y, b2z, q):
    """Trace-line point of the wheel circle at profile coordinate yw (track frame)."""
    u = sig * (dtc + yw)
    r = r0 + F
    rp = sig * dF  # dr/du
    ct = rp * ax / q
    if ct > 1.0:
        ct = 1.0
    elif ct < -1.0:
        ct = -1.0
    st = np.sqrt(1.0 - ct * ct)
    px = u * ax + r * ct * b1x  # relative to the centre (b2x = 0)
    py = cy + u * ay + r * (ct * b1y + st * b2y)
    pz = cz + u * az + r * (ct * b1z + st * b2z)
    return px, py, pz, r


@njit(cache=True)
def _gap_at(k, yw, wtab, wy0, wdy, rtab, ry0, rdy, rn, r0, dtc, hg, cy, cz,
            ax, ay, az, b1x, b1y, b1z, b2y, b2z, q):
    """Continuous vertical gap at wheel coordinate yw, with cubic tables."""
    sig = 1.0 if k == 0 else -1.0
    F, dF, _, _ = table_eval(wtab, wy0, wdy, yw)
    px, py, pz, r = _trace_point(sig, yw, F, dF, r0, dtc, cy, cz, ax, ay, az, b1x, b1y, b1z, b2y, b2z, q)
    eta = sig * py - hg
    zr, _, _, _ = table_eval(rtab, ry0, rdy, eta)
    return pz - zr
