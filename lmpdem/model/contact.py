"""The cohesive-frictional contact law in closed form (Nitka & Tejchman eqs. 1-5; YADE CohFrictMat).

These functions are the reference every engine path is verified against, and the source of the
per-interaction coefficients written into LAMMPS commands.  SI units: radii in m, forces in N,
stiffnesses in N/m.  Sign convention: a normal force F_n is positive in compression.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .material import Material


def normal_stiffness(E_c, ra, rb):
    """K_n = E_c * 2 R_A R_B / (R_A + R_B)  [N/m] (eq. 3)."""
    ra = np.asarray(ra, dtype=float)
    rb = np.asarray(rb, dtype=float)
    return E_c * 2.0 * ra * rb / (ra + rb)


def shear_stiffness(E_c, nu_c, ra, rb):
    """K_s = nu_c * K_n  [N/m] (eq. 3)."""
    return nu_c * normal_stiffness(E_c, ra, rb)


def tensile_limit(T, ra, rb):
    """F_n^min = T * R_min^2  [N]: a bond breaks when its tensile force reaches this (eq. 5)."""
    return T * np.minimum(ra, rb) ** 2


def cohesion_limit(C, ra, rb):
    """F_s^max = C * R_min^2  [N] (eq. 5)."""
    return C * np.minimum(ra, rb) ** 2


def shear_limit(C, tan_mu, fn, ra, rb):
    """Largest shear force an intact bond carries: C R_min^2 + F_n tan(mu), never below 0 (eq. 4).

    F_n is compressive positive, so tension lowers the limit."""
    return np.maximum(0.0, cohesion_limit(C, ra, rb) + np.asarray(fn, dtype=float) * tan_mu)


def break_mode(fn, fs, T, C, tan_mu, ra, rb):
    """Failure mode of intact bonds: 0 intact, 1 tension, 2 shear (tension is tested first).

    fn: normal force (compression positive), fs: shear force magnitude; arrays or scalars."""
    fn = np.asarray(fn, dtype=float)
    fs = np.asarray(fs, dtype=float)
    tension = -fn >= tensile_limit(T, ra, rb)
    shear = fs > shear_limit(C, tan_mu, fn, ra, rb)
    return np.where(tension, 1, np.where(shear, 2, 0))


@dataclass(frozen=True)
class Interaction:
    """Coefficients of one kind of interaction (a pair of phases, or an ITZ): per-contact values
    follow from these and the two radii."""

    E_c: float
    nu_c: float
    tan_mu: float
    cohesion: float
    tensile: float

    @classmethod
    def of(cls, mat: Material) -> "Interaction":
        return cls(mat.E_c, mat.nu_c, mat.tan_mu, mat.cohesion, mat.tensile)

    @classmethod
    def between(cls, a: Material, b: Material) -> "Interaction":
        """Mixing rule for a contact between two phases.

        Moduli combine as two springs in series (harmonic mean), which is YADE's CohFrictMat
        rule for equal radii; friction, cohesion and tensile strength take the smaller value,
        as the paper states for C and T."""
        if a == b:
            return cls.of(a)
        return cls(
            E_c=2 * a.E_c * b.E_c / (a.E_c + b.E_c),
            nu_c=0.0 if a.nu_c == 0 or b.nu_c == 0 else 2 * a.nu_c * b.nu_c / (a.nu_c + b.nu_c),
            tan_mu=min(a.tan_mu, b.tan_mu),
            cohesion=min(a.cohesion, b.cohesion),
            tensile=min(a.tensile, b.tensile),
        )

    def kn(self, ra, rb):
        return normal_stiffness(self.E_c, ra, rb)

    def ks(self, ra, rb):
        return shear_stiffness(self.E_c, self.nu_c, ra, rb)
