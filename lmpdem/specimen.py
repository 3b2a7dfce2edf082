"""Concrete specimens: grading -> packing -> phases -> plates -> bonds -> Scene.

After settling every touching (or overlapping) pair gets a bond whose rest length is its current
distance, so the specimen starts stress-free ("all contact forces between spheres were deleted");
the friction angle then takes its final value through the phase materials.  The grains whose
centres lie within ``plate_thickness`` of the bottom / top face become the rigid plates
(roles "plate_bottom" / "plate_top"); plate grains are not bonded to each other.  SI units.
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from .errors import ParameterError, check_choice, check_range
from .geometry import Outline
from .grading import GradingCurve, Recipe, measure_coeff, snap_to_classes
from .packing import Packing, PackingSettings, pack
from .phases import PhaseModel
from .scene import Scene, touching_pairs

ROLES = ("specimen", "plate_bottom", "plate_top")
MEASURES_2D = ("area", "layer")


@dataclass(frozen=True)
class SpecimenSpec:
    """Everything that defines a specimen (and its cached packing).

    measure_2d: "area" (V_I = disc area / specimen area) or "layer" (V_I = sphere volume /
      (specimen area x layer_depth), a 3D measure of the one-layer specimen).
    size_class_ratio: diameters rounded to classes spaced by this ratio (1: exact); the granular
      contact law needs it (one atom type per distinct radius).
    bond_gap: pairs with a gap up to bond_gap x R_min are bonded too (0: touching pairs only).
    Plate grains are always bonded to the specimen grains they touch (smooth glue that never
    fails, docs/conventions.md): a dense packing overlaps them, and only bonds remove those
    forces (the paper's "all contact forces were deleted").
    """

    outline: Outline = field(default_factory=Outline)
    grading: GradingCurve = field(default_factory=GradingCurve)
    recipe: Recipe = field(default_factory=Recipe)
    phases: PhaseModel = field(default_factory=PhaseModel)
    packing: PackingSettings = field(default_factory=PackingSettings)
    plate_thickness: float | None = None   # m; default d_max
    size_class_ratio: float = 1.02
    bond_gap: float = 0.0
    measure_2d: str = "area"
    layer_depth: float | None = None       # m; default d50

    def __post_init__(self):
        check_choice("specimen.measure_2d", self.measure_2d, MEASURES_2D)
        check_range("specimen.size_class_ratio", self.size_class_ratio, 1.0, 1.5)
        check_range("specimen.bond_gap", self.bond_gap, 0.0, 1.0)
        o, g = self.outline, self.grading
        # the outer size (the paper's smallest dog-bone, h = 75 mm, has a 30 mm neck with 12 mm grains)
        smallest = min(o.width, o.height) if o.dimension == 2 else min(o.width, o.height, o.depth)
        if smallest < 3 * g.d_max:
            raise ParameterError(f"specimen size {smallest} m is smaller than 3 x grading.d_max = "
                                 f"{3 * g.d_max} m")
        if self.plate_thickness is not None:
            check_range("specimen.plate_thickness", self.plate_thickness, 0.0, 0.25 * o.height,
                        lo_open=True, unit="m")

    @property
    def plate_t(self) -> float:
        return self.grading.d_max if self.plate_thickness is None else self.plate_thickness

    def measure_setup(self) -> tuple[float, int]:
        """(specimen measure, dimension of the particle measure) for the recipe."""
        o = self.outline
        if o.dimension == 2 and self.measure_2d == "layer":
            depth = self.grading.d50 if self.layer_depth is None else self.layer_depth
            return o.measure() * depth, 3
        return o.measure(), o.dimension

    def diameters(self) -> np.ndarray:
        measure, mdim = self.measure_setup()
        rng = np.random.default_rng(self.packing.seed)
        d = self.recipe.diameters(self.grading, measure, mdim, rng)
        return snap_to_classes(d, self.size_class_ratio)

    def expected_count(self) -> float:
        measure, mdim = self.measure_setup()
        return self.recipe.expected_count(self.grading, measure, mdim)


@dataclass
class Specimen:
    spec: SpecimenSpec
    scene: Scene
    packing: Packing
    stats: dict


def build_specimen(spec: SpecimenSpec, use_cache: bool = True, progress=None) -> Specimen:
    o = spec.outline
    d = spec.diameters()
    pk = pack(o, d, spec.phases.concrete if spec.phases.kind == "one" else spec.phases.aggregate,
              spec.packing, use_cache=use_cache, progress=progress)
    radii = 0.5 * d
    x = pk.positions
    phase = spec.phases.assign(d)
    h = x[:, o.axis]
    role = np.zeros(len(d), dtype=np.int64)
    role[h <= spec.plate_t] = 1
    role[h >= o.height - spec.plate_t] = 2
    phase = np.where(role > 0, spec.phases.plate_phase, phase)
    bonds = touching_pairs(x, radii, spec.bond_gap)
    plate_a, plate_b = role[bonds[:, 0]] > 0, role[bonds[:, 1]] > 0
    bonds = bonds[~(plate_a & plate_b)]
    scene = Scene(x, radii, spec.phases.materials, phase, bonds, ROLES, role, o.dimension,
                  interactions=spec.phases.interactions())
    stats = specimen_stats(spec, scene, pk)
    return Specimen(spec, scene, pk, stats)


def specimen_stats(spec: SpecimenSpec, scene: Scene, pk: Packing) -> dict:
    o = spec.outline
    d = 2 * scene.radii
    c, p = measure_coeff(o.dimension)
    inner = scene.role == 0
    bonds = scene.bonds
    inner_bonds = bonds[inner[bonds[:, 0]] & inner[bonds[:, 1]]]
    contacts = touching_pairs(scene.positions, scene.radii)
    return {
        "n_particles": int(scene.n_particles),
        "n_specimen": int(inner.sum()),
        "n_plate": int((~inner).sum()),
        "n_bonds": int(scene.n_bonds),
        "coordination": float(2 * len(contacts) / scene.n_particles),
        "coordination_bonds_specimen": float(2 * len(inner_bonds) / max(inner.sum(), 1)),
        "volume_ratio": float(np.sum(c * d**p) / o.measure()),
        "unbalanced_force": float(pk.unbalanced),
        "settle_steps": int(pk.steps),
        "packing_cached": bool(pk.cached),
    }
