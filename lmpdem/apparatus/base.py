"""The apparatus of a test: the boundary that loads the specimen, as one strategy object.

An apparatus owns everything of its boundary: the layer of grains it takes from the specimen
(``layer``, ``check_grains``), which tests it can run (``check``), the operations that drive
its grains during a stage (``operations``), its fixes (``fixes``: ids ``engine.ids.PLATE_FIXES``,
whose vector ``engine.ids.PLATE_VECTOR`` is work, axial force, velocity, displacement), the
springs its platens add to the stability limit (``wall_springs``), its terms of the energy
balance (``energies``) and its YADE counterpart (``yade``).  No code outside an apparatus'
module branches on its name; ``APPARATUS`` (the package) is the registry.  SI units.
"""
from __future__ import annotations

from typing import ClassVar

from ..engine import ids
from ..errors import ParameterError

#: the roles of a specimen's grains: the concrete and the grain layers of the two plates
ROLES = ("specimen", "plate_bottom", "plate_top")
PLATE_ROLES = {"bottom": ROLES[1], "top": ROLES[2]}
MODES = ("compression", "tension")


class Apparatus:
    """Base: an apparatus of two plates at the bottom and top faces of the specimen.

    thickness: the grains whose centres lie within this distance [m] of a face form that
    face's plate (None: d_max / 2); apparatus without grain layers ignore it.
    friction: the coefficient of friction between the plates and the specimen, refused (above 0)
    by an apparatus whose plates have none (``frictional``).
    confinement: the lateral pressure sigma_3 [Pa] of an apparatus that holds one
    (``confining``), refused (above 0) by the others."""

    name: ClassVar[str] = ""
    #: one line: what the boundary is physically (the scene file's plates.model doc)
    description: ClassVar[str] = ""
    #: the plates are layers of the specimen's grains
    has_grains: ClassVar[bool] = True
    #: the test modes the apparatus can load
    modes: ClassVar[tuple[str, ...]] = MODES
    #: the top plate's speed can follow fix lmpdem/adaptive (loading.adaptive_rate)
    adaptive: ClassVar[bool] = False
    #: the plates can have friction with the specimen (plates.friction)
    frictional: ClassVar[bool] = False
    #: lateral platens hold a confining pressure (plates.confinement)
    confining: ClassVar[bool] = False

    def __init__(self, thickness: float | None = None, friction: float = 0.0, confinement: float = 0.0):
        if friction and not self.frictional:
            raise ParameterError(f"plates.friction = {friction:g} needs plates.model = "
                                 f"{' or '.join(repr(n) for n, c in _registry().items() if c.frictional)}: "
                                 f"{self.name!r} has no friction with the specimen")
        if confinement and not self.confining:
            raise ParameterError(f"plates.confinement = {confinement:g} Pa needs plates.model = "
                                 f"{' or '.join(repr(n) for n, c in _registry().items() if c.confining)}: "
                                 f"{self.name!r} has no lateral platens")
        self.thickness = thickness
        self.friction = friction
        self.confinement = confinement

    def check_outline(self, outline) -> None:
        """Refuse a specimen outline this apparatus cannot load (before anything is packed)."""

    def mount(self, outline, depth_2d: float) -> None:
        """Fit the apparatus to the specimen's ``outline`` (``depth_2d`` [m]: a 2D specimen's
        depth) before its fixes are asked for."""
        self.check_outline(outline)

    def layer(self, d_max: float) -> float:
        """Thickness [m] of each plate's grain layer (0: none)."""
        if not self.has_grains:
            return 0.0
        return 0.5 * d_max if self.thickness is None else self.thickness

    def check(self, mode: str, adaptive: bool = False) -> None:
        """Refuse a test this apparatus cannot load (before anything is packed)."""
        if mode not in self.modes:
            raise ParameterError(f"plates.model = {self.name!r} only loads in {' and '.join(self.modes)}; "
                                 f"a {mode} test needs plates.model = "
                                 f"{' or '.join(repr(n) for n in _able(mode))}")
        if adaptive and not self.adaptive:
            raise ParameterError(f"loading.adaptive_rate needs plates.model = "
                                 f"{' or '.join(repr(n) for n in _able(mode, adaptive=True))} (got {self.name!r})")

    def check_grains(self, scene) -> None:
        """Plates of grains need grains: a specimen without any near a face (an imported
        packing) would run to its end with no load on it."""
        if not self.has_grains:
            return
        empty = [r for r in ROLES[1:] if r not in scene.roles or not len(scene.indices(r))]
        if empty:
            raise ParameterError(f"the specimen has no grains in {' or '.join(empty)} (no grain "
                                 "centre within plates.thickness of that face, and within "
                                 "specimen.strip_width of a disc's or beam's strips): raise "
                                 "plates.thickness (or the strip width), or use a plates.model "
                                 "without grain layers")

    def operations(self, velocity: float, axis: int, dimension: int, damping: float,
                   adaptive_velocity: float | None = None) -> dict:
        """The stage operations that hold the bottom plate and drive the top one at
        ``velocity`` [m/s] along ``axis`` (``adaptive_velocity``: the start speed of a plate
        that follows fix lmpdem/adaptive); ``damping``: the model's Cundall damping."""
        return {}

    def fixes(self, axis: int, height: float, velocity: float, wall_moduli) -> list[str]:
        """The fixes ``ids.PLATE_FIXES``: here lmpdem/work on each grain layer (its work and
        reaction).  ``wall_moduli``: (E_c, nu_c) of each atom type against a platen."""
        dim = "xyz"[axis]
        return [f"fix {fid} {PLATE_ROLES[end]} lmpdem/work {dim}" for end, fid in ids.PLATE_FIXES.items()]

    def wall_springs(self, axis: int, height: float, positions, radii, moduli) -> tuple | None:
        """(particle indices, stiffness [N/m], axis of each or of all) of the platens' springs
        at the start, for the stability limit (None: no platens)."""
        return None

    def work(self, engine) -> float:
        """The plates' external work on the specimen [J]."""
        return sum(engine.fix_scalar(fid) for fid in ids.PLATE_FIXES.values())

    def energies(self, engine, damping: float) -> dict[str, float]:
        """What the apparatus adds to terms of the balance (``run.energy``) [J]."""
        return {}

    def driven_mass(self, scene) -> float:
        """Mass [kg] of the driven grains whose axial speed the drive changes (their kinetic
        energy is no state of the specimen): 0 where the drive is at constant speed."""
        return 0.0

    def yade(self) -> dict:
        """The apparatus in the YADE script (``io.yade_script``): ``driven_grains`` (the plate
        grains move with blocked axial DOFs) and ``platens`` (two boxes)."""
        raise ParameterError(f"plates.model = {self.name!r} has no YADE counterpart in export-yade: use "
                             f"{' or '.join(repr(n) for n, c in _registry().items() if c.yade is not Apparatus.yade)}")


def _registry() -> dict:
    from . import APPARATUS

    return APPARATUS


def _able(mode: str, adaptive: bool = False) -> list[str]:
    return [n for n, c in _registry().items() if mode in c.modes and (c.adaptive or not adaptive)]
