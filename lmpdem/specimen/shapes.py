"""The shapes of specimen outlines, one class each: what lies inside, the LAMMPS region of the
packing's walls, the measure, the section a load is divided by, and where the apparatus grips.

Coordinates as ``geometry.Outline``: x across (0..W), h the loading axis (y in 2D, z in 3D,
0..H), the depth along y in 3D.  SI units (m).

* ``prism``: W x H (x t), the compression specimen.
* ``dogbone``: van Vliet & van Mier's tension specimen (``geometry``'s docstring).
* ``disc``: the Brazilian splitting specimen, diameter D = W = H (3D: a cylinder of length t
  along y), gripped by two loading strips of width b on the loaded (vertical) diameter.
* ``beam``: the three-point bending beam, length W, height H, with a central notch of depth a and
  width w from the bottom face (spheres removed), on two supports at span S, loaded by a pin at
  mid-length; supports and pin are strips of width b.

Grip windows: where along x the bottom and top plates' grains lie (None: the whole face).
"""
from __future__ import annotations

import math

import numpy as np

ARC_RADIUS = 0.725  # dog-bone arc radius, of D
NARROWING = 0.2     # dog-bone inset of each side, of D


class Prism:
    """W x H (x t); the base of every shape (the box is every outline's frame)."""

    name = "prism"
    #: the specimen fails by one brittle crack whatever the mode (a run outputs as densely as a
    #: tension run: ``run.uniaxial.DEFAULT_ROWS``)
    one_crack = False

    @staticmethod
    def half_narrowing(o, h) -> np.ndarray:
        """Inset of each side from the full width at loading-axis coordinate h."""
        return np.zeros_like(np.asarray(h, dtype=float))

    def area(self, o) -> float:
        """Area of the outline in the x-h plane [m^2]."""
        return o.width * o.height

    def inside(self, o, x, h, m) -> np.ndarray:
        """The shape's own test beyond the box (points at least m inside)."""
        return np.ones(len(x), dtype=bool)

    def regions(self, o, name: str, box: str, big: float) -> list[str]:
        return [box.replace(f"region {name}_box", f"region {name}")]

    def section(self, o, depth: float, stress_area: str) -> float:
        """The area [m^2] the mean plate force is divided by (the gauge's stress)."""
        width = o.min_width if stress_area == "neck" else o.width
        return width * depth

    def windows(self, o) -> dict:
        """role end ("bottom", "top") -> list of (x_lo, x_hi) the plate's grains lie in, or None."""
        return {"bottom": None, "top": None}

    def attrs(self, o, depth: float) -> dict:
        """What a results file records of the shape for its test's numbers (``run.strengths``)."""
        return {}

    def mouth(self, o) -> tuple[float, float] | None:
        """The x of the two edges of a notch's mouth at the bottom face (None: no notch)."""
        return None

    def boundary(self, o) -> np.ndarray:
        """The outline as a closed polygon (x, h) [m], for figures."""
        W, H = o.width, o.height
        return np.array([(0, 0), (W, 0), (W, H), (0, H), (0, 0)], dtype=float)


class DogBone(Prism):
    name = "dogbone"

    @staticmethod
    def half_narrowing(o, h):
        h = np.asarray(h, dtype=float)
        D = o.width
        R = ARC_RADIUS * D
        yc = 0.5 * o.height
        dy = np.abs(h - yc)
        centre = R - NARROWING * D  # distance of the arc centre outside the full width
        inside = dy < 0.5 * D
        inset = np.sqrt(np.maximum(R**2 - np.minimum(dy, 0.5 * D) ** 2, 0.0)) - centre
        return np.where(inside, np.maximum(inset, 0.0), 0.0)

    def area(self, o):
        D = o.width
        R = ARC_RADIUS * D
        theta = 2 * math.asin(0.5 * D / R)   # one circular segment of half-chord D/2
        return o.width * o.height - 2 * (0.5 * R**2 * (theta - math.sin(theta)))

    def _arcs(self, o):
        D = o.width
        R = ARC_RADIUS * D
        centre = R - NARROWING * D
        return R, ((("l", -centre), ("r", o.width + centre)))

    def inside(self, o, x, h, m):
        R, arcs = self._arcs(o)
        ok = np.ones(len(x), dtype=bool)
        for _, cx in arcs:
            ok &= np.hypot(x - cx, h - 0.5 * o.height) >= R + m
        return ok

    def regions(self, o, name, box, big):
        R, arcs = self._arcs(o)
        yc = 0.5 * o.height
        axis = "z" if o.dimension == 2 else "y"
        return [box] + [f"region {name}_{side} cylinder {axis} {cx!r} {yc!r} {R!r} -{big!r} {big!r} "
                        "side out units box" for side, cx in arcs] + \
            [f"region {name} intersect 3 {name}_box {name}_l {name}_r"]

    def boundary(self, o):
        h = np.linspace(0, o.height, 200)
        inset = self.half_narrowing(o, h)
        left = np.column_stack([inset, h])
        right = np.column_stack([o.width - inset, h])[::-1]
        return np.vstack([left, right, left[:1]])


