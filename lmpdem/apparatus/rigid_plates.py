"""``rigid``: the grain layers at the bottom and top faces, each moving as one rigid body (axial
velocity prescribed, free to translate across the axis, no rotation).  The glue bonds then hold
the end faces at the plate's width: confined ends.  SI units.
"""
from __future__ import annotations

from ..engine.operations import RigidPlates as RigidBodies
from .base import PLATE_ROLES, Apparatus


class RigidGrainPlates(Apparatus):
    name = "rigid"
    description = "each plate one rigid body (confined ends)"

    def operations(self, velocity, axis, dimension, damping, adaptive_velocity=None):
        return {"plates": RigidBodies(PLATE_ROLES["bottom"], (PLATE_ROLES["top"],), (0.0, velocity),
                                      axis, dimension)}
