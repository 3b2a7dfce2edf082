"""Speed benchmark of lmpdem against YADE 2023.02a on one core: same specimen, same loading.

    .venv/bin/python -m bench.yade.run_bench [--rebuild] [--repeats 3] [--steps 3000]
                                             [--cases yade,plugin,bpm20,bpm1] [--no-md] [--results PATH]

1. builds (or takes from the cache) the benchmark's uniaxial test (bench/yade/problem.py: a 3D
   bonded 30 mm prism between plates of grains, top plate at VELOCITY, lmpdem's time step);
2. exports it with the package's YADE writer (``write_yade``, the script of ``lmpdem
   export-yade``) to bench/yade/out/yade/case.py, the run's parameters to bench/yade/out/params.json;
3. runs every case ``--repeats`` times, each in a fresh process on one core, interleaved
   (yade, plugin, bpm20, bpm1, yade, ...) so that a change of the machine's load spreads over all:
     yade   the exported script, ``yade -n -x -j1 case.py OUT.csv steps=N every=N`` (no recording
            inside the timed run)
     plugin lmpdem bond_law="plugin" (default; lmpdem/cohfrict + lmpdem/contact)
     bpm20  lmpdem bond_law="bpm-python", check_every=20
     bpm1   lmpdem bond_law="bpm-python", check_every=1
   lmpdem runs the test's scene and plates in a bare ``Simulation``; only the run is timed
   (``sim.run()``, ``O.run``), not the setup;
4. writes bench/yade/results.json (or --results) and, unless --no-md, bench/speed.md (speed_md.py).

--rebuild first reinstalls lmpdem (``pip install -q -e . --no-build-isolation``: recompiles the
plugin).  The git state, the plugin's sha256 and the time are recorded in the results.
"""
from __future__ import annotations

import argparse
import dataclasses
import datetime as _dt
import hashlib
import json
import os
import platform
import shlex
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from .. import compact_json
from . import problem
from .speed_md import render_md

HERE = problem.HERE
ROOT = problem.ROOT
OUT = problem.OUT
RESULTS = HERE / "results.json"
SPEED_MD = ROOT / "bench" / "speed.md"

# 0.01 m/s: 3000 steps reach a strain of 0.8e-4, well before the first bond breaks (about 2e-4
# with these plates), so that every case times the same intact network
VELOCITY = 0.01

CASES = {
    "yade": {"label": "YADE 2023.02a CohFrictMat (Law2_ScGeom6D_CohFrictPhys_CohesionMoment)"},
    "plugin": {"label": 'lmpdem bond_law="plugin"', "bond_law": "plugin", "check_every": 1},
    "bpm20": {"label": 'lmpdem bond_law="bpm-python", check_every=20', "bond_law": "bpm-python",
              "check_every": 20},
    "bpm1": {"label": 'lmpdem bond_law="bpm-python", check_every=1', "bond_law": "bpm-python",
             "check_every": 1},
}


# -- one lmpdem run (in its own process) --------------------------------------------------------
def run_lmpdem_case(case: str, out_path: Path) -> None:
    P = json.loads((OUT / "params.json").read_text())
    c = CASES[case]
    test = problem.uniaxial_test(P["velocity_top"])
    scene = test.scene
    model = dataclasses.replace(test.model, bond_law=c["bond_law"], check_every=c["check_every"])
    with tempfile.TemporaryDirectory(prefix="lmpdem-bench-") as wd:
        t_setup = time.perf_counter()
        sim = problem.simulation(test, P["steps"], wd, model)
        t_setup = time.perf_counter() - t_setup
        so = Path(wd) / "lmpdemplugin.so"   # the copy this run loads
        plugin_sha = hashlib.sha256(so.read_bytes()).hexdigest() if so.exists() else None
        t0 = time.perf_counter()
        sim.run()
        wall = time.perf_counter() - t0
        tally = sim.bond_state()
        events = sim.break_events()
        res = {
            "code": "lmpdem", "case": case, "bond_law": c["bond_law"], "plugin_sha256": plugin_sha,
            "contact_law": model.contact_law, "check_every": c["check_every"],
            "n_particles": int(scene.n_particles), "n_bonds": int(scene.n_bonds),
            "steps": int(sim.step), "timestep": float(sim.dt),
            "wall_s": wall, "setup_s": t_setup,
            "particle_steps_per_s": scene.n_particles * P["steps"] / wall,
            "intact_bonds": tally.intact, "broken_bonds": len(events),
            "breaks_by_mode": {m: sum(1 for e in events if e.mode == m) for m in ("tension", "shear")},
            "top_plate_force_N": problem.top_force(test, sim),
            "top_plate_displacement_m": P["velocity_top"] * P["steps"] * P["timestep"],
        }
        sim.close()
    out_path.write_text(json.dumps(res, indent=1))


