"""bench/report.md and bench/figures/*.png from bench/results/*.json (written by bench/run.py);
with --results DIR (the quick suite: bench/results/quick), DIR/report.md and DIR/figures/.

    .venv/bin/python -m bench.report [--results DIR]
"""
from __future__ import annotations

import argparse
import json
from pathlib import Path

from .report_speed_error import adaptive_section, pareto_figure, speed_error_section

HERE = Path(__file__).resolve().parent
RESULTS = HERE / "results"
FIGS = HERE / "figures"

def load(results: Path, name: str) -> dict | None:
    p = results / f"{name}.json"
    return json.loads(p.read_text()) if p.exists() else None


def goals_section(g: dict) -> list[str]:
    out = ["## Goals", "", "From `bench/results/goals.json` (each with the command that reproduces it).", "",
           "| goal | measured | target | reached | note | command |", "|---|---|---|---|---|---|"]
    for name, r in g.items():
        val = "-" if r["value"] is None or r["value"] != r["value"] else f"{r['value']:.3g} {r['unit']}"
        out.append(f"| {name} | {val} | {r['goal']} {r['unit']} | {'yes' if r['reached'] else '**no**'} | "
                   f"{r['note']} | `{r['command']}` |")
    return out + [""]


def overhead_section(o: dict) -> list[str]:
    out = ["## Overhead of lmpdem over plain `lmp` on the same deck", "",
           f"Case: `{o['case']['scene']}` with {', '.join(o['case']['overrides'])}; paired runs, "
           f"interleaved; load average at the end {', '.join(f'{x:.1f}' for x in o['load_average'])}.", "",
           "| variant | what it switches on | lmp [s] | lmpdem [s] | overhead, process | overhead, run alone | "
           "range (process) | pairs | measured at |",
           "|---|---|---|---|---|---|---|---|---|"]
    for v, r in o["variants"].items():
        lo, hi = r["overhead_process_s_range"]
        at = r.get("provenance", o.get("provenance", {}))
        out.append(f"| {v} | {r['feature']} | {r['lmp_process_s']:.1f} | {r['lmpdem_process_s']:.1f} | "
                   f"{r['overhead_process_s'] * 100:+.1f} % | {r['overhead_run_s'] * 100:+.1f} % | "
                   f"{lo * 100:+.1f} … {hi * 100:+.1f} % | {r['repeats']} | `{_short(at.get('commit', '?'))}` "
                   f"{at.get('date', '')[:10]} |")
    return out + [""]


def _short(commit: str) -> str:
    """A commit as the tables print it: 7 digits, and +changes where the code had uncommitted ones."""
    return commit[:7] + ("+changes" if commit.endswith("+changes") else "")


def run_phases_section(p: dict) -> list[str]:
    from .run_phases import PHASES

    out = ["## Where the time of one `lmpdem run` goes", "",
           "The default variant above, timed in phases (`python -m bench.run_phases --label NAME`, median of "
           "its repeats; `lammps_runs` is the LAMMPS loop that `lmp` runs too).", "",
           "| measurement | " + " | ".join(f"{k} [s]" for k in PHASES) + " | total [s] | scipy imported | commit |",
           "|---" * (len(PHASES) + 4) + "|"]
    for label, r in p.items():
        if label == "provenance":
            continue
        out.append(f"| {label} | " + " | ".join(f"{r[k]:.3f}" for k in PHASES) + f" | {r['total']:.2f} | "
                   f"{'yes' if r['scipy_imported'] else 'no'} | `{_short(r['provenance']['commit'])}` |")
    return out + [""]


