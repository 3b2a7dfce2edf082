"""Scene files (TOML): every field typed, with an SI unit, a default and an allowed range.

``load(path, overrides)`` reads a file, applies ``section.key=value`` overrides and validates all
of it before anything runs; ``SceneSpec.build()`` turns it into (Scene, Model, stages, outputs).
docs/schema.md is generated from these dataclasses (``lmpdem schema``).
"""
from __future__ import annotations

import dataclasses
import tomllib
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from . import schema
from .deck import BOND_LAWS, CONTACT_LAWS, Model
from .errors import ParameterError
from .loading import Hold, Move, Stage
from .material import Material
from .scene import Scene, touching_pairs
from .schema import field


@dataclass
class SpecimenSection:
    shape: str = field("pair", "specimen kind (prism/dogbone: packed concrete; pair/cluster: test "
                       "scenes)", choices=("pair", "cluster", "prism", "dogbone"))
    preset: str = field("", "the paper's named specimens: 'compression' (prism 0.1 x 0.1 (x 0.1) m) "
                        "or 'tension' (dog-bone D = 0.1 m, h = 0.15 m); sets shape and sizes",
                        choices=("", "compression", "tension"))
    scale: float = field(1.0, "preset size factor (geometrically similar specimens: 0.5, 1, 2, 4 "
                         "give h = 75, 150, 300, 600 mm in tension)", lo=0, lo_open=True)
    dimension: int = field(3, "2 (one layer of discs) or 3 (spheres)", lo=2, hi=3)
    width: float = field(0.1, "width across x (dog-bone: D, the end width)", unit="m", lo=0, lo_open=True)
    height: float = field(0.1, "height along the loading axis (dog-bone: 1.5 D)", unit="m", lo=0, lo_open=True)
    depth: float = field(0.1, "3D depth t", unit="m", lo=0, lo_open=True)
    size_class_ratio: float = field(1.02, "diameters rounded to classes d_k = 1 mm x ratio^k (needed "
                                    "by contact_law granular; 1 = exact)", lo=1, hi=1.5)
    bond_range: float = field(1.0, "lambda: bond every pair with centre distance <= lambda x "
                              "(R_A + R_B), stress-free (YADE's interaction-detection factor)",
                              lo=1, hi=2)
    measure_2d: str = field("area", "2D V_I: disc area / specimen area, or sphere volume / "
                            "(area x layer_depth)", choices=("area", "layer"))
    layer_depth: float | None = field(None, "2D 'layer' measure depth; default d50", unit="m",
                                      lo=0, lo_open=True)


@dataclass
class PlatesSection:
    model: str = field("grains", "grains: every plate grain driven axially and free across "
                       "(the paper's smooth plates); rigid: each plate one rigid body (confined "
                       "ends); wall: flat frictionless platens, no glue (compression only)",
                       choices=("grains", "rigid", "wall"))
    thickness: float | None = field(None, "grains/rigid: grains with centres this close to the "
                                    "bottom/top face form the plates; default d_max/2", unit="m",
                                    lo=0, lo_open=True)


@dataclass
class GradingSection:
    d_min: float = field(1e-3, "smallest diameter (0 % point of the curve)", unit="m", lo=0, lo_open=True)
    d50: float = field(2e-3, "50 % point of the curve", unit="m", lo=0, lo_open=True)
    d_max: float = field(12e-3, "largest diameter (100 % point)", unit="m", lo=0, lo_open=True)
    basis: str = field("volume", "the curve is cumulative volume (the paper) or number (YADE "
                       "makeCloud's default)", choices=("volume", "number"))
    axis: str = field("linear", "diameter axis on which the curve is piecewise linear",
                      choices=("linear", "log"))
    volume_ratio: float = field(0.90, "V_I = V_s/V (2D: disc area ratio); > 1 means overlaps",
                                lo=0, hi=1.5, lo_open=True)
    aggregate_fraction: float = field(0.75, "specimen fraction filled first with d >= d_aggregate",
                                      lo=0, hi=1.5)
    d_aggregate: float | None = field(None, "aggregate/fines boundary; default d50", unit="m",
                                      lo=0, lo_open=True)


