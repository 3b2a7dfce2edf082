"""Cracks and damage (the paper's Figs. 13, 15 and 23): broken bonds drawn as crack faces (a
short segment across the broken pair, through its contact point), the grains that lost bonds,
the interaction and coordination numbers against strain, and the width of the damage zone
along a section.  SI units.
"""
from __future__ import annotations

import numpy as np


def crack_faces(contact, x_a, x_b, r_a, r_b) -> np.ndarray:
    """Crack faces (K, 2, 2) [m] of broken pairs: through each contact point ``contact`` (K, 2),
    perpendicular to the line of centres x_a -> x_b (K, 2), as long as the smaller diameter
    (the bond's cross-section: the law's strengths scale with R_min^2)."""
    n = np.asarray(x_b, float) - np.asarray(x_a, float)
    n /= np.linalg.norm(n, axis=1, keepdims=True)
    half = np.minimum(r_a, r_b)[:, None] * np.column_stack([-n[:, 1], n[:, 0]])
    return np.stack([contact - half, contact + half], axis=1)


def frame_crack_faces(record, frame, breaks) -> np.ndarray:
    """Crack faces of ``breaks`` (records of the results file) with the grains where they
    stand in ``frame``."""
    ia, ib = frame.index(breaks["id_a"]), frame.index(breaks["id_b"])
    return crack_faces(record.break_points(breaks), frame.x[ia], frame.x[ib],
                       frame.radius[ia], frame.radius[ib])


def damaged(frame, breaks) -> np.ndarray:
    """Mask of the frame's grains that lost a bond in ``breaks`` (Fig. 23's black spheres)."""
    lost = np.zeros(len(frame.ids), bool)
    if len(breaks):
        lost[frame.index(np.concatenate([breaks["id_a"], breaks["id_b"]]))] = True
    return lost


def interaction_series(series: dict) -> dict:
    """Strain magnitude, interaction number (bonds, sliding bonds and contacts) and coordination
    number at every output of a run (Fig. 15)."""
    return {"strain": np.abs(series["strain"]),
            "interactions": series["n_bonds_intact"] + series["n_sliding"] + series["n_contacts"],
            "coordination": series["coordination"]}


def existing_interactions(frame) -> int:
    """Interactions as YADE counts them (the paper's Fig. 15): those that exist, i.e. intact
    bonds and the other pairs whose grains touch (centre distance below the sum of radii).  A
    bond broken between grains that still overlap counts as their contact; one whose grains
    have parted counts no more (lmpdem's series keep a broken bond 'sliding' until the pair
    leaves the bond law).  Two plate grains never interact (docs/conventions.md): their
    touching pairs are none."""
    from scipy.spatial import cKDTree

    pos = frame.x if frame.depth is None else np.column_stack([frame.x[:, 0], frame.depth, frame.x[:, 1]])
    r = frame.radius
    pairs = cKDTree(pos).query_pairs(2.0 * float(r.max()), output_type="ndarray")
    touch = np.linalg.norm(pos[pairs[:, 0]] - pos[pairs[:, 1]], axis=1) < r[pairs[:, 0]] + r[pairs[:, 1]]
    pairs = np.sort(pairs[touch], axis=1)
    pairs = pairs[(frame.role[pairs[:, 0]] == 0) | (frame.role[pairs[:, 1]] == 0)]
    intact = np.sort(frame.pairs["intact"][0], axis=1) if "intact" in frame.pairs else np.zeros((0, 2), int)
    n = len(r)
    touching_bonded = np.isin(pairs[:, 0] * n + pairs[:, 1], intact[:, 0] * n + intact[:, 1])
    return int(len(intact) + np.count_nonzero(~touching_bonded))


def damage_zone_width(x_a, x_b, r_a, r_b, start, end, band: float, x0: float | None = None,
                      gap: float = 0.0) -> dict:
    """Width [m] of the damage zone along the section ``start`` -> ``end`` (2,) [m]: each broken
    pair whose mid-point lies within ``band``/2 of the section covers the interval its two
    grains span along it; overlapping intervals (closer than ``gap``) join; the width is that of
    the joined run that holds section coordinate ``x0`` (default: the run of most pairs), or
    lies nearest to it (Fig. 23: the black grains along the section).  Returns ``width``,
    ``lo``, ``hi`` (section coordinates [m], 0 at ``start``), ``pairs`` and ``contact_spread``,
    the extent of the pairs' mid-points in that run (how far the broken contacts themselves
    spread across the section); width 0 when no broken pair lies in the band."""
    start, end = np.asarray(start, float), np.asarray(end, float)
    length = np.linalg.norm(end - start)
    s_dir = (end - start) / length
    t_dir = np.array([-s_dir[1], s_dir[0]])
    xa, xb = np.asarray(x_a, float).reshape(-1, 2), np.asarray(x_b, float).reshape(-1, 2)
    mid = 0.5 * (xa + xb) - start
    sel = (np.abs(mid @ t_dir) <= 0.5 * band) & (mid @ s_dir >= 0) & (mid @ s_dir <= length)
    if not sel.any():
        return {"width": 0.0, "lo": float("nan"), "hi": float("nan"), "pairs": 0,
                "contact_spread": 0.0}
    sa, sb = (xa[sel] - start) @ s_dir, (xb[sel] - start) @ s_dir
    ra, rb = np.asarray(r_a, float)[sel], np.asarray(r_b, float)[sel]
    lo, hi = np.minimum(sa - ra, sb - rb), np.maximum(sa + ra, sb + rb)
    runs = _join(lo, hi, gap)
    if x0 is None:
        pick = max(runs, key=lambda r: r[2])
    else:
        pick = min(runs, key=lambda r: max(r[0] - x0, x0 - r[1], 0.0))
    mids = (mid @ s_dir)[sel]
    mids = mids[(lo >= pick[0]) & (hi <= pick[1])]
    return {"width": float(pick[1] - pick[0]), "lo": float(pick[0]), "hi": float(pick[1]),
            "pairs": int(pick[2]), "contact_spread": float(np.ptp(mids))}


def _join(lo, hi, gap):
    """Runs (lo, hi, count) of intervals that overlap or lie closer than ``gap``."""
    order = np.argsort(lo)
    runs = []
    for a, b in zip(lo[order], hi[order]):
        if runs and a <= runs[-1][1] + gap:
            runs[-1] = (runs[-1][0], max(runs[-1][1], b), runs[-1][2] + 1)
        else:
            runs.append((a, b, 1))
    return runs
