"""The plates of a specimen: which apparatus loads its ends (``lmpdem.apparatus``: what each
is physically and how it is driven), and how thick the plate layers are.  SI units.
"""
from __future__ import annotations

from dataclasses import dataclass

from ..apparatus import APPARATUS, ROLES, Apparatus
from ..params import check, param

PLATE_MODELS = tuple(APPARATUS)
__all__ = ["PLATE_MODELS", "ROLES", "Plates"]


@dataclass(frozen=True)
class Plates:
    """The boundary that loads the specimen (``apparatus`` builds it).

    model: the name of an apparatus (``lmpdem.apparatus.APPARATUS``), default "grains".
    thickness: apparatus with grain layers: the grains whose centres lie within this distance
      [m] of the bottom / top face form the plates; default d_max / 2.
    friction: mu_p between the plates and the specimen (0: smooth), for the apparatus that
      have it (``Apparatus.frictional``); the others refuse it.
    confinement: the lateral pressure sigma_3 [Pa] of the apparatus that hold one
      (``Apparatus.confining``); the others refuse it."""

    model: str = param("grains", "; ".join(f"{n}: {c.description}" for n, c in APPARATUS.items()),
                       choices=PLATE_MODELS)
    thickness: float | None = param(None, "grains/rigid: grains with centres this close to the "
                                    "bottom/top face form the plates; default d_max/2", "m", lo=0,
                                    lo_open=True)
    friction: float = param(0.0, "wall: Coulomb friction coefficient mu_p of the platens with the "
                            "grains (tangential stiffness nu_c K_n); 0: smooth", lo=0)
    confinement: float = param(0.0, "confined: the lateral pressure sigma_3 the servo-controlled side "
                               "platens hold (first on every face, then through the axial drive); "
                               "0: unconfined", "Pa", lo=0)

    def __post_init__(self):
        check(self, "plates")
        self.apparatus   # an apparatus without friction (confinement) refuses plates.friction (confinement) > 0

    @property
    def apparatus(self) -> Apparatus:
        return APPARATUS[self.model](self.thickness, self.friction, self.confinement)

    @property
    def has_grains(self) -> bool:
        return self.apparatus.has_grains

    def layer(self, d_max: float) -> float:
        """Thickness [m] of each plate's grain layer (0: none)."""
        return self.apparatus.layer(d_max)