@dataclass
class PackingSection:
    seed: int = field(1, "random seed (same seed, same packing, bit for bit)", lo=0)
    placement_ratio: float | None = field(None, "measure ratio of the shrunk random placement; "
                                          "default 0.45 (2D) / 0.30 (3D)", lo=0.05, hi=0.8)
    damping: float = field(0.5, "Cundall damping while settling", lo=0, hi=1, hi_open=True)
    unbalanced_tol: float = field(1e-3, "settled when mean |resultant| / mean |contact force| is "
                                  "below this", lo=0, hi=1, lo_open=True)
    max_relax_steps: int = field(40000, "upper bound of the relaxation steps", lo=1)
    cache: bool = field(True, "reuse a packing cached under the same inputs ($LMPDEM_CACHE or "
                        "~/.cache/lmpdem)")


@dataclass
class PhasesSection:
    kind: str = field("one", "one-phase ([material]) or three-phase ([aggregate], [cement], [itz])",
                      choices=("one", "three"))
    d_itz: float = field(2e-3, "aggregate at/above this diameter carries an ITZ", unit="m", lo=0, lo_open=True)
    d_cement: float = field(1e-3, "cement matrix below this diameter", unit="m", lo=0, lo_open=True)


@dataclass
class PairSection:
    radius_a: float = field(1e-3, "radius of sphere A (held)", unit="m", lo=0, lo_open=True)
    radius_b: float = field(2e-3, "radius of sphere B (driven along +x / -x)", unit="m", lo=0, lo_open=True)
    overlap: float = field(0.0, "initial overlap R_A+R_B-r (negative: a gap)", unit="m")
    bonded: bool = field(True, "bond the pair at its initial distance")


@dataclass
class ClusterSection:
    nx: int = field(3, "spheres along x", lo=1, hi=1000)
    ny: int = field(3, "spheres along y", lo=1, hi=1000)
    nz: int = field(4, "spheres along z (the loading axis; first and last layers are driven)", lo=3, hi=1000)
    radius: float = field(1e-3, "sphere radius (simple cubic lattice, touching)", unit="m", lo=0, lo_open=True)
    radius_spread: float = field(0.0, "radii uniform in radius*(1 +- spread/2), seeded", lo=0, hi=0.5)
    seed: int = field(1, "random seed of the radius spread", lo=0)


@dataclass
class MaterialSection:
    E_c: float = field(15e9, "contact modulus, K_n = E_c 2 R_A R_B/(R_A+R_B)", unit="Pa", lo=0, lo_open=True)
    nu_c: float = field(0.2, "stiffness ratio K_s/K_n", lo=0, hi=1)
    friction_deg: float = field(30.0, "friction angle mu", unit="deg", lo=0, hi=90, hi_open=True)
    cohesion: float = field(140e6, "C: cohesive shear force C R_min^2", unit="Pa", lo=0)
    tensile: float = field(25e6, "T: tensile strength T R_min^2", unit="Pa", lo=0)
    density: float = field(2500.0, "grain density", unit="kg/m^3", lo=0, lo_open=True)

    def material(self, name="concrete") -> Material:
        return Material(**dataclasses.asdict(self), name=name)


def _material_section(name, E_c, C, T, doc):
    """A MaterialSection class with other defaults (three-phase materials of the paper)."""
    fields = []
    for f in dataclasses.fields(MaterialSection):
        default = {"E_c": E_c, "cohesion": C, "tensile": T}.get(f.name, f.default)
        fields.append((f.name, f.type, dataclasses.field(default=default, metadata=f.metadata)))
    cls = dataclasses.make_dataclass(name, fields, bases=(MaterialSection,))
    cls.__doc__ = doc
    return cls


AggregateSection = _material_section("AggregateSection", 50e9, 140e6, 25e6, "three-phase aggregate")
CementSection = _material_section("CementSection", 10e9, 140e6, 25e6, "three-phase cement matrix")
ItzSection = _material_section("ItzSection", 5e9, 100e6, 15e6, "three-phase ITZ contacts")


