"""Loading plates and the uniaxial test: strain, stress and the stages that drive the plates.

The plates are the grain layers of roles "plate_bottom" and "plate_top" (see ``specimen``).  Each
moves as one rigid body (``loading.RigidPlates``): the bottom plate is fixed along the loading
axis, the top plate moves at constant velocity along it, both are free to translate across it
and cannot rotate — the paper's smooth, horizontally free boundaries (their interactions with
the specimen also have no shear stiffness and no friction, ``phases``).

Strain = (displacement of the top plate) / L0, L0 = height - 2 x plate thickness (the concrete
between the plates; the plates are rigid); positive in tension.  Stress = axial reaction of the
top plate / A, A = the narrowest cross-section (prism: width x depth; dog-bone: 0.6 D x depth),
positive in tension.  In 2D the depth is ``depth_2d`` (see docs/conventions.md).  SI units.
"""
from __future__ import annotations

from dataclasses import dataclass

from .errors import check_choice, check_range
from .geometry import Outline
from .loading import RigidPlates, Stage

MODES = ("compression", "tension")


@dataclass(frozen=True)
class UniaxialLoading:
    """mode; strain_rate [1/s] of the gauge length; final_strain (absolute value); stop when the
    stress magnitude falls below stop_fraction x peak after the peak (0: never)."""

    mode: str = "compression"
    strain_rate: float = 1e-3
    final_strain: float | None = None   # default 0.4 % (compression), 0.06 % (tension)
    stop_fraction: float = 0.0

    def __post_init__(self):
        check_choice("loading.mode", self.mode, MODES)
        check_range("loading.strain_rate", self.strain_rate, 0.0, 10.0, lo_open=True, unit="1/s")
        if self.final_strain is not None:
            check_range("loading.final_strain", self.final_strain, 0.0, 0.5, lo_open=True)
        check_range("loading.stop_fraction", self.stop_fraction, 0.0, 1.0, hi_open=True)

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
    def of(cls, outline: Outline, plate_thickness: float, depth_2d: float | None = None) -> "Gauge":
        length = outline.height - 2 * plate_thickness
        width = outline.min_width
        depth = outline.depth if outline.dimension == 3 else depth_2d
        if depth is None:
            raise ValueError("a 2D gauge needs depth_2d")
        return cls(length, width * depth, outline.axis)


def plate_velocity(loading: UniaxialLoading, gauge: Gauge) -> float:
    """Top plate velocity [m/s] along the loading axis (positive: away from the bottom plate)."""
    return loading.sign * loading.strain_rate * gauge.length


def uniaxial_stages(loading: UniaxialLoading, gauge: Gauge, dimension: int, timestep: float) -> list[Stage]:
    """One stage: bottom plate held axially, top plate driven, until the final strain."""
    v = plate_velocity(loading, gauge)
    steps = int(round(loading.strain_limit / (loading.strain_rate * timestep)))
    ops = {"plates": RigidPlates("plate_bottom", ("plate_top",), (0.0, v), gauge.axis, dimension)}
    return [Stage(max(steps, 1), ops, name=loading.mode)]
