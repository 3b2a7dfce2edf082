"""lmpdem against YADE 2023.02a through failure: the benchmarks' 3D specimen (bench/yade/
problem.py: 30 mm prism, grading 1/2/8 mm, V_I 0.9, glued 2 mm plates of grains, driven axially
and free across) compressed until well past its peak, top-plate force recorded every RECORD
steps in both codes.

Cases (each in its own process, one core):
    yade     the package's YADE script of the test (``write_yade``, ``lmpdem export-yade``): a
             tension-broken pair whose spheres still overlap becomes, at the next step, an
             ordinary contact from R_A + R_B
    end      lmpdem, model.tension_break = "end": the same rule (YADE's, literally)
    contact  lmpdem default, tension_break = "contact": the pair stays a contact from r0
With --shrink every radius is scaled by 0.999 x the smallest r0 / (R_A + R_B) of the bonds, so
that no bonded pair overlaps (bonds keep their r0 across a gap): then the two tension rules are
the same law, and YADE and lmpdem should agree through failure.
Writes bench/yade/failure[_shrunk].json (or --results) and docs/figures/yade_failure[_shrunk].png
(or --figure).  Run:
    .venv/bin/python -m bench.yade.failure [--steps 110000] [--velocity 0.02] [--cases yade,end,contact]
    .venv/bin/python -m bench.yade.failure --shrink --cases yade,contact
"""
from __future__ import annotations

import argparse
import dataclasses
import json
import sys
import tempfile
import time
from pathlib import Path

from .. import compact_json
from . import problem
from .run_bench import yade_version

HERE = problem.HERE
ROOT = problem.ROOT
OUT = problem.OUT
PARAMS = OUT / "failure_params.json"

RECORD = 500
END_CONTACT_SLOTS = 96   # tension_break "end": the cascade packs grains together (run_lmpdem)
LABELS = {"yade": "YADE 2023.02a CohFrictMat", "end": 'lmpdem, tension_break="end" (YADE rule)',
          "contact": 'lmpdem default, tension_break="contact"'}


def run_lmpdem(tension_break: str, out: Path) -> None:
    """lmpdem's side (in its own process) with ``tension_break``: the series every RECORD steps."""
    P = json.loads(PARAMS.read_text())
    test = problem.uniaxial_test(P["velocity_top"], problem.specimen(P["shrink"] != 1.0)[0])
    series = []

    def record(sim):
        series.append((sim.step, problem.top_force(test, sim), sim.bond_state().intact))
        return False

    with tempfile.TemporaryDirectory(prefix="lmpdem-failure-") as wd:
        # YADE's rule throws the broken overlapping pairs apart: a grain meets more unbonded
        # neighbours than the packing's default history slots (24) hold
        slots = END_CONTACT_SLOTS if tension_break == "end" else test.model.contact_slots
        sim = problem.simulation(test, P["steps"], wd, dataclasses.replace(test.model, tension_break=tension_break,
                                                                            contact_slots=slots))
        sim.observe(record, every=P["record_every"])
        t0 = time.perf_counter()
        sim.run()
        wall = time.perf_counter() - t0
        events = sim.break_events()
        sim.close()
    out.write_text(json.dumps({
        "code": "lmpdem", "tension_break": tension_break, "wall_s": wall,
        "n_particles": int(test.scene.n_particles), "n_bonds": int(test.scene.n_bonds),
        "breaks_by_mode": {m: sum(1 for e in events if e.mode == m) for m in ("tension", "shear")},
        "series": series}, indent=1))


def run_case(case: str, test, script: Path, P: dict, reuse: bool) -> dict:
    """One case's result (``reuse``: a previous run's of the same setting, in bench/yade/out)."""
    stem = "failure_shrunk" if P["shrink"] != 1.0 else "failure"   # --reuse must not take the other's
    if case == "yade":
        out = OUT / f"{stem}_yade.csv"
        if reuse and out.exists():
            return problem.yade_result(test, out)
        return problem.run_yade(test, script, out, P["steps"], P["record_every"])
    out = OUT / f"{stem}_{case}.json"
    if not (reuse and out.exists()):
        problem.one_core([sys.executable, "-m", __spec__.name, "--one", case, "--out", str(out)], out)
    return json.loads(out.read_text())


def curve(res: dict, P: dict) -> dict:
    import numpy as np

    s = np.array([row for row in res["series"] if row[0] > 0], dtype=float)   # lmpdem's start at RECORD
    disp = s[:, 0] * P["timestep"] * P["velocity_top"]
    force = s[:, 1]
    i = int(np.argmax(force))
    return {"step": s[:, 0], "displacement_m": disp, "force_N": force, "intact": s[:, 2],
            "peak_force_N": float(force[i]), "displacement_at_peak_m": float(disp[i]),
            "first_break_step": int(s[np.argmax(s[:, 2] < s[0, 2]), 0]) if np.any(s[:, 2] < s[0, 2]) else None}


