"""Displacement fluctuations and vortices (the paper's Fig. 19).

The fluctuation of a grain is its displacement over a window of k steps minus the affine
displacement of the homogeneous deformation (the least-squares linear field A x + b of all the
specimen's grains).  A vortex is a cell of grains circulating as a quasi-rigid body: found where
the local rotation of the smoothed fluctuation field stands out, its centre is the point the
cell turns about, its diameter the circle inside which the grains turn with at least half the
core's rotation, its rotation the least-squares rigid rotation of the grains inside.  SI units,
angles in radians (counter-clockwise in the plane (width axis, loading axis) positive).
"""
from __future__ import annotations

import numpy as np

MAD_SCALE = 1.4826          # median absolute deviation -> standard deviation of a normal law


def affine_part(x, u) -> np.ndarray:
    """The least-squares affine field A x + b of displacements ``u`` (N, 2) at ``x`` (N, 2) [m]."""
    x, u = np.asarray(x, float), np.asarray(u, float)
    design = np.column_stack([x - x.mean(axis=0), np.ones(len(x))])
    coef, *_ = np.linalg.lstsq(design, u, rcond=None)
    return design @ coef


def displacement_fluctuations(x, u) -> np.ndarray:
    """Displacement fluctuations: ``u`` minus its affine part (``affine_part``) [m]."""
    return np.asarray(u, float) - affine_part(x, u)


def smoothed_field(x, u, spacing: float):
    """Gaussian-weighted mean (width ``spacing``) of ``u`` on a square grid of that spacing:
    (grid x (nx,), grid y (ny,), field (ny, nx, 2)); NaN where less than one grain's weight."""
    from scipy.spatial import cKDTree

    lo, hi = x.min(axis=0), x.max(axis=0)
    gx = np.arange(lo[0], hi[0] + spacing, spacing)
    gy = np.arange(lo[1], hi[1] + spacing, spacing)
    g = np.column_stack([a.ravel() for a in np.meshgrid(gx, gy)])
    dist = cKDTree(g).sparse_distance_matrix(cKDTree(x), 3 * spacing, output_type="coo_matrix")
    w = dist.copy()
    w.data = np.exp(-0.5 * (dist.data / spacing) ** 2)
    w = w.tocsr()
    total = np.asarray(w.sum(axis=1)).ravel()
    with np.errstate(invalid="ignore", divide="ignore"):
        field = (w @ u) / total[:, None]
    field[total < 1.0] = np.nan
    return gx, gy, field.reshape(len(gy), len(gx), 2)


def local_rotation(gx, gy, field) -> np.ndarray:
    """Half the curl of a gridded displacement field (ny, nx, 2): the local rotation [rad]."""
    dux_dy = np.gradient(field[..., 0], gy, axis=0)
    duy_dx = np.gradient(field[..., 1], gx, axis=1)
    return 0.5 * (duy_dx - dux_dy)


def vortices(x, u, spacing: float, threshold: float = 3.0, max_count: int = 5) -> list[dict]:
    """Vortices of a fluctuation field ``u`` (N, 2) at grain positions ``x`` (N, 2) [m]: cores
    where the local rotation of the field smoothed over ``spacing`` (about d50) exceeds
    ``threshold`` robust standard deviations of it (and a fifth of its largest value).  Each:
    ``centre`` (2,) [m], ``diameter`` [m], ``rotation`` [rad], ``grains`` inside, ``swirl``
    (mean tangential over mean radial displacement about the centre) and ``coherence`` (share
    of the grains inside turning the vortex's way) and ``opening`` (the widest angle around the
    centre with no grain inside [rad]); kept if it circulates (swirl >= 1, coherence >= 0.7),
    lies within the specimen (opening below 2 pi / 3: not a group of edge grains) and is at
    least 2 ``spacing`` across; strongest (rotation x diameter^2) first, at most
    ``max_count``."""
    from scipy.ndimage import label

    x, u = np.asarray(x, float), np.asarray(u, float)
    gx, gy, field = smoothed_field(x, u, spacing)
    phi = local_rotation(gx, gy, field)
    valid = np.isfinite(phi)
    if not valid.any():
        return []
    p = phi[valid]
    level = max(threshold * MAD_SCALE * np.median(np.abs(p - np.median(p))), 0.2 * np.abs(p).max())
    found = []
    for sign in (1.0, -1.0):
        core = np.where(valid, sign * phi, -np.inf) > level
        labels, n = label(core)
        for k in range(1, n + 1):
            j, i = np.nonzero(labels == k)
            weight = sign * phi[j, i]
            c = np.array([np.average(gx[i], weights=weight), np.average(gy[j], weights=weight)])
            jc, ic = np.argmin(np.abs(gy - c[1])), np.argmin(np.abs(gx - c[0]))
            if labels[jc, ic] != k:        # a ring around a stronger core, not a core itself
                continue
            v = _characterise(x, u, c, spacing)
            if v and v["diameter"] >= 2 * spacing and np.sign(v["rotation"]) == sign \
                    and v["swirl"] >= 1.0 and v["coherence"] >= 0.7 and v["opening"] < 2 * np.pi / 3:
                found.append(v)
    return _strongest(found, max_count)


