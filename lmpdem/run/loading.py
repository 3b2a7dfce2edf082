"""Loading plates and the uniaxial test: strain, stress and the stages that drive the plates.

Three plate models (``Plates.model``), each a different physical boundary:

* ``grains`` (default, the paper's): the grain layers at the bottom and top faces (roles
  "plate_bottom", "plate_top") are the plates.  Every plate grain has its axial velocity
  prescribed (bottom 0, top v), moves freely across the axis on its own (with the Cundall
  damping of every grain, as YADE damps the free degrees of freedom of a driven body) and does
  not rotate; grains of one plate do not touch each other.  The plate is glued to the specimen by the bonds
  the packing made (smooth: no shear stiffness, no friction, a strength that never fails), so it
  pulls in tension and lets the specimen's end faces spread: the paper's "ideally smooth",
  horizontally free boundaries.
* ``rigid``: the same grain layers, each moving as one rigid body (axial velocity prescribed,
  free to translate across the axis, no rotation).  The glue bonds then hold the end faces at
  the plate's width: confined ends.
* ``wall``: no plate grains; two flat frictionless platens (plugin fix ``lmpdem/platen``) with
  the contact law's stiffness against a flat, K_n = 2 E_c R, no glue: the smooth steel plate of
  a lab test.  Compression only.

Strain = (axial displacement of the top plate - of the bottom plate) / L0, L0 = height - 2 x
plate thickness (grains, rigid: the concrete between the plates) or the height (wall); positive
in tension.  Stress = mean axial reaction of the two plates / A, A = the narrowest cross-section
(prism: width x depth; dog-bone: 0.6 D x depth), positive in tension.  In 2D the depth is
``depth_2d`` (see docs/conventions.md).  SI units.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..errors import ParameterError
from ..params import check, param
from ..specimen.geometry import Outline
from ..specimen.plates import Plates
from ..engine.operations import PlateGrains, RigidPlates, Stage

MODES = ("compression", "tension")
#: fix ids of the two plates; each fix's vector is (work [J], axial force on the plate [N],
#: velocity [m/s], displacement [m]) (lmpdem/work for grain plates, lmpdem/platen for walls)
PLATE_FIXES = {"bottom": "lmpdem_plate_bottom", "top": "lmpdem_plate_top"}
MAX_RUN_STEPS = 2**31 - 1   # LAMMPS keeps output intervals in an int
ADAPTIVE_VELOCITY = "lmpdem_vtop"   # variable with the top plate's speed under adaptive loading
ADAPTIVE_FIX = "lmpdem_adapt"      # fix lmpdem/adaptive: its scalar is that speed
PLATE_ROLES = {"bottom": "plate_bottom", "top": "plate_top"}
#: damping tallies of grain plates (their stage operations are named after the roles)
PLATE_DAMP_TALLIES = tuple(PlateGrains.tally_id(role) for role in PLATE_ROLES.values())


@dataclass(frozen=True)
class UniaxialLoading:
    """How the top plate is driven (SI units)."""

    mode: str = param("compression", "uniaxial compression or tension (pair/cluster scenes: the "
                      "direction the driven particles move)", choices=MODES)
    strain_rate: float = param(1e-3, "strain rate of the gauge length (paper: 1e-3)", "1/s", lo=0,
                               hi=10, lo_open=True)
    final_strain: float | None = param(None, "stop at this strain magnitude; default 0.4 % "
                                       "(compression), 0.06 % (tension)", lo=0, hi=0.5, lo_open=True)
    stop_fraction: float = param(0.0, "stop when |stress| falls below this fraction of the peak "
                                 "after the peak (0: never)", lo=0, hi=1, hi_open=True)
    adaptive_rate: float | None = param(None, "adaptive loading (plates.model grains): the strain "
                                        "rate while the specimen stays quasi-static; the plate "
                                        "slows down to loading.strain_rate when the kinetic energy "
                                        "of the specimen passes adaptive_target x its elastic "
                                        "energy (None: constant rate)", "1/s", lo=0, hi=10,
                                        lo_open=True)
    adaptive_target: float = param(1e-3, "adaptive loading: the kinetic/elastic energy ratio of "
                                   "the specimen above which the plate slows down", lo=0, hi=1,
                                   lo_open=True)

    def __post_init__(self):
        check(self, "loading")
        if self.adaptive_rate is not None and self.adaptive_rate < self.strain_rate:
            raise ParameterError(f"loading.adaptive_rate = {self.adaptive_rate:g} /s must be at least "
                                 f"loading.strain_rate = {self.strain_rate:g} /s (the slowest rate)")

    @property
    def sign(self) -> int:
        return 1 if self.mode == "tension" else -1

    @property
    def strain_limit(self) -> float:
        if self.final_strain is not None:
            return self.final_strain
        return 4e-3 if self.mode == "compression" else 6e-4


@dataclass(frozen=True)
class Gauge:
    """How plate motion and reaction become strain and stress."""

    length: float   # L0 [m]
    area: float     # A [m^2]
    axis: int       # loading axis index

    @classmethod
    def of(cls, outline: Outline, layer: float, depth_2d: float | None = None,
           stress_area: str = "neck", strain_length: str = "between_plates") -> "Gauge":
        """``layer``: thickness of each plate's grain layer [m] (0: walls at the faces);
        ``stress_area``: the stress over the narrowest section ("neck") or over the end width
        ("end"; the same for a prism); ``strain_length``: the strain over the concrete between
        the plate layers ("between_plates", H - 2 layer) or over the whole height ("height")."""
        length = outline.height - (2 * layer if strain_length == "between_plates" else 0.0)
        return cls(length, cls.section(outline, depth_2d, stress_area), outline.axis)

    @staticmethod
    def section(outline: Outline, depth_2d: float | None, stress_area: str) -> float:
        """The area [m^2] a force is divided by (``of``)."""
        width = outline.min_width if stress_area == "neck" else outline.width
        depth = outline.depth if outline.dimension == 3 else depth_2d
        if depth is None:
            raise ValueError("a 2D gauge needs depth_2d")
        return width * depth


def plate_velocity(loading: UniaxialLoading, gauge: Gauge, rate: float | None = None) -> float:
    """Top plate velocity [m/s] along the loading axis at ``rate`` (default the strain rate)
    (positive: away from the bottom plate)."""
    return loading.sign * (loading.strain_rate if rate is None else rate) * gauge.length


def uniaxial_stages(loading: UniaxialLoading, plates: Plates, gauge: Gauge, dimension: int,
                    timestep: float, damping: float = 0.0) -> list[Stage]:
    """One stage: bottom plate held axially, top plate driven, until the final strain.

    damping: Cundall damping of the free components of grain plates (the model's)."""
    plates.check_mode(loading.mode)
    v = plate_velocity(loading, gauge)
    steps = max(int(round(loading.strain_limit / (loading.strain_rate * timestep))), 1)
    if steps > MAX_RUN_STEPS:
        raise ParameterError(
            f"the loading needs {steps:.3g} time steps of {timestep:.3g} s, more than LAMMPS runs "
            f"in one command ({MAX_RUN_STEPS}): raise loading.strain_rate or model.density_scaling, "
            "lower loading.final_strain, or check material.E_c and material.density")
    if loading.adaptive_rate is not None and plates.model != "grains":
        raise ParameterError(f"loading.adaptive_rate needs plates.model = 'grains' (got {plates.model!r})")
    if plates.model == "grains":
        top_v, top_fix = v, ""
        if loading.adaptive_rate is not None:   # the speed follows fix lmpdem/adaptive (reporters)
            top_v, top_fix = plate_velocity(loading, gauge, loading.adaptive_rate), ADAPTIVE_FIX
        ops = {PLATE_ROLES["bottom"]: PlateGrains(PLATE_ROLES["bottom"], 0.0, gauge.axis, damping),
               PLATE_ROLES["top"]: PlateGrains(PLATE_ROLES["top"], top_v, gauge.axis, damping,
                                               velocity_fix=top_fix)}
    elif plates.model == "rigid":
        ops = {"plates": RigidPlates(PLATE_ROLES["bottom"], (PLATE_ROLES["top"],), (0.0, v),
                                     gauge.axis, dimension)}
    else:
        ops = {}  # the platens are fixes of the measuring commands (they move themselves)
    return [Stage(steps, ops, name=loading.mode)]


def plate_commands(plates: Plates, outline: Outline, velocity: float,
                   wall_moduli: list[float]) -> list[str]:
    """The fixes PLATE_FIXES: work and reaction of the grain plates, or the platens themselves.

    wall_moduli: E_c of the contact of each atom type with a platen (walls only).  Placed
    before the integrator and damping (see deck.build): a platen's force is damped like a
    contact force."""
    dim = "xyz"[outline.axis]
    if plates.has_grains:
        return [f"fix {fid} {PLATE_ROLES[end]} lmpdem/work {dim}" for end, fid in PLATE_FIXES.items()]
    moduli = " ".join(repr(float(e)) for e in wall_moduli)
    return [f"fix {PLATE_FIXES['bottom']} specimen lmpdem/platen {dim} lower 0.0 0.0 {moduli}",
            f"fix {PLATE_FIXES['top']} specimen lmpdem/platen {dim} upper "
            f"{float(outline.height)!r} {float(velocity)!r} {moduli}"]


def wall_springs(plates: Plates, outline: Outline, positions, radii, moduli) -> tuple | None:
    """(particle indices, stiffness [N/m]) of the grains touching a platen at the start, for the
    stability limit (None without walls).  ``moduli``: E_c of each particle against a platen."""
    if plates.has_grains:
        return None
    h = np.asarray(positions)[:, outline.axis]
    r = np.asarray(radii)
    touch = np.flatnonzero((h - r <= 0.0) | (h + r >= outline.height))
    return touch, 2.0 * np.asarray(moduli)[touch] * r[touch]