def yade_section(y: dict) -> list[str]:
    p = y["params"]["specimen"]
    out = ["## lmpdem and YADE 2023.02a side by side", "",
           f"`{y['command']}`: {p['n_particles']} spheres, {p['n_bonds']} bonds, {y['params']['steps']} steps, "
           "one core each, interleaved.", "", "| code | particle-steps/s (median) | best | worst |", "|---|---|---|---|"]
    for case, s in y["summary"].items():
        out.append(f"| {case} | {s['median'] / 1e6:.2f} M | {s['best'] / 1e6:.2f} M | {s['worst'] / 1e6:.2f} M |")
    r = y["ratios"]
    out += ["", f"plugin / YADE: {r.get('plugin/yade (median)', float('nan')):.2f} (medians), "
            f"{r.get('plugin/yade', float('nan')):.2f} (best).", ""]
    return out


def knobs_section(validation: dict | None) -> list[str]:
    """The knobs that are not a row of the speed-against-error tables, and why."""
    out = ["## Knobs without their own row, and knobs that change the model", "",
           "* **Plates** (`plates_rigid`, `plates_wall`) and **d_min** (`dmin0.5`) rows are changes of",
           "  the model (boundary, grading: 4 x the grains), not approximations of the reference: their",
           "  \"errors\" measure how much the result depends on them (docs/validation.md), and their wall",
           "  times what they cost.",
           "* **Density scaling** is a change of rate, exactly: the law has no rate term and Cundall",
           "  damping no time scale, so scaling every mass by s^2 with the time step scaled by s",
           "  gives the same trajectory in units of strain as the rate divided by s (bit for bit:",
           "  `tests/run/test_density_scaling.py`).  Its error is the rate's error in the tables above.",
           "* **2D against 3D** is a change of model, not an approximation of the 2D reference: the",
           "  3D cube's curves differ in kind (docs/validation.md).  Its cost per curve, measured in",
           "  bench/validation.json:"]
    if validation:
        runs = validation["runs"]
        for n in ("compression_2dL_grains_r1e-1", "compression_3d_grains_r1e-1", "tension_2dL_grains_r1e-2",
                  "tension_3d_grains_r1e-1"):
            if n in runs:
                r = runs[n]
                out.append(f"  * {n}: {r['n_particles']} grains, {r['steps']} steps, {r['wall_time_s']:.0f} s "
                           f"({r['particle_steps_per_s'] / 1e6:.2f} M particle-steps/s)")
    return out + [""]


def _ranks_table(r: dict) -> list[str]:
    """The variants of a bench/ranks.py result as table rows."""
    out = ["| variant | loop time [s] (median) | speed-up | efficiency | runs | Bond / Modify / Comm / Pair [s] "
           "| particle-steps/s |", "|---|---|---|---|---|---|---|"]
    for v, row in r["variants"].items():
        runs = f"{min(row['efficiency_paired']) * 100:.0f}-{max(row['efficiency_paired']) * 100:.0f} %"
        if "sections_median_s" not in row:     # the two 1-rank runs at once
            out.append(f"| {v} (the slower one) | {row['median_s']:.2f} | | {row['efficiency'] * 100:.1f} % "
                       f"(this machine's bound) | {runs} | | |")
            continue
        sec = row["sections_median_s"]
        out.append(f"| {v} | {row['median_s']:.2f} | {row['speedup']:.2f} | {row['efficiency'] * 100:.1f} % | {runs} | "
                   f"{sec['Bond']:.2f} / {sec['Modify']:.2f} / {sec['Comm']:.2f} / {sec['Pair']:.2f} | "
                   f"{row['particle_steps_per_s'] / 1e6:.2f} M |")
    return out


