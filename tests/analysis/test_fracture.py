"""The closed forms of the splitting and bending tests (lmpdem.analysis.fracture): Hondros' strip solution against the
point-load (Frocht) stresses and the disc's equilibrium, Timoshenko's beam in its limits, the
Love-Weber stress of grains with known forces."""
import math

import numpy as np
import pytest
from scipy.integrate import quad

from lmpdem import ParameterError
from lmpdem.analysis.fracture import (hondros, hondros_centre, splitting_strength, stress_from_contacts,
                                      timoshenko_deflection, timoshenko_stiffness)

D, T, F = 0.15, 0.02, 1e4


def frocht(r, diameter):
    """The point-load stresses (sigma_x, sigma_y) along a diameter (Frocht 1948)."""
    s = 2 * F / (math.pi * D * T)
    if diameter == "horizontal":
        return s * ((1 - r ** 2) / (1 + r ** 2)) ** 2, -s * (4 / (1 + r ** 2) ** 2 - 1)
    return s * np.ones_like(r), -s * (3 + r ** 2) / (1 - r ** 2)


def test_the_centre_and_the_splitting_strength_are_the_point_load_forms():
    sx, sy = hondros_centre(F, D, T)
    assert sx == pytest.approx(splitting_strength(F, D, T)) and sy == pytest.approx(-3 * sx)
    assert sx == pytest.approx(2 * F / (math.pi * D * T))


@pytest.mark.parametrize("diameter", ["horizontal", "loaded"])
def test_hondros_tends_to_the_point_load_stresses_as_the_strip_narrows(diameter):
    r = np.linspace(-0.9, 0.9, 37)
    scale = 2 * F / (math.pi * D * T)
    errors = []
    for b in (D * 1e-3, D * 1e-4):
        got, want = hondros(F, D, T, b, r, diameter), frocht(r, diameter)
        errors.append([np.max(np.abs(g - w)) / scale for g, w in zip(got, want)])
    # the difference falls as (b / D)^2: 1e-4 of the point-load stress at b = D / 1e4 (measured
    # 1.2e-5 at r = 0.9 of the loaded diameter, 1.2e-8 on the horizontal one)
    assert np.all(np.array(errors[1]) < 1e-4), errors
    assert np.all(np.array(errors[0]) / np.array(errors[1]) > 90), errors
    sx, sy = hondros(F, D, T, D / 12, r, diameter)
    assert np.allclose(sx, sx[::-1]) and np.allclose(sy, sy[::-1])   # even in r


def test_hondros_keeps_the_disc_in_equilibrium_and_its_boundary_conditions():
    b = D / 12
    a, p = math.asin(b / D), F / (b * T)
    centre = [np.array(hondros(F, D, T, b, [0.0], k)).ravel() for k in ("horizontal", "loaded")]
    assert np.allclose(*centre)
    sx, _ = hondros(F, D, T, b, [-1.0, 1.0], "horizontal")      # the free rim: no radial stress
    assert np.allclose(sx, 0.0, atol=1e-9 * p)
    _, sy = hondros(F, D, T, b, [-1.0, 1.0], "loaded")          # under the strip: the pressure
    assert np.allclose(sy, -p)
    R = D / 2
    # the upper half: the vertical stress on the horizontal diameter carries the load
    lift = quad(lambda x: hondros(F, D, T, b, [x / R], "horizontal")[1][0], -R, R)[0] * T
    assert lift == pytest.approx(-F, rel=1e-9)
    # the left half: the horizontal stress on the loaded diameter balances the strips' push
    push = quad(lambda y: hondros(F, D, T, b, [y / R], "loaded")[0][0], -R, R, limit=200)[0] * T
    assert push == pytest.approx(-2 * p * R * T * (1 - math.cos(a)), rel=1e-6)


def test_hondros_refuses_strips_wider_than_the_disc_and_points_outside():
    with pytest.raises(ParameterError, match="strip width"):
        hondros(F, D, T, D, [0.0])
    with pytest.raises(ParameterError, match="r must lie"):
        hondros(F, D, T, D / 12, [1.5])


def test_timoshenko_is_euler_bernoulli_for_a_slender_beam_and_adds_the_shear_term():
    E, nu, h, t = 30e9, 0.2, 0.08, 0.05
    for S in (0.24, 2.4, 24.0):
        bending = S ** 3 / (48 * E * t * h ** 3 / 12)
        got = timoshenko_deflection(1.0, S, h, t, E, nu)
        # shear over bending: E h^2 / (kappa G S^2) = 2.4 (1 + nu) (h / S)^2
        assert got / bending - 1 == pytest.approx(2.4 * (1 + nu) * (h / S) ** 2, rel=1e-12)
        assert timoshenko_stiffness(S, h, t, E, nu) == pytest.approx(1 / got, rel=1e-12)
    assert timoshenko_deflection(2.0, 0.24, h, t, E, nu) == pytest.approx(2 * timoshenko_deflection(1.0, 0.24, h, t, E, nu))
    with pytest.raises(ParameterError, match="nu in"):
        timoshenko_deflection(1.0, 0.24, h, t, E, 0.5)


def test_two_grains_pressed_together_give_a_compressive_stress_along_their_line():
    R, Fc, V = 1e-3, 50.0, 4e-6 * 0.01
    for angle in (0.0, 0.3, 1.2):
        n = np.array([math.cos(angle), math.sin(angle)])
        # the force on a from b pushes a away from b; the branch runs from a to b
        s = stress_from_contacts([R * n], [-Fc * n], [2 * R * n], V)
        assert s == pytest.approx(-2 * R * Fc / V * np.outer(n, n), rel=1e-12, abs=1e-9)
        # the same contact seen from b: the same stress
        assert np.allclose(stress_from_contacts([R * n], [Fc * n], [-2 * R * n], V), s)
        assert np.trace(s) == pytest.approx(-2 * R * Fc / V) and np.allclose(s, s.T)
    # a bond in tension along x and a contact in compression along y, in 3D
    s = stress_from_contacts(np.zeros((2, 3)), [[10.0, 0, 0], [0, -20.0, 0]], [[1e-3, 0, 0], [0, 2e-3, 0]], 1e-6)
    assert np.allclose(s, np.diag([1e4, -4e4, 0.0]))
    with pytest.raises(ParameterError, match="same"):
        stress_from_contacts(np.zeros((1, 2)), np.zeros((1, 2)), np.zeros((1, 3)), 1.0)