@dataclass
class ModelSection:
    bond_law: str = field("plugin", "exact bond law inside LAMMPS (plugin) or bpm/rotational "
                          "checked from Python", choices=BOND_LAWS)
    contact_law: str | None = field(None, "unbonded contacts; default plugin (with plugin bonds) "
                                    "or granular (with bpm-python)", choices=(None,) + CONTACT_LAWS)
    damping: float = field(0.08, "Cundall local damping alpha (paper: 0.08; 0.1 in its tension "
                           "energy study)", lo=0, hi=1, hi_open=True)
    timestep: float | None = field(None, "time step; default timestep_safety * 2/omega_max", unit="s",
                                   lo=0, lo_open=True)
    timestep_safety: float = field(0.2, "fraction of the stability limit 2/omega_max", lo=0, hi=1,
                                   lo_open=True, hi_open=True)
    check_every: int = field(1, "bpm-python: steps between checks of the exact criterion", lo=1)
    contact_slots: int | None = field(None, "plugin contacts: most unbonded contacts of one grain; "
                                      "default from the packing (lmpdem.deck.contact_slots_for)",
                                      lo=1, hi=1000)
    tension_break: str = field("contact", "plugin: after a tension break an overlapping pair stays "
                               "a contact from r0 (contact) or is handed to the pair style at "
                               "once (end, YADE's literal rule)", choices=("contact", "end"))
    density_scaling: float = field(1.0, "specimens: every mass multiplied by this factor (dt grows "
                                   "by its square root; recorded in the results)", lo=1, hi=1e12)


@dataclass
class LoadingSection:
    mode: str = field("compression", "uniaxial compression or tension", choices=("compression", "tension"))
    strain_rate: float = field(1e-3, "specimens: strain rate of the gauge length (paper: 1e-3)",
                               unit="1/s", lo=0, hi=10, lo_open=True)
    final_strain: float | None = field(None, "specimens: stop at this strain magnitude; default "
                                       "0.4 % (compression), 0.06 % (tension)", lo=0, hi=0.5, lo_open=True)
    stop_fraction: float = field(0.0, "specimens: stop when |stress| falls below this fraction of "
                                 "the peak after the peak (0: never)", lo=0, hi=1, hi_open=True)
    velocity: float = field(0.01, "pair/cluster: speed of the driven particles", unit="m/s",
                            lo=0, lo_open=True)
    steps: int = field(2000, "pair/cluster: number of time steps", lo=1)


@dataclass
class OutputSection:
    every: int | None = field(None, "steps between outputs (default: about 400 over the run)", lo=1)
    snapshots: list[float] = field([], "strains (magnitudes) at which full snapshots are stored")
    dump_every: int = field(0, "also write a LAMMPS dump (pair/cluster: forces.dump; specimens: "
                            "dump.lammpstrj for MDAnalysis/OVITO) every N steps (0: none)", lo=0)
    progress: bool = field(True, "progress bar on stderr")
    depth_2d: float | None = field(None, "2D stress depth: stress = force / (width x depth_2d); "
                                   "default d50 (docs/conventions.md)", unit="m", lo=0, lo_open=True)


SECTIONS = {
    "specimen": SpecimenSection, "plates": PlatesSection, "grading": GradingSection, "packing": PackingSection,
    "phases": PhasesSection, "material": MaterialSection, "aggregate": AggregateSection,
    "cement": CementSection, "itz": ItzSection, "model": ModelSection, "loading": LoadingSection,
    "output": OutputSection, "pair": PairSection, "cluster": ClusterSection,
}
SPECIMEN_SHAPES = ("prism", "dogbone")


