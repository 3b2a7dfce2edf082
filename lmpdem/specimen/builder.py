"""Concrete specimens: grading -> packing -> phases -> plates -> bonds -> Scene.

The packing is generated (``packing_job.pack_for_run``: ``packing.pack`` here or beside an MPI run) or read from a file (``SpecimenSpec.source``,
``imported``: then used as the settled positions, bonded by the same rule or by the file's bonds).

After settling every touching (or overlapping) pair gets a bond whose rest length is its current
distance, so the specimen starts stress-free ("all contact forces between spheres were deleted");
the friction angle then takes its final value through the phase materials.  The grains whose
centres lie within the plate thickness of the bottom / top face become the plates
(roles "plate_bottom" / "plate_top") unless the plates are walls (``plates.Plates``); plate
grains are not bonded to each other.  SI units.
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from .. import portable
from ..errors import ParameterError, check_range
from ..facts import Facts
from ..params import check, param
from .geometry import Outline
from .shapes import in_windows
from .grading import GradingCurve, Recipe, measure_coeff, snap_to_classes
from .imported import ImportedPacking, PackingSource, check_overlaps, read_packing
from .packing import Packing, PackingSettings
from .packing_job import pack_for_run
from ..model.phases import PhaseModel
from .plates import ROLES, Plates
from ..model.scene import Scene, pairs_in_range, touching_pairs

MEASURES_2D = ("area", "layer")


@dataclass(frozen=True)
class SpecimenSpec:
    """Everything that defines a specimen (and its cached packing): the outline, the grading
    curve and filling recipe, the phases, the packing settings and the plates, and the scalars
    below.  Plate grains are always bonded to the specimen grains they touch (smooth glue that
    never fails, docs/conventions.md): a dense packing overlaps them, and only bonds remove
    those forces (the paper's "all contact forces were deleted")."""

    outline: Outline = field(default_factory=Outline)
    grading: GradingCurve = field(default_factory=GradingCurve)
    recipe: Recipe = field(default_factory=Recipe)
    phases: PhaseModel = field(default_factory=PhaseModel)
    packing: PackingSettings = field(default_factory=PackingSettings)
    plates: Plates = field(default_factory=Plates)
    source: PackingSource = field(default_factory=PackingSource)
    size_class_ratio: float = param(1.02, "diameters rounded to classes d_k = 1 mm x ratio^k "
                                    "(needed by contact_law granular; 1 = exact)", lo=1, hi=1.5)
    bond_range: float = param(1.0, "lambda: bond every pair with centre distance <= lambda x "
                              "(R_A + R_B), stress-free (1: touching and overlapping pairs; YADE's "
                              "interaction-detection factor)", lo=1, hi=2)
    measure_2d: str = param("area", "2D V_I: disc area / specimen area, or sphere volume / "
                            "(area x layer_depth)", choices=MEASURES_2D)
    layer_depth: float | None = param(None, "2D 'layer' measure depth; default d50", "m", lo=0,
                                      lo_open=True)

    def __post_init__(self):
        check(self, "specimen")
        o, g = self.outline, self.grading
        # the outer size (the paper's smallest dog-bone, h = 75 mm, has a 30 mm neck with 12 mm grains)
        smallest = min(o.width, o.height) if o.dimension == 2 else min(o.width, o.height, o.depth)
        if smallest < 3 * g.d_max:
            raise ParameterError(f"specimen size {smallest} m is smaller than 3 x grading.d_max = "
                                 f"{3 * g.d_max} m")
        if not self.plates.has_grains and any(w is not None for w in o.windows().values()):
            raise ParameterError(f"specimen.shape = {o.shape!r} is gripped by strips of its grains "
                                 f"(specimen.strip_width): plates.model = {self.plates.model!r} has none; "
                                 "use a plates.model with grain layers")
        if self.plates.has_grains:
            check_range("plates.thickness", self.plate_t, 0.0, 0.25 * o.height, lo_open=True, unit="m")

    @property
    def plate_t(self) -> float:
        """Thickness of each plate's grain layer [m] (0 for walls)."""
        return self.plates.layer(self.grading.d_max)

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


@dataclass(repr=False)
class Specimen(Facts):
    spec: SpecimenSpec
    scene: Scene
    packing: Packing
    stats: dict

    def facts(self) -> list[tuple[str, str]]:
        o, st = self.spec.outline, self.stats
        size = " x ".join(f"{v * 1e3:g}" for v in (o.width, o.height, o.depth)[:o.dimension])
        return [("shape", f"{o.dimension}D {o.shape} {size} mm"),
                ("grains", f"{st['n_particles']} ({st['n_specimen']} specimen, {st['n_plate']} plate)"),
                ("bonds", str(st["n_bonds"])), ("coordination", f"{st['coordination']:.2f}"),
                ("V_I", f"{st['volume_ratio']:.3f}")]


def roles_and_bonds(spec: SpecimenSpec, pk, radii) -> tuple[np.ndarray, np.ndarray]:
    """Each grain's role (0 specimen; 1, 2 the bottom and top plate: the grains whose centres lie
    within the plate thickness of a face, and within the outline's grip windows: the strips of a
    disc, the supports and the pin of a beam) and the bonds of packing ``pk`` (every pair within
    ``bond_range``, or the file's own bonds), plate-plate pairs left out."""
    o = spec.outline
    h = pk.positions[:, o.axis]
    role = np.zeros(len(radii), dtype=np.int64)
    if spec.plates.has_grains:
        grip = {end: in_windows(pk.positions[:, 0], w) for end, w in o.windows().items()}
        role[(h <= spec.plate_t) & grip["bottom"]] = 1
        role[(h >= o.height - spec.plate_t) & grip["top"]] = 2
    bonds = pairs_in_range(pk.positions, radii, spec.bond_range) if pk.bonds is None else pk.bonds
    return role, bonds[~((role[bonds[:, 0]] > 0) & (role[bonds[:, 1]] > 0))]


def build_specimen(spec: SpecimenSpec) -> Specimen:
    """The specimen of ``spec``: its packing generated (or taken from the cache), or read from
    ``spec.source.file``, then phases, plates and bonds.  A packing being made says how it goes
    through logger "lmpdem" (INFO: ``logging.basicConfig(level=logging.INFO)`` shows it)."""
    o = spec.outline
    if spec.source.file:
        pk = read_packing(spec.source, o)
        d = 2 * pk.radii
    else:
        d = spec.diameters()
        pk = pack_for_run(o, d, spec.phases.concrete if spec.phases.kind == "one" else spec.phases.aggregate,
                          spec.packing)
    radii = 0.5 * d
    x = pk.positions
    role, bonds = roles_and_bonds(spec, pk, radii)
    phase = np.where(role > 0, spec.phases.plate_phase, spec.phases.assign(d))
    if isinstance(pk, ImportedPacking):
        check_overlaps(pk, radii, bonds, role, spec.source.max_overlap)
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
        "volume_ratio": float(np.sum(c * portable.power(d, p)) / o.measure()),
        "unbalanced_force": float(pk.unbalanced),
        "settle_steps": int(pk.steps),
        "packing_cached": bool(pk.cached),
        **({"packing_file": pk.path, "packing_file_sha256": pk.sha256}
           if isinstance(pk, ImportedPacking) else {}),
    }
