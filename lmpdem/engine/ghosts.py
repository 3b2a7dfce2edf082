"""How far each rank's ghost atoms must reach, and the neighbour-list collections that let small
grains reach less far than large ones (LAMMPS' ``neighbor multi`` with ``comm_modify mode
multi``).  SI units (m).

A rank needs a ghost copy of atom j when it owns a partner i of j: a contact candidate
(``|x_i - x_j| < R_i + R_j`` + skin) or a bond, whose length stays near max(r0, R_A + R_B)
while it exists (it breaks in tension at a stretch of micrometres; a sliding bond ends once its
grains part).  One reach for every atom is set by the largest pair, so with radii spanning a
factor of 12 every small grain within two large radii of a rank's boundary is sent each step.
Collections of grains by diameter (bounds doubling from the smallest) give each its own reach,
so on the paper's grading a rank holds fewer ghosts and communicates less (bench/plugin_speed.md,
"Ghost atoms by size", measures it).  Run on one rank, nothing is communicated and the lists
hold the same pairs."""
from __future__ import annotations

import math

import numpy as np

from .. import portable

#: slack on every reach: the longest bond or contact may grow this much before it ends
MARGIN = 1.1
#: a collection's diameters end at twice its start (fewer: more collections, each smaller)
RATIO = 2.0


def bond_lengths(positions: np.ndarray, radii: np.ndarray, bonds: np.ndarray) -> np.ndarray:
    """max(centre distance, R_A + R_B) of each bond (M,)."""
    if not len(bonds):
        return np.zeros(0)
    a, b = bonds[:, 0], bonds[:, 1]
    return np.maximum(np.linalg.norm(positions[b] - positions[a], axis=1), radii[a] + radii[b])


def collection_bounds(radii: np.ndarray) -> np.ndarray:
    """Upper diameter of each collection: 2 r_min RATIO^k up to (just above) 2 r_max."""
    rmin, rmax = float(radii.min()), float(radii.max())
    n = max(1, math.ceil(math.log(rmax / rmin, RATIO) - 1e-9))
    bounds = 2.0 * rmin * portable.power(RATIO, np.arange(1, n + 1, dtype=float))
    bounds[-1] = 2.0 * rmax * (1.0 + 1e-6)    # every grain inside, rounding included
    return bounds


def commands(positions: np.ndarray, radii: np.ndarray, bonds: np.ndarray, skin: float,
             fixed_radii: bool, fmt=repr) -> tuple[list[str], list[str]]:
    """The deck's neighbour and ghost commands: (before the box exists, after read_data).
    fixed_radii=False (radii grow during the run) or radii within a factor RATIO: one reach."""
    rmax = float(radii.max())
    lengths = bond_lengths(positions, radii, bonds)
    bounds = collection_bounds(radii)
    if not fixed_radii or len(bounds) < 2:
        reach = MARGIN * max(2.0 * rmax, float(lengths.max(initial=0.0))) + skin
        return ([f"comm_modify vel yes cutoff {fmt(reach)}", f"neighbor {fmt(skin)} bin",
                 "neigh_modify every 1 delay 0 check yes"], [])
    which = np.searchsorted(bounds, 2.0 * radii)           # collection of each grain
    longest = np.zeros(len(bounds))
    if len(bonds):
        for end in (0, 1):                                  # both grains of a bond need it
            np.maximum.at(longest, which[bonds[:, end]], lengths)
    reach = MARGIN * np.maximum(0.5 * bounds + rmax, longest) + skin
    before = [f"neighbor {fmt(skin)} multi",
              "neigh_modify every 1 delay 0 check yes collection/interval "
              f"{len(bounds)} " + " ".join(fmt(float(b)) for b in bounds),
              "comm_modify mode multi vel yes"]
    after = ["comm_modify " + " ".join(f"cutoff/multi {c + 1} {fmt(float(r))}" for c, r in enumerate(reach))]
    return before, after
