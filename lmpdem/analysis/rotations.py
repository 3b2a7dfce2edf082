"""Resultant rotations of the grains since the start, from their orientation quaternions (the
paper's Figs. 17 and 18).  Angles in radians."""
from __future__ import annotations

import numpy as np

from ..errors import ParameterError


def rotation_angle(quat, dimension: int = 2) -> np.ndarray:
    """Rotation of each grain from its start orientation [rad], from unit quaternions (N, 4)
    (w, i, j, k).  2D: signed, about the out-of-plane axis z (counter-clockwise positive) in
    (-pi, pi]; 3D: the magnitude of the rotation, in [0, pi]."""
    q = np.asarray(quat, float)
    if int(dimension) == 2:
        return 2.0 * np.arctan2(q[:, 3], q[:, 0]) if len(q) else np.zeros(0)
    return 2.0 * np.arctan2(np.linalg.norm(q[:, 1:], axis=1), np.abs(q[:, 0]))


def frame_rotations(frame, dimension: int) -> np.ndarray:
    """``rotation_angle`` of every grain of a frame; ParameterError if the snapshot holds no
    orientations (results files written before lmpdem recorded ``quat``)."""
    if frame.quat is None:
        raise ParameterError("the snapshots hold no orientations (quat): rerun the case with "
                             "this version of lmpdem to get rotations")
    return rotation_angle(frame.quat, dimension)


def rotation_series(frames, ids, dimension: int) -> tuple[np.ndarray, np.ndarray]:
    """Strain magnitude of each frame (F,) and the rotation [rad] of grains ``ids`` in each
    (F, len(ids)); 2D angles unwrapped from frame to frame (a grain may turn past pi)."""
    strain = np.array([abs(f.strain) for f in frames])
    rot = np.array([frame_rotations(f, dimension)[f.index(ids)] for f in frames])
    rot = rot.reshape(len(frames), len(ids))
    return strain, np.unwrap(rot, axis=0) if int(dimension) == 2 else rot


def most_rotated(frame, dimension: int, count: int = 3, among=None) -> np.ndarray:
    """Ids of the ``count`` grains that turned most by ``frame`` (the spheres 'a', 'b', 'c' of
    Fig. 18), largest first, among the grains of mask ``among`` (default: the specimen's grains
    still held by two intact bonds: a grain freed by a crack may spin on its contacts and
    sliding bonds)."""
    among = frame.specimen & (frame.interactions(("intact",)) >= 2) if among is None else among
    rot = np.abs(frame_rotations(frame, dimension))
    rot[~among] = -1.0
    return frame.ids[np.argsort(rot)[::-1][:count]]
