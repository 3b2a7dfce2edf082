"""Does a documented run come back on this machine?  (issue 24: a documented number is a claim,
and its command must give it back on any machine.)

Reruns runs of bench/validation.json by their recorded commands, each with an empty packing
cache (so the packing is built here), and compares every number of the run's summary with the
committed one (every number the command prints), bit for bit; only the timings (wall time,
throughput) may differ.  Records the
check and its provenance under this machine's CPU in bench/results/reproduce.json, beside the
checks made on other CPUs, with the CPU the committed run was made on.  Run:
    .venv/bin/python -m bench.reproduce [--runs tension_2dL_grains_r1e-2 compression_2dL_grains_r1e-1]
"""
from __future__ import annotations

import argparse
import json
import os
import shlex
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path

from lmpdem.run.provenance import cpu_model

from . import compact_json
from .provenance import provenance

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent

RESULTS = HERE / "results" / "reproduce.json"
DEFAULT_RUNS = ("tension_2dL_grains_r1e-2", "compression_2dL_grains_r1e-1")
TIMINGS = ("wall_time_s", "particle_steps_per_s")


def rerun(command: str, folder: Path) -> dict:
    """The summary (--json) of ``command`` with its results file moved into ``folder``."""
    argv = shlex.split(command)
    argv[argv.index("-o") + 1] = str(folder / "run.h5")
    if "--json" not in argv:     # a study task's command (bench/tasks.py) prints no summary
        argv.append("--json")
    env = dict(os.environ, LMPDEM_CACHE=str(folder / "cache"), OMP_NUM_THREADS="1")
    out = subprocess.run([str(ROOT / ".venv" / "bin" / argv[0]), *argv[1:]], cwd=ROOT, env=env,
                         capture_output=True, text=True, check=True)
    return json.loads(out.stdout)


def numbers(summary: dict, prefix: str = "") -> dict:
    """Every number of a summary, nested keys joined by '.', timings left out."""
    flat = {}
    for k, v in summary.items():
        if k in TIMINGS:
            continue
        if isinstance(v, dict):
            flat.update(numbers(v, f"{prefix}{k}."))
        elif isinstance(v, (int, float)) and not isinstance(v, bool):
            flat[prefix + k] = v
    return flat


def check(name: str, committed: dict) -> dict:
    folder = Path(tempfile.mkdtemp(prefix="lmpdem-reproduce-"))
    try:
        got = numbers(rerun(committed["command"], folder))
    finally:
        shutil.rmtree(folder, ignore_errors=True)
    # the numbers the command prints (bench/validation.py adds some of its own to the records)
    want = {k: v for k, v in numbers(committed).items() if k in got}
    differ = {k: [want[k], got[k]] for k in want if got[k] != want[k]}
    return {"command": committed["command"], "committed_on": committed["provenance"]["cpu"],
            "committed_commit": committed["provenance"]["commit"], "numbers_compared": len(want),
            "n_bonds": got.get("n_bonds"), "peak_stress": got.get("peak_stress"),
            "identical": not differ, "differ": differ}


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--runs", nargs="*", default=list(DEFAULT_RUNS), help="names in bench/validation.json")
    a = ap.parse_args()
    runs = json.loads((HERE / "validation.json").read_text())["runs"]
    unknown = [n for n in a.runs if n not in runs]
    if unknown:
        ap.error(f"--runs: {', '.join(unknown)} not in bench/validation.json")
    checks = {n: check(n, runs[n]) for n in a.runs}
    for n, c in checks.items():
        verdict = "identical" if c["identical"] else f"differ: {c['differ']}"
        print(f"{n}: {c['numbers_compared']} numbers, {verdict}")
    machines = json.loads(RESULTS.read_text())["machines"] if RESULTS.exists() else {}
    machines[cpu_model()] = {"runs": checks, "provenance": provenance()}
    RESULTS.write_text(compact_json.dumps({"question": "does each documented run's command give its committed "
                                           "numbers back on this machine, bit for bit (timings excepted)?",
                                           "machines": machines}))
    print(f"wrote {RESULTS.relative_to(ROOT)}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
