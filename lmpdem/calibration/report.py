"""What a calibration writes into its folder: ``calibrated.toml`` (the user's scene with the
calibrated parameters), ``calibration.json`` (everything, machine-readable), ``calibration.md``
(achieved values +- spread against the targets, the sensitivities, the path of the search,
runs and wall time) and ``calibration.png`` (the path of the search)."""
from __future__ import annotations

import json
from pathlib import Path

import numpy as np

from ..studies.definitions import toml_value
from .search import Outcome, misfit
from .targets import FREE, TARGETS
from .trials import Trials


def write(out: Outcome, trials: Trials, outdir, wall_s: float) -> list[Path]:
    outdir = Path(outdir)
    outdir.mkdir(parents=True, exist_ok=True)
    doc = record(out, trials, wall_s)
    files = [outdir / "calibrated.toml", outdir / "calibration.json", outdir / "calibration.md",
             outdir / "calibration.png"]
    files[0].write_text(scene_text(trials, out.best.params, doc))
    files[1].write_text(json.dumps(doc, indent=1))
    files[2].write_text(markdown(doc))
    figure(doc, files[3])
    return files


def record(out: Outcome, trials: Trials, wall_s: float) -> dict:
    b = out.best
    runs = sum(len(e.files) for e in out.history)
    return {
        "scene": str(trials.scene), "sets": list(trials.sets), "seeds": trials.seeds,
        "tests": trials.tests, "targets": out.targets, "free": list(out.free),
        "tolerance": out.tolerance, "met": out.met, "reason": out.reason,
        "unreachable": out.unreachable, "calibrated": b.params,
        "achieved": {k: {"mean": b.mean[k], "spread": b.spread[k], "values": b.values[k],
                         "error": b.mean[k] / v - 1.0, "allowed": max(out.tolerance, b.spread[k])}
                     for k, v in out.targets.items()},
        "sensitivity": None if out.jacobian is None else {
            "rows": list(out.targets), "columns": list(out.free),
            "d_log_target_d_log_parameter": np.asarray(out.jacobian).round(4).tolist()},
        "evaluations": [dict(e.to_json(), stage=s, misfit=max(misfit(e, out.targets, out.tolerance).values()))
                        for e, s in zip(out.history, out.stages)],
        "n_evaluations": len(out.history), "n_runs": runs,
        "runs_wall_s": sum(e.wall_s for e in out.history), "wall_s": wall_s,
    }


def scene_text(trials: Trials, params: dict, doc: dict) -> str:
    """The user's scene (with its --set overrides) and the calibrated parameters, as TOML."""
    values = {sec: dict(row) for sec, row in trials.spec.values.items()}
    for n, v in params.items():
        sec, key = FREE[n].key.split(".")
        values.setdefault(sec, {})[key] = v
    achieved = ", ".join(f"{k} = {TARGETS[k].shown(a['mean'])} ({a['error']:+.1%})"
                         for k, a in doc["achieved"].items())
    lines = [f"# Calibrated by lmpdem calibrate from {Path(trials.scene).name}"
             + (f" with {' '.join('--set ' + s for s in trials.sets)}" if trials.sets else ""),
             f"# free {', '.join(params)}; {achieved}; {trials.seeds} packing seed(s)",
             f"# {'every target met' if doc['met'] else 'NOT every target met: ' + (doc['unreachable'] or doc['reason'])}",
             "# (calibration.md beside this file).  SI units."]
    for sec, row in values.items():
        lines += ["", f"[{sec}]"] + [f"{k} = {toml_value(_plain(v))}" for k, v in row.items()]
    return "\n".join(lines) + "\n"


def _plain(v):
    return list(v) if isinstance(v, tuple) else v


