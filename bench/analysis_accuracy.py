"""The accuracy of the micro-level analyses (docs/analysis.md), measured: the void ratio of
regular lattices and of two touching discs against geometry, its resolution on the paper-count
specimens of bench/micro.py, and the localization fit on synthetic erf profiles (the profiles
of tests/analysis, imported from the root: the test and this script read the same cases).  Writes
bench/results/analysis_accuracy.json.  Run (after bench/micro.py):
    .venv/bin/python -m bench.analysis_accuracy      # about a minute
"""
from __future__ import annotations

import math
import sys
from pathlib import Path

import numpy as np
from scipy.optimize import least_squares
from scipy.special import erf

from lmpdem.analysis import localization_width, readers
from lmpdem.analysis.voids import void_ratio
from tests.analysis.test_localization import _coarse_profiles
from tests.analysis.test_voids import D, lattice, touching_pair

from .provenance import write_result

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent

EXACT = {"square": 4 / math.pi - 1, "hexagonal": 2 * math.sqrt(3) / math.pi - 1}


def lattices() -> dict:
    """Relative error of e at cells of d/20 (three random offsets and sizes, as the test) and on
    a grid commensurate with the lattice (the worst case: every disc makes the same error)."""
    out = {}
    rng = np.random.default_rng(7)
    for kind, exact in EXACT.items():
        c, box = lattice(kind)
        errs = []
        for _ in range(3):
            shift = rng.uniform(0, D, 2)
            cell = D / (20 * rng.uniform(1.0, 1.1))
            b = (box[0] + shift[0], box[1] + shift[0], box[2] + shift[1], box[3] + shift[1])
            errs.append(void_ratio(c + shift, np.full(len(c), D / 2), cell, box=b) / exact - 1)
        commensurate = void_ratio(c, np.full(len(c), D / 2), D / 20, box=box) / exact - 1
        out[kind] = {"exact": exact, "worst_random": float(np.max(np.abs(errs))),
                     "commensurate": float(abs(commensurate))}
    return out


def cusps() -> dict:
    """Two touching discs closed by the rolling disc, cells of r/100, against the area geometry
    gives the two cusps (tests/analysis/test_voids.touching_pair)."""
    c, r, probe, box, expected = touching_pair()
    e = void_ratio(c, np.full(2, r), r / 100, box=box, probe=probe)
    return {"expected": expected, "measured": e, "error": abs(e / expected - 1)}


def specimen_resolution() -> dict:
    """e of the paper-count specimens (bench/micro.py) at cells of d_min/10, /20, /40, at their
    first and last snapshot, and the change of e between them."""
    out = {}
    for name in ("compression", "tension"):
        path = ROOT / "out" / "micro" / f"{name}.h5"
        if not path.exists():
            continue
        rec = readers.load(path)
        first, last = rec.frames[0], rec.frames[-1]
        row = {}
        for k in (10, 20, 40):
            cell = rec.d_min / k
            e0 = void_ratio(first.x, first.radius, cell, probe=rec.d50)
            e1 = void_ratio(last.x, last.radius, cell, probe=rec.d50)
            row[f"d_min/{k}"] = {"e_first": e0, "e_last": e1, "change": e1 - e0}
        ref = row["d_min/40"]
        for k in ("d_min/10", "d_min/20"):
            row[k]["e_off"] = abs(row[k]["e_first"] / ref["e_first"] - 1)
            row[k]["change_off"] = abs(row[k]["change"] / ref["change"] - 1) if ref["change"] else float("nan")
        out[name] = {"grains": int(len(first.ids)), "strain_last": abs(last.strain), **row}
    return out


def _plain_fit(x, u, s):
    """Least squares started at the answer (the comparison of docs/analysis.md)."""
    def res(p):
        return p[0] + p[1] * erf((x - p[2]) / (p[3] * np.sqrt(2))) - u
    p0 = [u.mean(), 0.5 * np.ptp(u), x[np.argmin(np.abs(u - u.mean()))], s]
    return least_squares(res, p0, x_scale=[1e-6, 1e-6, 1e-3, 1e-3]).x[3]


def localization() -> dict:
    clean = [abs(localization_width(x, u)["s"] / s - 1) for s, _, x, u in _coarse_profiles(0.0)]
    noisy = [(s, sp, abs(localization_width(x, u)["width"] / (4 * s) - 1), abs(_plain_fit(x, u, s) / s - 1))
             for s, sp, x, u in _coarse_profiles(0.01)]
    scatter = {}
    for label, frac in (("s/4", 0.25), ("s/2", 0.5), ("3s/4", 0.75), ("s", 1.0)):
        sds = []
        for seed in range(1, 101):
            fits = [(s, localization_width(x, u)["s"]) for s, sp, x, u in _coarse_profiles(0.01, seed)
                    if abs(sp / s - frac) < 1e-9]
            sds.append([f / s - 1 for s, f in fits])
        errs = np.array(sds)                      # (100 seeds, 3 widths)
        scatter[label] = {"sd_of_s": errs.std(axis=0).tolist(), "share_past_5_percent": float(np.mean(np.abs(errs) > 0.05))}
    dense = []
    for s in (0.5e-3, 1e-3, 2e-3):
        rng = np.random.default_rng(11)
        x = np.sort(rng.uniform(-0.016, 0.016, 300))
        u = 3e-6 + 10e-6 * erf((x - 1e-3) / (s * np.sqrt(2))) + rng.normal(0, 0.2e-6, x.size)
        dense.append(abs(localization_width(x, u)["width"] / (4 * s) - 1))
    return {"noise_free_worst_s": max(clean), "noisy_worst_width": max(n[2] for n in noisy),
            "plain_fit_worst_s": max(n[3] for n in noisy), "scatter_over_100_seeds": scatter,
            "dense_300_points_worst_width": max(dense)}


def main() -> int:
    out = {"lattices": lattices(), "cusps": cusps(), "specimens": specimen_resolution(), "localization": localization()}
    write_result("analysis_accuracy", out)
    return 0


if __name__ == "__main__":
    sys.exit(main())
