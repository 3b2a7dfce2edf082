"""lmpdem against YADE 2023.02a through failure: the speed benchmark's 3D specimen (bench/yade/
run_bench.py: 30 mm prism, grading 1/2/8 mm, V_I 0.9, glued 2 mm plates) compressed by held
plates until well past its peak, top-plate force recorded every RECORD steps in both codes.

Cases (each in its own process, one core):
    yade     YADE's CohFrictMat law (bench/yade/yade_case.py): a tension-broken pair whose spheres
             still overlap becomes, at the next step, an ordinary contact from R_A + R_B
    end      lmpdem, model.tension_break = "end": the same rule (YADE's, literally)
    contact  lmpdem default, tension_break = "contact": the pair stays a contact from r0
With --shrink every radius is scaled by 0.999 x the smallest r0 / (R_A + R_B) of the bonds, so
that no bonded pair overlaps (bonds keep their r0 across a gap): then the two tension rules are
the same law, and YADE and lmpdem should agree through failure.
Writes bench/yade/failure[_shrunk].json and docs/figures/yade_failure[_shrunk].png.  Run:
    .venv/bin/python -m bench.yade.failure [--steps 110000] [--velocity 0.02] [--cases yade,end,contact]
    .venv/bin/python -m bench.yade.failure --shrink --cases yade,contact
"""
from __future__ import annotations

import argparse
import json
import sys
import tempfile
import time
from pathlib import Path

from .. import compact_json
from . import run_bench   # specimen, export, one-core environment

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent.parent

RECORD = 500


def bench_scene(shrink: bool):
    """The benchmark specimen; shrunk: radii scaled so that no bonded pair overlaps."""
    import dataclasses

    import numpy as np

    sc = run_bench.specimen().scene
    if not shrink:
        return sc, 1.0
    a, b = sc.bonds[:, 0], sc.bonds[:, 1]
    r0 = np.linalg.norm(sc.positions[a] - sc.positions[b], axis=1)
    s = 0.999 * float(np.min(r0 / (sc.radii[a] + sc.radii[b])))
    return dataclasses.replace(sc, radii=sc.radii * s, interactions=sc.interactions), s


def run_lmpdem(tension_break: str, out: Path) -> None:
    import numpy as np

    from lmpdem import Hold, Numerics, Move, Simulation, Stage

    P = json.loads((run_bench.OUT / "failure_params.json").read_text())
    scene = bench_scene(P.get("shrink", 1.0) != 1.0)[0]
    model = Numerics(damping=P["damping"], timestep=P["timestep"], tension_break=tension_break)
    stages = [Stage(P["steps"], {"hold": Hold("plate_bottom"),
                                 "push": Move("plate_top", (0.0, 0.0, -P["velocity_top"]))})]
    top = scene.indices("plate_top")
    series = []

    def record(sim):
        f = sim.engine.atoms("f")
        series.append((sim.step, float(np.sum(f[top, 2])), sim.bond_state().intact))
        return False

    with tempfile.TemporaryDirectory(prefix="lmpdem-failure-") as wd:
        sim = Simulation.of(scene, model, stages, workdir=wd)
        sim.observe(record, every=P["record_every"])
        t0 = time.perf_counter()
        sim.run()
        wall = time.perf_counter() - t0
        events = sim.break_events()
        sim.close()
    out.write_text(json.dumps({
        "code": "lmpdem", "tension_break": tension_break, "wall_s": wall,
        "n_particles": int(scene.n_particles), "n_bonds": int(scene.n_bonds),
        "breaks_by_mode": {m: sum(1 for e in events if e.mode == m) for m in ("tension", "shear")},
        "series": series}, indent=1))


def run_case(case: str, reuse: bool = False) -> dict:
    out = run_bench.OUT / f"failure_{case}.json"
    if reuse and out.exists():
        return json.loads(out.read_text())
    return run_bench.run_process(case, out, run_bench.OUT / "failure_params.json", __spec__.name)


