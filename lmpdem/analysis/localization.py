"""Width of the localized zone (the paper's Fig. 22): displacement profiles along a section
across the zone and the fit u(x) = a + b erf((x - x0) / (s sqrt 2)); width = 4 s (95 % of the
normal law within 2 s of x0), jump = 2 b.  Sections are given, or laid across the main crack
(the largest cluster of broken bonds).  SI units.
"""
from __future__ import annotations

import numpy as np
from scipy.special import erf

from ..errors import ParameterError


def _design(x, x0, s, linear):
    cols = [np.ones_like(x), erf((x - x0) / (s * np.sqrt(2.0)))]
    if linear:
        cols.append(x - x0)
    return np.column_stack(cols)


def localization_width(x, u, linear: bool = False) -> dict:
    """Fit u(x) = a + b erf((x - x0) / (s sqrt 2)) (``linear``: + c (x - x0), a background
    strain) to a profile: section coordinates ``x`` [m], displacements ``u`` [m].  Returns
    ``width`` = 4 s, ``s``, ``x0``, ``jump`` = 2 b, ``a``, ``b`` (``c``), the residual ``rms``
    [m] and ``rms_over_jump``, ``r2``, the number of points ``n``, ``gap``, the distance
    between the samples on either side of x0 (a width below it is not resolved), and
    ``localized``: the profile is a jump (r2 >= 0.8, the zone narrower than half the
    profile, x0 at least a zone's width from both ends).  Least
    squares, started from the best (x0, s) of a grid (the model is linear in a, b, c for given
    x0, s), in the profile's own units (x by its length, u by its range)."""
    from scipy.optimize import least_squares

    x, u = np.asarray(x, float).ravel(), np.asarray(u, float).ravel()
    keep = np.isfinite(x) & np.isfinite(u)
    x, u = x[keep], u[keep]
    if len(x) < 5 or np.ptp(x) <= 0:
        raise ParameterError(f"a localization profile needs at least 5 points, got {len(x)}")
    # fitted in units of the profile (x centred, by its length; u centred, by its range):
    # in metres the gradient of the cost (u ~ 1e-5 m) is below least_squares' gtol at the
    # start, so it stopped there, on the grid's (x0, s)
    xc, xs = x.mean(), np.ptp(x)
    uc, us = u.mean(), (np.ptp(u) or 1.0)
    X, U = (x - xc) / xs, (u - uc) / us

    def grid_fit(x0, s):
        design = _design(X, x0, s, linear)
        coef, *_ = np.linalg.lstsq(design, U, rcond=None)
        r = design @ coef - U
        return coef, r @ r

    grid = [(x0, s) for x0 in np.linspace(X.min(), X.max(), 41)
            for s in np.geomspace(1 / 400, 1 / 2, 24)]
    x0, s = min(grid, key=lambda p: grid_fit(*p)[1])
    coef, _ = grid_fit(x0, s)

    def residual(p):
        return _design(X, p[0], p[1], linear) @ p[2:] - U

    fit = least_squares(residual, np.concatenate([[x0, s], coef]),
                        bounds=([X.min(), 1e-4] + [-np.inf] * len(coef),
                                [X.max(), 1.0] + [np.inf] * len(coef)))
    x0, s, a, b, *c = fit.x
    p = [xc + x0 * xs, s * xs, uc + a * us, b * us] + [ci * us / xs for ci in c]
    return _fit_numbers(x, u, np.array(p), fit.fun * us, linear)


def _fit_numbers(x, u, p, r, linear) -> dict:
    x0, s, a, b = p[:4]
    rms = float(np.sqrt(np.mean(r ** 2)))
    left, right = x[x <= x0], x[x > x0]
    out = {"width": float(4 * s), "s": float(s), "x0": float(x0), "jump": float(2 * b),
           "a": float(a), "b": float(b), "rms": rms,
           "rms_over_jump": rms / abs(2 * b) if b else float("inf"),
           "r2": float(1 - (r @ r) / np.sum((u - u.mean()) ** 2)) if np.ptp(u) > 0 else 0.0,
           "n": int(len(x)),
           "gap": float(right.min() - left.max()) if len(left) and len(right) else float("inf")}
    out["localized"] = bool(out["r2"] >= 0.8 and 4 * s < 0.5 * np.ptp(x)
                            and x.min() + 4 * s <= x0 <= x.max() - 4 * s)
    if linear:
        out["c"] = float(p[4])
    return out


