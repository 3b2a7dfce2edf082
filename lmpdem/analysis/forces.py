"""The contact force network (the paper's Figs. 20 and 21): the normal forces of bonds and
contacts as segments between grain centres, the largest compressive and tensile forces, force
chains and the forces along them against strain.  SI units; F_n > 0 is compression.
"""
from __future__ import annotations

import numpy as np


def network(x, pairs, f_n) -> tuple[np.ndarray, np.ndarray]:
    """Segments (M, 2, 2) [m] between the centres ``x`` (N, 2) of each pair (M, 2) of rows, and
    their normal forces ``f_n`` (M,) [N] (compression positive)."""
    pairs = np.asarray(pairs, int).reshape(-1, 2)
    return np.stack([x[pairs[:, 0]], x[pairs[:, 1]]], axis=1), np.asarray(f_n, float)


def extremes(f_n) -> dict:
    """Largest compressive and tensile normal force [N] (tension as a positive magnitude; 0 if
    there is none of that sign)."""
    f = np.asarray(f_n, float)
    return {"max_compression_N": float(max(f.max(initial=0.0), 0.0)),
            "max_tension_N": float(max(-f.min(initial=0.0), 0.0))}


def force_chains(x, pairs, f_n, sign: int = 1, count: int = 3, min_links: int = 3,
                 max_angle_deg: float = 45.0) -> list[np.ndarray]:
    """Force chains of one sign (+1 compression, -1 tension): paths of links carrying more than
    the mean force of that sign, grown from the strongest unused link at both ends by the
    strongest next link that turns by less than ``max_angle_deg``.  Returns the chains (row
    sequences of grains) of at least ``min_links`` links: the strongest and its ``count`` - 1
    nearest neighbours (the paper's neighbouring chains 'a', 'b', 'c')."""
    pairs = np.asarray(pairs, int).reshape(-1, 2)
    f = sign * np.asarray(f_n, float)
    strong = np.flatnonzero(f > f[f > 0].mean()) if np.any(f > 0) else np.zeros(0, int)
    links: dict[int, list] = {}
    for k in strong:
        a, b = pairs[k]
        links.setdefault(a, []).append((b, f[k]))
        links.setdefault(b, []).append((a, f[k]))
    cos_max = np.cos(np.radians(max_angle_deg))
    used: set = set()
    chains = []
    for k in strong[np.argsort(-f[strong])]:
        a, b = pairs[k]
        if a in used or b in used:
            continue
        path = _grow(x, links, _grow(x, links, [a, b], used, cos_max)[::-1], used, cos_max)
        used.update(path)
        if len(path) - 1 >= min_links:
            chains.append(np.array(path))
    return _neighbours(x, chains, count)


def _grow(x, links, path, used, cos_max) -> list:
    """Extend ``path`` at its last grain while a strong link continues it straight enough."""
    while True:
        here, before = path[-1], path[-2]
        d = x[here] - x[before]
        d = d / np.linalg.norm(d)
        best, best_f = None, 0.0
        for nxt, force in links.get(here, []):
            if nxt in used or nxt in path:
                continue
            e = x[nxt] - x[here]
            if e @ d >= cos_max * np.linalg.norm(e) and force > best_f:
                best, best_f = nxt, force
        if best is None:
            return path
        path.append(best)


def _neighbours(x, chains, count) -> list:
    """The first (strongest) chain and the ``count`` - 1 chains whose centres lie nearest it."""
    if not chains:
        return []
    centre = x[chains[0]].mean(axis=0)
    rest = sorted(chains[1:], key=lambda c: np.linalg.norm(x[c].mean(axis=0) - centre))
    return [chains[0]] + rest[: count - 1]


def chain_force(frame, chain_ids) -> float:
    """Mean normal force [N] over the links of a chain given by atom ids, in ``frame`` (a link no
    longer bonded nor in contact carries 0)."""
    pairs, f_n = frame.all_pairs()
    ids = frame.ids[pairs]
    lookup = dict(zip(zip(ids.min(axis=1), ids.max(axis=1)), f_n))
    a, b = np.asarray(chain_ids[:-1]), np.asarray(chain_ids[1:])
    return float(np.mean([lookup.get((min(p, q), max(p, q)), 0.0) for p, q in zip(a, b)]))


def chain_series(frames, chains_ids) -> tuple[np.ndarray, np.ndarray]:
    """Strain magnitude of each frame (F,) and the mean force [N] of each chain (F, C)."""
    strain = np.array([abs(f.strain) for f in frames])
    forces = np.array([[chain_force(f, c) for c in chains_ids] for f in frames])
    return strain, forces.reshape(len(frames), len(chains_ids))
