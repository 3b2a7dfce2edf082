"""Speed against error: every cost knob of a run against a converged reference of the paper's
2D cases, with the run-to-run scatter (bench/report.md, section "Speed against error").

Cases (plates: the paper's free plate grains): the 2D one-phase compression prism and tension
dog-bone, area convention (inputs/compression_2d.toml, inputs/tension_2d.toml), and the same at
the paper's counts (layer convention) for the wall-time goals.  Each run is a scene file plus
`--set` overrides, run by the `lmpdem` CLI into out/speed_error/NAME.h5.  For each run: E, peak
stress, strain at peak, the energy dissipated up to the first output after the peak where the
stress is below half the peak, and the wall time; errors relative to the case's reference (the
mean of the slowest rate at the default time step and at -1 %); the scatter is the spread of
runs whose time step differs by 1 %, at the reference and at the base setting (the base-rate
run with its runs at 0.99 and 1.01 x its time step).  The runs go through the package's study
sweep (bench/tasks.py); the 2-rank ones after the others, each alone on two cores.

    .venv/bin/python -m bench.speed_error --run [--jobs 2] [--quick]
    .venv/bin/python -m bench.speed_error            # collect, write bench/results/speed_error.json
"""
import argparse
import json
from pathlib import Path

import numpy as np

from lmpdem import read_results
from lmpdem.model.timestep import DEFAULT_SAFETY
from lmpdem.run.summary import summary
from lmpdem.studies.definitions import LAYER

from . import tasks
from .provenance import write_result

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent
OUT = ROOT / "out" / "speed_error"
RESULTS = HERE / "results"
SCENES = {"c": "compression_2d.toml", "t": "tension_2d.toml"}
MODES = {"c": "compression", "t": "tension"}
# per case: the reference rate (the slowest; converged where the next faster rate agrees with
# it within the scatter) and the rates of the rate knob [1/s]
# (tension: 1e-2 and the paper's 1e-3 /s agree within 1 %, bench/validation.json)
REF_RATE = {"c": 0.01, "t": 0.01}
# the paper's counts are 3x dearer: their reference is one rate up (its distance from the
# converged one is the area case's error at that rate)
REF_RATE_PAPER = {"c": 0.03, "t": 0.01}
RATES = {"c": (1.0, 0.3, 0.1, 0.03), "t": (0.3, 0.1, 0.03)}
BASE_RATE = {"c": 0.1, "t": 0.03}   # the rate the other knobs are varied at
# adaptive loading: the fast rate and the slow rates it falls back to [1/s]
ADAPTIVE = {"c": (1.0, (0.1, 0.03, 0.01)), "t": (0.3, (0.03, 0.01))}
#: the rate of each case's scatter runs (time step x 0.99 and 1.01): the base rate, and for the
#: paper's counts the third of the rate knob's values
BASE_RATES = {**BASE_RATE, "cL": RATES["c"][2], "tL": RATES["t"][2]}


