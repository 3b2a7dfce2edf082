"""lmpdem's overhead over plain `lmp` running the same deck, per output feature (bench/report.md,
section "Overhead").

Case: the paper's 2D compression prism (area convention, 1 353 grains) at 0.3 /s to a strain of
0.15 % (through the first breaks).  For each variant the scene's deck is exported (`lmpdem
export`) and run by the wheel's `lmp`, and the same scene is run by `lmpdem run`; lmp and lmpdem
runs alternate, variants interleave, and everything repeats (a noisy machine shifts all alike).
Timed: the whole process (what a user waits for) and the run alone (the sum of LAMMPS's loop
times for lmp, the results file's wall_time_s for lmpdem).

A variant with the progress bar runs lmpdem with its stderr on a pseudo-terminal, so the bar is
drawn as on a user's terminal.  The overhead of a variant is the median over its interleaved
pairs of lmpdem's time over lmp's; this machine's speed drifts by 10-20 % over minutes, so the
pairs (not the medians of each side) carry the comparison, and more repeats narrow it.

    .venv/bin/python -m bench.overhead [--repeats 3] [--quick] [--variants NAME ...]
    # writes bench/results/overhead.json (variants not measured now are kept, each with its own
    # provenance) and the goals of GOALS
"""
from __future__ import annotations

import argparse
import json
import os
import pty
import re
import shutil
import subprocess
import threading
import time
from pathlib import Path

import numpy as np

from lmpdem.engine import runtime
from lmpdem.run.summary import summary

from . import goals
from .bench_env import ENV
from .provenance import provenance, write_result

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent

OUT = ROOT / "out" / "overhead"
SCENE = "inputs/compression_2d.toml"
CASE = ["loading.strain_rate=0.3", "loading.final_strain=0.0015", "output.progress=false"]
#: variant -> (what it switches on, overrides)
VARIANTS = {
    "default": ("the default outputs (about 400 rows: stress, strain, contacts, energies)", []),
    "every20": ("a row every 20 steps (about 3 000 rows)", ["output.every=20"]),
    "snapshots": ("5 snapshots (positions, velocities, bonds, contacts with forces)",
                  ["output.snapshots=[0.0003,0.0006,0.0009,0.0012,0.0015]"]),
    "dump": ("a LAMMPS dump every 500 steps", ["output.dump_every=500"]),
    "progress": ("the progress bar", ["output.progress=true"]),
    "checkpoint": ("a checkpoint every 10 000 steps (restart file and reload)", ["output.checkpoint_every=10000"]),
    "progress_checkpoint": ("the progress bar on a terminal and a checkpoint every 10 000 steps",
                            ["output.progress=true", "output.checkpoint_every=10000"]),
}
#: variant -> goal of issue 30 item 4 (whole process < 10 % over lmp)
GOALS = {"default": ("overhead_over_lmp", "whole process, default outputs"),
         "progress_checkpoint": ("overhead_progress_checkpoint",
                                 "whole process, the progress bar drawn on a terminal and checkpoints on")}
QUICK = ("default", "snapshots")
LOOP = re.compile(r"^Loop time of ([0-9.eE+-]+) on")


def sets(variant) -> list[str]:
    out = []
    for s in CASE + VARIANTS[variant][1]:
        out += ["--set", s]
    return out


def lmpdem(*args):
    return [str(ROOT / ".venv" / "bin" / "lmpdem"), *args]


def export(variant) -> Path:
    d = OUT / variant / "deck"
    shutil.rmtree(d, ignore_errors=True)
    subprocess.run(lmpdem("export", SCENE, "-o", str(d), *sets(variant)), cwd=ROOT, env=ENV, check=True,
                   capture_output=True)
    return d


def time_lmp(deck: Path) -> dict:
    for f in ("breaks.log", "log.lammps"):
        (deck / f).unlink(missing_ok=True)
    t0 = time.perf_counter()
    subprocess.run([str(runtime.lmp_executable()), "-in", "in.lmpdem", "-log", "log.lammps", "-screen", "none"],
                   cwd=deck, env=ENV, check=True)
    wall = time.perf_counter() - t0
    loop = sum(float(m.group(1)) for line in (deck / "log.lammps").read_text().splitlines()
               if (m := LOOP.match(line)))
    return {"process_s": wall, "run_s": loop}


