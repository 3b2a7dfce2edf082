"""Scene validation and the bonding of touching pairs."""
import numpy as np
import pytest

from lmpdem import ParameterError, Scene
from lmpdem.model.scene import element_mass, touching_pairs


def test_negative_radius_is_refused_with_range():
    with pytest.raises(ParameterError, match=r"radius = -0.001 m is outside the allowed range \(0, inf\)"):
        Scene([[0, 0, 0], [1, 0, 0]], [1e-3, -1e-3])


def test_bad_bonds_and_2d_positions():
    with pytest.raises(ParameterError, match="itself"):
        Scene([[0, 0, 0], [1, 0, 0]], [1, 1], bonds=[[0, 0]])
    with pytest.raises(ParameterError, match="duplicate"):
        Scene([[0, 0, 0], [1, 0, 0]], [1, 1], bonds=[[0, 1], [1, 0]])
    with pytest.raises(ParameterError, match="z must be 0"):
        Scene([[0, 0, 1e-3]], [1e-3], dimension=2)


def test_masses_3d_and_2d_cylinder():
    r = np.array([1e-3])
    assert element_mass(r, 2500, 3)[0] == pytest.approx(4 / 3 * np.pi * 1e-9 * 2500)
    # 2D element: a cylinder as long as its diameter, m = pi r^2 * 2r * rho
    assert element_mass(r, 2500, 2)[0] == pytest.approx(np.pi * 1e-6 * 2e-3 * 2500)


def test_touching_pairs_includes_overlaps_and_gaps_within_tolerance():
    x = np.array([[0, 0, 0], [2e-3, 0, 0], [4.09e-3, 0, 0], [0, 1.9e-3, 0]])
    r = np.full(4, 1e-3)
    assert touching_pairs(x, r).tolist() == [[0, 1], [0, 3]]
    assert touching_pairs(x, r, tolerance=0.1).tolist() == [[0, 1], [0, 3], [1, 2]]
