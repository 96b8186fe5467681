"""Curving quantities of a batch row (railsim.results.metrics) against closed forms and standards."""

import math

import numpy as np
from numpy.testing import assert_allclose

from railsim.config.base import load_model
from railsim.config.track import TrackConfig
from railsim.profiles.profile import load_profile
from railsim.results.metrics import curve_window, flange_angle, nadal_limit
from railsim.track.alignment import Alignment

from tests.test_case import ROOT


def test_nadal_limit_of_the_usual_flange_angle_and_friction():
    # gamma = 70 deg, mu = 0.36: the Y/Q limit of 1.2 used in EN 14363's flange-climbing assessment
    assert_allclose(nadal_limit(math.radians(70.0), 0.36), 1.2003, atol=5e-5)
    # frictionless: tan(gamma); vertical flange: 1/mu
    assert_allclose(nadal_limit(math.radians(60.0), 0.0), math.sqrt(3.0), rtol=1e-12)
    assert_allclose(nadal_limit(math.radians(89.9999), 0.25), 4.0, rtol=1e-5)


def test_the_s1002_flange_angle_is_70_degrees():
    """EN 13715's S1002 flange face is inclined at 70 degrees."""
    assert_allclose(math.degrees(flange_angle(load_profile("S1002", "wheel"))), 70.0, atol=0.05)


def test_the_steady_window_is_the_circular_curve_past_its_settling_length():
    al = Alignment.from_config(load_model(ROOT / "tracks" / "seed001_R450.yaml", TrackConfig))
    s = np.array([0.0, 50.0, 80.5, 84.9, 85.1, 100.0, 119.9, 121.0, np.nan])
    # 30 m tangent + 50 m transition: the curve runs from 80 m to 120 m
    assert curve_window(s, al, settle=5.0).tolist() == [False, False, False, False, True, True, True, False, False]
    straight = Alignment.from_config(load_model(ROOT / "tracks" / "straight.yaml", TrackConfig))
    assert not curve_window(s, straight).any()
