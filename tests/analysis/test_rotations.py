"""Rotations from orientation quaternions: signed about z in 2D, magnitudes in 3D, series
unwrapped past half a turn, the most rotated of the held grains."""
import numpy as np
import pytest

from lmpdem.analysis.readers import Frame
from lmpdem.analysis.rotations import most_rotated, rotation_angle, rotation_series


def about(axis, angle):
    axis = np.asarray(axis, float) / np.linalg.norm(axis)
    return np.concatenate([[np.cos(angle / 2)], np.sin(angle / 2) * axis])


def test_angles_from_quaternions():
    angles = np.array([0.0, 0.01, -0.3, 2.5])
    q = np.array([about([0, 0, 1], a) for a in angles])
    assert rotation_angle(q, 2) == pytest.approx(angles, abs=1e-14)
    q3 = np.array([about([1, 2, -2], a) for a in angles])
    assert rotation_angle(q3, 3) == pytest.approx(np.abs(angles), abs=1e-14)
    assert rotation_angle(-q3, 3) == pytest.approx(np.abs(angles), abs=1e-14)   # same rotation


def frame(angles, strain, pairs=((0, 1), (0, 2), (1, 2))):
    n = len(angles)
    f = Frame(step=0, time=0.0, strain=strain, stress=0.0, ids=np.arange(1, n + 1),
              x=np.zeros((n, 2)), radius=np.ones(n), role=np.zeros(n, int),
              quat=np.array([about([0, 0, 1], a) for a in angles]))
    f.pairs["bonds"] = f.pairs["intact"] = (np.array(pairs), np.ones(len(pairs)))
    return f


def test_series_unwraps_and_the_loose_grain_is_not_chosen():
    turns = np.linspace(0, 5.0, 6)               # grain 1 turns past pi
    frames = [frame([a, 0.1 * a, -0.2 * a, 3.0], -1e-4 * k) for k, a in enumerate(turns)]
    strain, rot = rotation_series(frames, [1, 3], 2)
    assert strain == pytest.approx(1e-4 * np.arange(6))
    assert rot[:, 0] == pytest.approx(turns) and rot[:, 1] == pytest.approx(-0.2 * turns)
    # grain 4 has no bond: it spins freely and is not one of 'a', 'b', 'c'
    f = frames[2]
    f.pairs["contacts"] = (np.array([[3, 0]]), np.ones(1))
    assert list(most_rotated(f, 2)) == [1, 3, 2]
    assert list(most_rotated(f, 2, among=np.ones(4, bool))) == [4, 1, 3]
