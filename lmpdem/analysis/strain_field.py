"""A DIC-like strain field from grain displacements, and the width of the localized zone across
a line (the notched beam's ligament, issue 27).

The specimen's reference box is cut into square (cubic) cells of side h; in each cell the
deformation gradient F is the least-squares fit x = F X + c of the grains whose reference
positions X lie in it (the discrete counterpart of a DIC subset), the Green-Lagrange strain
E = (F^T F - I) / 2.  An affine motion gives its own F in every cell, a rigid rotation E = 0.
The zone's width: the profile of the displacement across the line in cells
(``localization.cell_profile``) fitted by the erf of ``localization.localization_width``.
Positions (N, 2) or (N, 3) [m]; SI units.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..errors import ParameterError
from .localization import cell_profile, localization_width


@dataclass(frozen=True)
class StrainField:
    """A field on a grid of cells: ``edges`` per axis [m]; per cell (index order of the axes:
    ``F[i, j]`` is the cell of x edge i and y edge j) the deformation gradient ``F`` (..., d,
    d), the Green-Lagrange strain ``E`` (..., d, d), NaN in cells of fewer than ``min_grains``
    grains or of grains on one line, and ``count``, the grains per cell."""

    edges: tuple
    F: np.ndarray
    E: np.ndarray
    count: np.ndarray

    @property
    def centres(self) -> tuple:
        """The cell centres [m] along each axis."""
        return tuple(0.5 * (e[1:] + e[:-1]) for e in self.edges)

    def component(self, i: int, j: int) -> np.ndarray:
        """E_ij of every cell (NaN where no fit)."""
        return self.E[..., i, j]


def cell_gradient(X, x) -> np.ndarray:
    """The least-squares F (d, d) of x = F X + c over grains (n, d); NaN if they span less than
    d dimensions."""
    dX = X - X.mean(axis=0)
    dx = x - x.mean(axis=0)
    d = X.shape[1]
    if len(X) <= d or np.linalg.matrix_rank(dX) < d:
        return np.full((d, d), np.nan)
    sol, *_ = np.linalg.lstsq(dX, dx, rcond=None)   # dX @ F^T = dx
    return sol.T


def strain_field(X, x, h: float, origin=None, shape=None, min_grains: int | None = None) -> StrainField:
    """The field of the grains at reference positions ``X`` and current positions ``x`` (N, d)
    [m] on cells of side ``h`` [m] from ``origin`` (default: the lowest reference corner), as
    many as cover the grains or ``shape`` (cells per axis); ``min_grains`` (default 2 d: a fit
    that can say something beyond the d + 1 of a bare solution) per cell."""
    X, x = np.asarray(X, float), np.asarray(x, float)
    if X.ndim != 2 or X.shape != x.shape or X.shape[1] not in (2, 3):
        raise ParameterError(f"reference and current positions need the same (N, 2) or (N, 3) shape, "
                             f"got {X.shape} and {x.shape}")
    if not h > 0:
        raise ParameterError(f"the cell size h = {h!r} m must be > 0")
    d = X.shape[1]
    need = 2 * d if min_grains is None else int(min_grains)
    if need < d + 1:
        raise ParameterError(f"min_grains = {min_grains!r}: a cell's fit needs at least {d + 1} grains")
    lo = X.min(axis=0) if origin is None else np.asarray(origin, float)
    n = (np.floor((X.max(axis=0) - lo) / h).astype(int) + 1) if shape is None else np.asarray(shape, int)
    edges = tuple(lo[k] + h * np.arange(n[k] + 1) for k in range(d))
    index = np.floor((X - lo) / h).astype(int)
    inside = np.all((index >= 0) & (index < n), axis=1)
    flat = np.ravel_multi_index(tuple(index[inside].T), tuple(n))
    Xi, xi = X[inside], x[inside]
    order = np.argsort(flat, kind="stable")
    cells, starts, counts = np.unique(flat[order], return_index=True, return_counts=True)
    F = np.full((int(np.prod(n)), d, d), np.nan)
    for cell, a, c in zip(cells, starts, counts):
        if c >= need:
            rows = order[a:a + c]
            F[cell] = cell_gradient(Xi[rows], xi[rows])
    E = 0.5 * (np.einsum("nki,nkj->nij", F, F) - np.eye(d))
    count = np.zeros(int(np.prod(n)), int)
    count[cells] = counts
    grid = tuple(n)
    return StrainField(edges, F.reshape(grid + (d, d)), E.reshape(grid + (d, d)), count.reshape(grid))


def zone_width(X, x, start, end, cell: float, step: float, component=(1.0, 0.0), linear: bool = False) -> dict:
    """The width of the localized zone across the section ``start`` -> ``end`` [m] (in the
    plane of the first two columns: a frame's in-plane ``readers.Frame.x``, the width and the
    loading axis, for a 3D specimen): the displacement x - X of the grains (at their reference
    positions) projected on ``component`` (default the horizontal: across a vertical crack;
    or "jump", "resultant": ``localization.grain_profile``), averaged in cells of side
    ``cell`` moved by ``step`` along the section (``cell_profile``), fitted by
    ``localization_width`` (``linear``: with a background strain).  Returns its dict and the
    ``profile`` (centres [m], means [m])."""
    X, x = np.asarray(X, float), np.asarray(x, float)
    centres, means = cell_profile(X[:, :2], (x - X)[:, :2], start, end, cell, step, component)
    fit = localization_width(centres, means, linear)
    return {**fit, "profile": (centres, means)}
