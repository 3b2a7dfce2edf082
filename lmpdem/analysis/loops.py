"""The figure of a cyclic run (``lmpdem plot``: loops.png): the stress-strain loops, each
cycle's unloading stiffness as its fitted line down to zero stress, and the damage and plastic
strain per cycle (``run.cycles``; the cycles whose unloading fit was refused named above
them).  Compression drawn positive, strains in % and stresses in MPa, as in the other figures
(``plots``)."""
from __future__ import annotations

from pathlib import Path

import numpy as np

from ..run.cycles import FITTED, branches, unloading_lines
from ..run.summary import summary
from . import plots   # its helpers looked up when drawing (tests replace plots._save)


def loop_figure(path, out: Path, sign: float, word: str) -> Path | None:
    """loops.png of results file ``path`` in folder ``out`` (None: not a cyclic run); ``sign``
    and ``word``: the drawing convention of ``plots.plot_all``."""
    from ..run.reader import read

    s = read(path).series
    rows = branches(s)
    if len(rows) < 2:
        return None
    d = summary(path)
    plt = plots._plt()
    fig, (ax, bx) = plt.subplots(1, 2, figsize=(10, 4), gridspec_kw={"width_ratios": [1.6, 1]})
    eps, sig = sign * s["strain"] * 100, sign * s["stress"] / 1e6
    for k, r in enumerate(rows):
        ax.plot(eps[r], sig[r], "-", color="k" if k % 2 == 0 else "tab:blue", lw=1)
    for e0, (slope, intercept, _) in zip(d["cycle_peak_strain"], unloading_lines(s, rows, d["young_modulus"])):
        if np.isfinite(slope):   # the fitted line, from the turning strain to zero stress
            e = np.array([e0, -intercept / slope])
            ax.plot(sign * e * 100, sign * (slope * e + intercept) / 1e6, "r--", lw=0.8)
    ax.plot([], [], "k-", label="loading")
    ax.plot([], [], "-", color="tab:blue", label="unloading")
    ax.plot([], [], "r--", label="unloading stiffness")
    ax.set_xlabel(f"{word} strain [%]")
    ax.set_ylabel(f"{word} stress [MPa]")
    ax.set_title(f"{len(d['cycle_damage'])} loops, E_0 = {d['young_modulus'] / 1e9:.3g} GPa", fontsize=10)
    ax.legend(fontsize=7)
    ax.grid(alpha=0.3)
    n = np.arange(1, len(d["cycle_damage"]) + 1)
    bx.plot(n, d["cycle_damage"], "ko-", ms=4, label="damage d = 1 - E_unload / E_0")
    bx.set_xlabel("cycle")
    bx.set_ylabel("damage d [-]")
    bx.set_ylim(-0.05, 1.35)   # the legend above the curves
    cx = bx.twinx()
    plastic = sign * np.array(d["cycle_plastic_strain"]) * 100
    cx.plot(n, plastic, "s--", color="tab:orange", ms=4, label="plastic strain at zero stress")
    top = np.nanmax(plastic) if np.any(np.isfinite(plastic)) else 0.0
    if top > 0:
        cx.set_ylim(top=1.35 * top)
    cx.set_ylabel(f"{word} plastic strain [%]")
    lines = bx.get_lines() + cx.get_lines()
    bx.legend(lines, [ln.get_label() for ln in lines], fontsize=7, loc="upper left")
    bx.set_xticks(n)
    refused = [str(k) for k, note in zip(n, d["cycle_unloading_fit"]) if note != FITTED]
    if refused:   # their damage is not drawn: the summary's cycle_unloading_fit says why
        bx.set_title(f"no unloading fit for cycle {', '.join(refused)} (summary: cycle_unloading_fit)", fontsize=8)
    bx.grid(alpha=0.3)
    return plots._save(fig, out / "loops.png")