def _runs(quick: bool) -> dict:
    """name -> (case, scene, overrides, {knob: value})."""
    runs = {}

    def add(name, case, sets, **knob):
        runs[name] = (case, SCENES[case[0]], sets, knob)

    for c in ("c", "t"):
        ref = REF_RATE[c]
        for f in (1.0, 0.99):   # the reference and its scatter (time step -1 %)
            add(f"{c}_ref_dt{f}", c, [f"loading.strain_rate={ref}"]
                + ([f"model.timestep_safety={DEFAULT_SAFETY * f!r}"] if f != 1.0 else []),
                kind="reference", dt_factor=f)
        for rate in RATES[c]:
            add(f"{c}_rate{rate}", c, [f"loading.strain_rate={rate}"], kind="rate", value=rate)
        fast, slows = ADAPTIVE[c]
        for slow in slows:
            add(f"{c}_adaptive{fast}-{slow}", c, [f"loading.strain_rate={slow}", f"loading.adaptive_rate={fast}"],
                kind="adaptive", value=slow, fast=fast)
        slow = slows[-1]              # the controller's own knobs: a stricter target, a lower ceiling
        add(f"{c}_adaptive{fast}-{slow}_target1e-4", c, [f"loading.strain_rate={slow}",
            f"loading.adaptive_rate={fast}", "loading.adaptive_target=1e-4"], kind="adaptive", value=slow,
            fast=fast, target=1e-4)
        add(f"{c}_adaptive{fast / 3:.3g}-{slow}", c, [f"loading.strain_rate={slow}",
            f"loading.adaptive_rate={fast / 3:.3g}"], kind="adaptive", value=slow, fast=float(f"{fast / 3:.3g}"))
        base = [f"loading.strain_rate={BASE_RATE[c]}"]
        for f in (0.99, 1.01):        # scatter at the base setting
            add(f"{c}_base_dt{f}", c, base + [f"model.timestep_safety={DEFAULT_SAFETY * f!r}"],
                kind="scatter", dt_factor=f)
        for s in (0.1, 0.4, 0.7):
            add(f"{c}_safety{s}", c, base + [f"model.timestep_safety={s}"], kind="timestep_safety", value=s)
        for a in (0.05, 0.12):
            add(f"{c}_damping{a}", c, base + [f"model.damping={a}"], kind="damping", value=a)
        for every in (20, 2000):
            add(f"{c}_every{every}", c, base + [f"output.every={every}"], kind="output_every", value=every)
        for plates in ("rigid",) + (("wall",) if c == "c" else ()):
            add(f"{c}_plates_{plates}", c, base + [f"plates.model={plates}"], kind="plates", value=plates)
        add(f"{c}_dmin0.5", c, base + ["grading.d_min=0.0005"], kind="d_min", value=0.5e-3)
        add(f"{c}_ranks2", c, base, kind="ranks", value=2)
        # the paper's counts (layer convention): reference and fast settings for the goals
        cl = c + "L"
        add(f"{cl}_ref", cl, [f"loading.strain_rate={REF_RATE_PAPER[c]}", *LAYER], kind="reference")
        for rate in RATES[c][:3]:
            add(f"{cl}_rate{rate}", cl, [f"loading.strain_rate={rate}", *LAYER], kind="rate", value=rate)
        for f in (0.99,):             # the scatter where the goals are met (with the base-rate run)
            add(f"{cl}_base_dt{f}", cl, [f"loading.strain_rate={RATES[c][2]}", *LAYER,
                f"model.timestep_safety={DEFAULT_SAFETY * f!r}"], kind="scatter", dt_factor=f)
        add(f"{cl}_ranks2", cl, [f"loading.strain_rate={RATES[c][2]}", *LAYER], kind="ranks", value=2)
        for slow in slows[:2]:
            add(f"{cl}_adaptive{fast}-{slow}", cl, [f"loading.strain_rate={slow}",
                f"loading.adaptive_rate={fast}", *LAYER], kind="adaptive", value=slow, fast=fast)
    if quick:   # a few minutes: errors against the slowest rate of the set (not a converged reference)
        keep = ("c_rate1.0", "c_rate0.3", "c_rate0.1", "c_adaptive1.0-0.1", "t_rate0.3", "t_rate0.1")
        runs = {k: v for k, v in runs.items() if k in keep}
        for k in ("c_rate0.1", "t_rate0.1"):
            case, scene, sets, knob = runs[k]
            runs[k] = (case, scene, sets, {**knob, "kind": "reference"})
    return runs


def task(name, spec):
    """The run ``name`` (``_runs``) as a study task; a ranks knob runs on that many MPI ranks."""
    case, scene, sets, knob = spec
    ranks = knob["value"] if knob["kind"] == "ranks" else 1
    return tasks.task(OUT / f"{name}.h5", scene, sets, MODES[case[0]], ranks)


def dissipated_to_half_peak(series) -> float:
    """Energy dissipated (damping + friction + broken bonds) up to the first output after the
    peak with |stress| below half the peak (NaN if the run never got there)."""
    s = np.abs(series["stress"])
    ip = int(np.argmax(s))
    after = np.flatnonzero(s[ip:] < 0.5 * s[ip])
    if not len(after):
        return float("nan")
    i = ip + int(after[0])
    return float(series["D_damping"][i] + series["D_friction"][i] + series["D_broken"][i])


