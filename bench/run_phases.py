"""Where the wall time of one `lmpdem run` goes, beside the LAMMPS loop that `lmp` would run too:
the case of bench/overhead.py (default outputs), its packing from the benchmark's cache, timed
in phases by wrapping the functions that make them (median of --repeats processes).

    .venv/bin/python -m bench.run_phases [--repeats 3] [--label NAME] [--file JSON]
    # adds (or replaces) measurement NAME in bench/results/run_phases.json; "before" there: the
    # same command run in a checkout of the commit before, with --file pointing here

Phases: ``imports`` (Python start to the CLI imported), ``scene`` (the specimen from the cached
packing, its bonds, contacts and time step: ``compose.uniaxial_test``), ``lammps_start`` (deck
files, the LAMMPS instance, its plugin: ``Simulation()``), ``lammps_runs`` (every ``run``
command), ``output_rows`` (the hooks at the output steps: reads, results file, reporters), and
``rest`` (the whole process less those).  ``scipy_imported``: whether the run imported scipy.
"""
from __future__ import annotations

import argparse
import functools
import json
import os
import subprocess
import sys
import time
from pathlib import Path

import numpy as np

from .bench_env import ENV
from .overhead import CASE, ROOT, SCENE
from .provenance import provenance, write_result

PHASES = ("imports", "scene", "lammps_start", "lammps_runs", "output_rows", "rest")


def _timed(owner, name: str, into: dict, key: str) -> None:
    f = getattr(owner, name)

    @functools.wraps(f)
    def timed(*args, **kwargs):
        t = time.perf_counter()
        try:
            return f(*args, **kwargs)
        finally:
            into[key] = into.get(key, 0.0) + time.perf_counter() - t
    setattr(owner, name, timed)


def child(start: float) -> None:
    """One run in this process, its phases as JSON on the last line of stdout."""
    from lmpdem import cli

    t = {"imports": time.perf_counter() - start}
    from lmpdem.engine import lammps_engine, simulation
    from lmpdem.io import compose

    _timed(compose, "uniaxial_test", t, "scene")
    _timed(simulation.Simulation, "__init__", t, "lammps_start")
    _timed(lammps_engine.Engine, "run", t, "lammps_runs")
    _timed(simulation.Simulation, "_due", t, "output_rows")
    out = ROOT / "out" / "run_phases" / "run.h5"
    out.parent.mkdir(parents=True, exist_ok=True)
    sys.argv = ["lmpdem", "run", SCENE, "-o", str(out), "--overwrite", *(a for s in CASE for a in ("--set", s))]
    try:
        cli.main()
    except SystemExit:
        pass
    t["rest"] = time.perf_counter() - start - sum(t.values())
    t["scipy_imported"] = any(m.startswith("scipy") for m in sys.modules)
    print(json.dumps(t))


def measure(repeats: int) -> dict:
    runs = []
    for _ in range(repeats):
        p = subprocess.run([sys.executable, "-m", "bench.run_phases", "--child", repr(time.time())], cwd=ROOT,
                           env=ENV, check=True, capture_output=True, text=True)
        runs.append(json.loads(p.stdout.strip().splitlines()[-1]))
    row = {k: float(np.median([r[k] for r in runs])) for k in PHASES}
    row["total"] = float(np.median([sum(r[k] for k in PHASES) for r in runs]))
    row["scipy_imported"] = any(r["scipy_imported"] for r in runs)
    return {**row, "repeats": repeats, "load_average": list(os.getloadavg()), "provenance": provenance()}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--label", default="now", help="the name of this measurement in the file (default: now)")
    ap.add_argument("--file", default=str(ROOT / "bench" / "results" / "run_phases.json"),
                    help="the results file (default: %(default)s; another checkout's code can add to it)")
    ap.add_argument("--child", help=argparse.SUPPRESS)
    a = ap.parse_args()
    if a.child:
        return child(time.perf_counter() - (time.time() - float(a.child)))
    path = Path(a.file)
    doc = json.loads(path.read_text()) if path.is_file() else {}
    doc.pop("provenance", None)
    doc[a.label] = measure(a.repeats)
    write_result(path.stem, doc, path.parent)
    for label, row in doc.items():
        print(f"{label:10s} " + "  ".join(f"{k} {row[k]:.3f}" for k in (*PHASES, "total")) + " s")


if __name__ == "__main__":
    main()
