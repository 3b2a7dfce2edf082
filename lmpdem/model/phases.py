"""One- and three-phase concrete, and the plates' grains, as phases with interaction rules.

One phase (section 3): E_c 15 GPa, nu_c 0.2, mu 30 deg, C 140 MPa, T 25 MPa, rho 2500 kg/m^3.

Three phases (section 3, "Effect of three phases"), by sphere diameter d:
  d >= d_itz (2 mm)             aggregate carrying an ITZ: every contact it takes part in is ITZ
  d_cement (1 mm) <= d < d_itz  aggregate   (E_c 50 GPa, C 140 MPa, T 25 MPa)
  d < d_cement                  cement matrix (E_c 10 GPa, C 140 MPa, T 25 MPa)
Contact rules: any contact of an ITZ-carrying aggregate sphere -> ITZ (E_c 5 GPa, C 100 MPa,
T 15 MPa); aggregate-aggregate -> aggregate; cement-cement -> cement; aggregate-cement -> moduli in
series, the smaller mu, C, T (Interaction.between).  The stiffness proportion aggregate : cement :
ITZ is 10 : 2 : 1 as in the paper.

Plates (the grain layers of an apparatus that has them, ``lmpdem.apparatus``; how they move is
the apparatus'): plate-specimen interactions are smooth (no shear stiffness, no friction) with the normal stiffness of the specimen grain's phase; a plate bond
(tension test: the specimen is glued) has a tensile strength of GLUE_STRENGTH, i.e. never breaks.
SI units.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .contact import Interaction
from ..errors import ParameterError
from ..params import check, param
from .material import CONCRETE, Material
from .scene import InteractionTable

GLUE_STRENGTH = 1e15   # Pa: T and C of plate bonds (the glue never fails)
PLATE = Material(E_c=CONCRETE.E_c, nu_c=0.0, friction_deg=0.0, cohesion=GLUE_STRENGTH,
                 tensile=GLUE_STRENGTH, density=7850.0, name="plate")

AGGREGATE = Material(E_c=50e9, nu_c=0.2, friction_deg=30.0, cohesion=140e6, tensile=25e6,
                     density=2500.0, name="aggregate")
CEMENT = Material(E_c=10e9, nu_c=0.2, friction_deg=30.0, cohesion=140e6, tensile=25e6,
                  density=2500.0, name="cement")
ITZ = Material(E_c=5e9, nu_c=0.2, friction_deg=30.0, cohesion=100e6, tensile=15e6,
               density=2500.0, name="itz")


@dataclass(frozen=True)
class PhaseModel:
    """Phases of a specimen; the last phase is always the plate."""

    kind: str = param("one", "one-phase ([material]) or three-phase ([aggregate], [cement], [itz])",
                      choices=("one", "three"))
    concrete: Material = CONCRETE    # one phase
    aggregate: Material = AGGREGATE  # three phases
    cement: Material = CEMENT
    itz: Material = ITZ
    d_itz: float = param(2e-3, "aggregate at/above this diameter carries an ITZ", "m", lo=0, lo_open=True)
    d_cement: float = param(1e-3, "cement matrix below this diameter", "m", lo=0, lo_open=True)

    def __post_init__(self):
        check(self, "phases")
        if self.kind == "three" and not self.d_cement < self.d_itz:
            raise ParameterError(f"phases.d_cement = {self.d_cement} m must be below "
                                 f"phases.d_itz = {self.d_itz} m")

    @property
    def names(self) -> tuple[str, ...]:
        return ("concrete", "plate") if self.kind == "one" else \
            ("aggregate_itz", "aggregate", "cement", "plate")

    @property
    def materials(self) -> tuple[Material, ...]:
        if self.kind == "one":
            return (self.concrete, self._plate(self.concrete))
        agg_itz = Material(**{**self.aggregate.__dict__, "name": "aggregate_itz"})
        return (agg_itz, self.aggregate, self.cement, self._plate(self.aggregate))

    @staticmethod
    def _plate(mat: Material) -> Material:
        return Material(E_c=mat.E_c, nu_c=0.0, friction_deg=0.0, cohesion=GLUE_STRENGTH,
                        tensile=GLUE_STRENGTH, density=PLATE.density, name="plate")

    @property
    def plate_phase(self) -> int:
        return len(self.names) - 1

    def assign(self, diameters) -> np.ndarray:
        """Phase index of every sphere (plates are assigned later, by position)."""
        d = np.asarray(diameters, dtype=float)
        if self.kind == "one":
            return np.zeros(len(d), dtype=np.int64)
        return np.where(d >= self.d_itz, 0, np.where(d >= self.d_cement, 1, 2)).astype(np.int64)

    def interactions(self) -> InteractionTable:
        mats = self.materials
        n = len(mats)
        explicit = {}
        if self.kind == "three":
            itz = Interaction.of(self.itz)
            for k in range(n - 1):
                explicit[(0, k)] = itz
        plate = self.plate_phase
        for k in range(n):
            other = mats[k] if k != plate else mats[0]
            explicit[(k, plate)] = Interaction(E_c=other.E_c, nu_c=0.0, tan_mu=0.0,
                                               cohesion=GLUE_STRENGTH, tensile=GLUE_STRENGTH)
        return InteractionTable(mats, explicit)