def throughput_section(results: Path) -> list[str]:
    """MPI ranks on a 34 000-sphere 3D specimen (bench/ranks.py) and packing at scale
    (bench/pack_one.py): issue 12."""
    out = ["## Throughput and scale", ""]
    r = load(results, "ranks")
    if r:
        c = r["case"]
        out += [f"`python -m bench.ranks`: `{c['scene']}` with {', '.join(c['overrides'])}: {c['atoms']} spheres, "
                f"{c['steps']} steps, the exported deck under `mpiexec -n N lmp`, loop time, the variants one "
                f"after the other, {len(r['variants']['2 ranks']['loop_s'])} rounds, a 1-rank run between any "
                f"two (load average at the end {', '.join(f'{x:.1f}' for x in r['load_average'])}); efficiency: "
                "the median over the runs of the mean 1-rank loop time just before and after / (N x this one); "
                "LAMMPS' timer sections averaged over the ranks.", ""] + _ranks_table(r) + [""]
    p = load(results, "ranks_probes")
    if p:
        rounds = max(len(row["loop_s"]) for v, row in p["variants"].items() if v != "1 rank")
        out += [f"Probes (`python -m bench.ranks --probes`, {rounds} rounds, "
                "measured the same way): variants of the deck that did not pay.", ""] + _ranks_table(p) + [""]
    packs = sorted(results.glob("pack_*.json"))
    if packs:
        out += ["Packing, bonding and caching one specimen (`python -m bench.pack_one SCENE [--set ...] --out "
                "FILE`), one core:", "", "| scene | overrides | spheres | bonds | wall [s] | CPU [s] | peak memory [MB] |",
                "|---|---|---|---|---|---|---|"]
        for f in packs:
            d = json.loads(f.read_text())
            out.append(f"| {d['scene']} | {' '.join(d['set']) or '-'} | {d['n_particles']} | {d['n_bonds']} | "
                       f"{d['wall_s']:.0f} | {d['cpu_s']:.0f} | {d['peak_rss_MB']:.0f} |")
        out.append("")
    return out