def curve(res: dict, P: dict) -> dict:
    import numpy as np

    s = np.array([row for row in res["series"] if row[0] > 0], dtype=float)   # YADE has no step 0
    disp = s[:, 0] * P["timestep"] * P["velocity_top"]
    force = s[:, 1]
    i = int(np.argmax(force))
    return {"step": s[:, 0], "displacement_m": disp, "force_N": force, "intact": s[:, 2],
            "peak_force_N": float(force[i]), "displacement_at_peak_m": float(disp[i]),
            "first_break_step": int(s[np.argmax(s[:, 2] < s[0, 2]), 0]) if np.any(s[:, 2] < s[0, 2]) else None}


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--steps", type=int, default=110000)
    ap.add_argument("--velocity", type=float, default=0.02, help="top plate speed [m/s]")
    ap.add_argument("--cases", default="yade,end,contact")
    ap.add_argument("--shrink", action="store_true", help="no bonded overlaps (see above)")
    ap.add_argument("--reuse", action="store_true",
                    help="take a case's result from a previous run of the same setting (bench/yade/out)")
    ap.add_argument("--one", help=argparse.SUPPRESS)
    ap.add_argument("--out", help=argparse.SUPPRESS)
    a = ap.parse_args(argv)
    if a.one:
        return run_lmpdem({"end": "end", "contact": "contact"}[a.one], Path(a.out))

    import numpy as np

    from lmpdem.model.timestep import network_limit
    from lmpdem.model.timestep import DEFAULT_SAFETY, choose_timestep

    P = run_bench.export(a.steps)
    sc, s = bench_scene(a.shrink)
    if a.shrink:   # the exported specimen with the shrunk radii, and its own time step
        spec = dict(np.load(run_bench.OUT / "specimen.npz"))
        spec["radii"] = sc.radii
        np.savez(run_bench.OUT / "specimen.npz", **spec)
        P["timestep"] = float(choose_timestep(network_limit(sc), None, DEFAULT_SAFETY))
        P["detection_factor"] = 1.0 / s + 0.01
    P.update(velocity_top=a.velocity, record_every=RECORD, shrink=s)
    (run_bench.OUT / "failure_params.json").write_text(json.dumps(P, indent=1))
    suffix = "_shrunk" if a.shrink else ""
    results, figure = HERE / f"failure{suffix}.json", ROOT / "docs" / "figures" / f"yade_failure{suffix}.png"
    cases = [c for c in a.cases.split(",") if c]
    res = {}
    for c in cases:
        print("running", c, flush=True)
        res[c] = run_case(c, a.reuse)
        print(f"  {c}: {res[c]['wall_s']:.0f} s", flush=True)
    curves = {c: curve(r, P) for c, r in res.items()}
    out = {"command": ".venv/bin/python -m bench.yade.failure " + " ".join(argv or sys.argv[1:]),
           "params": {k: P[k] for k in ("steps", "timestep", "damping", "velocity_top", "record_every",
                                        "shrink")},
           "specimen": P["specimen"], "yade": run_bench.yade_version(), "cases": {}}
    for c, cv in curves.items():
        out["cases"][c] = {k: v for k, v in cv.items() if not isinstance(v, np.ndarray)}
        out["cases"][c]["wall_s"] = res[c]["wall_s"]
        out["cases"][c]["intact_bonds_end"] = int(cv["intact"][-1])
        out["cases"][c]["series"] = res[c]["series"]
    if "yade" in curves:
        y = curves["yade"]
        for c, cv in curves.items():
            if c == "yade":
                continue
            common, iy, ic = np.intersect1d(y["step"], cv["step"], return_indices=True)
            first = y["first_break_step"] or P["steps"]
            pre = common < first
            rel = np.abs(cv["force_N"][ic] - y["force_N"][iy]) / np.maximum(np.abs(y["force_N"][iy]), 1e-30)
            out["cases"][c]["vs_yade"] = {
                "max_rel_force_difference_before_first_yade_break": float(rel[pre].max()) if pre.any() else None,
                "peak_force_ratio": cv["peak_force_N"] / y["peak_force_N"],
                "displacement_at_peak_ratio": cv["displacement_at_peak_m"] / y["displacement_at_peak_m"]}
    results.write_text(compact_json.dumps(out))

    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(6, 4.2))
    labels = {"yade": "YADE 2023.02a CohFrictMat", "end": 'lmpdem, tension_break="end" (YADE rule)',
              "contact": 'lmpdem default, tension_break="contact"'}
    for c, cv in curves.items():
        ax.plot(cv["displacement_m"] * 1e6, cv["force_N"] / 1e3, lw=1.2, label=labels[c])
    ax.set_xlabel("top plate displacement [um]")
    ax.set_ylabel("top plate force [kN]")
    ax.legend(fontsize=7)
    ax.grid(alpha=0.3)
    fig.tight_layout()
    figure.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(figure, dpi=100)
    print(json.dumps({c: {k: v for k, v in d.items() if k != "series"} for c, d in out["cases"].items()}, indent=1))


if __name__ == "__main__":
    main()
