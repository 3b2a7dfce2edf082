"""The 2D compression crack pattern (issue 24 item 6): the paper shows several inclined cracks,
our paper-count prism diffuse damage.  Each hypothesis is one change to the paper-count run
(compression_2dL_grains_r1e-1 of bench/validation.py), measured on the broken bonds:

* specimen structure: the area convention (no overlapping discs: 1 mm and 0.5 mm d_min) against
  the layer convention (disc-area fraction above 1);
* the perfectly smooth ends: rigid plates and frictionless walls (bench/validation.py's runs);
* the rate: 0.02 /s (the strain-rate study's run, bench/studies.py) against 0.1 /s.

Measures at the strain where the stress has fallen to half the peak after it (else at the end):
the share of bonds broken, the concentration of the breaks (the share of them in the 20 % of
5 d50 cells that hold most: 0.2 when spread evenly), and the band index: the breaks projected
across every direction (5 deg steps) into strips 2 d50 wide, the largest strip count over the
mean one, and the direction of that band (deg from the horizontal: a straight crack crossing
the prism stands out as one strip of many breaks), beside the index of as many breaks spread at
random over the same box (mean and sd of 20 draws), with the crack maps in
docs/figures/cracks_hypotheses.png.  Writes
bench/results/cracks.json.  Run:
    .venv/bin/python -m bench.cracks --run     # runs its own cases (out/cracks), then collects
"""
from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

import numpy as np

from . import compact_json, tasks
from .provenance import recorded_beside
from .validation import draw_breaks

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent
OUT = ROOT / "out" / "cracks"
VALIDATION = ROOT / "out" / "validation"
CELL_D50 = 5
TOP_CELLS = 0.2
# hypothesis -> (label, results file, scene, --set of its own run or None: a validation run)
CASES = {
    "paper_counts": ("layer convention, grain plates, 0.1 /s (the reference)",
                     VALIDATION / "compression_2dL_grains_r1e-1.h5", None, None),
    "area_dmin1": ("area convention, d_min 1 mm", VALIDATION / "compression_2d_grains_r1e-1.h5", None, None),
    "area_dmin05": ("area convention, d_min 0.5 mm", OUT / "area_dmin05.h5", "compression_2d.toml",
                    ["loading.strain_rate=0.1", "grading.d_min=0.0005"]),
    "rigid_plates": ("rigid plates", VALIDATION / "compression_2dL_rigid_r1e-1.h5", None, None),
    "wall_plates": ("frictionless walls", VALIDATION / "compression_2dL_wall_r1e-1.h5", None, None),
    "rate_0.02": ("0.02 /s (the strain-rate study's point)", None, None, None),
    # a contrast with one crack: the dog-bone in tension at the paper's counts
    "tension_crack": ("tension, the paper's counts (one crack)", VALIDATION / "tension_2dL_grains_r1e-2.h5", None, None),
}
RATE_STUDY = ROOT / "bench" / "results" / "studies" / "strain-rate.json"


def _study_point(rate: float) -> Path | None:
    """The results file of the strain-rate study's point at ``rate`` (bench/studies.py)."""
    if not RATE_STUDY.exists():
        return None
    for p in json.loads(RATE_STUDY.read_text())["points"]:
        if p["mode"] == "compression" and abs(p["value"] - rate) < 1e-12 and p["runs"]:
            f = p["runs"][0]["file"]
            return ROOT / f[f.index("out/"):]     # the study's file, wherever it ran
    return None


def task(name: str):
    """The study task of a case with a run of its own."""
    _, path, scene, sets = CASES[name]
    return tasks.task(path, scene, sets, "compression")


def _at_half_peak(strain, stress) -> int:
    """Index of the first output after the peak where |stress| <= 0.5 peak (else the last)."""
    s = np.abs(stress)
    ip = int(np.argmax(s))
    after = np.nonzero(s[ip:] <= 0.5 * s[ip])[0]
    return ip + int(after[0]) if len(after) else len(s) - 1


