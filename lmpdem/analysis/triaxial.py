"""The figure of a confined run (``lmpdem plot``: confined.png): the deviator sigma_1 - sigma_3
and the volumetric strain against the axial strain of the drive, both from the platens
(``run.confinement``), with sigma_3 as measured.  Strains from the confined state in %
(compression positive, as in the other figures; the volumetric strain signed: positive is
dilation), stresses in MPa."""
from __future__ import annotations

from pathlib import Path

import numpy as np

from ..run.summary import summary
from . import plots   # its helpers looked up when drawing (tests replace plots._save)


def confined_figure(path, out: Path) -> Path | None:
    """confined.png of results file ``path`` in folder ``out`` (None: not a confined run)."""
    from ..run.reader import read

    s = read(path).series
    if "deviator" not in s or not np.any(s["drive"] > 0.5):
        return None
    d = summary(path)
    drive = s["drive"] > 0.5
    since = {k: (1 + s[k][drive]) / (1 + s[k][drive][0]) - 1 for k in ("axial_strain_walls", "volumetric_strain_walls")}
    eps = -since["axial_strain_walls"] * 100
    plt = plots._plt()
    fig, (ax, bx) = plt.subplots(1, 2, figsize=(10, 4))
    ax.plot(eps, s["deviator"][drive] / 1e6, "k-", label="sigma_1 - sigma_3")
    ax.plot(eps, s["sigma_3"][drive] / 1e6, "b:", label="sigma_3 (measured)")
    ax.set(xlabel="axial strain [%]", ylabel="stress [MPa]",
           title=f"confined at {d['confinement'] / 1e6:.3g} MPa: peak deviator {d['peak_deviator'] / 1e6:.3g} MPa")
    bx.plot(eps, since["volumetric_strain_walls"] * 100, "k-")
    bx.axhline(0.0, color="0.6", lw=0.8)
    bx.set(xlabel="axial strain [%]", ylabel="volumetric strain [%] (+: dilation)",
           title=f"Poisson's ratio {d['poisson_ratio_confined']:.3g}")
    for x in (ax, bx):
        x.grid(alpha=0.3)
    ax.legend(fontsize=8)
    return plots._save(fig, Path(out) / "confined.png")