def _characterise(x, u, c, spacing: float, iterations: int = 5, reach: float = 10.0) -> dict | None:
    """Centre, diameter and rotation of the cell turning about (near) ``c``: the rigid fit
    t + theta z x (x - c) of the grains within the core radius moves c to the fit's fixed point
    c + z x t / theta; the radius follows (``_core_radius``).  None if the grains still turn
    with it ``reach`` spacings out (a large-scale mode, not a cell)."""
    radius = 2 * spacing
    for _ in range(iterations):
        t, theta, n = _rigid_fit(x, u, c, radius)
        if n < 4 or theta == 0:
            return None
        c = c + np.array([-t[1], t[0]]) / theta
        radius = _core_radius(x, u, c, theta, spacing, reach)
    t, theta, n = _rigid_fit(x, u, c, radius)
    if n < 4 or radius >= reach * spacing:
        return None
    d = x - c
    inside = np.hypot(d[:, 0], d[:, 1]) < radius
    d, w = d[inside], u[inside]
    r = np.maximum(np.hypot(d[:, 0], d[:, 1]), 1e-300)
    tangential = (d[:, 0] * w[:, 1] - d[:, 1] * w[:, 0]) / r
    radial = np.abs(d[:, 0] * w[:, 0] + d[:, 1] * w[:, 1]) / r
    angles = np.sort(np.arctan2(d[:, 1], d[:, 0]))
    return {"centre": c, "diameter": 2 * radius, "rotation": theta, "grains": n,
            "swirl": float(np.abs(tangential).mean() / max(radial.mean(), 1e-300)),
            "coherence": float(np.mean(np.sign(tangential) == np.sign(theta))),
            "opening": float(np.diff(np.append(angles, angles[0] + 2 * np.pi)).max())}


def _rigid_fit(x, u, c, radius):
    """Least-squares translation t and rotation theta of the grains within ``radius`` of c."""
    d = x - c
    sel = np.hypot(d[:, 0], d[:, 1]) < radius
    n = int(sel.sum())
    if n < 4:
        return np.zeros(2), 0.0, n
    d = d[sel]
    design = np.zeros((2 * n, 3))
    design[0::2, 0] = 1.0
    design[1::2, 1] = 1.0
    design[0::2, 2] = -d[:, 1]
    design[1::2, 2] = d[:, 0]
    coef, *_ = np.linalg.lstsq(design, u[sel].ravel(), rcond=None)
    return coef[:2], float(coef[2]), n


def _core_radius(x, u, c, theta: float, spacing: float, reach: float = 10.0) -> float:
    """Radius inside which the grains turn with at least half of ``theta``: annuli of width
    spacing / 2 stepped outwards by spacing / 8; the centre of the first one whose mean
    tangential displacement is below theta/2 x its mean radius (at most ``reach`` spacings)."""
    d = x - c
    r = np.hypot(d[:, 0], d[:, 1])
    with np.errstate(invalid="ignore", divide="ignore"):
        tangential = (d[:, 0] * u[:, 1] - d[:, 1] * u[:, 0]) / r
    half = spacing / 2
    for outer in np.arange(spacing, reach * spacing, spacing / 8):
        ring = (r > outer - half) & (r <= outer)
        if ring.sum() >= 3 and tangential[ring].mean() / theta < 0.5 * r[ring].mean():
            return float(outer - half / 2)
    return float(reach * spacing)


def _strongest(found: list, max_count: int) -> list:
    """Strongest first; a vortex whose centre lies inside a stronger one is the same one."""
    found = sorted(found, key=lambda v: -abs(v["rotation"]) * v["diameter"] ** 2)
    kept = []
    for v in found:
        if all(np.hypot(*(v["centre"] - k["centre"])) > 0.5 * k["diameter"] for k in kept):
            kept.append(v)
    return kept[:max_count]


def frame_fluctuations(frame):
    """Positions and displacement fluctuations over the window of ``frame``
    (``readers.window_displacement``), both (N, 2) [m], of the specimen's grains held by at
    least two bonds or contacts (loose grains rattle in their pores: noise, not the field)."""
    from .readers import window_displacement

    keep = frame.specimen & (frame.interactions() >= 2)
    x = frame.x[keep]
    return x, displacement_fluctuations(x, window_displacement(frame)[keep])


def vortex_series(frames, spacing: float) -> tuple[np.ndarray, list]:
    """Strain magnitude of each windowed frame and its strongest vortex (None if none): the
    vortex rotation against strain (Fig. 19 d, e)."""
    strain, strongest = [], []
    for f in frames:
        x, du = frame_fluctuations(f)
        found = vortices(x, du, spacing, max_count=1)
        strain.append(abs(f.strain))
        strongest.append(found[0] if found else None)
    return np.array(strain), strongest
