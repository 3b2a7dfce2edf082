"""The apparatus of a test: the boundary that loads the specimen (``base.Apparatus``), one
class per module, registered here by the name ``plates.model`` takes."""
from __future__ import annotations

from .base import MODES, PLATE_ROLES, ROLES, Apparatus
from .confined import ConfinedPlatens
from .grain_plates import GrainPlates
from .platens import Platens
from .rigid_plates import RigidGrainPlates

APPARATUS = {cls.name: cls for cls in (GrainPlates, RigidGrainPlates, Platens, ConfinedPlatens)}

__all__ = ["APPARATUS", "MODES", "PLATE_ROLES", "ROLES", "Apparatus", "ConfinedPlatens", "GrainPlates",
           "Platens", "RigidGrainPlates"]
