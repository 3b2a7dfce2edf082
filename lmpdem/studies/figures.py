"""A study's figure in the paper's layout: one panel per mode (compression, tension) with one
curve per point (stress-strain; Fig. 12's energy terms for the energies study), every seed drawn
(seed 1 bold, the others thin), and for a numeric study a last panel with the study's metric
against the studied quantity (mean ± standard deviation over seeds)."""
from __future__ import annotations

from pathlib import Path

import numpy as np

from . import metrics
from .definitions import Study

METRIC_UNITS = {"peak_stress": ("peak stress [MPa]", 1e-6), "young_modulus": ("E [GPa]", 1e-9),
                "sigma_1_at_peak": ("peak sigma_1 [MPa]", 1e-6)}
ENERGY_LABELS = {"W": "external work W", "E_elastic": "elastic", "D_friction": "plastic (friction)",
                 "D_damping": "numerical damping", "D_broken": "released by broken bonds",
                 "dE_kin": "kinetic"}


def figure(study: Study, rows: list[dict], path: Path) -> Path:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    modes = [m for m in study.modes if any(r["mode"] == m and r["stats"]["n"] for r in rows)]
    n = len(modes) + (study.numeric and study.kind == "stress")
    fig, axes = plt.subplots(1, n, figsize=(4.8 * n, 4.0), squeeze=False)
    axes = list(axes[0])
    for ax, mode in zip(axes, modes):
        mine = [r for r in rows if r["mode"] == mode]
        if study.kind == "energies":
            _energies(ax, mine)
        else:
            _curves(ax, mine, plt.get_cmap("viridis"), study.curve)
        ax.set_title(f"{'A' if mode == 'compression' else 'B'}) {mode}", fontsize=10)
        ax.set_xlabel(f"{'compressive' if mode == 'compression' else 'tensile'} strain [%]")
        ax.grid(alpha=0.3)
    if len(axes) > len(modes):
        _metric(axes[-1], study, rows)
    fig.suptitle(f"{study.name} ({study.figure})" if study.figure else study.name, fontsize=11)
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)
    return path


def _curves(ax, rows, cmap, name: str = "stress") -> None:
    for k, r in enumerate(rows):
        color = cmap(0.9 * k / max(1, len(rows) - 1))
        for j, run in enumerate(r["runs"]):
            c = metrics.curves(run["file"])
            ax.plot(c["strain"], c["stress"], color=color, lw=1.5 if j == 0 else 0.7,
                    alpha=1.0 if j == 0 else 0.45,
                    label=f"{r['label']} ({_seeds(len(r['runs']))})" if j == 0 else None)
    ax.set_ylabel(f"{name} [MPa]")
    ax.set_ylim(bottom=0)
    ax.set_xlim(left=0)
    ax.legend(fontsize=7)


def _seeds(n: int) -> str:
    return "1 seed" if n == 1 else f"{n} seeds"


def _energies(ax, rows) -> None:
    if not rows or not rows[0]["runs"]:
        return
    run = rows[0]["runs"][0]
    c = metrics.curves(run["file"])
    for key, label in ENERGY_LABELS.items():
        ax.plot(c["strain"], c[key], lw=2.0 if key == "W" else 1.2, label=label)
    ax.axvline(run["strain_at_peak"] * 100, color="k", ls=":", lw=1, label="peak stress")
    ax.set_ylabel("energy [J]")
    ax.legend(fontsize=7)


def _metric(ax, study: Study, rows) -> None:
    label, scale = METRIC_UNITS[study.metric]
    for mode, marker in (("compression", "o-"), ("tension", "s--")):
        mine = [r for r in rows if r["mode"] == mode and r["stats"]["n"]]
        if not mine:
            continue
        x = np.array([r["value"] for r in mine])
        st = [r["stats"][study.metric] for r in mine]
        y = np.array([s["mean"] for s in st]) * scale
        err = np.nan_to_num(np.array([s["sd"] for s in st]) * scale)
        line = ax.errorbar(x, y, yerr=err, fmt=marker, capsize=3, label=mode)
        if study.metric == "young_modulus":   # proportionality through the geometric mean
            g = np.exp(np.mean(np.log(y / x)))
            ax.plot(x, g * x, ":", color=line[0].get_color(), lw=1,
                    label=f"{mode}: E proportional to {study.axis.split()[0]}")
    if study.log:
        _plain_log(ax, "x", sorted({r["value"] for r in rows}))
        if study.metric == "young_modulus":
            _plain_log(ax, "y")
    ax.set_xlabel(study.axis)
    ax.set_ylabel(label)
    ax.set_title(f"{label.split(' [')[0]} against {study.axis.split(' [')[0]}", fontsize=10)
    ax.grid(alpha=0.3, which="both")
    ax.legend(fontsize=7)


def _plain_log(ax, which: str, ticks=None) -> None:
    """A logarithmic ``which`` axis labelled in plain numbers (at ``ticks`` where given)."""
    from matplotlib.ticker import FormatStrFormatter, LogLocator, NullFormatter

    getattr(ax, f"set_{which}scale")("log")
    axis = getattr(ax, f"{which}axis")
    if ticks:
        axis.set_ticks(ticks)
    else:
        axis.set_major_locator(LogLocator(subs=(1.0, 2.0, 5.0)))
    axis.set_major_formatter(FormatStrFormatter("%g"))
    axis.set_minor_formatter(NullFormatter())
