"""Specimen outlines: the compression prism and the tension dog-bone, in 2D and 3D.

Coordinates: x across the width (0..W), y along the loading axis in 2D / z in 3D (0..H), the
third axis across the depth (0..t) in 3D.  SI units (m).

Dog-bone profile (van Vliet & van Mier's specimens, which the paper follows): width D at the ends,
0.6 D at mid-height, each side narrowed by a circular arc of radius 0.725 D whose chord spans the
middle D of the height h = 1.5 D (0.25 D straight at each end).  With D = 0.1 m: h = 0.15 m, widths
0.10 / 0.06 m as in the paper.  Sagitta 0.2 D and half-chord sqrt(R^2-(R-0.2D)^2) = 0.5 D exactly.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..errors import ParameterError
from ..params import check, param

SHAPES = ("prism", "dogbone")
ARC_RADIUS = 0.725  # of D
NARROWING = 0.2     # of D, each side


@dataclass(frozen=True)
class Outline:
    """A specimen outline.  shape: "prism" (W x H [x t]) or "dogbone" (D = width, H = 1.5 D)."""

    shape: str = param("prism", "prism (compression) or van Vliet & van Mier's dog-bone (tension)",
                       choices=SHAPES)
    width: float = param(0.1, "width across x (dog-bone: D, the end width)", "m", lo=0, lo_open=True)
    height: float = param(0.1, "height along the loading axis (dog-bone: 1.5 D)", "m", lo=0, lo_open=True)
    depth: float = param(0.1, "3D depth t", "m", lo=0, lo_open=True)
    dimension: int = param(2, "2 (one layer of discs) or 3 (spheres)", lo=2, hi=3)

    def __post_init__(self):
        check(self, "specimen")
        if self.shape == "dogbone" and not math.isclose(self.height, 1.5 * self.width, rel_tol=1e-9):
            raise ParameterError(f"specimen.height = {self.height} m: a dog-bone has height 1.5 x width "
                                 f"= {1.5 * self.width} m (geometrically similar specimens)")

    @property
    def axis(self) -> int:
        """Index of the loading axis (y in 2D, z in 3D)."""
        return 1 if self.dimension == 2 else 2

    @property
    def depth_axis(self) -> int | None:
        return None if self.dimension == 2 else 1

    # -- profile --------------------------------------------------------------------------------
    def half_narrowing(self, h) -> np.ndarray:
        """Inset of each side from the full width at loading-axis coordinate h (0 for a prism)."""
        h = np.asarray(h, dtype=float)
        if self.shape == "prism":
            return np.zeros_like(h)
        D = self.width
        R = ARC_RADIUS * D
        yc = 0.5 * self.height
        dy = np.abs(h - yc)
        centre = R - NARROWING * D  # distance of the arc centre outside the full width
        inside = dy < 0.5 * D
        inset = np.sqrt(np.maximum(R**2 - np.minimum(dy, 0.5 * D) ** 2, 0.0)) - centre
        return np.where(inside, np.maximum(inset, 0.0), 0.0)

    def width_at(self, h) -> np.ndarray:
        return self.width - 2 * self.half_narrowing(h)

    @property
    def min_width(self) -> float:
        return float(self.width_at(0.5 * self.height))

    def section_area(self, h: float | None = None) -> float:
        """Cross-section normal to the loading axis at h (default: the narrowest); 2D: a length."""
        w = self.min_width if h is None else float(self.width_at(h))
        return w if self.dimension == 2 else w * self.depth

    def measure(self) -> float:
        """Area (2D) or volume (3D) of the outline."""
        if self.shape == "prism":
            a = self.width * self.height
        else:
            D = self.width
            R = ARC_RADIUS * D
            c = 0.5 * D  # half-chord
            # area of one circular segment of half-chord c and radius R
            theta = 2 * math.asin(c / R)
            segment = 0.5 * R**2 * (theta - math.sin(theta))
            a = self.width * self.height - 2 * segment
        return a if self.dimension == 2 else a * self.depth

    def contains(self, x, margin=0.0) -> np.ndarray:
        """True where points lie inside the outline by at least ``margin`` (per point or scalar)."""
        x = np.atleast_2d(np.asarray(x, dtype=float))
        m = np.broadcast_to(np.asarray(margin, dtype=float), (len(x),))
        h = x[:, self.axis]
        ok = (h >= m) & (h <= self.height - m)
        ok &= (x[:, 0] >= m) & (x[:, 0] <= self.width - m)
        if self.dimension == 3:
            ok &= (x[:, 1] >= m) & (x[:, 1] <= self.depth - m)
        if self.shape == "dogbone":
            D = self.width
            R = ARC_RADIUS * D
            centre = R - NARROWING * D
            yc = 0.5 * self.height
            for cx in (-centre, self.width + centre):
                dist = np.hypot(x[:, 0] - cx, h - yc)
                ok &= dist >= R + m
        return ok

    def region_commands(self, name: str) -> list[str]:
        """LAMMPS regions of the outline (``name`` is the whole outline, interior side)."""
        W, H = self.width, self.height
        big = 10 * max(W, H, self.depth)
        if self.dimension == 2:
            box = f"region {name}_box block 0 {W!r} 0 {H!r} -{big!r} {big!r} side in units box"
        else:
            box = f"region {name}_box block 0 {W!r} 0 {self.depth!r} 0 {H!r} side in units box"
        if self.shape == "prism":
            return [box.replace(f"region {name}_box", f"region {name}")]
        D = W
        R = ARC_RADIUS * D
        centre = R - NARROWING * D
        yc = 0.5 * H
        cmds = [box]
        for side, cx in (("l", -centre), ("r", W + centre)):
            if self.dimension == 2:
                cmds.append(f"region {name}_{side} cylinder z {cx!r} {yc!r} {R!r} -{big!r} {big!r} "
                            "side out units box")
            else:
                cmds.append(f"region {name}_{side} cylinder y {cx!r} {yc!r} {R!r} -{big!r} {big!r} "
                            "side out units box")
        cmds.append(f"region {name} intersect 3 {name}_box {name}_l {name}_r")
        return cmds

    def random_points(self, n: int, margins, rng: np.random.Generator) -> np.ndarray:
        """n uniformly random points inside the outline, each at least its margin from the edge."""
        out = np.zeros((n, 3))
        todo = np.arange(n)
        margins = np.broadcast_to(np.asarray(margins, float), (n,))
        lo = np.zeros(3)
        hi = np.array([self.width, self.height, 0.0]) if self.dimension == 2 else \
            np.array([self.width, self.depth, self.height])
        for _ in range(1000):
            if todo.size == 0:
                return out
            p = lo + rng.random((todo.size, 3)) * (hi - lo)
            ok = self.contains(p, margins[todo])
            out[todo[ok]] = p[ok]
            todo = todo[~ok]
        raise ParameterError("could not place points inside the outline (margins too large?)")


def named_outline(name: str, dimension: int, scale: float = 1.0) -> Outline:
    """Presets of the paper: "compression" prism 0.1 x 0.1 (x 0.1) m; "tension" dog-bone
    D = 0.1 m, h = 0.15 m; ``scale`` makes geometrically similar specimens (h = 75..600 mm)."""
    if name == "compression":
        return Outline("prism", 0.1 * scale, 0.1 * scale, 0.1 * scale, dimension)
    if name == "tension":
        return Outline("dogbone", 0.1 * scale, 0.15 * scale, 0.1 * scale, dimension)
    raise ParameterError(f"unknown specimen preset {name!r}; known: 'compression', 'tension'")
