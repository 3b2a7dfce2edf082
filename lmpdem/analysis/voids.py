"""Void ratio e = V_p / V_s of a 2D specimen (areas) by rasterising it into small square cells:
the global value and local maps on square windows of 5 d50 moved by d50 (the paper's Figs. 7
and 16).

A cell is solid when its centre lies inside a disc; the specimen region is the box given, or
the envelope of the grains traced by a rolling disc of radius ``probe`` (morphological closing:
pores and cracks narrower than 2 ``probe`` are inside, the space beyond the boundary grains is
not).  Cell size and its error: docs/analysis.md.  SI units.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..errors import ParameterError


@dataclass
class Raster:
    """Solid cells ``solid`` (ny, nx) of sides ``cell`` = (c_x, c_y) [m]; cell (j, i) has its
    centre at ``origin + (i + 0.5, j + 0.5) * cell``; ``region``: the cells of the specimen."""

    solid: np.ndarray
    region: np.ndarray
    origin: np.ndarray
    cell: np.ndarray

    @property
    def void_ratio(self) -> float:
        solid = np.count_nonzero(self.solid & self.region)
        return np.count_nonzero(self.region & ~self.solid) / solid if solid else float("nan")


def box_of(centres: np.ndarray, radii: np.ndarray, margin: float = 0.0) -> tuple:
    """(x_lo, x_hi, y_lo, y_hi) [m] around the discs, widened by ``margin``."""
    lo = (centres - radii[:, None]).min(axis=0) - margin
    hi = (centres + radii[:, None]).max(axis=0) + margin
    return float(lo[0]), float(hi[0]), float(lo[1]), float(hi[1])


def rasterise(centres, radii, cell: float, box=None, probe: float | None = None) -> Raster:
    """Raster of discs (centres (N, 2), radii (N,) [m]) over ``box`` (default: the discs'
    bounding box) on cells of sides at most ``cell`` [m] that tile the box exactly.  Region: the
    whole box if ``probe`` is None, else the rolling-disc envelope of radius ``probe`` [m]."""
    centres, radii = np.asarray(centres, float), np.asarray(radii, float)
    if cell <= 0:
        raise ParameterError(f"raster cell must be positive, got {cell!r}")
    box = box_of(centres, radii) if box is None else box
    origin = np.array([box[0], box[2]])
    size = np.array([box[1] - box[0], box[3] - box[2]])
    n = np.maximum(np.ceil(size / cell).astype(int), 1)
    h = size / n
    solid = np.zeros((n[1], n[0]), bool)
    for (cx, cy), r in zip(centres, radii):
        i0, i1 = _span(cx, r, origin[0], h[0], n[0])
        j0, j1 = _span(cy, r, origin[1], h[1], n[1])
        if i1 <= i0 or j1 <= j0:
            continue
        xs = origin[0] + (np.arange(i0, i1) + 0.5) * h[0] - cx
        ys = origin[1] + (np.arange(j0, j1) + 0.5) * h[1] - cy
        solid[j0:j1, i0:i1] |= xs[None, :] ** 2 + ys[:, None] ** 2 <= r * r
    region = np.ones_like(solid) if probe is None else envelope(solid, probe / h.mean())
    return Raster(solid, region, origin, h)


def _span(c, r, lo, cell, n):
    """Index range of the cells whose centres may lie within r of c along one axis."""
    return max(int(np.floor((c - r - lo) / cell)), 0), min(int(np.ceil((c + r - lo) / cell)) + 1, n)


def envelope(solid: np.ndarray, probe_cells: float) -> np.ndarray:
    """Morphological closing of ``solid`` by a disc of radius ``probe_cells`` (in cells), from
    two Euclidean distance transforms (a padded frame keeps the image border outside)."""
    from scipy.ndimage import distance_transform_edt

    pad = int(np.ceil(probe_cells)) + 1
    s = np.pad(solid, pad)
    dilated = distance_transform_edt(~s) <= probe_cells
    closed = distance_transform_edt(dilated) > probe_cells
    return closed[pad:-pad, pad:-pad] | solid


def void_ratio(centres, radii, cell: float, box=None, probe: float | None = None) -> float:
    """Global void ratio e = void area / solid area of the region (``rasterise``)."""
    return rasterise(centres, radii, cell, box, probe).void_ratio


def local_void_ratio(raster: Raster, window: float, step: float, min_region: float = 0.5):
    """Void ratio on square windows of side ``window`` [m] moved by ``step`` [m] over a raster:
    (x centres (nx,), y centres (ny,), e (ny, nx)); NaN where less than ``min_region`` of a
    window lies in the specimen."""
    h = raster.cell.mean()
    w = max(int(round(window / h)), 1)
    k = max(int(round(step / h)), 1)
    region = raster.region
    void = _window_sums(region & ~raster.solid, w, k)
    solid = _window_sums(region & raster.solid, w, k)
    inside = _window_sums(region, w, k)
    with np.errstate(invalid="ignore", divide="ignore"):
        e = np.where((inside >= min_region * w * w) & (solid > 0), void / solid, np.nan)
    xs = raster.origin[0] + (np.arange(e.shape[1]) * k + 0.5 * w) * raster.cell[0]
    ys = raster.origin[1] + (np.arange(e.shape[0]) * k + 0.5 * w) * raster.cell[1]
    return xs, ys, e


def _window_sums(mask: np.ndarray, w: int, k: int) -> np.ndarray:
    """Sums of ``mask`` over w x w windows whose corners step by k cells (summed-area table)."""
    s = np.zeros((mask.shape[0] + 1, mask.shape[1] + 1))
    s[1:, 1:] = np.cumsum(np.cumsum(mask, axis=0), axis=1)
    j = np.arange(0, mask.shape[0] - w + 1, k)
    i = np.arange(0, mask.shape[1] - w + 1, k)
    return s[np.ix_(j + w, i + w)] - s[np.ix_(j, i + w)] - s[np.ix_(j + w, i)] + s[np.ix_(j, i)]


def section_discs(x, depth, radii, plane: float | None = None):
    """A 3D specimen's grains cut by the plane ``depth = plane`` (default: mid-depth): in-plane
    centres and the radii of the circles of the cut (grains the plane misses are left out)."""
    plane = 0.5 * (depth.min() + depth.max()) if plane is None else plane
    r2 = radii ** 2 - (depth - plane) ** 2
    cut = r2 > 0
    return x[cut], np.sqrt(r2[cut])
