"""The worked examples of docs/calibration.md (issue 28): each case is one ``lmpdem calibrate``
command, run as a user runs it, into out/calibration/NAME/; its calibration.json goes to
bench/results/calibration/NAME.json with the command, the whole command's wall time and the
provenance, its figure (drawn from that file) to docs/figures/calibration_NAME.png.  With --fresh
the case starts from an empty folder and an empty packing cache (every packing made again): the
wall time of the goal ``calibration_paper_2d`` is that.  Run:
    .venv/bin/python -m bench.calibration [--fresh] [--only NAME ...] [--goal]
"""
from __future__ import annotations

import argparse
import json
import os
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from lmpdem.calibration import report

from . import goals
from .provenance import write_result

ROOT = Path(__file__).resolve().parent.parent
OUT = ROOT / "out" / "calibration"
RESULTS = ROOT / "bench" / "results" / "calibration"
FIGURES = ROOT / "docs" / "figures"
#: the paper's conventions (docs/paper_reproduction.md): V_I and stresses over the 3.2 mm layer,
#: the tension stress over the end width (the paper's "vertical normal stress along the top edge")
PAPER = ("specimen.measure_2d=layer", "specimen.layer_depth=0.0032", "output.depth_2d=0.0032",
         "output.stress_area=end")
PAPER_TARGETS = ("E=30e9", "f_c=43e6", "f_t=4.5e6")
# name -> (scene, targets, extra arguments, what it is)
CASES = {
    "paper_2d": ("inputs/compression_2d.toml", PAPER_TARGETS, ["--seeds", "2", *(a for s in PAPER for a in ("--set", s))],
                 "the paper's 2D specimens to its E = 30 GPa, f_c = 43 MPa, f_t = 4.5 MPa"),
    "paper_2d_ft27": ("inputs/compression_2d.toml", ("E=30e9", "f_c=43e6", "f_t=2.7e6"),
                      ["--seeds", "1", "--budget", "6", *(a for s in PAPER for a in ("--set", s))],
                      "the same with the experiment's f_t = 2.7 MPa (f_c/f_t = 15.9)"),
    "cube_3d": ("inputs/cube_3d_30mm.toml", PAPER_TARGETS, ["--seeds", "1", "--set", PAPER[-1]],
                "a 3D 30 mm cube (and its 3D dog-bone) to the paper's targets, the tension stress "
                "over the end as in 2D"),
}
GOAL_MINUTES = 30.0


def command(name: str) -> list[str]:
    scene, targets, extra, _ = CASES[name]
    return ["lmpdem", "calibrate", scene, *(a for t in targets for a in ("--target", t)), *extra,
            "-o", f"out/calibration/{name}"]


def run(name: str, fresh: bool) -> dict:
    out = OUT / name
    env = dict(os.environ)
    cache = None
    if fresh:
        shutil.rmtree(out, ignore_errors=True)
        cache = tempfile.mkdtemp(prefix="lmpdem-cache-")
        env["LMPDEM_CACHE"] = cache
    argv = command(name)
    t0 = time.perf_counter()
    proc = subprocess.run([sys.executable, "-m", "lmpdem.cli", *argv[1:]], cwd=ROOT, env=env)
    wall = time.perf_counter() - t0
    if cache:
        shutil.rmtree(cache, ignore_errors=True)
    doc = json.loads((out / "calibration.json").read_text())
    report.figure(doc, FIGURES / f"calibration_{name}.png")
    doc["scene"] = str(Path(doc["scene"]).relative_to(ROOT))
    load = os.getloadavg()
    write_result(name, {"case": CASES[name][3], "command": " ".join(argv), "exit": proc.returncode,
                        "fresh": fresh, "command_wall_s": wall, "load_after": list(load), **doc},
                 folder=RESULTS)
    return doc | {"command_wall_s": wall, "fresh": fresh, "load": load}


def main(argv=None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--only", nargs="*", choices=list(CASES), help="these cases (default all)")
    ap.add_argument("--fresh", action="store_true", help="empty folder and packing cache first")
    ap.add_argument("--goal", action="store_true", help="record paper_2d's goal (with --fresh)")
    a = ap.parse_args(argv)
    for name in a.only or CASES:
        d = run(name, a.fresh)
        if a.goal and name == "paper_2d":
            minutes = d["command_wall_s"] / 60
            worst = max(abs(v["error"]) / v["allowed"] for v in d["achieved"].values())
            goals.record("calibration_paper_2d", minutes, "min", f"< {GOAL_MINUTES:g}",
                         d["met"] and minutes < GOAL_MINUTES and a.fresh,
                         "python -m bench.calibration --fresh --only paper_2d --goal",
                         f"the paper's 2D targets E = 30 GPa, f_c = 43 MPa, f_t = 4.5 MPa within 5 % or the "
                         f"packing spread (met: {d['met']}, worst error / allowed {worst:.2f}); "
                         f"{d['n_evaluations']} evaluations, {d['n_runs']} runs at 2 packing seeds, every "
                         f"packing made afresh; load average after {d['load'][0]:.1f}")


if __name__ == "__main__":
    main()
