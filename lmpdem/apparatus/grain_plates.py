"""``grains`` (default, the paper's plates): the grain layers at the bottom and top faces.

Every plate grain has its axial velocity prescribed (bottom 0, top v), moves freely across the
axis on its own (with the Cundall damping of every grain, as YADE damps the free degrees of
freedom of a driven body) and does not rotate; grains of one plate do not touch each other.
The plate is glued to the specimen by the bonds the packing made (smooth: no shear stiffness,
no friction, a strength that never fails), so it pulls in tension and lets the specimen's end
faces spread: the paper's "ideally smooth", horizontally free boundaries.  SI units.
"""
from __future__ import annotations

from ..engine import ids
from ..engine.operations import PlateGrains
from .base import PLATE_ROLES, Apparatus


class GrainPlates(Apparatus):
    name = "grains"
    description = "every plate grain driven axially and free across (the paper's smooth plates)"
    adaptive = True

    def operations(self, velocity, axis, dimension, damping, adaptive_velocity=None):
        top_v, top_fix = velocity, ""
        if adaptive_velocity is not None:   # the speed follows fix lmpdem/adaptive (reporters)
            top_v, top_fix = adaptive_velocity, ids.ADAPT
        bottom, top = PLATE_ROLES["bottom"], PLATE_ROLES["top"]
        return {bottom: PlateGrains(bottom, 0.0, axis, damping),
                top: PlateGrains(top, top_v, axis, damping, velocity_fix=top_fix)}

    def energies(self, engine, damping):
        if damping <= 0:
            return {}
        tallies = [ids.tally(role) for role in PLATE_ROLES.values()]   # the operations' names
        n = ids.DAMP_VECTOR.upto("yade")
        return {"D_damping": sum(engine.fix_scalar(t) for t in tallies),
                "D_damping_yade": sum(float(engine.fix_vector(t, n)[-1]) for t in tallies)}

    def driven_mass(self, scene):
        return float(scene.masses()[scene.indices(PLATE_ROLES["top"])].sum())

    def yade(self):
        return {"driven_grains": True, "platens": False}
