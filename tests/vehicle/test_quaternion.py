"""Quaternions written to the MCAP against scipy's rotation conversion (an independent method)."""

import numpy as np
from numpy.testing import assert_allclose
from scipy.spatial.transform import Rotation

from railsim.frames import quaternions as _quaternions


def test_quaternions_match_scipy():
    R = Rotation.random(500, random_state=3)
    mats = R.as_matrix()
    q = np.zeros((500, 4))
    _quaternions(mats, q)
    ref = R.as_quat()[:, [3, 0, 1, 2]]  # scipy: x, y, z, w
    ref *= np.sign(ref[:, :1]) * np.sign(q[:, :1])  # q and -q are the same rotation
    assert_allclose(q, ref, atol=1e-12)
    # the branch for rotations near 180 degrees (trace <= 0)
    for axis in np.eye(3):
        m = Rotation.from_rotvec(np.pi * 0.999 * axis).as_matrix()[None]
        qq = np.zeros((1, 4))
        _quaternions(m, qq)
        assert_allclose(Rotation.from_quat(qq[0, [1, 2, 3, 0]]).as_matrix(), m[0], atol=1e-12)
