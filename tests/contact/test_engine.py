"""The per-wheelset kernel against the model classes and the creepage function (second methods)."""

import numpy as np
import pytest
from numpy.testing import assert_allclose

from railsim.contact import layout as L
from railsim.contact.creepage import creepages
from railsim.contact.geometry import WheelsetGeometry
from railsim.contact.models import ContactChain, Material, curvatures_from_semi_axes
from railsim.contact.registry import model_params


@pytest.fixture(scope="module")
def geo():
    return WheelsetGeometry("S1002", "60E1")


@pytest.mark.parametrize("tangential", ["kalker_linear", "fastsim", "polach"])
def test_kernel_matches_chain_and_creepage_function(geo, tangential):
    m = Material()
    V = 16.0
    z, roll, _ = geo.rest(0.003)
    pose = np.array([0.003, z - 6e-5, roll, 0.002])
    vel = np.array([V, 0.02, 0.0, 0.0, V / 0.46, 0.01])
    out, _, _, _ = geo.evaluate(*pose, vel=vel, V=V, mp=model_params(m, 0.3, "hertz", tangential))
    chain = ContactChain("hertz", tangential)
    n_active = 0
    for k in range(2):
        for c in out[k][out[k][:, L.ACTIVE] == 1.0]:
            n_active += 1
            A = 0.5 * (c[L.KWX] + c[L.KRX])
            B = 0.5 * (c[L.KWY] + c[L.KRY])
            res = chain.solve(A, B, m, delta=c[L.DELTA], xi=c[L.XI], eta=c[L.ETA], phi=c[L.PHI], mu=0.3, V=V)
            assert_allclose([res["N"], res["a"], res["b"], res["p_max"]],
                            [c[L.FN], c[L.A], c[L.B], c[L.PMAX]], rtol=1e-7)  # tabulated Hertz in the kernel
            assert_allclose([res["Fx"], res["Fy"], res["Mz"]], [c[L.FX], c[L.FY], c[L.MZ]], rtol=1e-6,
                            atol=1e-9)
            xi, eta, phi = creepages(vel[:3], vel[3:], c[[L.RX, L.RY, L.RZ]], c[[L.T1X, L.T1Y, L.T1Z]],
                                     c[[L.T2X, L.T2Y, L.T2Z]], c[[L.NX, L.NY, L.NZ]], V)
            assert_allclose([xi, eta, phi], [c[L.XI], c[L.ETA], c[L.PHI]], rtol=1e-12, atol=1e-15)
    assert n_active == 2


def test_centred_wheelset_rolling_freely_has_only_spin(geo):
    m = Material()
    V = 20.0
    z, roll, out = geo.rest(0.0)
    r = out[0, 0, L.R_ROLL]
    pose = np.array([0.0, z - 5e-5, 0.0, 0.0])
    vel = np.array([V, 0.0, 0.0, 0.0, V / r, 0.0])
    out, _, _, _ = geo.evaluate(*pose, vel=vel, V=V, mp=model_params(m, 0.3, "hertz", "fastsim"))
    for k in range(2):
        c = out[k, 0]
        assert abs(c[L.XI]) < 1e-4 and abs(c[L.ETA]) < 1e-12
        # geometric spin -sin(gamma)/r on the left wheel, +sin(gamma)/r on the right
        assert_allclose(c[L.PHI], -(1 if k == 0 else -1) * np.sin(c[L.GAMMA]) / r, rtol=1e-3)
    assert_allclose(out[0, 0, L.FN], out[1, 0, L.FN], rtol=1e-12)
    assert_allclose(out[0, 0, L.FY], -out[1, 0, L.FY], rtol=1e-9)  # spin forces mirror


def test_semi_axes_round_trip():
    m = Material()
    for A, B in [(1.1, 3.0), (4.0, 1.0), (2.0, 2.0)]:
        p = ContactChain("hertz", "kalker_linear").solve(A, B, m, N=9e4)
        A2, B2 = curvatures_from_semi_axes(p["a"], p["b"], m, 9e4)
        assert_allclose([A2, B2], [A, B], rtol=1e-9)


def test_unknown_model_names():
    with pytest.raises(KeyError, match="unknown tangential model 'fastsimm'"):
        ContactChain("hertz", "fastsimm")
    with pytest.raises(KeyError, match="unknown normal model"):
        ContactChain("hurtz", "fastsim")


@pytest.mark.parametrize("tangential", ["kalker_linear", "fastsim", "polach"])
def test_running_backwards_is_the_mirror_in_x(geo, tangential):
    """Reversing the motion (V, all velocities) mirrors the problem in x: the lateral force
    from geometric spin stays, the longitudinal force from a braking torque flips with V."""
    m = Material()
    z, roll, out = geo.rest(0.002)
    pose = np.array([0.002, z - 5e-5, roll, 0.0])
    r = out[0, 0, L.R_ROLL]
    res = []
    for V in (20.0, -20.0):
        vel = np.array([V, 0.0, 0.0, 0.0, 0.999 * V / r, 0.0])  # rolling with a little slip
        o, _, _, _ = geo.evaluate(*pose, vel=vel, V=V, mp=model_params(m, 0.3, "hertz", tangential))
        res.append(o[:, 0, [L.FX, L.FY, L.MZ]].copy())
    assert_allclose(res[1][:, 1], res[0][:, 1], rtol=1e-9)  # Fy unchanged
    assert_allclose(res[1][:, 0], -res[0][:, 0], rtol=1e-9)  # Fx opposes the (reversed) slip