# -- the machine, the code ----------------------------------------------------------------------
def sh(cmd, **kw) -> str:
    return subprocess.run(cmd, check=True, capture_output=True, text=True, **kw).stdout.strip()


def git_state() -> dict:
    try:
        head = sh(["git", "-C", str(ROOT), "rev-parse", "HEAD"])
        subject = sh(["git", "-C", str(ROOT), "log", "-1", "--format=%s %ci"])
        dirty = sh(["git", "-C", str(ROOT), "status", "--porcelain", "--", "lmpdem", "setup.py",
                    "pyproject.toml"])
    except (OSError, subprocess.CalledProcessError):
        return {}
    return {"head": head, "head_subject": subject, "package_dirty": dirty.splitlines()}


def plugin_state() -> dict:
    from lmpdem.engine.runtime import plugin_path

    so = plugin_path()
    src = sorted((ROOT / "lmpdem" / "_plugin").glob("*"))
    hs = hashlib.sha256()
    for f in src:
        if f.is_file():
            hs.update(f.name.encode() + f.read_bytes())
    return {"path": str(so), "sha256": hashlib.sha256(so.read_bytes()).hexdigest(),
            "mtime": _dt.datetime.fromtimestamp(so.stat().st_mtime).isoformat(timespec="seconds"),
            "source_sha256": hs.hexdigest()}


def machine() -> dict:
    cpu = ""
    try:
        for line in open("/proc/cpuinfo"):
            if line.startswith("model name"):
                cpu = line.split(":", 1)[1].strip()
                break
    except OSError:
        pass
    return {"cpu": cpu, "cores": os.cpu_count(), "platform": platform.platform(),
            "python": platform.python_version()}


def yade_version() -> str:
    try:
        return sh(["yade", "--version"]).splitlines()[-1].strip()
    except (OSError, subprocess.CalledProcessError):
        return "not installed"


def rebuild(strict: bool) -> str:
    """``pip install -e .`` (the plugin recompiled): "ok", or why it failed (then the installed
    plugin is measured, unless ``strict``)."""
    print("rebuilding lmpdem (pip install -q -e . --no-build-isolation) ...", flush=True)
    p = subprocess.run([sys.executable, "-m", "pip", "install", "-q", "-e", ".", "--no-build-isolation"],
                       cwd=ROOT, capture_output=True, text=True)
    if p.returncode == 0:
        return "ok"
    err = [ln.strip() for ln in (p.stdout + p.stderr).splitlines() if "error:" in ln][:3]
    state = "FAILED (the installed plugin was measured): " + " | ".join(err)
    print("WARNING: rebuild " + state, flush=True)
    if strict:
        raise SystemExit(1)
    return state


# -- the measurement ----------------------------------------------------------------------------
def run_one(case: str, k: int, test, script: Path, steps: int) -> dict:
    """Run ``k`` of ``case`` in a fresh process on one core, with the load average before it."""
    load = os.getloadavg()[0]
    if case == "yade":   # every = steps: nothing recorded inside the timed run
        res = problem.run_yade(test, script, OUT / f"run_yade_{k}.csv", steps, every=steps)
    else:
        out = OUT / f"run_{case}_{k}.json"
        problem.one_core([sys.executable, "-m", __spec__.name, "--one", case, "--out", str(out)], out)
        res = json.loads(out.read_text())
    res["loadavg_1min_before"] = load
    return res


def measure(cases: list[str], repeats: int, test, script: Path, steps: int) -> dict[str, list]:
    runs: dict[str, list] = {c: [] for c in cases}
    for k in range(repeats):
        for c in cases:
            r = run_one(c, k, test, script, steps)
            runs[c].append(r)
            print(f"  {c:7s} run {k}: {r['particle_steps_per_s'] / 1e6:7.3f} M particle-steps/s "
                  f"({r['wall_s']:.2f} s), intact {r['intact_bonds']}, F_top {r['top_plate_force_N']:.1f} N, "
                  f"load {r['loadavg_1min_before']:.2f}", flush=True)
    return runs


