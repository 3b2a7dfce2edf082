"""``wall``: no plate grains; two flat frictionless platens (plugin fix ``lmpdem/platen``) with the
contact law's stiffness against a flat, K_n = 2 E_c R, no glue: the smooth steel plate of a lab
test.  Compression only.  The platens are fixes that move themselves (no stage operation).
SI units.
"""
from __future__ import annotations

import numpy as np

from ..engine import ids
from ..engine.commands import num
from .base import Apparatus


class Platens(Apparatus):
    name = "wall"
    description = "flat frictionless platens, no glue (compression only)"
    has_grains = False
    modes = ("compression",)

    def fixes(self, axis, height, velocity, wall_moduli):
        dim = "xyz"[axis]
        moduli = " ".join(num(e) for e in wall_moduli)
        return [f"fix {ids.PLATE_FIXES['bottom']} specimen lmpdem/platen {dim} lower 0.0 0.0 {moduli}",
                f"fix {ids.PLATE_FIXES['top']} specimen lmpdem/platen {dim} upper "
                f"{num(height)} {num(velocity)} {moduli}"]

    def wall_springs(self, axis, height, positions, radii, moduli):
        h = np.asarray(positions)[:, axis]
        r = np.asarray(radii)
        touch = np.flatnonzero((h - r <= 0.0) | (h + r >= height))
        return touch, 2.0 * np.asarray(moduli)[touch] * r[touch]

    def energies(self, engine, damping):
        n = ids.PLATE_VECTOR.upto("wall_energy")
        return {"E_wall": sum(float(engine.fix_vector(fid, n)[-1])
                              for fid in ids.PLATE_FIXES.values())}

    def yade(self):
        return {"driven_grains": False, "platens": True}
