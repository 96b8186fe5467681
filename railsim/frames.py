"""Frames and sign conventions of railsim, fixed once and used everywhere.

All quantities inside the engine are SI (m, N, s, rad). Profiles are read in
mm and converted once, in :mod:`railsim.profiles`.

Track frame (``_trk`` suffix)
    Right-handed, attached to the track centre line at station ``s``:
    x along the track in the running direction, y lateral to the LEFT, z UP,
    normal to the (canted) top-of-rail plane. Origin on the centre line in the
    top-of-rail plane. Note: seed 004 uses z down; railsim uses z up.

Global (inertial) frame (``_glob`` suffix)
    x, y horizontal, z up. The alignment starts at the origin heading +x.

Left / right
    The left rail/wheel is at +y (index 0), the right one at -y (index 1).

Rail profile frame
    Per rail, lateral coordinate ``y_r`` positive towards the FIELD side
    (outwards, away from the track centre), ``z_r`` up, origin at the head top
    of the un-inclined profile. The rail is inclined towards the track centre
    (1:40 by default) by rotating the profile about that origin.

Wheel profile frame
    Per wheel, ``y_w`` measured from the tape circle (nominal rolling circle),
    positive towards the field side; the flange is at negative ``y_w``.
    ``F(y_w)`` is the radius increase over the nominal radius ``r0``.

Wheelset pose relative to the track frame
    ``y`` lateral shift of the axle centre [m] (positive left),
    ``z`` height of the axle centre above the top-of-rail plane [m],
    ``roll`` rotation about the track x axis [rad] (positive lifts the left wheel),
    ``yaw`` rotation about the track z axis [rad] (positive turns the axle's
    left end backwards, i.e. heads the wheelset to the left).
    Wheelset rotation ``R = Rz(yaw) @ Rx(roll)``; axle direction ``R @ e_y``.
    The angle of attack reported in results is the yaw relative to the track
    in the curving sense: positive when the wheelset is yawed towards the
    outer rail, i.e. ``-yaw`` in left curves (and on tangent track) and
    ``+yaw`` in right curves.

Contact frame (per contact), columns ``t1, t2, n`` in the track frame
    ``n``: unit normal of the rail surface, pointing from the rail into the
    wheel (direction of the normal force acting ON THE WHEEL); it has no x
    component (the rail is a prism along x).
    ``t1 = e_x`` (rolling direction of the rail), ``t2 = n x t1`` (lateral, in
    the tangent plane, pointing to +y for a flat rail on either side).

Contact angle ``gamma``
    Angle between ``n`` and the track z axis, positive when ``n`` tilts
    towards the track centre (flange contact has a large positive angle on
    both wheels).

Creepages (Kalker's definition, in the contact frame)
    ``xi = (v_wheel - v_rail) . t1 / V``, ``eta = (...) . t2 / V``,
    ``phi = (omega_wheel - omega_rail) . n / V`` [1/m], with ``V`` the rolling
    speed. Creep forces are forces ON THE WHEEL in the contact frame; Kalker's
    linear theory gives ``Fx = -G a b C11 xi``.
"""

from __future__ import annotations

import numpy as np
from numba import njit

LEFT = 0
RIGHT = 1
SIDE_SIGN = (1.0, -1.0)  # lateral sign of the left/right rail and wheel


@njit(cache=True)
def rot_x(angle: float) -> np.ndarray:
    """Rotation matrix about x [rad]."""
    c, s = np.cos(angle), np.sin(angle)
    return np.array([[1.0, 0.0, 0.0], [0.0, c, -s], [0.0, s, c]])


@njit(cache=True)
def rot_y(angle: float) -> np.ndarray:
    """Rotation matrix about y [rad]."""
    c, s = np.cos(angle), np.sin(angle)
    return np.array([[c, 0.0, s], [0.0, 1.0, 0.0], [-s, 0.0, c]])


@njit(cache=True)
def rot_z(angle: float) -> np.ndarray:
    """Rotation matrix about z [rad]."""
    c, s = np.cos(angle), np.sin(angle)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


def mirror_pose(pose):
    """Mirror a wheelset pose (y, z, roll, yaw) in the track x-z plane."""
    y, z, roll, yaw = pose
    return (-y, z, -roll, -yaw)


# ---------------------------------------------------------------------------- quaternions
@njit(cache=True)
def quaternions(rot, out):
    """Unit quaternions (w, x, y, z) of rotation matrices ``rot`` (n, 3, 3) into ``out`` (n, 4).

    Shepperd's method: the largest of w, x, y, z is computed first (no loss of precision near
    180 degrees). The one conversion of the package: the simulation writes these to the results
    file and the replay draws with them (:func:`quaternions_of` for any array shape).
    """
    for i in range(rot.shape[0]):
        R = rot[i]
        tr = R[0, 0] + R[1, 1] + R[2, 2]
        if tr > 0.0:
            s = 0.5 / np.sqrt(tr + 1.0)
            out[i, 0] = 0.25 / s
            out[i, 1] = (R[2, 1] - R[1, 2]) * s
            out[i, 2] = (R[0, 2] - R[2, 0]) * s
            out[i, 3] = (R[1, 0] - R[0, 1]) * s
        else:
            k = 0
            if R[1, 1] > R[k, k]:
                k = 1
            if R[2, 2] > R[k, k]:
                k = 2
            i1 = (k + 1) % 3
            i2 = (k + 2) % 3
            s = 2.0 * np.sqrt(max(1.0 + R[k, k] - R[i1, i1] - R[i2, i2], 1e-300))
            out[i, 0] = (R[i2, i1] - R[i1, i2]) / s
            out[i, 1 + k] = 0.25 * s
            out[i, 1 + i1] = (R[i1, k] + R[k, i1]) / s
            out[i, 1 + i2] = (R[i2, k] + R[k, i2]) / s


def quaternions_of(rot, scalar_last: bool = False) -> np.ndarray:
    """Quaternions of rotation matrices of any leading shape (..., 3, 3) -> (..., 4).

    ``(w, x, y, z)``, or ``(x, y, z, w)`` with ``scalar_last`` (Rerun's order); computed by
    :func:`quaternions`.
    """
    R = np.asarray(rot, dtype=np.float64)
    flat = np.ascontiguousarray(R.reshape(-1, 3, 3))
    q = np.empty((flat.shape[0], 4))
    quaternions(flat, q)
    if scalar_last:
        q = q[:, [1, 2, 3, 0]]
    return q.reshape(R.shape[:-2] + (4,))
