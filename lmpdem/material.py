"""Contact materials of the cohesive-frictional law (Nitka & Tejchman, eqs. 3-5).

All values SI: moduli and strengths in Pa, density in kg/m^3, friction angle in degrees.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

from .errors import check_nonnegative, check_positive, check_range


@dataclass(frozen=True)
class Material:
    """Parameters of one phase (or of one kind of contact, e.g. an ITZ).

    E_c: modulus of the grain contact [Pa], K_n = E_c*2*R_A*R_B/(R_A+R_B)
    nu_c: stiffness ratio K_s/K_n [-] (the paper's "Poisson's ratio of the contact")
    friction_deg: inter-particle friction angle mu [deg], Coulomb tan(mu)
    cohesion: C [Pa], cohesive shear force C*R_min^2
    tensile: T [Pa], tensile strength T*R_min^2
    density: rho [kg/m^3]
    """

    E_c: float = 15e9
    nu_c: float = 0.2
    friction_deg: float = 30.0
    cohesion: float = 140e6
    tensile: float = 25e6
    density: float = 2500.0
    name: str = "concrete"

    def __post_init__(self):
        check_positive(f"{self.name}.E_c", self.E_c, "Pa")
        check_range(f"{self.name}.nu_c", self.nu_c, 0.0, 1.0)
        check_range(f"{self.name}.friction_deg", self.friction_deg, 0.0, 90.0, hi_open=True, unit="deg")
        check_nonnegative(f"{self.name}.cohesion", self.cohesion, "Pa")
        check_nonnegative(f"{self.name}.tensile", self.tensile, "Pa")
        check_positive(f"{self.name}.density", self.density, "kg/m^3")

    @property
    def tan_mu(self) -> float:
        return math.tan(math.radians(self.friction_deg))


#: The paper's one-phase concrete (section 3).
CONCRETE = Material()
