"""The benchmark suite in one command: speed against error, overhead over plain `lmp`, YADE side
by side, 1 against 2 MPI ranks, the 3D scaling series, the paper's 3D case, the goals (issues 11, 12); writes bench/results/*.json and
bench/report.md with its figures.

    .venv/bin/python -m bench.run [--quick] [--parts speed_error,overhead,yade,ranks,scaling,paper_3d,goals] [--jobs 2]
    .venv/bin/python -m bench.run --report-only        # bench/report.md from bench/results/

--quick: a few minutes (four speed-against-error runs, two overhead variants once, a short YADE
run; no ranks, scaling, 3D case or goals), into bench/results/quick/ (report: bench/results/quick/report.md).  Parts run one after the other; the timed comparisons inside each part are
interleaved with repeats (overhead, YADE); the goals rerun their command alone, three times.
"""
from __future__ import annotations

import argparse
import dataclasses
import json
import statistics
import subprocess
import sys
import time
from pathlib import Path

from . import goals, speed_error
from .bench_env import ENV
from .provenance import write_result

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent
PY = str(ROOT / ".venv" / "bin" / "python")
RESULTS = HERE / "results"

PARTS = ("speed_error", "overhead", "yade", "ranks", "scaling", "paper_3d", "goals")
# not in --quick: 3D packings of 34 000-125 000 spheres, the paper's 3D case, timings of the full runs
FULL_ONLY = ("ranks", "scaling", "paper_3d", "goals")
#: goal -> (paper-count case of speed_error, wall-time goal [s], what it is)
GOALS = {"compression_2d_paper_counts": ("cL", 60.0, "the paper's 2D compression case at its counts (3 996 grains)"),
         "tension_2d_paper_counts": ("tL", 30.0, "the paper's 2D tension case at its counts (4 894 grains)")}
ACCURACY = 0.02     # E and peak within 2 % of the reference, or within the scatter where larger
BALANCE = 1e-3      # and an energy balance that closes to this fraction of the work (a trustworthy run)


def sh(module: str, *args: str) -> None:
    """Run the part ``module`` of the suite (bench.MODULE) with ``args``, from the root."""
    cmd = [PY, "-m", f"bench.{module}", *args]
    print("$", " ".join(cmd), flush=True)
    subprocess.run(cmd, cwd=ROOT, check=True)


def results_dir(quick: bool) -> Path:
    return RESULTS / "quick" if quick else RESULTS


def part_speed_error(quick: bool, jobs: int) -> None:
    sh("speed_error", "--run", "--jobs", str(jobs), "--results", str(results_dir(quick)), *(["--quick"] if quick else []))


def part_overhead(quick: bool, jobs: int) -> None:
    sh("overhead", "--results", str(results_dir(quick)), *(["--quick"] if quick else ["--repeats", "3"]))


def part_yade(quick: bool, jobs: int) -> None:
    full = results_dir(quick) / "yade_full.json"
    sh("yade.run_bench", "--no-md", "--cases", "yade,plugin", "--results", str(full.relative_to(ROOT)),
       "--repeats", "1" if quick else "3", "--steps", "1000" if quick else "3000")
    d = json.loads(full.read_text())
    full.unlink()
    keep = {k: d[k] for k in ("started", "command", "machine", "git", "yade", "params", "summary", "ratios")}
    write_result("yade", keep, results_dir(quick))
    if not quick:
        yade_goal(keep)


def yade_goal(d: dict) -> None:
    """Goal single_core_vs_yade (issue 12) from the side-by-side comparison's medians."""
    ratio = d["ratios"]["plugin/yade (median)"]
    s = d["summary"]
    goals.record("single_core_vs_yade", ratio, "x", ">= 8", ratio >= 8, d["command"],
                 f"particle-steps/s of the plugin law against YADE 2023.02a on the same packing and law, one core "
                 f"each, side by side (medians {s['plugin']['median'] / 1e6:.2f} M and {s['yade']['median'] / 1e6:.2f} M, "
                 f"{s['plugin']['intact_bonds']} bonds); what limits it: bench/plugin_speed.md")