def summarize(runs: list[dict]) -> dict:
    rates = [r["particle_steps_per_s"] for r in runs]
    best = max(rates)
    return {"best": best, "median": statistics.median(rates), "worst": min(rates),
            "spread_pct": 100.0 * (best - min(rates)) / best, "rates": rates,
            "wall_s": [r["wall_s"] for r in runs],
            "intact_bonds": runs[-1]["intact_bonds"], "broken_bonds": runs[-1]["broken_bonds"],
            "top_plate_force_N": runs[-1]["top_plate_force_N"],
            "plugin_sha256": sorted({r["plugin_sha256"] for r in runs if r.get("plugin_sha256")})}


def ratios_of(summary: dict) -> dict:
    ratios = {}
    if "plugin" in summary:
        for other in ("yade", "bpm20", "bpm1"):
            if other in summary:
                ratios[f"plugin/{other}"] = summary["plugin"]["best"] / summary[other]["best"]
                ratios[f"plugin/{other} (median)"] = summary["plugin"]["median"] / summary[other]["median"]
    return ratios


def goals(ratios: dict) -> dict:
    out = {}
    if "plugin/bpm20" in ratios:
        out["plugin >= 3x bpm-python every 20"] = ratios["plugin/bpm20"] >= 3.0
    if "plugin/yade" in ratios:
        out["plugin >= 3x YADE"] = ratios["plugin/yade"] >= 3.0
    return out


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--rebuild", action="store_true", help="pip install -e . (recompile the plugin) first")
    ap.add_argument("--strict", action="store_true", help="stop if --rebuild fails (default: measure the installed plugin)")
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--steps", type=int, default=3000)
    ap.add_argument("--cases", default="yade,plugin,bpm20,bpm1")
    ap.add_argument("--no-md", action="store_true", help="do not regenerate bench/speed.md")
    ap.add_argument("--note", default="", help="free text stored with the results (machine load...)")
    ap.add_argument("--results", default=str(RESULTS), help="where the results go (default: %(default)s)")
    ap.add_argument("--one", help=argparse.SUPPRESS)
    ap.add_argument("--out", help=argparse.SUPPRESS)
    a = ap.parse_args(argv)
    if a.one:
        return run_lmpdem_case(a.one, Path(a.out))
    cases = [c.strip() for c in a.cases.split(",") if c.strip()]
    for c in cases:
        if c not in CASES:
            raise SystemExit(f"unknown case {c!r}; known: {', '.join(CASES)}")
    started = _dt.datetime.now().astimezone().isoformat(timespec="seconds")
    built = rebuild(a.strict) if a.rebuild else "not requested"
    plugin_before = plugin_state()
    test = problem.uniaxial_test(VELOCITY)
    script = problem.export(test, "yade")
    params = problem.params(test, a.steps)
    (OUT / "params.json").write_text(json.dumps(params, indent=1))
    print(f"specimen: {params['specimen']['n_particles']} spheres, {params['specimen']['n_bonds']} bonds; "
          f"dt = {params['timestep']:.4g} s, {a.steps} steps; YADE script {script}", flush=True)
    runs = measure(cases, a.repeats, test, script, a.steps)
    summary = {c: summarize(runs[c]) for c in cases}
    ratios = ratios_of(summary)
    results = {
        "started": started,
        "finished": _dt.datetime.now().astimezone().isoformat(timespec="seconds"),
        "command": ".venv/bin/python -m bench.yade.run_bench " + shlex.join(
            x for x in (argv if argv is not None else sys.argv[1:]) if x != "--no-md"),
        "note": a.note, "rebuild": built, "machine": machine(), "git": git_state(), "plugin": plugin_before,
        "plugin_after": plugin_state(),
        "yade": yade_version(), "params": params, "cases": {c: CASES[c]["label"] for c in cases},
        "summary": summary, "ratios": ratios, "goals": goals(ratios), "runs": runs,
    }
    Path(a.results).write_text(compact_json.dumps(results))
    print(json.dumps({"summary": {c: {k: v for k, v in s.items() if k in ("best", "median", "spread_pct")}
                                  for c, s in summary.items()}, "ratios": ratios}, indent=1))
    if not a.no_md:
        SPEED_MD.write_text(render_md(results))
        print(f"wrote {a.results} and {SPEED_MD.relative_to(ROOT)}")


if __name__ == "__main__":
    main()