class Disc(Prism):
    name = "disc"
    one_crack = True

    @staticmethod
    def half_narrowing(o, h):
        R = 0.5 * o.width
        dh = np.asarray(h, dtype=float) - R
        return R - np.sqrt(np.maximum(R**2 - dh**2, 0.0))

    def area(self, o):
        return math.pi * (0.5 * o.width) ** 2

    def inside(self, o, x, h, m):
        R = 0.5 * o.width
        return np.hypot(x - R, h - R) <= R - m

    def regions(self, o, name, box, big):
        R = 0.5 * o.width
        if o.dimension == 2:
            return [f"region {name} cylinder z {R!r} {R!r} {R!r} -{big!r} {big!r} side in units box"]
        return [f"region {name} cylinder y {R!r} {R!r} {R!r} 0 {o.depth!r} side in units box"]

    def section(self, o, depth, stress_area):
        # 2F/(pi D t) is the splitting tensile stress at the centre (Hondros, point loads)
        return 0.5 * math.pi * o.width * depth

    def attrs(self, o, depth):
        return {"diameter": o.width}

    def windows(self, o):
        c, b = 0.5 * o.width, o.strip
        return {"bottom": [(c - 0.5 * b, c + 0.5 * b)], "top": [(c - 0.5 * b, c + 0.5 * b)]}

    def boundary(self, o):
        t = np.linspace(0, 2 * math.pi, 241)
        R = 0.5 * o.width
        return np.column_stack([R + R * np.cos(t), R + R * np.sin(t)])


class Beam(Prism):
    name = "beam"
    one_crack = True

    def area(self, o):
        return o.width * o.height - o.notch_depth * o.notch_width

    def _notch(self, o):
        c = 0.5 * o.width
        return c - 0.5 * o.notch_width, c + 0.5 * o.notch_width

    def mouth(self, o):
        return self._notch(o)

    def attrs(self, o, depth):
        return {"span": o.span_length, "ligament_area": (o.height - o.notch_depth) * depth}

    def inside(self, o, x, h, m):
        if o.notch_depth <= 0:
            return np.ones(len(x), dtype=bool)
        lo, hi = self._notch(o)
        return ~((x > lo - m) & (x < hi + m) & (h < o.notch_depth + m))

    def regions(self, o, name, box, big):
        if o.notch_depth <= 0:
            return super().regions(o, name, box, big)
        lo, hi = self._notch(o)
        a = o.notch_depth
        notch = (f"block {lo!r} {hi!r} -{big!r} {a!r} -{big!r} {big!r}" if o.dimension == 2 else
                 f"block {lo!r} {hi!r} -{big!r} {big!r} -{big!r} {a!r}")
        return [box, f"region {name}_notch {notch} side out units box",
                f"region {name} intersect 2 {name}_box {name}_notch"]

    def section(self, o, depth, stress_area):
        # F / A is the nominal flexural stress of the net section, 3 F S / (2 t (H - a)^2)
        return 2.0 * depth * (o.height - o.notch_depth) ** 2 / (3.0 * o.span_length)

    def windows(self, o):
        b, L, S = o.strip, o.width, o.span_length
        strip = lambda c: (c - 0.5 * b, c + 0.5 * b)   # noqa: E731
        return {"bottom": [strip(0.5 * (L - S)), strip(0.5 * (L + S))], "top": [strip(0.5 * L)]}

    def boundary(self, o):
        W, H = o.width, o.height
        if o.notch_depth <= 0:
            return super().boundary(o)
        lo, hi = self._notch(o)
        a = o.notch_depth
        return np.array([(0, 0), (lo, 0), (lo, a), (hi, a), (hi, 0), (W, 0), (W, H), (0, H), (0, 0)])


SHAPES = {c.name: c() for c in (Prism, DogBone, Disc, Beam)}


def in_windows(x, windows) -> np.ndarray:
    """True where x lies in one of ``windows`` (None: everywhere)."""
    x = np.asarray(x, dtype=float)
    if windows is None:
        return np.ones(x.shape, dtype=bool)
    return np.logical_or.reduce([(x >= lo) & (x <= hi) for lo, hi in windows])