def measure(name) -> dict | None:
    path = OUT / f"{name}.h5"
    if not path.exists():
        return None
    d = summary(path)
    if not d.get("complete"):
        return None
    r = read_results(path)
    return {"E": d["young_modulus"], "peak": d["peak_stress"], "strain_at_peak": abs(d["strain_at_peak"]),
            "dissipated": dissipated_to_half_peak(r.series), "wall_s": d["wall_time_s"],
            "steps": d["steps"], "n_particles": d["n_particles"], "balance_error": d["energy_balance_error"]}


QUANTITIES = ("E", "peak", "strain_at_peak", "dissipated")


def collect(runs) -> dict:
    rows = {n: {"case": s[0], **s[3], "command": tasks.command(task(n, s)), **(measure(n) or {})}
            for n, s in runs.items()}
    out = {"runs": rows, "references": {}, "scatter": {}}
    for case in ("c", "t", "cL", "tL"):
        refs = [r for r in rows.values() if r["case"] == case and r.get("kind") == "reference" and "E" in r]
        if not refs:
            continue
        ref = {q: float(np.nanmean([r[q] for r in refs])) for q in QUANTITIES}
        out["references"][case] = ref
        spread = {q: float(np.nanmax([r[q] for r in refs]) - np.nanmin([r[q] for r in refs])) / abs(ref[q])
                  if len(refs) > 1 else float("nan") for q in QUANTITIES}
        # the scatter runs and the base-rate run they perturb (dt x 1)
        base = [r for r in rows.values() if r["case"] == case and "E" in r and (r.get("kind") == "scatter" or (
            r.get("kind") == "rate" and r.get("value") == BASE_RATES[case]))]
        base_spread = {q: float(np.nanmax([r[q] for r in base]) - np.nanmin([r[q] for r in base])) / abs(ref[q])
                       if len(base) > 1 else float("nan") for q in QUANTITIES}
        out["scatter"][case] = {"reference": spread, "base": base_spread}
        for r in rows.values():
            if r["case"] == case and "E" in r:
                r["error"] = {q: (r[q] - ref[q]) / abs(ref[q]) for q in QUANTITIES}
        out.setdefault("pareto", {})[case] = pareto([(n, r) for n, r in rows.items()
                                                     if r["case"] == case and "error" in r])
    return out


def pareto(named_rows) -> list[str]:
    """Runs no other run beats in both wall time and error (the larger of |E| and |peak|
    error), fastest first."""
    pts = sorted(((r["wall_s"], max(abs(r["error"]["E"]), abs(r["error"]["peak"])), n) for n, r in named_rows))
    front, best = [], float("inf")
    for _, err, name in pts:
        if err < best:
            front.append(name)
            best = err
    return front


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--run", action="store_true")
    ap.add_argument("--jobs", type=int, default=1)
    ap.add_argument("--quick", action="store_true", help="a few runs only (minutes)")
    ap.add_argument("--only", nargs="*", help="run names (NAME* for a prefix)")
    ap.add_argument("--results", default=str(RESULTS), help="folder of speed_error.json (default: %(default)s)")
    a = ap.parse_args()
    runs = _runs(a.quick)
    if a.run:
        todo = [task(n, s) for n, s in runs.items()
                if not a.only or any(n == p or (p.endswith("*") and n.startswith(p[:-1])) for p in a.only)]
        tasks.run(sorted(todo, key=lambda t: t.ranks), a.jobs)   # the MPI runs last
    results = Path(a.results)
    results.mkdir(parents=True, exist_ok=True)
    data = collect(runs)
    write_result("speed_error", data, results)
    for name, r in data["runs"].items():
        if "E" in r:
            err = r.get("error", {})
            print(f"{name:28s} E {r['E'] / 1e9:6.2f} peak {r['peak'] / 1e6:6.2f} at {r['strain_at_peak'] * 100:.4f} % "
                  f"dissipated {r['dissipated']:.3g} J  wall {r['wall_s']:7.1f} s  errors "
                  + " ".join(f"{q} {v * 100:+.1f}%" for q, v in err.items()))
    print(json.dumps(data["scatter"], indent=1))


if __name__ == "__main__":
    main()