@dataclass
class SceneSpec:
    specimen: SpecimenSection
    plates: PlatesSection
    grading: GradingSection
    packing: PackingSection
    phases: PhasesSection
    material: MaterialSection
    aggregate: MaterialSection
    cement: MaterialSection
    itz: MaterialSection
    model: ModelSection
    loading: LoadingSection
    output: OutputSection
    pair: PairSection
    cluster: ClusterSection
    source: str = ""
    given: dict = dataclasses.field(default_factory=dict)  # keys present in the file, by section

    @property
    def is_specimen(self) -> bool:
        return self.specimen.shape in SPECIMEN_SHAPES or bool(self.specimen.preset)

    def model_obj(self) -> Model:
        m = self.model
        return Model(bond_law=m.bond_law, contact_law=m.contact_law, damping=m.damping,
                     timestep=m.timestep, timestep_safety=m.timestep_safety, check_every=m.check_every,
                     contact_slots=m.contact_slots, tension_break=m.tension_break)

    # -- concrete specimens -----------------------------------------------------------------------
    def outline(self):
        from .geometry import Outline, named_outline

        sp = self.specimen
        if sp.preset:
            clash = {"shape", "width", "height", "depth"} & set(self.given.get("specimen", ()))
            if clash:
                raise ParameterError(f"specimen.{sorted(clash)[0]} cannot be given with "
                                     f"specimen.preset = {sp.preset!r} (use specimen.scale)")
            return named_outline(sp.preset, sp.dimension, sp.scale)
        return Outline(sp.shape, sp.width, sp.height, sp.depth, sp.dimension)

    def specimen_spec(self):
        from .grading import GradingCurve, Recipe
        from .packing import PackingSettings
        from .phases import PhaseModel
        from .plates import Plates
        from .specimen import SpecimenSpec

        g, pk, ph, sp = self.grading, self.packing, self.phases, self.specimen
        curve = GradingCurve(g.d_min, g.d50, g.d_max, g.basis, g.axis)
        phases = PhaseModel(ph.kind, concrete=self.material.material("concrete"),
                            aggregate=self.aggregate.material("aggregate"),
                            cement=self.cement.material("cement"), itz=self.itz.material("itz"),
                            d_itz=ph.d_itz, d_cement=ph.d_cement)
        return SpecimenSpec(
            outline=self.outline(), grading=curve,
            recipe=Recipe(g.volume_ratio, g.aggregate_fraction, g.d_aggregate),
            phases=phases,
            packing=PackingSettings(seed=pk.seed, placement_ratio=pk.placement_ratio,
                                    damping=pk.damping, unbalanced_tol=pk.unbalanced_tol,
                                    max_relax_steps=pk.max_relax_steps),
            plates=Plates(self.plates.model, self.plates.thickness),
            size_class_ratio=sp.size_class_ratio, bond_range=sp.bond_range,
            measure_2d=sp.measure_2d, layer_depth=sp.layer_depth)

    def loading_obj(self):
        from .plates import UniaxialLoading

        lo = self.loading
        return UniaxialLoading(lo.mode, lo.strain_rate, lo.final_strain, lo.stop_fraction)

    def uniaxial_test(self, progress=None):
        """The UniaxialTest of this scene file (packs the specimen, or takes it from the cache)."""
        from .specimen import build_specimen
        from .uniaxial import RunOutput, UniaxialTest

        if not self.is_specimen:
            raise ParameterError(f"specimen.shape = {self.specimen.shape!r}: `run` needs a concrete "
                                 f"specimen ({' or '.join(SPECIMEN_SHAPES)}, or a preset)")
        spec = self.specimen_spec()
        spec.plates.check_mode(self.loading.mode)  # before anything is packed
        specimen = build_specimen(spec, use_cache=self.packing.cache, progress=progress)
        out = self.output
        return UniaxialTest(specimen, self.loading_obj(), self.model_obj(),
                            RunOutput(out.every, tuple(out.snapshots), out.dump_every, out.progress),
                            depth_2d=out.depth_2d, density_scaling=self.model.density_scaling,
                            attrs={"scene": self.to_json(), "scene_source": self.source})

    def to_json(self) -> str:
        import json

        return json.dumps({name: dataclasses.asdict(getattr(self, name)) for name in SECTIONS},
                          sort_keys=True)

    # -- test scenes: a pair or a cluster ---------------------------------------------------------
    def build(self):
        """(Scene, Model, stages, outputs) of a pair / cluster scene, or of a specimen's test."""
        if self.is_specimen:
            test = self.uniaxial_test()
            return test.scene, test.model, test.stages, test._extra_commands()
        mat = self.material.material()
        dim = self.specimen.dimension
        if self.specimen.shape == "pair":
            p = self.pair
            d = p.radius_a + p.radius_b - p.overlap
            if d <= 0:
                raise ParameterError("pair.overlap must be smaller than radius_a + radius_b")
            scene = Scene([[0, 0, 0], [d, 0, 0]], [p.radius_a, p.radius_b], (mat,),
                          bonds=[[0, 1]] if p.bonded else None, roles=("a", "b"), role=[0, 1],
                          dimension=dim)
            fixed, driven, axis = "a", "b", 0
        else:
            scene = cubic_cluster(self.cluster, mat, dim)
            fixed, driven, axis = "bottom", "top", dim - 1
        v = np.zeros(3)
        v[axis] = self.loading.velocity * (1 if self.loading.mode == "tension" else -1)
        stages = [Stage(self.loading.steps, {"hold": Hold(fixed), "drive": Move(driven, tuple(v))},
                        name=self.loading.mode)]
        outputs = []
        if self.output.dump_every:
            outputs = [f"dump lmpdem_forces all custom {self.output.dump_every} forces.dump id x y z fx fy fz",
                       "dump_modify lmpdem_forces format float %.17g sort id"]
        return scene, self.model_obj(), stages, outputs


