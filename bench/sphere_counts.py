"""How many spheres the paper's 10 cm 3D specimens hold under each reading of its grading
(`lmpdem plan ... --json`: expected_particles, no packing made), against the paper's counts.
Writes bench/results/sphere_counts.json.  Run:
    .venv/bin/python -m bench.sphere_counts      # seconds
"""
from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

from .provenance import write_result

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent

CHANGES = {"none": [], "grading by number": ["grading.basis=number"], "linear in log d": ["grading.axis=log"],
           "aggregate fraction 0.675": ["grading.aggregate_fraction=0.675"],
           "log d and aggregate fraction 0.675": ["grading.axis=log", "grading.aggregate_fraction=0.675"],
           **{f"d_min {d} mm": [f"grading.d_min={d / 1000}"] for d in (0.6, 0.58, 0.55, 0.5)}}
SCENES = {"compression": "inputs/compression_3d.toml", "tension": "inputs/tension_3d.toml"}


def expected(scene: str, sets: list[str]) -> int:
    cmd = [str(ROOT / ".venv" / "bin" / "lmpdem"), "plan", scene, "--json"]
    for s in sets:
        cmd += ["--set", s]
    return int(json.loads(subprocess.run(cmd, cwd=ROOT, capture_output=True, text=True, check=True).stdout)
               ["expected_particles"])


def main() -> int:
    paper = json.loads((HERE / "results" / "paper.json").read_text())["statements"]["grains_c_3d"]["value"]
    counts = {k: expected(SCENES["compression"], v) for k, v in CHANGES.items()}
    out = {"compression": counts, "compression_of_paper": {k: n / paper for k, n in counts.items()},
           "tension": {"none": expected(SCENES["tension"], [])},
           "commands": {k: " ".join(["lmpdem plan", SCENES["compression"], "--json"] + [f"--set {s}" for s in v])
                        for k, v in CHANGES.items()}}
    write_result("sphere_counts", out)
    return 0


if __name__ == "__main__":
    sys.exit(main())