def on_terminal(argv) -> None:
    """Run ``argv`` with its stderr on a pseudo-terminal (drained as it runs), so a progress bar
    is drawn as a user sees it."""
    master, slave = pty.openpty()
    drain = threading.Thread(target=lambda: _drain(master), daemon=True)
    drain.start()
    try:
        subprocess.run(argv, cwd=ROOT, env=ENV, check=True, stdout=subprocess.DEVNULL, stderr=slave)
    finally:
        os.close(slave)
        drain.join(5)
        os.close(master)


def _drain(fd) -> None:
    try:
        while os.read(fd, 65536):
            pass
    except OSError:   # the terminal closed
        pass


def time_api(variant) -> dict:
    path = OUT / variant / "api.h5"
    argv = lmpdem("run", SCENE, "-o", str(path), "--overwrite", *sets(variant))
    t0 = time.perf_counter()
    if "output.progress=true" in VARIANTS[variant][1]:
        on_terminal(argv)
    else:
        subprocess.run(argv, cwd=ROOT, env=ENV, check=True, capture_output=True)
    wall = time.perf_counter() - t0
    d = summary(path)
    return {"process_s": wall, "run_s": d["wall_time_s"], "steps": d["steps"], "rows": d.get("n_rows")}


def measure(variants, repeats) -> dict:
    decks = {v: export(v) for v in variants}
    times = {v: {"lmp": [], "lmpdem": []} for v in variants}
    for r in range(repeats):
        for v in variants:
            pair = [("lmp", lambda: time_lmp(decks[v])), ("lmpdem", lambda: time_api(v))]
            for name, fn in (pair if r % 2 == 0 else pair[::-1]):
                times[v][name].append(fn())
                print(v, name, times[v][name][-1], flush=True)
    out = {}
    for v in variants:
        row = {"feature": VARIANTS[v][0], "overrides": VARIANTS[v][1], "repeats": repeats}
        for name in ("lmp", "lmpdem"):
            for key in ("process_s", "run_s"):
                row[f"{name}_{key}"] = float(np.median([t[key] for t in times[v][name]]))
        # paired ratios (the two runs of a pair saw about the same machine load)
        for key in ("process_s", "run_s"):
            ratios = [a[key] / b[key] for a, b in zip(times[v]["lmpdem"], times[v]["lmp"])]
            row[f"overhead_{key}"] = float(np.median(ratios) - 1)
            row[f"overhead_{key}_range"] = [float(min(ratios) - 1), float(max(ratios) - 1)]
        out[v] = {**row, "provenance": provenance()}   # kept beside rows measured at other commits
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--quick", action="store_true", help=f"variants {', '.join(QUICK)}, one repeat")
    ap.add_argument("--variants", nargs="+", choices=list(VARIANTS), help="only these (default all)")
    ap.add_argument("--results", default=str(HERE / "results"),
                    help="folder of overhead.json (default: %(default)s; goals.json only there)")
    a = ap.parse_args()
    variants = QUICK if a.quick else tuple(a.variants or VARIANTS)
    rows = measure(variants, 1 if a.quick else a.repeats)
    results = Path(a.results)
    path = results / "overhead.json"
    old = json.loads(path.read_text()) if path.is_file() else {"variants": {}}
    kept = {v: {"provenance": old.get("provenance"), **r} for v, r in old["variants"].items() if v in VARIANTS}
    data = {"case": {"scene": SCENE, "overrides": CASE}, "load_average": os.getloadavg(),
            "variants": {**kept, **rows}}
    results.mkdir(parents=True, exist_ok=True)
    write_result("overhead", data, results)
    cmd = "python -m bench.overhead" + (" --quick" if a.quick else f" --repeats {a.repeats}")
    for v, (goal, what) in GOALS.items():
        if v in rows and results.resolve() == (HERE / "results").resolve() and not a.quick:
            d = rows[v]
            goals.record(goal, d["overhead_process_s"] * 100, "%", "< 10", d["overhead_process_s"] < 0.10,
                         cmd + f" --variants {v}", f"{what}; the run alone: {d['overhead_run_s'] * 100:+.1f} %; "
                         f"{d['repeats']} interleaved pairs")
    for v, r in rows.items():
        print(f"{v:11s} lmp {r['lmp_process_s']:6.1f} s  lmpdem {r['lmpdem_process_s']:6.1f} s  "
              f"overhead {r['overhead_process_s'] * 100:+5.1f} % (run alone {r['overhead_run_s'] * 100:+5.1f} %)")


if __name__ == "__main__":
    main()
