"""The paper's 3D compression case run once (issue 12, Fig. 9A): the 10 cm cube of
inputs/compression_3d.toml (d 1/2/12 mm, V_I 90 %) on both cores (`mpiexec -n 2 lmpdem run`), at
1 /s: the fastest rate at which the speed-against-error study kept E and the peak of the paper's
2D compression case within 2 % of converged (bench/report.md, run cL_rate1.0).  Beside it, as in
the paper's Fig. 9A, the 2D case at its grain counts at the same rate.

A results file that is already complete is read, not rerun, and an interrupted one resumed
from its checkpoint (the package's study sweep, bench/tasks.py); with --read an existing one is
read as it is (a run that was ended by a signal once past its peak).  Writes
bench/results/paper_3d.json (the numbers, commands, wall times), docs/figures/paper_3d_compression.png
and the goal paper_3d_compression_hours.

    LMPDEM_CACHE=out/cache .venv/bin/python -m bench.paper_3d [--read]
"""
from __future__ import annotations

import argparse
import json
import time
from pathlib import Path

from lmpdem.studies.definitions import LAYER
from lmpdem.studies.metrics import curves, run_metrics

from . import goals, tasks
from .provenance import write_result

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent
OUT = ROOT / "out" / "cube3d"
RATE = "loading.strain_rate=1"
CASES = {
    # ended at 0.3 % strain, past the peak (about 0.19 %), instead of the scene's 0.4 %
    "3d": tasks.task(OUT / "compression_3d_rate1.h5", "compression_3d.toml", (RATE, "loading.final_strain=0.003"),
                     "compression", ranks=2),
    "2d": tasks.task(OUT / "compression_2dL_rate1.h5", "compression_2d.toml", (RATE, *LAYER), "compression"),
}
PAPER = {"spheres": 291577, "coordination": 11.0, "days": 30}
PAST = 0.9    # "past its peak": the last stress of the run at most this fraction of the peak


def run(task, read: bool) -> float | None:
    """Run ``task`` unless its results file is complete (or exists, with ``read``); the process's
    wall time [s] of a whole run (None: read or resumed)."""
    before = task.state()
    if before == "complete" or (read and before != "missing"):
        return None
    t = time.perf_counter()
    if tasks.run([task], task.ranks)[task] != "complete":
        raise SystemExit(f"{task.path.relative_to(ROOT)} did not complete: {task.error()}")
    return time.perf_counter() - t if before != "resumable" else None


def figure(curve_of: dict, path: Path) -> None:
    """Stress-strain curves (label -> ``metrics.curves`` of a run) on one axes."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(5.2, 3.6))
    for label, c in curve_of.items():
        ax.plot(c["strain"], c["stress"], label=label)
    ax.set_xlabel("vertical strain [%]")
    ax.set_ylabel("vertical stress [MPa]")
    ax.set_title("uniaxial compression, d 1/2/12 mm, V_I 90 %, 1 /s")
    ax.legend(fontsize=8)
    fig.tight_layout()
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=120)
    plt.close(fig)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--read", action="store_true", help="record the existing results files as they are")
    a = ap.parse_args()
    data = {"cases": {}, "paper": PAPER}
    curve_of = {}
    for name, task in CASES.items():
        wall = run(task, a.read)
        m = run_metrics(task.path)
        c = curve_of[name] = curves(task.path)
        data["cases"][name] = {"command": tasks.command(task), "process_wall_s": wall,
                               "final_strain": float(c["strain"][-1] / 100),
                               "final_over_peak": float(c["stress"][-1] / c["stress"].max()), **m}
    pack = json.loads((HERE / "results" / "pack_cube_10cm.json").read_text())
    d3 = data["cases"]["3d"]
    d3.update(pack_wall_s=pack["wall_s"], pack_cpu_s=pack["cpu_s"], coordination_packing=pack["coordination"])
    figure({f"3D, 10 cm cube ({d3['n_particles']} spheres)": curve_of["3d"],
            f"2D, the paper's counts ({data['cases']['2d']['n_particles']} grains)": curve_of["2d"]},
           ROOT / "docs" / "figures" / "paper_3d_compression.png")
    write_result("paper_3d", data)
    whole = d3["process_wall_s"] is not None
    hours = (d3["process_wall_s"] if whole else d3["wall_time_s"]) / 3600.0
    past = d3["final_over_peak"] <= PAST
    goals.record("paper_3d_compression_hours", hours, "h", "< 3", hours < 3 and past,
                 "LMPDEM_CACHE=out/cache " + d3["command"],
                 f"the paper's 3D compression cube at 1 /s on 2 MPI ranks, {d3['n_particles']} spheres "
                 f"(paper {PAPER['spheres']}), packing cached (its build: {pack['wall_s'] / 3600:.2f} h, "
                 f"bench/results/pack_cube_10cm.json); status {d3['status']} at {d3['final_strain'] * 100:.3f} % strain, the "
                 f"stress there {d3['final_over_peak']:.2f} x the peak ({'past' if past else 'not past'} its peak: "
                 f"at most {PAST:g}); "
                 + ("whole process" if whole else "the run's own wall time (the results file was read or resumed, "
                    "not run whole: start-up not counted)"))
    print(json.dumps({k: {kk: v[kk] for kk in ("young_modulus", "peak_stress", "strain_at_peak", "ductility",
                                              "wall_time_s", "status")} for k, v in data["cases"].items()}, indent=1))


if __name__ == "__main__":
    main()
