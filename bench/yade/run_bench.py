"""Speed benchmark of lmpdem against YADE 2023.02a on one core: same specimen, same loading.

    .venv/bin/python -m bench.yade.run_bench [--rebuild] [--repeats 3] [--steps 3000]
                                             [--cases yade,plugin,bpm20,bpm1] [--no-md]

1. builds (or takes from the cache bench/yade/cache, $LMPDEM_CACHE) one 3D bonded specimen with
   lmpdem's API: 30 mm compression prism, grading d 1/2/8 mm, V_I 0.9, plates 3 mm thick;
2. exports it (positions, radii, bonds, role) to bench/yade/out/specimen.npz, with the run
   parameters in bench/yade/out/params.json (time step: lmpdem's own choice for this network);
3. runs every case ``--repeats`` times, each in a fresh process on one core, interleaved
   (yade, plugin, bpm20, bpm1, yade, ...) so that a change of the machine's load spreads over all:
     yade   YADE CohFrictMat law (bench/yade/yade_case.py, ``yade -n -x -j1``)
     plugin lmpdem bond_law="plugin" (default; lmpdem/cohfrict + lmpdem/contact)
     bpm20  lmpdem bond_law="bpm-python", check_every=20
     bpm1   lmpdem bond_law="bpm-python", check_every=1
   loading: bottom plate grains held, top plate grains moved down at constant velocity, Cundall
   damping on the specimen grains, no gravity; only the run is timed (not setup);
4. writes bench/yade/results.json and (unless --no-md) regenerates bench/speed.md.

--rebuild first reinstalls lmpdem (``pip install -q -e . --no-build-isolation``: recompiles the
plugin).  The git state, the plugin's sha256 and the time are recorded in results.json.
"""
from __future__ import annotations

import argparse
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

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent.parent

OUT = HERE / "out"
RESULTS = HERE / "results.json"
SPEED_MD = ROOT / "bench" / "speed.md"

CASES = {
    "yade": {"label": "YADE 2023.02a CohFrictMat (Law2_ScGeom6D_CohFrictPhys_CohesionMoment)"},
    "plugin": {"label": 'lmpdem bond_law="plugin"', "bond_law": "plugin", "check_every": 1},
    "bpm20": {"label": 'lmpdem bond_law="bpm-python", check_every=20', "bond_law": "bpm-python",
              "check_every": 20},
    "bpm1": {"label": 'lmpdem bond_law="bpm-python", check_every=1', "bond_law": "bpm-python",
             "check_every": 1},
}

# the specimen (section 3 of the paper, one phase; scaled down to a few thousand spheres)
SCALE = 0.3          # 0.03 m cube
GRADING = dict(d_min=1e-3, d50=2e-3, d_max=8e-3)
PLATE_THICKNESS = 2e-3
DAMPING = 0.08
VELOCITY = 0.05      # m/s, top plate moving down

ONE_CORE_ENV = {"OMP_NUM_THREADS": "1", "OPENBLAS_NUM_THREADS": "1", "MKL_NUM_THREADS": "1"}


# -- specimen and export ----------------------------------------------------------------------
def specimen():
    os.environ.setdefault("LMPDEM_CACHE", str(HERE / "cache"))
    from lmpdem.specimen.geometry import named_outline
    from lmpdem.specimen.grading import GradingCurve
    from lmpdem.run.loading import Plates
    from lmpdem.specimen.builder import SpecimenSpec, build_specimen

    spec = SpecimenSpec(outline=named_outline("compression", 3, scale=SCALE),
                        grading=GradingCurve(**GRADING), plates=Plates(thickness=PLATE_THICKNESS))
    return build_specimen(spec)


def export(steps: int) -> dict:
    """Build the specimen, choose lmpdem's time step, write specimen.npz and params.json."""
    import numpy as np

    from lmpdem.model.timestep import network_limit
    from lmpdem.model.timestep import DEFAULT_SAFETY, choose_timestep

    sp = specimen()
    scene = sp.scene
    dt = float(choose_timestep(network_limit(scene), None, DEFAULT_SAFETY))
    OUT.mkdir(parents=True, exist_ok=True)
    inter = scene.bond_interactions()
    np.savez(OUT / "specimen.npz", positions=scene.positions, radii=scene.radii,
             bonds=scene.bonds, role=scene.role, phase=scene.phase,
             bond_tensile=np.array([it.tensile for it in inter]),     # T [Pa] of every bond
             bond_cohesion=np.array([it.cohesion for it in inter]))   # C [Pa] of every bond
    concrete, plate = scene.phases[0], scene.phases[-1]
    params = {
        "steps": steps, "timestep": dt, "damping": DAMPING, "velocity_top": VELOCITY,
        "material": {k: getattr(concrete, k) for k in
                     ("E_c", "nu_c", "friction_deg", "cohesion", "tensile", "density")},
        "plate": {"E_c": plate.E_c, "nu_c": 0.0, "friction_deg": 0.0, "density": plate.density,
                  "bonded_to_specimen": True},
        "roles": list(scene.roles),
        "specimen": {"scale": SCALE, "grading_m": GRADING, "plate_thickness_m": PLATE_THICKNESS,
                     **sp.stats},
    }
    (OUT / "params.json").write_text(json.dumps(params, indent=1))
    return params