def section_frame(start, end):
    """Unit vectors along the section and across it, and its length [m]."""
    start, end = np.asarray(start, float), np.asarray(end, float)
    length = float(np.linalg.norm(end - start))
    if length <= 0:
        raise ParameterError("a section needs two distinct end points")
    along = (end - start) / length
    return along, np.array([-along[1], along[0]]), length


def _values(s, u, length, component):
    """The displacement along a section: u . (unit vector) for a vector ``component``; "jump":
    along the jump (mean u of the last quarter of the section minus that of the first);
    "resultant": |u|."""
    u = np.asarray(u, float)
    if isinstance(component, str) and component == "resultant":
        return np.hypot(u[:, 0], u[:, 1])
    if isinstance(component, str) and component == "jump":
        first, last = s < 0.25 * length, s > 0.75 * length
        if not (first.any() and last.any()):
            raise ParameterError("no grains at the two ends of the section to tell its jump")
        component = u[last].mean(axis=0) - u[first].mean(axis=0)
    component = np.asarray(component, float)
    return u @ (component / np.linalg.norm(component))


def grain_profile(x, u, start, end, band: float, component="jump"):
    """Every grain within ``band``/2 of the section start -> end: (section coordinate [m],
    displacement [m]), sorted along the section; ``component`` (``_values``): "jump" (default),
    "resultant" (the paper's |u|) or a vector to project u on."""
    along, across, length = section_frame(start, end)
    d = np.asarray(x, float) - np.asarray(start, float)
    s, t = d @ along, d @ across
    sel = (np.abs(t) <= 0.5 * band) & (s >= 0) & (s <= length)
    order = np.argsort(s[sel])
    return s[sel][order], _values(s[sel], np.asarray(u)[sel], length, component)[order]


def cell_profile(x, u, start, end, cell: float, step: float, component="jump"):
    """The paper's profile: mean displacement [m] of the grains in square cells of side
    ``cell`` (5 d50) centred on the section, moved along it by ``step`` (d50); returns (cell
    centres along the section [m], means), NaN in empty cells."""
    s, v = grain_profile(x, u, start, end, cell, component)
    _, _, length = section_frame(start, end)
    centres = np.arange(0.5 * cell, length - 0.5 * cell + 1e-12, step)
    means = np.array([v[np.abs(s - c) <= 0.5 * cell].mean() if np.any(np.abs(s - c) <= 0.5 * cell)
                      else np.nan for c in centres])
    return centres, means


def main_crack(points, link: float):
    """The largest cluster of broken-bond points (K, 2) [m] linked within ``link`` [m]: its
    points, centre and unit direction (principal axis)."""
    from scipy.sparse import coo_matrix
    from scipy.sparse.csgraph import connected_components
    from scipy.spatial import cKDTree

    points = np.asarray(points, float).reshape(-1, 2)
    if len(points) < 3:
        raise ParameterError(f"no crack to lay sections across: {len(points)} broken bonds")
    pairs = cKDTree(points).query_pairs(link, output_type="ndarray")
    graph = coo_matrix((np.ones(len(pairs)), (pairs[:, 0], pairs[:, 1])), shape=(len(points),) * 2)
    _, labels = connected_components(graph, directed=False)
    crack = points[labels == np.bincount(labels).argmax()]
    centre = crack.mean(axis=0)
    _, _, vt = np.linalg.svd(crack - centre, full_matrices=False)
    return crack, centre, vt[0]


def crack_sections(points, d50: float, link: float | None = None, half_length: float | None = None,
                   where=(0.25, 0.5, 0.75)) -> list[tuple[np.ndarray, np.ndarray]]:
    """Sections across the main crack (``main_crack`` with links up to ``link``, default 3 d50:
    a crack runs around the large grains) at the fractions ``where`` of its length (the paper's
    alpha, beta, gamma), each through the mean of the crack points within d50 of that place,
    ``half_length`` (default 8 d50) to each side, perpendicular to the crack and running
    towards + loading axis."""
    crack, centre, direction = main_crack(points, 3 * d50 if link is None else link)
    half_length = 8 * d50 if half_length is None else half_length
    normal = np.array([-direction[1], direction[0]])
    if normal[1] < 0 or (normal[1] == 0 and normal[0] < 0):
        normal = -normal
    along = (crack - centre) @ direction
    sections = []
    for q in where:
        at = np.quantile(along, q)
        near = crack[np.abs(along - at) <= d50]
        c = near.mean(axis=0) if len(near) else centre + at * direction
        sections.append((c - half_length * normal, c + half_length * normal))
    return sections