def markdown(doc: dict) -> str:
    lines = [f"# Calibration of {Path(doc['scene']).name}", "",
             f"Free: {', '.join(doc['free'])}; tests: {', '.join(doc['tests'])}; {doc['seeds']} "
             f"packing seed(s) per evaluation; tolerance {doc['tolerance']:.1%} (or the packing spread).",
             "", f"**{'Every target met' if doc['met'] else 'Not every target met'}**: {doc['reason']}."]
    if doc["unreachable"]:
        lines += ["", f"**Refused**: {doc['unreachable']}."]
    lines += ["", achieved_table(doc), "", "Calibrated: " + ", ".join(f"{n} = {v:.5g}" for n, v in doc["calibrated"].items())
              + " (SI units; `calibrated.toml`)."]
    if doc["sensitivity"]:
        lines += ["", "Sensitivity at the result, d log(target) / d log(parameter), from the runs:", "",
                  sensitivity_table(doc)]
    lines += ["", f"{doc['n_evaluations']} evaluations, {doc['n_runs']} runs, {doc['runs_wall_s']:.0f} s "
              f"of run wall time (summed), {doc['wall_s']:.0f} s for this command.", "", path_table(doc)]
    return "\n".join(lines) + "\n"


def achieved_table(doc: dict) -> str:
    """Each target: wanted, achieved (mean ± spread over seeds), error, allowed."""
    lines = ["| target | wanted | achieved (mean ± spread over seeds) | error | allowed |",
             "|---|---|---|---|---|"]
    for k, a in doc["achieved"].items():
        tg = TARGETS[k]
        lines.append(f"| {k} | {tg.shown(doc['targets'][k])} | {tg.shown(a['mean'])} ± {a['spread']:.1%} | "
                     f"{a['error']:+.1%} | {a['allowed']:.1%} |")
    return "\n".join(lines)


def sensitivity_table(doc: dict) -> str:
    sens = doc["sensitivity"]
    lines = ["| | " + " | ".join(sens["columns"]) + " |", "|---|" + "---|" * len(sens["columns"])]
    for name, row in zip(sens["rows"], sens["d_log_target_d_log_parameter"]):
        lines.append(f"| {name} | " + " | ".join(f"{v:+.3f}" for v in row) + " |")
    return "\n".join(lines)


def path_table(doc: dict) -> str:
    """The path of the search: each evaluation's stage, parameters, values and misfit."""
    t = doc["targets"]
    lines = ["| # | stage | " + " | ".join(doc["free"]) + " | " + " | ".join(t) + " | misfit |",
             "|---|---|" + "---|" * (len(doc["free"]) + len(t) + 1)]
    for i, e in enumerate(doc["evaluations"]):
        lines.append(f"| {i} | {e['stage']} | " + " | ".join(f"{e['params'][n]:.4g}" for n in doc["free"])
                     + " | " + " | ".join(TARGETS[k].shown(e["mean"][k]) for k in t)
                     + f" | {e['misfit']:.2f} |")
    return "\n".join(lines)


def figure(doc: dict, path: Path) -> None:
    """Left: each target's error against the evaluation (the allowed band shaded); right: each
    free parameter over its calibrated value."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.ticker import MaxNLocator

    ev = doc["evaluations"]
    n = np.arange(len(ev))
    fig, (a, b) = plt.subplots(1, 2, figsize=(10, 4))
    for k, v in doc["targets"].items():
        a.plot(n, [100 * (e["mean"][k] / v - 1) for e in ev], "o-", label=k)
    a.axhspan(-100 * doc["tolerance"], 100 * doc["tolerance"], color="0.9")
    a.set(xlabel="evaluation", ylabel="error against the target [%]", yscale="symlog")
    a.legend()
    for name in doc["free"]:
        final = doc["calibrated"][name]
        b.plot(n, [e["params"][name] / final for e in ev], "o-", label=name)
    b.set(xlabel="evaluation", ylabel="parameter / calibrated value", yscale="log")
    b.legend()
    for ax in (a, b):
        ax.xaxis.set_major_locator(MaxNLocator(integer=True))
    fig.suptitle(f"calibration of {Path(doc['scene']).name}: "
                 + ("met" if doc["met"] else "refused" if doc["unreachable"] else "not met")
                 + f" after {len(ev)} evaluations")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)