# -- one lmpdem run (in its own process) --------------------------------------------------------
def run_lmpdem_case(case: str, out_path: Path) -> None:
    import numpy as np

    from lmpdem import Hold, Numerics, Move, Simulation, Stage

    P = json.loads((OUT / "params.json").read_text())
    c = CASES[case]
    scene = specimen().scene
    model = Numerics(bond_law=c["bond_law"], damping=P["damping"], timestep=P["timestep"],
                  check_every=c["check_every"])
    # rigid plates: the contacts between grains of one plate act on nothing (YADE: groupMask)
    stages = [Stage(P["steps"], {"hold": Hold("plate_bottom", rigid=True),
                                 "push": Move("plate_top", (0.0, 0.0, -P["velocity_top"]), rigid=True)})]
    with tempfile.TemporaryDirectory(prefix="lmpdem-bench-") as wd:
        t_setup = time.perf_counter()
        sim = Simulation.of(scene, model, stages, workdir=wd)
        t_setup = time.perf_counter() - t_setup
        so = Path(wd) / "lmpdemplugin.so"   # the copy this run loads
        plugin_sha = hashlib.sha256(so.read_bytes()).hexdigest() if so.exists() else None
        t0 = time.perf_counter()
        sim.run()
        wall = time.perf_counter() - t0
        f = sim.engine.atoms("f")
        top = scene.indices("plate_top")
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
            "top_plate_force_N": float(np.sum(f[top, 2])),
            "top_plate_displacement_m": P["velocity_top"] * P["steps"] * P["timestep"],
        }
        sim.close()
    out_path.write_text(json.dumps(res, indent=1))


# -- driver --------------------------------------------------------------------------------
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


def run_process(case: str, out: Path, params: Path, driver: str) -> dict:
    """One case in a fresh process on one core: YADE (yade_case.py on the exported specimen with
    ``params``) or an lmpdem case (``-m driver --one CASE --out OUT``); its JSON result."""
    out.unlink(missing_ok=True)
    env = {**os.environ, **ONE_CORE_ENV, "LMPDEM_CACHE": os.environ.get("LMPDEM_CACHE", str(HERE / "cache"))}
    if case == "yade":
        cmd = ["yade", "-n", "-x", "-j1", str(HERE / "yade_case.py"), str(OUT / "specimen.npz"),
               str(params), str(out)]
    else:
        cmd = [sys.executable, "-m", driver, "--one", case, "--out", str(out)]
    p = subprocess.run(cmd, env=env, capture_output=True, text=True, cwd=ROOT)
    if p.returncode != 0 or not out.exists():
        sys.stderr.write(p.stdout[-3000:] + p.stderr[-3000:])
        raise SystemExit(f"case {case} failed (rc {p.returncode}): {' '.join(cmd)}")
    return json.loads(out.read_text())


def run_one(case: str, k: int) -> dict:
    load = os.getloadavg()[0]
    res = run_process(case, OUT / f"run_{case}_{k}.json", OUT / "params.json", __spec__.name)
    res["loadavg_1min_before"] = load
    return res


