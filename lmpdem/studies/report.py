"""A study's table, numbers and figure from the results files of its points (every complete
seed found in the folder, also from earlier sweeps).

``OUT/NAME.json``: per point its runs' numbers (``metrics.run_metrics``), their mean and spread
over seeds and the command of each run; ``OUT/NAME.md``: the table and the measured trends;
``OUT/NAME.png``: the paper's layout, one panel per mode with one curve per point (every seed,
seed 1 bold), and the studied quantity's effect on the study's metric.  SI units in the JSON,
MPa / GPa / % in the table and figure.
"""
from __future__ import annotations

import json
import math
from pathlib import Path

from ..run.summary import json_safe
from . import metrics
from .definitions import Study
from .sweep import Task, done_seeds

ROOT = Path(__file__).resolve().parents[2]


def collect(study: Study, seed1: list[Task]) -> list[dict]:
    """One row per point: its complete runs' numbers and their aggregate."""
    rows = []
    for t in seed1:
        runs = done_seeds(t)
        per = [{"seed": r.seed, "file": str(r.path), "command": r.command(ROOT), **metrics.run_metrics(r.path)}
               for r in runs]
        rows.append({"mode": t.point.mode, "label": t.point.label, "value": t.point.value,
                     "command": t.command(ROOT), "runs": per, "stats": metrics.aggregate(per),
                     "state": "complete" if runs else f"{t.state()} {t.error()}".strip()})
    return rows


#: (key, name, unit, scale) of the trends every study states, and those some studies add
QUANTITIES = (("young_modulus", "E", "GPa", 1e-9), ("peak_stress", "peak", "MPa", 1e-6),
              ("nonlinearity", "E eps_peak / peak", "", 1.0),
              ("ductility", "softened-at / peak strain", "", 1.0))
EXTRA = {"damping": (("kinetic_max_after_peak", "largest kinetic / W after the peak", "", 1.0),),
         "strain-rate": (("kinetic_max_after_peak", "largest kinetic / W after the peak", "", 1.0),),
         "dimension": (("prepeak_fluctuation", "pre-peak falls / peak", "", 1.0),),
         "phases": (("work_after_peak", "work after the peak", "J", 1.0),),
         "confinement": (("sigma_1_at_peak", "peak sigma_1", "MPa", 1e-6),
                         ("deviator_drop", "post-peak drop of the deviator", "", 1.0),
                         ("sigma_3_error_max", "largest sigma_3 error", "", 1.0))}


def _mean(row, key):
    return row["stats"][key]["mean"] if row["stats"]["n"] else math.nan


def findings(study: Study, rows: list[dict]) -> list[str]:
    """The measured trends, one line each, in the terms of the paper's statement."""
    out = []
    for mode in study.modes:
        mine = [r for r in rows if r["mode"] == mode and r["stats"]["n"]]
        if len(mine) < 2:
            continue
        x = [r["value"] for r in mine]
        for key, name, unit, scale in QUANTITIES + EXTRA.get(study.name, ()):
            y = [_mean(r, key) for r in mine]
            trend = f"rank correlation with {study.axis} {metrics.spearman(x, y):+.2f}; " if study.numeric else ""
            out.append(f"{mode}: {name} {' / '.join(f'{v * scale:.3g}' for v in y)}{' ' + unit if unit else ''} "
                       f"({trend}last / first {y[-1] / y[0] if y[0] else math.nan:.3f})")
        if study.name == "contact-modulus":
            E = [_mean(r, "young_modulus") for r in mine]
            out.append(f"{mode}: log-log slope of E against E_c {metrics.loglog_slope(x, E):.3f}; E / E_c "
                       + " / ".join(f"{e / (v * 1e9):.3f}" for e, v in zip(E, x)))
        if study.name == "size-effect":
            f = {r["value"]: _mean(r, "peak_stress") for r in mine}
            out.append(f"{mode}: f_t(h = {min(f):g} mm) / f_t(h = {max(f):g} mm) - 1 = "
                       f"{(f[min(f)] / f[max(f)] - 1) * 100:+.0f} %")
    if study.kind == "energies":
        out += _energy_findings(rows)
    if study.name == "confinement":
        out += _envelope_findings(rows)
    walls = [run["wall_time_s"] for r in rows for run in r["runs"]]
    if walls:
        out.append(f"{len(walls)} runs, {sum(walls):.0f} s of run wall time in all (packing excluded), "
                   f"longest {max(walls):.0f} s")
    spreads = [r["stats"]["peak_stress"]["spread"] for r in rows if r["stats"]["peak_stress"]["n"] > 1]
    if spreads:
        out.append(f"packing seeds: peak spread (max - min) / mean {min(spreads) * 100:.1f} ... "
                   f"{max(spreads) * 100:.1f} % over {len(spreads)} points")
    return out


