"""The plates of a specimen: which model loads its ends, and how thick the plate layers are.

The models (what each is physically, and how it is driven: ``run.loading``):
* ``grains`` (default, the paper's): the grain layers at the bottom and top faces, every grain
  driven along the axis and free across it: smooth, horizontally free plates glued to the
  specimen;
* ``rigid``: the same layers, each moving as one rigid body: confined ends;
* ``wall``: no plate grains, flat frictionless platens without glue (compression only).
SI units.
"""
from __future__ import annotations

from dataclasses import dataclass

from ..errors import ParameterError
from ..params import check, param

PLATE_MODELS = ("grains", "rigid", "wall")
#: the roles of a specimen's grains: the concrete and the grain layers of the two plates
ROLES = ("specimen", "plate_bottom", "plate_top")


@dataclass(frozen=True)
class Plates:
    """The boundary that loads the specimen (see the module docstring).

    model: "grains" (default), "rigid" or "wall".
    thickness: grains and rigid: the grains whose centres lie within this distance [m] of the
      bottom / top face form the plates; default d_max / 2.  Not used by "wall"."""

    model: str = param("grains", "grains: every plate grain driven axially and free across (the "
                       "paper's smooth plates); rigid: each plate one rigid body (confined ends); "
                       "wall: flat frictionless platens, no glue (compression only)",
                       choices=PLATE_MODELS)
    thickness: float | None = param(None, "grains/rigid: grains with centres this close to the "
                                    "bottom/top face form the plates; default d_max/2", "m", lo=0,
                                    lo_open=True)

    def __post_init__(self):
        check(self, "plates")

    @property
    def has_grains(self) -> bool:
        return self.model != "wall"

    def layer(self, d_max: float) -> float:
        """Thickness [m] of each plate's grain layer (0 for walls)."""
        if not self.has_grains:
            return 0.0
        return 0.5 * d_max if self.thickness is None else self.thickness

    def check_grains(self, scene) -> None:
        """Plates of grains need grains: a specimen without any near a face (an imported
        packing) would run to its end with no load on it."""
        if not self.has_grains:
            return
        empty = [r for r in ROLES[1:] if r not in scene.roles or not len(scene.indices(r))]
        if empty:
            raise ParameterError(f"the specimen has no grains in {' or '.join(empty)} (no grain "
                                 "centre within plates.thickness of that face): raise "
                                 "plates.thickness, or use plates.model = 'wall'")

    def check_mode(self, mode: str) -> None:
        if self.model == "wall" and mode == "tension":
            raise ParameterError("plates.model = 'wall' only pushes (frictionless platens without "
                                 "glue): a tension test needs plates.model = 'grains' or 'rigid'")