def summarize(runs: list[dict]) -> dict:
    rates = [r["particle_steps_per_s"] for r in runs]
    best = max(rates)
    return {"best": best, "median": statistics.median(rates), "worst": min(rates),
            "spread_pct": 100.0 * (best - min(rates)) / best, "rates": rates,
            "wall_s": [r["wall_s"] for r in runs],
            "intact_bonds": runs[-1]["intact_bonds"], "broken_bonds": runs[-1]["broken_bonds"],
            "top_plate_force_N": runs[-1]["top_plate_force_N"],
            "plugin_sha256": sorted({r["plugin_sha256"] for r in runs if r.get("plugin_sha256")})}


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
    rebuild = "not requested"
    if a.rebuild:
        print("rebuilding lmpdem (pip install -q -e . --no-build-isolation) ...", flush=True)
        p = subprocess.run([sys.executable, "-m", "pip", "install", "-q", "-e", ".", "--no-build-isolation"],
                           cwd=ROOT, capture_output=True, text=True)
        if p.returncode == 0:
            rebuild = "ok"
        else:
            err = [ln.strip() for ln in (p.stdout + p.stderr).splitlines() if "error:" in ln][:3]
            rebuild = "FAILED (the installed plugin was measured): " + " | ".join(err)
            print("WARNING: rebuild " + rebuild, flush=True)
            if a.strict:
                raise SystemExit(1)
    plugin_before = plugin_state()
    params = export(a.steps)
    print(f"specimen: {params['specimen']['n_particles']} spheres, {params['specimen']['n_bonds']} bonds; "
          f"dt = {params['timestep']:.4g} s, {a.steps} steps", flush=True)
    runs: dict[str, list] = {c: [] for c in cases}
    for k in range(a.repeats):
        for c in cases:
            r = run_one(c, k)
            runs[c].append(r)
            print(f"  {c:7s} run {k}: {r['particle_steps_per_s'] / 1e6:7.3f} M particle-steps/s "
                  f"({r['wall_s']:.2f} s), intact {r['intact_bonds']}, F_top {r['top_plate_force_N']:.1f} N, "
                  f"load {r['loadavg_1min_before']:.2f}", flush=True)
    summary = {c: summarize(runs[c]) for c in cases}
    ratios = {}
    if "plugin" in summary:
        for other in ("yade", "bpm20", "bpm1"):
            if other in summary:
                ratios[f"plugin/{other}"] = summary["plugin"]["best"] / summary[other]["best"]
                ratios[f"plugin/{other} (median)"] = summary["plugin"]["median"] / summary[other]["median"]
    results = {
        "started": started,
        "finished": _dt.datetime.now().astimezone().isoformat(timespec="seconds"),
        "command": ".venv/bin/python -m bench.yade.run_bench " + shlex.join(
            x for x in (argv if argv is not None else sys.argv[1:]) if x != "--no-md"),
        "note": a.note, "rebuild": rebuild, "machine": machine(), "git": git_state(), "plugin": plugin_before,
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


def goals(ratios: dict) -> dict:
    out = {}
    if "plugin/bpm20" in ratios:
        out["plugin >= 3x bpm-python every 20"] = ratios["plugin/bpm20"] >= 3.0
    if "plugin/yade" in ratios:
        out["plugin >= 3x YADE"] = ratios["plugin/yade"] >= 3.0
    return out


# -- bench/speed.md ------------------------------------------------------------------------
def render_md(R: dict) -> str:
    P, S, ratio = R["params"], R["summary"], R["ratios"]
    sp = P["specimen"]
    m = R["machine"]
    g = R.get("git", {})
    lines = [
        "# Speed: lmpdem against YADE on one core",
        "",
        "Generated by `bench/yade/run_bench.py` from `bench/yade/results.json` (rerun it to refresh",
        "this page; YADE: `sh bench/yade/install.sh`).",
        "",
        "```",
        "# from the repository root",
        "sh bench/yade/install.sh   # once: YADE 2023.02a from Debian",
        R["command"],
        "```",
        "",
        f"Measured {R['started']} .. {R['finished']}; lmpdem at `{g.get('head', '?')[:12]}` "
        f"({g.get('head_subject', '')})"
        + (f", package files modified: {', '.join(x.strip() for x in g['package_dirty'])}"
           if g.get("package_dirty") else ", package files clean")
        + f"; plugin `{R['plugin']['sha256'][:12]}` built {R['plugin']['mtime']} (rebuild: "
        f"{R.get('rebuild', '?')}). {R['yade']}.",
        "",
        f"Machine: {m['cpu']}, {m['cores']} cores, **shared** with other work (load average of the "
        "minute before each run is in results.json: "
        + ", ".join(f"{c} {min(r['loadavg_1min_before'] for r in R['runs'][c]):.1f}-"
                    f"{max(r['loadavg_1min_before'] for r in R['runs'][c]):.1f}" for c in S)
        + "). Each run is a fresh process on one core (YADE `-j1`, LAMMPS one MPI rank, "
        "OMP_NUM_THREADS=1); runs of the cases are interleaved." + (f" {R['note']}" if R["note"] else ""),
        "",
        "## Problem",
        "",
        f"One bonded 3D specimen built with lmpdem's API (`build_specimen`, 30 mm compression prism, "
        f"grading d {GRADING['d_min'] * 1e3:g}/{GRADING['d50'] * 1e3:g}/{GRADING['d_max'] * 1e3:g} mm, "
        f"V_I {sp['volume_ratio']:.2f}, plates {PLATE_THICKNESS * 1e3:g} mm): **{sp['n_particles']} spheres** "
        f"({sp['n_specimen']} specimen, {sp['n_plate']} plate grains), **{sp['n_bonds']} bonds**, exported to "
        "YADE (positions, radii, bonds; YADE's cohesive links are exactly these bonds). One-phase "
        "concrete: E_c 15 GPa, nu_c 0.2, mu 30 deg, C 140 MPa, T 25 MPa, rho 2500 kg/m^3. "
        + ("Plate grains are glued to the specimen (plate bonds "
           "with K_s 0, mu 0 and strength 1e15 Pa, i.e. never breaking; plate grains are not "
           "bonded to each other, and the grains of one plate, blocked as one rigid body, do not "
           "interact: lmpdem Hold/Move rigid=True, YADE groupMask with the collider's "
           "avoidSelfInteractionMask; until 2026-12-18 both computed those 1 555 contacts, which "
           "act on nothing)." if P["plate"].get("bonded_to_specimen") else
           "Plate grains are smooth (K_s 0, mu 0) and not bonded to the specimen."),
        "",
        "Why glued plates (lmpdem always glues them): unglued, the settled packing (V_I 0.9) "
        "would leave the plate-specimen pairs as unbonded contacts with their packing overlaps (up "
        "to 0.52 mm here), i.e. about 1.45 MN of contact force on the top plate at step 0 (single "
        "contacts up to 380 x the bond tensile strength T R_min^2): the specimen was crushed in "
        "the first steps (YADE: 99 % of the bonds broken after 200 steps).",
        "",
        f"{P['steps']} steps of dt = {P['timestep']:.4g} s (lmpdem's choice, 0.2 x 2/omega_max; the "
        f"same in both codes), bottom plate grains held, top plate grains moved down at "
        f"{P['velocity_top']} m/s (total {P['velocity_top'] * P['steps'] * P['timestep'] * 1e6:.1f} um, "
        f"strain {P['velocity_top'] * P['steps'] * P['timestep'] / (SCALE * 0.1):.1e}), Cundall "
        f"damping {P['damping']} on the specimen grains, no gravity. Only the run is timed "
        "(`sim.run()`, `O.run(N, True)`), not the setup.",
        "",
        "## Results (particle-steps per second, all particles incl. plates)",
        "",
        "| case | best | median | worst | spread | intact bonds at end | top-plate force at end |",
        "|---|---|---|---|---|---|---|",
    ]
    for c, s in S.items():
        lines.append(f"| {R['cases'][c]} | {s['best'] / 1e6:.3f} M | {s['median'] / 1e6:.3f} M | "
                     f"{s['worst'] / 1e6:.3f} M | {s['spread_pct']:.0f} % | "
                     f"{s['intact_bonds']} / {sp['n_bonds']} | {s['top_plate_force_N']:.1f} N |")
    lines += ["", f"Best and spread ((best - worst)/best) of {len(next(iter(R['runs'].values())))} runs "
              "each.", ""]
    shas = sorted({h for c in S for h in S[c].get("plugin_sha256", [])})
    if len(shas) > 1 or (shas and shas[0] != R["plugin"]["sha256"]):
        lines += ["**Warning: the plugin changed during the measurement** (rebuilt by other work): "
                  "the lmpdem runs loaded " + ", ".join(f"`{h[:12]}`" for h in shas)
                  + "; see `plugin_sha256` of each run in results.json.", ""]
    if ratio:
        lines += ["| ratio (best / best) | value | median / median |", "|---|---|---|"]
        for k, v in ratio.items():
            if "(median)" in k:
                continue
            lines.append(f"| {k} | **{v:.2f}** | {ratio.get(k + ' (median)', float('nan')):.2f} |")
        lines.append("")
        for k, ok in R["goals"].items():
            lines.append(f"- goal {k}: **{'met' if ok else 'not met'}**")
        lines.append("")
    history = sorted(HERE.glob("results-*.json"))
    if history:
        lines += ["Earlier measurements (kept as bench/yade/results-*.json):", "",
                  "| measured | plugin build | YADE | plugin | bpm20 | bpm1 | plugin/YADE | plugin/bpm20 |",
                  "|---|---|---|---|---|---|---|---|"]
        for f in history:
            H = json.loads(f.read_text())
            hs, hr = H["summary"], H["ratios"]
            cell = lambda c: f"{hs[c]['best'] / 1e6:.3f} M" if c in hs else "-"
            lines.append(f"| {H['started']} | `{H['plugin']['sha256'][:12]}` {H['plugin']['mtime']} | "
                         f"{cell('yade')} | {cell('plugin')} | {cell('bpm20')} | {cell('bpm1')} | "
                         f"{hr.get('plugin/yade', float('nan')):.2f} | {hr.get('plugin/bpm20', float('nan')):.2f} |")
        lines.append("")
    lines += [
        "## Are the runs comparable?",
        "",
        "Same particles, bonds, masses, stiffnesses (K_n = E_c 2R_AR_B/(R_A+R_B), K_s = nu_c K_n), "
        "strengths, time step, loading and damping coefficient. Differences that remain:",
        "",
        "- Bonds start stress-free at their initial distance in both codes (YADE: `unp` set to the "
        "initial penetration by the benchmark script; YADE's own `setCohesionNow` would keep the "
        "initial overlaps as a prestress).",
        "- Plates are kinematic grain layers in both codes (lmpdem `fix move`, YADE `blockedDOFs` + "
        "prescribed velocity); neither is the paper's horizontally free rigid plate.",
        "- Tangential law: lmpdem rotates the shear force exactly and uses the lever arms R - delta/2 in "
        "increment and torque; YADE rotates to first order and uses `avoidGranularRatcheting` "
        "(docs/plugin.md). Cundall damping: LAMMPS `damping/cundall` uses the half-step velocity, "
        "YADE's NewtonIntegrator (`cundallDamp2nd`) the estimate v + a dt/2.",
        "- After a tension break YADE deletes the interaction (an overlapping pair comes back as a "
        "fresh frictional contact at the next collider pass); lmpdem removes the bond and the pair "
        "style takes over. A shear break keeps a sliding contact in both (YADE with its `unp`).",
        "- bpm-python uses `bond_style bpm/rotational` + `pair_style granular` (radii in size classes: "
        "exact K_n per class), and checks the criterion only every `check_every` steps.",
        "- Each code's own neighbour search (LAMMPS bins with skin 0.2 R_min, YADE "
        "InsertionSortCollider with verletDist 0.5 R_min).",
        "",
        "The intact-bond counts and top-plate forces above are the sanity check: they should agree to "
        "within a few per cent if the runs are the same mechanical problem.",
        "",
    ]
    if "plugin" in S and "yade" in S:
        fp, fy = S["plugin"]["top_plate_force_N"], S["yade"]["top_plate_force_N"]
        lines += [f"Top-plate force, plugin vs YADE: {100 * (fp - fy) / fy:+.1f} %; intact bonds "
                  f"{S['plugin']['intact_bonds']} vs {S['yade']['intact_bonds']}.", ""]
    lost = [c for c in ("bpm20", "bpm1") if c in S and "plugin" in S
            and S[c]["intact_bonds"] < S["plugin"]["intact_bonds"]]
    if lost:
        lines += [
            "**bpm-python loses bonds that the plugin and YADE keep** ("
            + ", ".join(f"{c}: {S['plugin']['intact_bonds'] - S[c]['intact_bonds']} more broken"
                        for c in lost)
            + "). In the measurement of 2026-12-13 this was a sudden blow-up in the "
            "bpm/rotational + granular run: the largest specimen-grain speed stayed below 0.3 m/s up "
            "to step 2750 and was 411 m/s at step 3000 (plugin: 0.07 m/s), followed by a break "
            "cascade from step 2929 on (diagnostic run with check_every=1: 926 breaks logged, 578 tension, 348 shear, all in the "
            "specimen). It is not a time-step instability: at dt/2 it happens at the same time "
            "(step 6000 of 6000, 671 m/s). The fastest grain is a 0.52 mm sphere (atom id 3295) next "
            "to the bottom plate, bonded with large overlaps (0.2-0.4 R) to larger spheres and to a "
            "plate grain. Before the blow-up the bpm-python force is also about 3 % lower (step 200: "
            "270.5 N, plugin 278.3 N, YADE 279.8 N). Its speed figures include the last part.",
            ""]
    return "\n".join(lines)


if __name__ == "__main__":
    main()