def against_yade(y: dict, cv: dict, steps: int) -> dict:
    """A case's curve ``cv`` against YADE's ``y``: force before YADE's first break, the peak."""
    import numpy as np

    common, iy, ic = np.intersect1d(y["step"], cv["step"], return_indices=True)
    pre = common < (y["first_break_step"] or steps)
    rel = np.abs(cv["force_N"][ic] - y["force_N"][iy]) / np.maximum(np.abs(y["force_N"][iy]), 1e-30)
    return {"max_rel_force_difference_before_first_yade_break": float(rel[pre].max()) if pre.any() else None,
            "peak_force_ratio": cv["peak_force_N"] / y["peak_force_N"],
            "displacement_at_peak_ratio": cv["displacement_at_peak_m"] / y["displacement_at_peak_m"]}


def summary(res: dict, P: dict, command: str) -> tuple[dict, dict]:
    """The results file's content, and each case's curve."""
    import numpy as np

    curves = {c: curve(r, P) for c, r in res.items()}
    out = {"command": command,
           "params": {k: P[k] for k in ("steps", "timestep", "damping", "velocity_top", "record_every", "shrink")},
           "plates": P["plates"], "specimen": P["specimen"], "yade": yade_version(), "cases": {}}
    for c, cv in curves.items():
        out["cases"][c] = {k: v for k, v in cv.items() if not isinstance(v, np.ndarray)}
        out["cases"][c].update(wall_s=res[c]["wall_s"], intact_bonds_end=int(cv["intact"][-1]),
                               series=res[c]["series"])
        if "yade" in curves and c != "yade":
            out["cases"][c]["vs_yade"] = against_yade(curves["yade"], cv, P["steps"])
    return out, curves


def plot(curves: dict, figure: Path) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(6, 4.2))
    for c, cv in curves.items():
        ax.plot(cv["displacement_m"] * 1e6, cv["force_N"] / 1e3, lw=1.2, label=LABELS[c])
    ax.set_xlabel("top plate displacement [um]")
    ax.set_ylabel("top plate force [kN]")
    ax.legend(fontsize=7)
    ax.grid(alpha=0.3)
    fig.tight_layout()
    figure.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(figure, dpi=100)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--steps", type=int, default=110000)
    ap.add_argument("--velocity", type=float, default=0.02, help="top plate speed [m/s]")
    ap.add_argument("--cases", default="yade,end,contact")
    ap.add_argument("--shrink", action="store_true", help="no bonded overlaps (see above)")
    ap.add_argument("--reuse", action="store_true",
                    help="take a case's result from a previous run of the same setting (bench/yade/out)")
    ap.add_argument("--results", help="where the results go (default: bench/yade/failure[_shrunk].json)")
    ap.add_argument("--figure", help="where the figure goes (default: docs/figures/yade_failure[_shrunk].png)")
    ap.add_argument("--one", help=argparse.SUPPRESS)
    ap.add_argument("--out", help=argparse.SUPPRESS)
    a = ap.parse_args(argv)
    if a.one:
        return run_lmpdem({"end": "end", "contact": "contact"}[a.one], Path(a.out))
    sp, shrink = problem.specimen(a.shrink)
    test = problem.uniaxial_test(a.velocity, sp)
    P = {**problem.params(test, a.steps, shrink), "record_every": RECORD}
    OUT.mkdir(parents=True, exist_ok=True)
    PARAMS.write_text(json.dumps(P, indent=1))
    suffix = "_shrunk" if a.shrink else ""
    script = problem.export(test, f"failure{suffix}_yade")
    res = {}
    for c in [c for c in a.cases.split(",") if c]:
        print("running", c, flush=True)
        res[c] = run_case(c, test, script, P, a.reuse)
        print(f"  {c}: {res[c]['wall_s']:.0f} s", flush=True)
    out, curves = summary(res, P, ".venv/bin/python -m bench.yade.failure " + " ".join(argv or sys.argv[1:]))
    Path(a.results or HERE / f"failure{suffix}.json").write_text(compact_json.dumps(out))
    plot(curves, Path(a.figure or ROOT / "docs" / "figures" / f"yade_failure{suffix}.png"))
    print(json.dumps({c: {k: v for k, v in d.items() if k != "series"} for c, d in out["cases"].items()}, indent=1))


if __name__ == "__main__":
    main()
