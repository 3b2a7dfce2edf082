"""Closed forms of the law (eqs. 3-5) and the mixing rule between phases."""
import math

import numpy as np
import pytest

from lmpdem.model.contact import (Interaction, break_mode, cohesion_limit, normal_stiffness,
                            shear_limit, shear_stiffness, tensile_limit)
from lmpdem import Material
from lmpdem.verify.pair import RA, RB


def test_stiffness_and_limits_of_the_verification_pair():
    # K_n = 15e9 * 2 * 1e-3 * 2e-3 / 3e-3 = 2e7 N/m; equal radii: K_n = E_c R
    assert normal_stiffness(15e9, RA, RB) == pytest.approx(2e7, rel=1e-15)
    assert normal_stiffness(15e9, RA, RA) == pytest.approx(15e9 * RA, rel=1e-15)
    assert shear_stiffness(15e9, 0.2, RA, RB) == pytest.approx(4e6, rel=1e-15)
    assert tensile_limit(25e6, RA, RB) == pytest.approx(25.0, rel=1e-15)
    assert cohesion_limit(140e6, RA, RB) == pytest.approx(140.0, rel=1e-15)


def test_shear_limit_follows_normal_force_and_never_negative():
    t = math.tan(math.radians(30))
    assert shear_limit(140e6, t, 50.0, RA, RB) == pytest.approx(140 + 50 * t)
    assert shear_limit(140e6, t, -10.0, RA, RB) == pytest.approx(140 - 10 * t)
    assert shear_limit(140e6, t, -1e6, RA, RB) == 0.0


def test_break_mode_tension_first_then_shear():
    t = math.tan(math.radians(30))
    fn = np.array([0.0, -25.0, -24.0, 10.0, 10.0])
    fs = np.array([0.0, 0.0, 200.0, 145.0, 146.0])
    assert break_mode(fn, fs, 25e6, 140e6, t, RA, RB).tolist() == [0, 1, 2, 0, 2]


def test_mixing_rule():
    a = Material(E_c=50e9, cohesion=140e6, tensile=25e6, friction_deg=30, name="agg")
    b = Material(E_c=10e9, cohesion=100e6, tensile=15e6, friction_deg=20, name="cem")
    it = Interaction.between(a, b)
    assert it.E_c == pytest.approx(2 * 50e9 * 10e9 / 60e9)
    assert (it.cohesion, it.tensile) == (100e6, 15e6)
    assert it.tan_mu == pytest.approx(math.tan(math.radians(20)))
    assert Interaction.between(a, a) == Interaction.of(a)