def _energy_findings(rows) -> list[str]:
    out = []
    for r in rows:
        if not r["stats"]["n"]:
            continue
        for when in ("peak", "end"):
            out.append(f"{r['mode']} at the {when}: " + ", ".join(
                f"{k} {_mean(r, f'{k}_at_{when}') * 100:.1f} %" for k in metrics.SHARES))
    byw = {r["mode"]: r for r in rows if r["stats"]["n"]}
    if {"compression", "tension"} <= set(byw):
        for when in ("peak", "end"):
            ratio = _mean(byw["compression"], f"work_at_{when}") / _mean(byw["tension"], f"work_at_{when}")
            out.append(f"total energy W at the {when}: compression / tension = {ratio:.1f}")
    return out


def _envelope(rows):
    """(sigma_3 [Pa], peak sigma_1 [Pa], deviator drop) of the complete points, and their fit."""
    from ..analysis.envelope import mohr_coulomb

    mine = [r for r in rows if r["stats"]["n"]]
    s3 = [r["value"] * 1e6 for r in mine]
    s1 = [_mean(r, "sigma_1_at_peak") for r in mine]
    return s3, s1, [_mean(r, "deviator_drop") for r in mine], mohr_coulomb(s3, s1)


def _envelope_findings(rows) -> list[str]:
    if sum(1 for r in rows if r["stats"]["n"]) < 2:
        return []
    s3, _, drops, env = _envelope(rows)
    return [f"Mohr-Coulomb fit over {env.n} points: c = {env.cohesion / 1e6:.3g} MPa, phi = "
            f"{env.friction_deg:.1f} deg (sigma_1 = {env.intercept / 1e6:.3g} MPa + {env.slope:.3g} "
            f"sigma_3, rms residual {env.rms / 1e6:.2g} MPa)",
            "post-peak drop of the deviator per sigma_3: " + ", ".join(
                f"{a / 1e6:g} MPa: {d * 100:.0f} %" for a, d in zip(s3, drops))]


def _pm(row, key, scale=1.0, fmt=".3g") -> str:
    st = row["stats"][key]
    if not st["n"]:
        return "-"
    text = f"{st['mean'] * scale:{fmt}}"
    return text + (f" ± {st['sd'] * scale:{fmt}}" if st["n"] > 1 else "")


def table(study: Study, rows: list[dict]) -> str:
    """The markdown table of a study's points (mean ± sd over the seeds run)."""
    head = ("| mode | point | seeds | grains | z0 | E [GPa] | peak [MPa] | at [%] | E eps_p / peak | "
            "softened-at / peak strain | pre-peak falls / peak | peak spread | shares at peak: elastic / "
            "plastic / damping / broken / kinetic | kinetic / W after peak (max) | wall [s] |")
    lines = [head, "|" + "---|" * (head.count("|") - 1)]
    for r in rows:
        st = r["stats"]
        if not st["n"]:
            lines.append(f"| {r['mode']} | {r['label']} | 0 | {r['state']} |" + " |" * 12)
            continue
        shares = " / ".join(f"{_mean(r, f'{k}_at_peak'):.3f}" for k in metrics.SHARES)
        spread = st["peak_stress"]["spread"]
        lines.append(f"| {r['mode']} | {r['label']} | {st['n']} | {_mean(r, 'n_particles'):.0f} | "
                     f"{_mean(r, 'coordination'):.2f} | {_pm(r, 'young_modulus', 1e-9)} | "
                     f"{_pm(r, 'peak_stress', 1e-6)} | {_pm(r, 'strain_at_peak', 100)} | "
                     f"{_pm(r, 'nonlinearity')} | {_pm(r, 'ductility')} | "
                     f"{_pm(r, 'prepeak_fluctuation', fmt='.2f')} | "
                     f"{'-' if math.isnan(spread) else f'{spread * 100:.1f} %'} | {shares} | "
                     f"{_mean(r, 'kinetic_max_after_peak'):.3f} | {_mean(r, 'wall_time_s'):.0f} |")
    return "\n".join(lines)


def write(study: Study, seed1: list[Task], outdir, name: str | None = None) -> list[Path]:
    """Write OUT/NAME.json, .md and .png; returns the files written."""
    outdir = Path(outdir)
    name = name or study.name
    rows = collect(study, seed1)
    found = findings(study, rows)
    doc = {"study": study.name, "figure": study.figure, "paper": study.claim, "axis": study.axis,
           "notes": list(study.notes), "findings": found, "points": rows}
    files = [outdir / f"{name}.json", outdir / f"{name}.md"]
    files[0].write_text(json.dumps(json_safe(doc), indent=1))
    md = [f"# Study {study.name} ({study.figure})", "", f"Paper: {study.claim}.", "",
          table(study, rows), "", "Measured:", "", *[f"* {line}" for line in found], "",
          "Commands (seed 1):", "", "```", *[r["command"] for r in rows], "```", ""]
    files[1].write_text("\n".join(md))
    from .figures import figure

    if any(r["stats"]["n"] for r in rows):
        files.append(figure(study, rows, outdir / f"{name}.png"))
    if study.name == "confinement" and sum(1 for r in rows if r["stats"]["n"]) >= 2:
        from ..analysis.envelope import envelope_figure

        s3, s1, drops, env = _envelope(rows)
        files.append(envelope_figure(s3, s1, drops, env, outdir / f"{name}_envelope.png",
                                     f"{study.name}: failure envelope"))
    return files