def part_ranks(quick: bool, jobs: int) -> None:
    sh("ranks", "--steps", "2000", "--repeats", "4")


def part_scaling(quick: bool, jobs: int) -> None:
    sh("scaling")


def part_paper_3d(quick: bool, jobs: int) -> None:
    sh("paper_3d")


def tolerance(scatter: dict, q: str) -> float:
    """What an error of quantity ``q`` is judged against: 2 %, or the measured scatter where larger."""
    vals = [v for v in (scatter.get("reference", {}).get(q), scatter.get("base", {}).get(q))
            if v is not None and v == v]
    return max([ACCURACY] + vals)


def candidate(se: dict, case: str) -> tuple[str, dict] | None:
    """The fastest run of ``case`` whose E and peak errors are within tolerance and whose energy
    balance closes (not a reference run)."""
    sc = se["scatter"].get(case, {})
    ok = [(r["wall_s"], n, r) for n, r in se["runs"].items() if r["case"] == case and "error" in r
          and r.get("kind") != "reference" and r.get("balance_error", 1.0) <= BALANCE
          and all(abs(r["error"][q]) <= tolerance(sc, q) for q in ("E", "peak"))]
    return (min(ok)[1], min(ok)[2]) if ok else None


def part_goals(quick: bool, jobs: int, repeats: int = 3) -> None:
    """Each goal's best candidate, rerun alone ``repeats`` times: the median wall time counts."""
    se = json.loads((RESULTS / "speed_error.json").read_text())
    for name, (case, limit, what) in GOALS.items():
        found = candidate(se, case)
        if found is None:
            goals.record(name, float("nan"), "s", f"< {limit:g}", False, "",
                         f"{what}: no run within {ACCURACY:.0%} (or the scatter) of the reference")
            continue
        run_name, row = found
        task = speed_error.task(run_name, speed_error._runs(False)[run_name])
        cmd = dataclasses.replace(task, path=ROOT / "out" / "goals" / f"{run_name}.h5").argv()
        walls = []
        for _ in range(repeats):
            t0 = time.perf_counter()
            subprocess.run(cmd, cwd=ROOT, check=True, capture_output=True, env=ENV)
            walls.append(time.perf_counter() - t0)
        wall = statistics.median(walls)
        err = row["error"]
        tol = {q: tolerance(se["scatter"].get(case, {}), q) for q in ("E", "peak")}
        goals.record(name, wall, "s", f"< {limit:g}", wall < limit, row["command"],
                     f"{what}: run {run_name}, whole process with the packing from the cache (median of {repeats}, "
                     f"alone on the machine); errors E {err['E'] * 100:+.1f} %, peak {err['peak'] * 100:+.1f} % "
                     f"against {case}_ref, within the tolerance E {tol['E'] * 100:.1f} %, peak {tol['peak'] * 100:.1f} % "
                     f"({ACCURACY:.0%} or the measured scatter where larger)",
                     walls_s=walls, run=run_name, errors=err, tolerance=tol)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true")
    ap.add_argument("--parts", default=",".join(PARTS))
    ap.add_argument("--jobs", type=int, default=2, help="speed-against-error runs at a time")
    ap.add_argument("--report-only", action="store_true")
    a = ap.parse_args(argv)
    results_dir(a.quick).mkdir(parents=True, exist_ok=True)
    if not a.report_only:
        for part in a.parts.split(","):
            if part not in PARTS:
                ap.error(f"--parts: {part!r} is not one of {', '.join(PARTS)}")
            if part in FULL_ONLY and a.quick:
                continue
            globals()[f"part_{part}"](a.quick, a.jobs)
    sh("report", "--results", str(results_dir(a.quick)))
    return 0


if __name__ == "__main__":
    sys.exit(main())