def cubic_cluster(c: ClusterSection, mat: Material, dimension: int) -> Scene:
    """Simple cubic lattice of touching spheres, all touching pairs bonded; first and last layers
    along the loading axis are the roles 'bottom' and 'top'."""
    nz = c.nz
    ny = c.ny if dimension == 3 else nz
    grid = [(i, j, k) for i in range(c.nx) for j in range(ny) for k in range(nz if dimension == 3 else 1)]
    x = np.array(grid, dtype=float) * 2 * c.radius
    rng = np.random.default_rng(c.seed)
    radii = c.radius * (1 + c.radius_spread * (rng.random(len(x)) - 0.5))
    axis = dimension - 1
    h = x[:, axis]
    role = np.where(h == h.min(), 1, np.where(h == h.max(), 2, 0))
    return Scene(x, radii, (mat,), bonds=touching_pairs(x, radii, 1e-9 if c.radius_spread == 0 else 0.05),
                 roles=("specimen", "bottom", "top"), role=role, dimension=dimension)


def load(path, overrides=None) -> SceneSpec:
    """Read and validate a scene file; ``overrides`` are ``section.key=value`` strings."""
    path = Path(path)
    if not path.is_file():
        raise ParameterError(f"scene file {str(path)!r} does not exist")
    try:
        doc = tomllib.loads(path.read_text())
    except tomllib.TOMLDecodeError as exc:
        raise ParameterError(f"{path}: not valid TOML: {exc}") from None
    return from_dict(schema.apply_overrides(doc, overrides), source=str(path))


def from_dict(doc: dict, source: str = "") -> SceneSpec:
    for key in doc:
        if key not in SECTIONS:
            raise ParameterError(f"unknown section [{key}]; known sections: {', '.join(SECTIONS)}")
    parts = {name: schema.parse(cls, name, doc.get(name, {})) for name, cls in SECTIONS.items()}
    given = {name: tuple(doc.get(name, {})) for name in SECTIONS}
    return SceneSpec(**parts, source=source, given=given)


def schema_markdown() -> str:
    """The scene-file reference (docs/schema.md is this text)."""
    lines = ["# Scene file reference", "",
             "Scene files are TOML; every key is optional (defaults below), SI units.  Unknown keys,",
             "wrong types and values outside the allowed range are refused before anything runs.",
             "`lmpdem run/export SCENE --set section.key=value` overrides any field.",
             "Generated by `lmpdem schema`."]
    for name, cls in SECTIONS.items():
        lines += ["", f"## [{name}]", "", "| key | type | unit | default | allowed | meaning |",
                  "|---|---|---|---|---|---|"] + schema.describe(cls, name)
    return "\n".join(lines) + "\n"
