"""Specimen outlines: the compression prism, the tension dog-bone, the splitting disc and the
notched bending beam, in 2D and 3D (each shape's geometry: ``shapes``).

Coordinates: x across the width (0..W), y along the loading axis in 2D / z in 3D (0..H), the
third axis across the depth (0..t) in 3D.  SI units (m).

Dog-bone profile (van Vliet & van Mier's specimens, which the paper follows): width D at the ends,
0.6 D at mid-height, each side narrowed by a circular arc of radius 0.725 D whose chord spans the
middle D of the height h = 1.5 D (0.25 D straight at each end).  With D = 0.1 m: h = 0.15 m, widths
0.10 / 0.06 m as in the paper.  Sagitta 0.2 D and half-chord sqrt(R^2-(R-0.2D)^2) = 0.5 D exactly.
"""
from __future__ import annotations

import math
from dataclasses import asdict, dataclass

import numpy as np

from ..errors import ParameterError, check_range
from ..params import check, param
from .shapes import SHAPES

SHAPE_NAMES = tuple(SHAPES)


@dataclass(frozen=True)
class Outline:
    """A specimen outline (``shapes``: prism, dog-bone, splitting disc, notched beam).
    shape "prism": W x H [x t]; "dogbone": D = width, H = 1.5 D; "disc": diameter D = width =
    height; "beam": length = width, height H, with span, notch and strips below."""

    shape: str = param("prism", "prism (compression), van Vliet & van Mier's dog-bone (tension), "
                       "disc (Brazilian splitting: a cylinder along the depth in 3D) or beam "
                       "(three-point bending)", choices=SHAPE_NAMES)
    width: float = param(0.1, "width across x (dog-bone: D, the end width; disc: the diameter D; "
                         "beam: its length)", "m", lo=0, lo_open=True)
    height: float = param(0.1, "height along the loading axis (dog-bone: 1.5 D; disc: D)", "m",
                          lo=0, lo_open=True)
    depth: float = param(0.1, "3D depth t", "m", lo=0, lo_open=True)
    dimension: int = param(2, "2 (one layer of discs) or 3 (spheres)", lo=2, hi=3)
    span: float | None = param(None, "beam: the distance S of its two supports, centred; default "
                               "0.75 x length", "m", lo=0, lo_open=True)
    notch_depth: float = param(0.0, "beam: depth a of the central notch from the bottom face "
                               "(spheres removed; 0: unnotched)", "m", lo=0)
    notch_width: float = param(3e-3, "beam: width of the notch", "m", lo=0, lo_open=True)
    strip_width: float | None = param(None, "disc: width b of the two loading strips (default D/12); "
                                      "beam: of the supports and the loading pin (default H/8); "
                                      "grains of the plates lie within it", "m", lo=0, lo_open=True)

    def __post_init__(self):
        check(self, "specimen")
        if self.shape == "dogbone" and not math.isclose(self.height, 1.5 * self.width, rel_tol=1e-9):
            raise ParameterError(f"specimen.height = {self.height} m: a dog-bone has height 1.5 x width "
                                 f"= {1.5 * self.width} m (geometrically similar specimens)")
        if self.shape == "disc":
            if not math.isclose(self.height, self.width, rel_tol=1e-9):
                raise ParameterError(f"specimen.height = {self.height} m: a disc has height = width "
                                     f"(its diameter, {self.width} m)")
            check_range("specimen.strip_width", self.strip, 0.0, 0.5 * self.width, lo_open=True, unit="m")
        self._check_beam()

    def _check_beam(self) -> None:
        beam = {"span": self.span is not None, "notch_depth": self.notch_depth > 0}
        if self.shape != "beam":
            if any(beam.values()):
                raise ParameterError(f"specimen.{next(k for k, v in beam.items() if v)} is a key of "
                                     "specimen.shape = 'beam'")
            if self.strip_width is not None and self.shape != "disc":
                raise ParameterError("specimen.strip_width is a key of specimen.shape 'disc' or 'beam'")
            return
        check_range("specimen.span", self.span_length, 0.0, self.width, lo_open=True, hi_open=True, unit="m")
        check_range("specimen.notch_depth", self.notch_depth, 0.0, 0.5 * self.height, hi_open=True, unit="m")
        check_range("specimen.notch_width", self.notch_width, 0.0, 0.25 * self.span_length,
                    lo_open=True, unit="m")
        check_range("specimen.strip_width", self.strip, 0.0, self.width - self.span_length, lo_open=True,
                    unit="m")   # the supports stay on the beam

    @property
    def kind(self):
        """The shape object (``shapes.SHAPES``)."""
        return SHAPES[self.shape]

    @property
    def span_length(self) -> float:
        """Beam: the support span S [m]."""
        return 0.75 * self.width if self.span is None else self.span

    @property
    def strip(self) -> float:
        """Width [m] of the loading strips (disc) or of the supports and the pin (beam)."""
        if self.strip_width is not None:
            return self.strip_width
        return self.width / 12 if self.shape == "disc" else self.height / 8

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
        return self.kind.half_narrowing(self, h)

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
        a = self.kind.area(self)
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
        return ok & self.kind.inside(self, x[:, 0], h, m)

    def region_commands(self, name: str) -> list[str]:
        """LAMMPS regions of the outline (``name`` is the whole outline, interior side)."""
        W, H = self.width, self.height
        big = 10 * max(W, H, self.depth)
        if self.dimension == 2:
            box = f"region {name}_box block 0 {W!r} 0 {H!r} -{big!r} {big!r} side in units box"
        else:
            box = f"region {name}_box block 0 {W!r} 0 {self.depth!r} 0 {H!r} side in units box"
        return self.kind.regions(self, name, box, big)

    def packing_fields(self) -> dict:
        """The fields that shape the packing (its cache key): the span and strips only say where
        the apparatus grips, and a beam without a notch has no notch width."""
        d = {k: v for k, v in asdict(self).items() if k not in ("span", "strip_width")}
        if not self.notch_depth:
            del d["notch_depth"], d["notch_width"]
        return d

    def mouth(self) -> tuple[float, float] | None:
        """A notched beam's crack mouth: the x of its two edges [m] (None: no notch)."""
        return self.kind.mouth(self)

    def windows(self) -> dict:
        """Where the plates grip: end ("bottom"/"top") -> (x_lo, x_hi) windows, or None (the face)."""
        return self.kind.windows(self)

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
