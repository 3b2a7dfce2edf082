"""Contact materials of the cohesive-frictional law (Nitka & Tejchman, eqs. 3-5).

All values SI: moduli and strengths in Pa, density in kg/m^3, friction angle in degrees.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

from ..params import check, param


@dataclass(frozen=True)
class Material:
    """Parameters of one phase (or of one kind of contact, e.g. an ITZ); SI units.  Defaults: the
    paper's one-phase concrete (section 3)."""

    E_c: float = param(15e9, "contact modulus, K_n = E_c 2 R_A R_B/(R_A+R_B)", "Pa", lo=0, lo_open=True)
    nu_c: float = param(0.2, "stiffness ratio K_s/K_n (the paper's Poisson's ratio of the contact)",
                        lo=0, hi=1)
    friction_deg: float = param(30.0, "friction angle mu (Coulomb tan mu)", "deg", lo=0, hi=90,
                                hi_open=True)
    cohesion: float = param(140e6, "C: cohesive shear force C R_min^2", "Pa", lo=0)
    tensile: float = param(25e6, "T: tensile strength T R_min^2", "Pa", lo=0)
    density: float = param(2500.0, "grain density", "kg/m^3", lo=0, lo_open=True)
    name: str = "concrete"

    def __post_init__(self):
        check(self, self.name)

    @property
    def tan_mu(self) -> float:
        return math.tan(math.radians(self.friction_deg))


#: The paper's one-phase concrete (section 3).
CONCRETE = Material()
