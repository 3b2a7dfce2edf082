"""1 against 2 MPI ranks on one 3D specimen of 30 000+ spheres (issue 12): parallel efficiency
of the exported deck under `mpiexec -n N lmp`, with and without `balance`.

Specimen: the paper's 3D compression cube scaled to 65 mm (inputs/compression_3d.toml,
specimen.scale 0.65: about 34 000 spheres, d 1/2/12 mm), packed once (cached), compressed at
1 /s for ``--steps`` steps.  Each variant's deck is run alternately (1 rank, 2 ranks, 2 ranks
with `balance 1.0 shift xyz 10 1.05` before the run), ``--repeats`` times; timed: LAMMPS' loop
time.  Writes bench/results/ranks.json and the goal two_ranks_efficiency.

    .venv/bin/python bench/ranks.py [--steps 2000] [--repeats 2]
"""
from __future__ import annotations

import argparse
import json
import os
import re
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent
sys.path.insert(0, str(ROOT))
sys.path.insert(0, str(HERE))

import compact_json  # noqa: E402
from bench_env import ENV  # noqa: E402
import goals  # noqa: E402
from lmpdem.engine import runtime  # noqa: E402

OUT = ROOT / "out" / "ranks"
SCENE = "inputs/compression_3d.toml"
SETS = ["specimen.scale=0.65", "loading.strain_rate=1.0", "loading.stop_fraction=0", "output.progress=false"]
LOOP = re.compile(r"^Loop time of ([0-9.eE+-]+) on (\d+) procs for (\d+) steps with (\d+) atoms")
BALANCE = "balance 1.0 shift xyz 10 1.05"


def export(steps: int, sets=SETS, out: Path = OUT) -> Path:
    """The deck of the case (``SCENE`` with ``sets``) in ``out``/deck, its final strain set so that
    the loading run takes ``steps`` steps at the 1 /s of ``sets``."""
    deck = out / "deck"
    shutil.rmtree(deck, ignore_errors=True)
    plan = subprocess.run([str(ROOT / ".venv" / "bin" / "lmpdem"), "plan", SCENE, "--json"]
                          + [x for s in sets for x in ("--set", s)], cwd=ROOT, env=ENV, check=True,
                          capture_output=True, text=True).stdout
    dt = json.loads(plan)["timestep_s"]
    final = f"loading.final_strain={steps * dt * 1.0!r}"
    subprocess.run([str(ROOT / ".venv" / "bin" / "lmpdem"), "export", SCENE, "-o", str(deck)]
                   + [x for s in list(sets) + [final] for x in ("--set", s)], cwd=ROOT, env=ENV, check=True)
    return deck


def run(deck: Path, ranks: int, balance: bool) -> dict:
    """Run the deck under ``mpiexec -n ranks lmp`` in a copy beside it: LAMMPS' loop time of the
    loading run, its steps, atoms and time step, and the peak resident memory of the largest rank [MB]."""
    name = f"n{ranks}{'b' if balance else ''}"
    d = deck.parent / name
    shutil.rmtree(d, ignore_errors=True)
    shutil.copytree(deck, d)
    text = (d / "in.lmpdem").read_text()
    if balance:   # before the loading run (the last run command of the deck)
        head, sep, tail = text.rpartition("\nrun ")
        text = head + f"\n{BALANCE}" + sep + tail
    (d / "in.lmpdem").write_text(text)
    dt = float(re.search(r"^timestep (\S+)", text, re.M).group(1))
    proc = subprocess.Popen([str(runtime.mpiexec_executable()), "-n", str(ranks), str(runtime.lmp_executable()),
                             "-in", "in.lmpdem", "-log", "log.lammps", "-screen", "none"], cwd=d, env=ENV)
    _, status, usage = os.wait4(proc.pid, 0)     # this child's own peak memory (ru_maxrss: largest descendant)
    proc.returncode = os.waitstatus_to_exitcode(status)
    if proc.returncode:
        raise subprocess.CalledProcessError(proc.returncode, proc.args)
    loops = [m for line in (d / "log.lammps").read_text().splitlines() if (m := LOOP.match(line))]
    m = loops[-1]     # the loading run
    return {"loop_s": float(m.group(1)), "steps": int(m.group(3)), "atoms": int(m.group(4)), "timestep_s": dt,
            "peak_rss_MB": usage.ru_maxrss / 1024.0}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--steps", type=int, default=2000)
    ap.add_argument("--repeats", type=int, default=2)
    a = ap.parse_args()
    deck = export(a.steps)
    variants = {"1 rank": (1, False), "2 ranks": (2, False), "2 ranks + balance": (2, True)}
    times = {v: [] for v in variants}
    for _ in range(a.repeats):
        for v, (n, b) in variants.items():
            times[v].append(run(deck, n, b))
            print(v, times[v][-1], flush=True)
    one = np.median([t["loop_s"] for t in times["1 rank"]])
    rows = {}
    for v, ts in times.items():
        loop = float(np.median([t["loop_s"] for t in ts]))
        rows[v] = {"loop_s": [t["loop_s"] for t in ts], "median_s": loop, "speedup": one / loop,
                   "efficiency": one / loop / variants[v][0],
                   "particle_steps_per_s": ts[0]["atoms"] * ts[0]["steps"] / loop}
    best = max(rows[v]["efficiency"] for v in rows if variants[v][0] == 2)
    data = {"case": {"scene": SCENE, "overrides": SETS, "atoms": times["1 rank"][0]["atoms"],
                     "steps": times["1 rank"][0]["steps"]}, "load_average": os.getloadavg(), "variants": rows}
    (HERE / "results").mkdir(exist_ok=True)
    (HERE / "results" / "ranks.json").write_text(compact_json.dumps(data))
    goals.record("two_ranks_efficiency", best * 100, "%", ">= 85", best >= 0.85,
                 f"python bench/ranks.py --steps {a.steps} --repeats {a.repeats}",
                 f"{data['case']['atoms']} spheres, loop time, median of {a.repeats}; best of plain and balanced "
                 "(issue 12's goal: 85 % or better)",
                 speedup=max(rows[v]["speedup"] for v in rows if variants[v][0] == 2))
    for v, r in rows.items():
        print(f"{v:18s} {r['median_s']:7.2f} s  speed-up {r['speedup']:.2f}  efficiency {r['efficiency'] * 100:.0f} %  "
              f"{r['particle_steps_per_s'] / 1e6:.2f} M particle-steps/s")


if __name__ == "__main__":
    main()
