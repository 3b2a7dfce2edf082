"""``wall``: no plate grains; two flat platens (plugin fix ``lmpdem/platen``) with the contact
law's stiffness against a flat, K_n = 2 E_c R, no glue: the steel plate of a lab test.  Smooth
(plates.friction = 0, the fix of the frictionless platen, bit for bit) or with Coulomb friction
mu_p: a tangential spring K_s = nu_c K_n per touching grain (nu_c of the grain's phase), capped at
mu_p F_n; its stored energy joins E_wall and its slip D_friction in the balance.  Compression
only.  The platens are fixes that move themselves (no stage operation).  SI units.
"""
from __future__ import annotations

import math

import numpy as np

from ..engine import ids
from ..engine.commands import num
from .base import Apparatus


class Platens(Apparatus):
    name = "wall"
    description = "flat platens (frictionless unless plates.friction), no glue (compression only)"
    has_grains = False
    modes = ("compression",)
    frictional = True

    def fixes(self, axis, height, velocity, wall_moduli):
        dim = "xyz"[axis]
        args = " ".join(num(e) for e, _ in wall_moduli)
        if self.friction:
            args += f" friction {num(self.friction)} " + " ".join(num(nu) for _, nu in wall_moduli)
        return [f"fix {ids.PLATE_FIXES['bottom']} specimen lmpdem/platen {dim} lower 0.0 0.0 {args}",
                f"fix {ids.PLATE_FIXES['top']} specimen lmpdem/platen {dim} upper "
                f"{num(height)} {num(velocity)} {args}"]

    def wall_springs(self, axis, height, positions, radii, moduli):
        # the normal springs only: a tangential one with the grain's rotation, 3.5 nu_c K_n / m
        # (docs/plugin.md), stays below K_n / m while nu_c < 2/7
        h = np.asarray(positions)[:, axis]
        r = np.asarray(radii)
        touch = np.flatnonzero((h - r <= 0.0) | (h + r >= height))
        return touch, 2.0 * np.asarray(moduli)[touch] * r[touch], axis

    def energies(self, engine, damping):
        if not self.friction:
            n = ids.PLATE_VECTOR.upto("wall_energy")
            return {"E_wall": sum(float(engine.fix_vector(fid, n)[-1])
                                  for fid in ids.PLATE_FIXES.values())}
        v = ids.PLATEN_VECTOR
        rows = [engine.fix_vector(fid, v.upto("friction")) for fid in ids.PLATE_FIXES.values()]
        return {"E_wall": sum(float(r[v.index("wall_energy")] + r[v.index("shear_energy")]) for r in rows),
                "D_friction": sum(float(r[v.index("friction")]) for r in rows)}

    def yade(self):
        # a box of friction angle atan(mu_p) (YADE takes the smaller of the two materials') and
        # poisson 1: ks = nu_c kn to 1e-6, as the platen's young is 1e6 E_c
        return {"driven_grains": False, "platens": True, "platen_friction": math.atan(self.friction),
                "platen_poisson": 1.0 if self.friction else 0.0}