def scaling_section(d: dict) -> list[str]:
    """The 3D scaling series and the projection of the paper's 3D case (bench/scaling.py)."""
    c = d["case"]
    out = ["### Scaling series in 3D", "",
           f"`LMPDEM_CACHE=out/cache python -m bench.scaling`: `{c['scene']}` scaled (specimen.scale), packed once "
           f"each (bench/pack_one.py), then its exported deck at 1 /s under `lmp` on one rank for {c['steps']} steps at "
           f"the planned time step (the steps column: at the deck's own) (loop time; load average at the end {', '.join(f'{x:.1f}' for x in d['load_average'])}).", "",
           "| scale | spheres | bonds | coordination | pack wall [s] | pack CPU [s] | pack memory [MB] | steps | time per step [ms] "
           "| particle-steps/s | run memory [MB] | per particle [kB] |", "|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for r in d["sizes"]:
        out.append(f"| {r['scale']:g} | {r['spheres']} | {r['bonds']} | {r['coordination']:.2f} | {r['pack_wall_s']:.0f} | "
                   f"{r['pack_cpu_s']:.0f} | {r['pack_peak_rss_MB']:.0f} | {r['steps']} | {r['step_s'] * 1e3:.2f} | "
                   f"{r['particle_steps_per_s'] / 1e6:.2f} M | {r['run_peak_rss_MB']:.0f} | {r['run_kB_per_particle']:.1f} |")
    pairs = list(zip(d["sizes"], d["sizes"][1:]))
    a, b = max(pairs, key=lambda p: p[0]["particle_steps_per_s"] / p[1]["particle_steps_per_s"])
    drop = a["particle_steps_per_s"] / b["particle_steps_per_s"]
    f = d["fits"]
    names = {"step_s": "time per step", "pack_wall_s": "packing wall time", "pack_cpu_s": "packing CPU time",
             "run_peak_rss_MB": "run memory", "pack_peak_rss_MB": "packing memory"}
    out += ["", "Fitted exponents b of y = a N^b: " + "; ".join(f"{names[k]} {v['exponent']:.2f}" for k, v in f.items()) + ".",
            f"The time per step is not a power law: the throughput falls most, by {drop:.1f} x, from {a['spheres']} to "
            f"{b['spheres']} spheres (a cache cliff of the bond history, whose per-atom rows are sized by the largest "
            "grain's bond count: bench/plugin_speed.md).  A packing wall time much above its CPU time was taken on a "
            "shared core.", ""]
    pr = d["projection"]
    node = ", ".join(f"{float(e) * 100:.0f} %: {h:.0f} h" for e, h in pr["node_h_at_efficiency"].items())
    flat = ", ".join(f"{float(e) * 100:.0f} %: {h:.0f} h" for e, h in pr["node_h_at_efficiency_flat"].items())
    out += [f"**Projection, not a measurement**: the paper's 3D case ({pr['spheres']} spheres, {pr['final_strain'] * 100:g} % "
            f"at {pr['strain_rate']:g} /s: {pr['steps']:.3g} steps of {pr['timestep_s']:.3g} s) takes "
            f"{pr['step_s_one_core'] * 1e3:.1f} ms per step by the fit, {pr['one_core_h']:.0f} h on one core, and on a "
            f"{pr['node_cores']}-core node at a parallel efficiency of {node}; with the largest cube's throughput held "
            f"instead (the other bound) {pr['one_core_h_flat']:.0f} h on one core, on the node {flat} (2 ranks were "
            f"measured above, 64 were not); memory about {pr['memory_GB']:.1f} GB.", ""]
    return out


def paper_3d_section(d: dict) -> list[str]:
    """The paper's 3D compression case run once (bench/paper_3d.py)."""
    out = ["### The paper's 3D compression case, run once", "",
           "`LMPDEM_CACHE=out/cache python -m bench.paper_3d` (figure: docs/figures/paper_3d_compression.png).", "",
           "| case | command | spheres | coordination | E [GPa] | peak [MPa] at [%] | softened at / peak strain | "
           "pre-peak fluctuation | end: strain [%], stress / peak | run wall [s] | status |",
           "|---|---|---|---|---|---|---|---|---|---|---|"]
    for name, r in d["cases"].items():
        out.append(f"| {name} | `{r['command']}` | {r['n_particles']} | {r['coordination']:.2f} | "
                   f"{r['young_modulus'] / 1e9:.2f} | {r['peak_stress'] / 1e6:.2f} at {r['strain_at_peak'] * 100:.3f} | "
                   f"{r['ductility']:.2f} | {r['prepeak_fluctuation']:.3f} | {r['final_strain'] * 100:.3f}, "
                   f"{r['final_over_peak']:.2f} | {r['wall_time_s']:.0f} | {r['status']} |")
    p = d["paper"]
    out += ["", f"The paper: {p['spheres']} spheres, coordination {p['coordination']:g}, {p['days']} days.", ""]
    return out


def writer_section() -> list[str]:
    """The YADE script writer's check (issue 16): bench/yade/writer_check*.json."""
    out = ["## The YADE script writer against lmpdem on one packing", "",
           "`lmpdem export-yade` run by YADE 2023.02a beside lmpdem at its time step and at 0.99 / 1.01",
           "of it (the scatter); details and the script: bench/yade_writer.md.", "",
           "| check | quantity | YADE | lmpdem (dt x 0.99 … 1.01) | YADE / lmpdem |", "|---|---|---|---|---|"]
    for f in sorted((HERE / "yade").glob("writer_check*.json")):
        d = json.loads(f.read_text())
        for q, unit, scale in (("young_modulus", "GPa", 1e-9), ("peak_stress", "MPa", 1e-6), ("broken_at_peak", "", 1)):
            lo, hi = d["lmpdem_range"][q]
            out.append(f"| `{d['command']}` | {q} | {d['yade'][q] * scale:.4g} {unit} | {lo * scale:.4g} … "
                       f"{hi * scale:.4g} {unit} | {d['yade_over_lmpdem'][q]:.3f} |")
    return out + [""]


#: the commit since which packings are the same on every CPU (docs/validation.md)
PORTABLE_SINCE = "2f3c149"


def provenance_section(results: Path) -> list[str]:
    """Which code, on which date and CPU, made each results file (its ``provenance``, or each
    record's; the last commit that wrote the file where it has none), and whether that code
    predates the machine-independent packings: a result made before them holds numbers of a
    packing that another CPU does not rebuild."""
    import subprocess

    def git(*args):
        return subprocess.run(["git", *args], cwd=HERE.parent, capture_output=True, text=True).stdout.strip()

    def before(commit):
        return subprocess.run(["git", "merge-base", "--is-ancestor", PORTABLE_SINCE, commit.split("+")[0]],
                              cwd=HERE.parent, capture_output=True).returncode != 0

    out = ["## Where each result came from", "",
           f"The code (commit), date and CPU of each results file; those made before {PORTABLE_SINCE} (the settling's",
           "inputs through lmpdem.portable, docs/validation.md \"The same numbers on any machine\") hold runs on",
           "packings that another CPU does not rebuild bit for bit, and are to be rerun with the command of",
           "their section.", "", "| file | made by | date | CPU | before the machine-independent packings |",
           "|---|---|---|---|---|"]
    for f in sorted(results.glob("*.json")):
        d = json.loads(f.read_text())
        marks = [d["provenance"]] if "provenance" in d else \
            [v["provenance"] for v in d.values() if isinstance(v, dict) and "provenance" in v]
        if not marks:   # made before results carried their provenance
            commit, date = (git("log", "-1", "--format=%h %ad", "--date=short", "--", str(f)).split() + ["", ""])[:2]
            marks = [{"commit": commit, "date": date, "cpu": "not recorded"}]
        rows = sorted({(m["commit"][:7], m["date"][:10], m["cpu"]) for m in marks}, key=lambda r: r[1])
        old = [r for r in rows if r[0] and before(r[0])]
        commit, date, cpu = rows[-1]
        what = f"`{commit}`" + (f" (and {len(rows) - 1} more)" if len(rows) > 1 else "")
        out.append(f"| `{f.relative_to(HERE.parent)}` | {what} | {date} | {cpu} | "
                   f"{'yes' if len(old) == len(rows) else f'{len(old)} of {len(rows)}' if old else 'no'} |")
    return out + [""]


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--results", default=str(RESULTS))
    a = ap.parse_args()
    results = Path(a.results).resolve()
    quick = results != RESULTS.resolve()
    figs = results / "figures" if quick else FIGS
    report = results / "report.md" if quick else HERE / "report.md"
    parts = ["# Benchmark report", "",
             "Generated by `bench/report.py` from `bench/results/*.json`; rerun the suite with",
             "`.venv/bin/python -m bench.run` (or `--quick`, a few minutes).  Machine: 2 cores, shared",
             "with other work while these numbers were taken unless a section says otherwise.",
             "Where each result came from: the last section.", "",
             "<!-- numbers from: " + " ".join(sorted(str(f.relative_to(HERE.parent)) for f in
                                                     [*results.glob("*.json"), *(HERE / "yade").glob("*.json")]))
             + " bench/validation.json -->", ""]
    if quick:
        parts += ["**Quick suite** (`python -m bench.run --quick`): errors against the slowest rate of its few runs,",
                  "not against a converged reference; a check that the suite works, not a result.", ""]
    g = load(results, "goals")
    if g:
        parts += goals_section(g)
    se = load(results, "speed_error")
    if se:
        parts += speed_error_section(se) + adaptive_section(se)
        if se["references"]:
            fig = pareto_figure(se, figs)
            parts += ["![speed against error](" + str(fig.relative_to(report.parent)) + ")", ""]
    parts += knobs_section(json.loads((HERE / "validation.json").read_text()))
    for name, fn in (("overhead", overhead_section), ("run_phases", run_phases_section), ("yade", yade_section)):
        d = load(results, name)
        if d:
            parts += fn(d)
    parts += throughput_section(results)
    for name, fn in (("scaling", scaling_section), ("paper_3d", paper_3d_section)):
        d = load(results, name)
        if d:
            parts += fn(d)
    parts += writer_section() + provenance_section(results)
    results.mkdir(parents=True, exist_ok=True)
    report.write_text("\n".join(parts) + "\n")
    print("wrote", report)


if __name__ == "__main__":
    main()