def measure(path: Path) -> dict:
    from lmpdem.run.reader import read

    r = read(path)
    s, b = r.series, r.breaks
    i = _at_half_peak(s["strain"], s["stress"])
    upto = b[b["step"] <= s["step"][i]] if len(b) else b
    d50 = float(r.attrs["scene"]["grading"]["d50"])
    cell = CELL_D50 * d50
    width, height = float(r.attrs["scene"]["specimen"]["width"]), float(r.attrs["scene"]["specimen"]["height"])
    grid = np.zeros((int(np.ceil(width / cell)), int(np.ceil(height / cell))))
    if len(upto):
        ix = np.clip((upto["x"] / cell).astype(int), 0, grid.shape[0] - 1)
        iy = np.clip((upto["y"] / cell).astype(int), 0, grid.shape[1] - 1)
        np.add.at(grid, (ix, iy), 1)
    pts = np.column_stack([upto["x"], upto["y"]]) if len(upto) else np.zeros((0, 2))
    band, angle = _band(pts, 2 * d50)
    # the same count of breaks spread at random over their bounding box: what no band gives
    rng = np.random.default_rng(0)
    null = [_band(rng.uniform(pts.min(axis=0), pts.max(axis=0), pts.shape), 2 * d50)[0] for _ in range(20)] \
        if len(pts) > 1 else [0.0]
    counts = np.sort(grid.ravel())[::-1]
    top = max(1, int(round(TOP_CELLS * len(counts))))
    peak = int(np.argmax(np.abs(s["stress"])))
    return {"grains": int(r.attrs["n_particles"]), "bonds": int(r.attrs["n_bonds"]),
            "peak_stress": float(abs(s["stress"][peak])), "strain_at_peak": float(abs(s["strain"][peak])),
            "strain_measured": float(abs(s["strain"][i])), "breaks": int(len(upto)),
            "broken_share": len(upto) / float(r.attrs["n_bonds"]),
            "concentration": float(counts[:top].sum() / max(counts.sum(), 1.0)),
            "cells": int(len(counts)), "band_index": band, "band_angle_deg": angle,
            "band_index_random": float(np.mean(null)), "band_index_random_sd": float(np.std(null)), "tension_share": float(np.mean(upto["mode"] == 1)) if len(upto) else 0.0}


def _band(points: np.ndarray, strip: float) -> tuple[float, float]:
    """(largest strip count over the mean strip count, the band's direction in deg from the
    horizontal) over directions 0, 5, ... 175 deg."""
    best = (0.0, float("nan"))
    if len(points) < 2:
        return best
    c = points - points.mean(axis=0)
    for deg in range(0, 180, 5):
        t = np.radians(deg)
        across = c @ np.array([-np.sin(t), np.cos(t)])
        counts = np.bincount(((across - across.min()) / strip).astype(int))
        counts = counts[counts > 0] if len(counts) > 2 else counts
        index = float(counts.max() / counts.mean())
        if index > best[0]:
            best = (index, float(deg))
    return best


def figure(rows: dict, paths: dict) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from lmpdem.run.reader import read

    names = list(rows)
    fig, axes = plt.subplots(1, len(names), figsize=(2.9 * len(names), 3.4))
    for ax, name in zip(np.atleast_1d(axes), names):
        r = read(paths[name])
        s, b = r.series, r.breaks
        draw_breaks(ax, b[b["step"] <= s["step"][_at_half_peak(s["strain"], s["stress"])]], name.startswith("tension"), 1.5)
        d = rows[name]
        ax.set_title(f"{CASES[name][0]}\n{d['breaks']} breaks, concentration {d['concentration']:.2f}, "
                     f"band {d['band_index']:.2f} at {d['band_angle_deg']:.0f} deg", fontsize=6)
        ax.tick_params(labelsize=5)
    fig.tight_layout()
    fig.savefig(ROOT / "docs" / "figures" / "cracks_hypotheses.png", dpi=110)
    plt.close(fig)


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--run", action="store_true", help="run this script's own cases that are not complete")
    a = ap.parse_args()
    if a.run:
        tasks.run([task(name) for name, case in CASES.items() if case[2]], record=True)
    rows, paths = {}, {name: case[1] or _study_point(0.02) for name, case in CASES.items()}
    for name, (label, _, scene, _) in CASES.items():
        path = paths[name]
        if path is None or not path.exists():
            continue
        rows[name] = {"label": label, "file": str(path.relative_to(ROOT)), **measure(path)}
        if scene:
            rows[name]["command"] = "LMPDEM_CACHE=out/cache " + tasks.command(task(name))
            rows[name]["provenance"] = recorded_beside(path)
    figure(rows, paths)
    (HERE / "results" / "cracks.json").write_text(compact_json.dumps(
        {"cell_d50": CELL_D50, "top_cells": TOP_CELLS, "runs": rows}))
    for name, d in rows.items():
        print(f"{name:14s} {d['breaks']:6d} breaks ({d['broken_share']:.2f} of bonds) concentration "
              f"{d['concentration']:.2f} band {d['band_index']:.2f} (random {d['band_index_random']:.2f}) at {d['band_angle_deg']:.0f} deg, "
              f"at {d['strain_measured'] * 100:.3f} %")
    return 0


if __name__ == "__main__":
    sys.exit(main())
