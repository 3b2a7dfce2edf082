"""The verification pair, defined once for ``lmpdem verify``, the test suite and the plugin
benchmarks: sphere A of radius R_A = 1 mm at the origin, B of R_B = 2 mm touching it on +x, of
the paper's one-phase concrete (``CONCRETE``: E_c 15 GPa, nu_c 0.2, mu 30 deg, T 25 MPa,
C 140 MPa, rho 2500 kg/m^3), and the closed forms of its bond (eqs. 3-5).
"""
from __future__ import annotations

import math

import numpy as np

from ..model.contact import Interaction, cohesion_limit, normal_stiffness, shear_stiffness, tensile_limit
from ..model.material import CONCRETE
from ..model.scene import Scene, element_mass

RA, RB = 1e-3, 2e-3
MAT = CONCRETE
INTER = Interaction.of(MAT)
KN = float(normal_stiffness(MAT.E_c, RA, RB))              # 2e7 N/m
KS = float(shear_stiffness(MAT.E_c, MAT.nu_c, RA, RB))     # 4e6 N/m
FT = float(tensile_limit(MAT.tensile, RA, RB))             # 25 N: the pull that breaks the bond
FC = float(cohesion_limit(MAT.cohesion, RA, RB))           # 140 N: its shear strength at F_n = 0


def pair_scene(ra=RA, rb=RB, distance=None, bonded=True) -> Scene:
    """The pair as a scene (roles 'a' and 'b'), at ``distance`` (default: touching)."""
    d = ra + rb if distance is None else distance
    return Scene(positions=[[0, 0, 0], [d, 0, 0]], radii=[ra, rb], phases=(MAT,),
                 bonds=[[0, 1]] if bonded else None, roles=("a", "b"), role=[0, 1])


def masses(ra=RA, rb=RB):
    return element_mass(np.array([ra, rb]), MAT.density, 3)


def omega_normal(ra=RA, rb=RB):
    """Angular frequency of the pair's normal mode, sqrt(K_n / m_eff)."""
    m = masses(ra, rb)
    return math.sqrt(normal_stiffness(MAT.E_c, ra, rb) / (m[0] * m[1] / (m[0] + m[1])))
