"""Scaling series in 3D (issue 12): the paper's compression cube (inputs/compression_3d.toml,
d 1/2/12 mm, V_I 90 %) scaled to about 6k, 16k, 64k spheres and at full size (about 125k; 6k,
not 4k, is the smallest: a specimen must be at least 3 d_max = 36 mm wide):
packing time and memory, time per step and memory per particle of the loading run, the exponents
fitted to them, and a projection of the paper's 3D case (291 577 spheres) on a 64-core node.

Each size is packed once in its own process (bench/pack_one.py: wall, CPU and peak memory of the
build; a size whose packing was timed before keeps that record) and its exported deck runs
``--steps`` steps of the 1 /s compression under ``lmp`` on one rank, output every 100 steps
(timed: LAMMPS' loop time;
memory: the process's peak resident size).  Writes bench/results/scaling.json.

    LMPDEM_CACHE=out/cache .venv/bin/python -m bench.scaling [--sizes 6000,16000,64000,124837] [--steps 1000]
"""
from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
from pathlib import Path

import numpy as np

from . import ranks
from .bench_env import ENV
from .provenance import write_result

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent

OUT = ROOT / "out" / "scaling"
FULL = 124837          # `lmpdem plan inputs/compression_3d.toml`: spheres of the full-size cube
PAPER = 291577         # the paper's 3D compression cube
PAPER_RATE = 1e-3      # the scene file's (the paper's) strain rate [1/s] and final strain
FINAL_STRAIN = 4e-3
NODE = 64


def scale_for(n: int) -> float:
    return round((n / FULL) ** (1.0 / 3.0), 3)


def pack(scale: float) -> dict:
    """The packing record of the cube at ``scale`` (bench/pack_one.py's); packed and timed only
    once."""
    rec = OUT / f"pack_s{scale:g}.json"
    if not rec.exists():
        subprocess.run([sys.executable, "-m", "bench.pack_one", ranks.SCENE, "--set", f"specimen.scale={scale:g}",
                        "--out", str(rec)], cwd=ROOT, env=ENV, check=True)
    out = json.loads(rec.read_text())
    if out["cached"]:
        sys.exit(f"{rec}: the packing came from the cache ({ENV['LMPDEM_CACHE']}), so its build time is "
                 "unknown; delete the record and that cache entry to time it")
    return out


def fit(n, y) -> dict:
    """y = a N^b by least squares in log-log: b and a."""
    b, loga = np.polyfit(np.log(n), np.log(y), 1)
    return {"exponent": float(b), "prefactor": float(np.exp(loga))}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--sizes", default=f"6000,16000,64000,{FULL}")
    ap.add_argument("--steps", type=int, default=1000)
    ap.add_argument("--refit", action="store_true", help="the fits and projection again from the sizes measured "
                    "in bench/results/scaling.json (nothing is run)")
    a = ap.parse_args()
    OUT.mkdir(parents=True, exist_ok=True)
    if a.refit:
        old = json.loads((HERE / "results" / "scaling.json").read_text())
        write(old["sizes"], old["case"]["steps"], old["load_average"])
        return
    rows = []
    for n in (int(x) for x in a.sizes.split(",")):
        s = scale_for(n)
        packed = pack(s)
        sets = [x for x in ranks.SETS if not x.startswith("specimen.scale=")] + [f"specimen.scale={s:g}"]
        deck = ranks.export(a.steps, sets, OUT / f"s{s:g}")
        timed = ranks.run(deck, 1)
        row = {"scale": s, "spheres": packed["n_particles"], "bonds": packed["n_bonds"],
               "coordination": packed["coordination"], "pack_wall_s": packed["wall_s"], "pack_cpu_s": packed["cpu_s"],
               "pack_peak_rss_MB": packed["peak_rss_MB"], "steps": timed["steps"], "loop_s": timed["loop_s"],
               "step_s": timed["loop_s"] / timed["steps"], "timestep_s": timed["timestep_s"], "run_peak_rss_MB": timed["peak_rss_MB"],
               "run_kB_per_particle": timed["peak_rss_MB"] * 1024 / packed["n_particles"],
               "particle_steps_per_s": packed["n_particles"] * timed["steps"] / timed["loop_s"]}
        rows.append(row)
        print(json.dumps(row), flush=True)
    write(rows, a.steps, os.getloadavg())


def write(rows: list[dict], nsteps: int, load) -> None:
    """Fits, projection and bench/results/scaling.json from the measured ``rows``."""
    n = np.array([r["spheres"] for r in rows], float)
    fits = {key: fit(n, [r[key] for r in rows]) for key in ("step_s", "pack_wall_s", "pack_cpu_s", "run_peak_rss_MB",
                                                           "pack_peak_rss_MB")}
    # steps of the paper's run: its final strain at its rate, at the time step of our largest cube
    # (set by d_min and the bonds, not by the size)
    dt = rows[-1]["timestep_s"]
    steps = FINAL_STRAIN / (PAPER_RATE * dt)
    step_paper = fits["step_s"]["prefactor"] * PAPER ** fits["step_s"]["exponent"]
    one_core_h = step_paper * steps / 3600.0
    # the time per step is not a clean power law (bench/plugin_speed.md); the largest size's
    # throughput held constant is the other bound
    flat_h = PAPER / rows[-1]["particle_steps_per_s"] * steps / 3600.0
    data = {"case": {"scene": ranks.SCENE, "overrides": ranks.SETS[1:], "steps": nsteps},
            "load_average": list(load), "sizes": rows, "fits": fits,
            "projection": {
                "spheres": PAPER, "strain_rate": PAPER_RATE, "final_strain": FINAL_STRAIN,
                "steps": steps, "timestep_s": dt, "step_s_one_core": step_paper, "one_core_h": one_core_h,
                "one_core_h_flat": flat_h,
                # a projection, not a measurement: 2 ranks were measured (bench/results/ranks.json), 64 were not
                "node_cores": NODE, "node_h_at_efficiency": {f"{e:g}": one_core_h / (NODE * e) for e in (1.0, 0.7, 0.5)},
                "node_h_at_efficiency_flat": {f"{e:g}": flat_h / (NODE * e) for e in (1.0, 0.7, 0.5)},
                "memory_GB": fits["run_peak_rss_MB"]["prefactor"] * PAPER ** fits["run_peak_rss_MB"]["exponent"] / 1024}}
    (HERE / "results").mkdir(exist_ok=True)
    write_result("scaling", data)
    print(json.dumps({"fits": fits, "projection": data["projection"]}, indent=1))


if __name__ == "__main__":
    main()
