"""Test scenes of scene files: a bonded pair and a small cubic cluster, driven at constant speed
(the verification pair of ``lmpdem verify`` and the export tests use them).  SI units."""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..engine.ids import FORCES_DUMP
from ..engine.operations import Hold, Move, Stage
from ..errors import ParameterError
from ..model.material import Material
from ..model.scene import Scene, touching_pairs
from ..params import check, param


@dataclass(frozen=True)
class Drive:
    """How a test scene is driven: its moving particles' speed and the number of steps."""

    velocity: float = param(0.01, "speed of the driven particles", "m/s", lo=0, lo_open=True)
    steps: int = param(2000, "number of time steps", lo=1)


@dataclass(frozen=True)
class PairSpec(Drive):
    """Sphere A held at the origin, sphere B on +x driven along x."""

    radius_a: float = param(1e-3, "radius of sphere A (held)", "m", lo=0, lo_open=True)
    radius_b: float = param(2e-3, "radius of sphere B (driven along +x / -x)", "m", lo=0, lo_open=True)
    overlap: float = param(0.0, "initial overlap R_A+R_B-r (negative: a gap)", "m")
    bonded: bool = param(True, "bond the pair at its initial distance")

    def __post_init__(self):
        check(self, "pair")
        if self.overlap >= self.radius_a + self.radius_b:
            raise ParameterError("pair.overlap must be smaller than radius_a + radius_b")

    def scene(self, material: Material, dimension: int) -> tuple[Scene, str, str, int]:
        """(scene, held role, driven role, axis of the drive)."""
        d = self.radius_a + self.radius_b - self.overlap
        scene = Scene([[0, 0, 0], [d, 0, 0]], [self.radius_a, self.radius_b], (material,),
                      bonds=[[0, 1]] if self.bonded else None, roles=("a", "b"), role=[0, 1],
                      dimension=dimension)
        return scene, "a", "b", 0


@dataclass(frozen=True)
class ClusterSpec(Drive):
    """Simple cubic lattice of touching spheres, all touching pairs bonded; the first and last
    layers along the loading axis are held and driven."""

    nx: int = param(3, "spheres along x", lo=1, hi=1000)
    ny: int = param(3, "spheres along y", lo=1, hi=1000)
    nz: int = param(4, "spheres along z (the loading axis; first and last layers are driven)", lo=3, hi=1000)
    radius: float = param(1e-3, "sphere radius (simple cubic lattice, touching)", "m", lo=0, lo_open=True)
    radius_spread: float = param(0.0, "radii uniform in radius*(1 +- spread/2), seeded", lo=0, hi=0.5)
    seed: int = param(1, "random seed of the radius spread", lo=0)

    def __post_init__(self):
        check(self, "cluster")
        from .plan import MAX_PARTICLES

        n = self.nx * self.ny * self.nz
        if n > MAX_PARTICLES:
            raise ParameterError(f"cluster.nx x cluster.ny x cluster.nz = {n:.3g} spheres, more than "
                                 f"{MAX_PARTICLES:.0e} (plan's limit): make the lattice smaller")

    def scene(self, material: Material, dimension: int) -> tuple[Scene, str, str, int]:
        nz = self.nz
        ny = self.ny if dimension == 3 else nz
        grid = [(i, j, k) for i in range(self.nx) for j in range(ny) for k in range(nz if dimension == 3 else 1)]
        x = np.array(grid, dtype=float) * 2 * self.radius
        rng = np.random.default_rng(self.seed)
        radii = self.radius * (1 + self.radius_spread * (rng.random(len(x)) - 0.5))
        axis = dimension - 1
        h = x[:, axis]
        role = np.where(h == h.min(), 1, np.where(h == h.max(), 2, 0))
        bonds = touching_pairs(x, radii, 1e-9 if self.radius_spread == 0 else 0.05)
        scene = Scene(x, radii, (material,), bonds=bonds, roles=("specimen", "bottom", "top"),
                      role=role, dimension=dimension)
        return scene, "bottom", "top", axis


def drive_program(spec: PairSpec | ClusterSpec, material: Material, dimension: int, mode: str,
                 dump_every: int = 0) -> tuple[Scene, list[Stage], list[str]]:
    """(scene, stages, output commands) of a test scene: one stage holding one role and moving
    the other at ``spec.velocity`` (apart in tension, together in compression)."""
    scene, fixed, driven, axis = spec.scene(material, dimension)
    v = np.zeros(3)
    v[axis] = spec.velocity * (1 if mode == "tension" else -1)
    stages = [Stage(spec.steps, {"hold": Hold(fixed), "drive": Move(driven, tuple(v))}, name=mode)]
    outputs = []
    if dump_every:
        outputs = [f"dump {FORCES_DUMP} all custom {dump_every} forces.dump id x y z fx fy fz",
                   f"dump_modify {FORCES_DUMP} format float %.17g sort id"]
    return scene, stages, outputs
