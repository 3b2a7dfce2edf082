"""Specimen fidelity and packing time: the paper's named specimens packed by lmpdem.

For each case: expected and packed sphere counts, coordination number, V_I, settling steps and
wall time of the packing (no cache).  Writes bench/specimens.json.  Run:
    .venv/bin/python -m bench.specimens [--3d]
"""
import json
import os
import sys
import tempfile
import time
from pathlib import Path

from lmpdem import GradingCurve, PackingSettings, Plates, Recipe, SpecimenSpec, build_specimen, named_outline

from . import compact_json

HERE = Path(__file__).resolve().parent

PAPER = {  # section 3 of the paper: sphere count and coordination number
    ("compression", 2, 1e-3): (3992, 5.1), ("compression", 2, 0.5e-3): (8791, 5.3),
    ("compression", 2, 0.25e-3): (23488, 5.8), ("tension", 2, 1e-3): (4935, 5.0),
    ("tension", 2, 0.5e-3): (10949, 5.4), ("tension", 2, 0.25e-3): (28862, 5.8),
    ("compression", 3, 1e-3): (291577, 11.0), ("tension", 3, 1e-3): (337982, 10.7),
}


def case(preset, dim, d_min, pack=True, scale=1.0, d_max=12e-3, **spec_kw):
    o = named_outline(preset, dim, scale)
    spec = SpecimenSpec(outline=o, grading=GradingCurve(d_min, 2e-3, d_max), recipe=Recipe(0.90),
                        plates=Plates(thickness=0.5 * d_max),
                        packing=PackingSettings(cache=False), **spec_kw)
    row = {"preset": preset, "dimension": dim, "d_min": d_min, "d_max": d_max, "scale": scale,
           "expected": round(spec.expected_count()), **{k: v for k, v in spec_kw.items()}}
    paper = PAPER.get((preset, dim, d_min))
    if paper and scale == 1.0:
        row["paper_count"], row["paper_coordination"] = paper
    if pack:
        t0 = time.perf_counter()
        sp = build_specimen(spec)
        row["packing_wall_s"] = round(time.perf_counter() - t0, 1)
        row.update(sp.stats)
    print(json.dumps(row), flush=True)
    return row


def main():
    os.environ.setdefault("LMPDEM_CACHE", tempfile.mkdtemp())
    rows = []
    for preset in ("compression", "tension"):
        for d_min in (1e-3, 0.5e-3, 0.25e-3):
            rows.append(case(preset, 2, d_min))
        rows.append(case(preset, 2, 1e-3, measure_2d="layer"))
        rows.append(case(preset, 2, 1e-3, measure_2d="layer", layer_depth=3.2e-3))
        rows.append(case(preset, 2, 1e-3, bond_range=1.1))
        rows.append(case(preset, 3, 1e-3, pack=False))
    if "--3d" in sys.argv:
        rows.append(case("compression", 3, 1e-3, scale=0.3, d_max=8e-3))
    (HERE / "specimens.json").write_text(compact_json.dumps(rows))


if __name__ == "__main__":
    main()
