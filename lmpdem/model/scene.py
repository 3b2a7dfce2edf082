"""The scene: particles, bonds, phases and how their interactions are parametrised.

A Scene is plain data (SI units), validated on creation.  It says nothing about LAMMPS; the
``deck`` module turns it into the one list of LAMMPS commands that both the Python API and an
exported input deck execute.
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from . import memo
from .contact import Interaction
from ..errors import ParameterError, check_choice, check_int, check_positive
from ..portable import cube
from .material import Material

#: 2D mass conventions: an element is a cylinder as long as its diameter (the paper's 2D runs are
#: "carried out as for cylinders" with depth = sphere diameter), or a sphere.
MASS_2D = ("cylinder", "sphere")


def sphere_volume(r):
    """4/3 pi r^3 [m^3], the same bits on every CPU (lmpdem.portable)."""
    return 4.0 / 3.0 * np.pi * cube(r)


def element_mass(radii, density, dimension: int, mass_2d: str = "cylinder"):
    """Mass of each element [kg]: spheres 4/3 pi r^3 rho; 2D cylinders of length 2r: 2 pi r^3 rho."""
    if dimension == 3 or mass_2d == "sphere":
        return sphere_volume(radii) * density
    return 2.0 * np.pi * cube(radii) * density


def inertia_factor(dimension: int, mass_2d: str = "cylinder") -> float:
    """I = factor * m * r^2: 2/5 for spheres, 1/2 for discs (cylinders about their axis)."""
    return 0.4 if dimension == 3 or mass_2d == "sphere" else 0.5


@dataclass
class InteractionTable:
    """Interaction coefficients for every pair of phases (symmetric).

    Pairs not given explicitly follow ``Interaction.between`` of the two phase materials."""

    phases: tuple[Material, ...]
    explicit: dict[tuple[int, int], Interaction] = field(default_factory=dict)

    def __post_init__(self):
        n = len(self.phases)
        norm = {}
        for (a, b), inter in self.explicit.items():
            if not (0 <= a < n and 0 <= b < n):
                raise ParameterError(f"interaction phase pair ({a}, {b}) outside 0..{n - 1}")
            norm[(min(a, b), max(a, b))] = inter
        self.explicit = norm

    def __call__(self, a: int, b: int) -> Interaction:
        key = (min(a, b), max(a, b))
        if key in self.explicit:
            return self.explicit[key]
        return Interaction.between(self.phases[key[0]], self.phases[key[1]])


@dataclass
class Scene:
    """Particles and bonds of one simulation (SI units).

    positions: (N, 3) m; radii: (N,) m; phase: (N,) index into ``phases``;
    role: (N,) index into ``roles`` (e.g. "specimen", "plate_bottom"); each role becomes a
    LAMMPS group of the same name; bonds: (M, 2) zero-based particle indices;
    velocities/omegas: optional (N, 3) m/s and rad/s.  In 2D all z must be 0.
    """

    positions: np.ndarray
    radii: np.ndarray
    phases: tuple[Material, ...] = (Material(),)
    phase: np.ndarray | None = None
    bonds: np.ndarray | None = None
    roles: tuple[str, ...] = ("specimen",)
    role: np.ndarray | None = None
    dimension: int = 3
    mass_2d: str = "cylinder"
    interactions: InteractionTable | None = None
    velocities: np.ndarray | None = None
    omegas: np.ndarray | None = None
    mass: np.ndarray | None = None  # (N,) kg; overrides density (density scaling, settling)

    def __post_init__(self):
        self.dimension = check_int("dimension", self.dimension, 2, 3)
        check_choice("mass_2d", self.mass_2d, MASS_2D)
        self.positions = np.array(self.positions, dtype=float).reshape(-1, 3)
        n = len(self.positions)
        if n == 0:
            raise ParameterError("a scene needs at least one particle")
        self.radii = np.array(self.radii, dtype=float).reshape(-1)
        if self.radii.shape != (n,):
            raise ParameterError(f"radii: expected {n} values, got {self.radii.size}")
        if not np.all(np.isfinite(self.positions)):
            raise ParameterError("positions must be finite")
        if not np.all(np.isfinite(self.radii)) or np.any(self.radii <= 0):
            bad = self.radii[~(self.radii > 0)][:1]
            raise ParameterError(f"radius = {bad[0] if bad.size else 'nan'} m is outside the allowed range (0, inf) m")
        if self.dimension == 2 and np.any(self.positions[:, 2] != 0):
            raise ParameterError("positions: in 2D every z must be 0")
        self.phases = tuple(self.phases)
        if not self.phases:
            raise ParameterError("phases: at least one Material is needed")
        self.phase = self._index_array("phase", self.phase, n, len(self.phases))
        self.roles = tuple(self.roles)
        for name in self.roles:
            if not name.isidentifier():
                raise ParameterError(f"role name {name!r} must be an identifier")
        self.role = self._index_array("role", self.role, n, len(self.roles))
        self.bonds = np.zeros((0, 2), dtype=np.int64) if self.bonds is None else \
            np.array(self.bonds, dtype=np.int64).reshape(-1, 2)
        if self.bonds.size:
            if self.bonds.min() < 0 or self.bonds.max() >= n:
                raise ParameterError(f"bonds: particle index outside 0..{n - 1}")
            if np.any(self.bonds[:, 0] == self.bonds[:, 1]):
                raise ParameterError("bonds: a particle cannot be bonded to itself")
            key = np.sort(self.bonds, axis=1)
            if len(np.unique(key, axis=0)) != len(key):
                raise ParameterError("bonds: duplicate bond")
        if self.interactions is None:
            self.interactions = InteractionTable(self.phases)
        if self.mass is not None:
            self.mass = np.array(self.mass, dtype=float).reshape(-1)
            if self.mass.shape != (n,) or np.any(~(self.mass > 0)):
                raise ParameterError(f"mass: expected {n} positive values")
        for name in ("velocities", "omegas"):
            v = getattr(self, name)
            if v is not None:
                v = np.array(v, dtype=float).reshape(-1, 3)
                if v.shape != (n, 3):
                    raise ParameterError(f"{name}: expected ({n}, 3), got {v.shape}")
                setattr(self, name, v)

    @staticmethod
    def _index_array(name, arr, n, count):
        a = np.zeros(n, dtype=np.int64) if arr is None else np.array(arr, dtype=np.int64).reshape(-1)
        if a.shape != (n,):
            raise ParameterError(f"{name}: expected {n} values, got {a.size}")
        if a.size and (a.min() < 0 or a.max() >= count):
            raise ParameterError(f"{name}: index outside 0..{count - 1}")
        return a

    @property
    def n_particles(self) -> int:
        return len(self.radii)

    @property
    def n_bonds(self) -> int:
        return len(self.bonds)

    def masses(self) -> np.ndarray:
        if self.mass is not None:
            return self.mass
        rho = np.array([m.density for m in self.phases])[self.phase]
        return element_mass(self.radii, rho, self.dimension, self.mass_2d)

    def indices(self, role: str) -> np.ndarray:
        check_choice("role", role, self.roles)
        return np.flatnonzero(self.role == self.roles.index(role))

    def bond_interactions(self) -> list[Interaction]:
        """The Interaction of every bond, from the phases of its two particles."""
        p = self.phase
        return [self.interactions(int(p[i]), int(p[j])) for i, j in self.bonds]


def touching_pairs(positions, radii, tolerance: float = 0.0) -> np.ndarray:
    """Pairs (i < j) whose gap r - (R_i + R_j) is at most ``tolerance`` times the smaller radius.

    Used to bond a settled packing: every touching (or overlapping) pair gets a bond."""
    x = np.asarray(positions, dtype=float)
    r = np.asarray(radii, dtype=float)
    check_positive("radii", r.min())
    return memo.array("touching", (x, r, float(tolerance)), lambda: _pairs(x, r, 1.0 + tolerance, tolerance),
                      (__file__,))


def _pairs(x, r, reach: float, tolerance: float | None) -> np.ndarray:
    """Pairs (i < j) within ``reach`` x (R_i + R_j) (``tolerance`` None) or with a gap of at most
    ``tolerance`` x the smaller radius, sorted."""
    from scipy.spatial import cKDTree

    cand = cKDTree(x).query_pairs(2.0 * r.max() * reach, output_type="ndarray")
    if cand.size == 0:
        return np.zeros((0, 2), dtype=np.int64)
    i, j = cand[:, 0], cand[:, 1]
    d = np.linalg.norm(x[i] - x[j], axis=1)
    if tolerance is None:
        keep = d <= reach * (r[i] + r[j])
    else:
        keep = d - (r[i] + r[j]) <= tolerance * np.minimum(r[i], r[j])
    pairs = np.sort(cand[keep], axis=1)
    return pairs[np.lexsort((pairs[:, 1], pairs[:, 0]))].astype(np.int64)


def pairs_in_range(positions, radii, factor: float = 1.0) -> np.ndarray:
    """Pairs (i < j) whose centre distance is at most ``factor`` x (R_i + R_j): the pairs a
    packing bonds (factor 1: touching or overlapping; above 1: YADE's interaction-detection
    factor, neighbours across small gaps too)."""
    x = np.asarray(positions, dtype=float)
    r = np.asarray(radii, dtype=float)
    check_positive("radii", r.min())
    return memo.array("in_range", (x, r, float(factor)), lambda: _pairs(x, r, factor, None), (__file__,))
