"""``lmpdem plot``: PNG figures of a results file (stress-strain, energies, contacts, crack maps;
a cyclic run's loops: ``loops``)."""
from __future__ import annotations

from pathlib import Path

import numpy as np

from ..run.results import MODE_CODE
from ..run.reader import read


def _plt():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def plot_all(path, outdir, crack_strains=None) -> list[Path]:
    """Write the figures of results file ``path`` into ``outdir``; returns the files written."""
    plt = _plt()
    r = read(path).require(path, "plot")
    s = r.series
    out = Path(outdir)
    out.mkdir(parents=True, exist_ok=True)
    # compression is drawn with positive strain and stress, as in the paper's figures
    sign = -1.0 if r.attrs.get("mode") == "compression" else 1.0
    word = "compressive" if sign < 0 else "tensile"
    eps = sign * s["strain"] * 100
    files = []

    fig, ax = plt.subplots(figsize=(5.5, 4))
    ax.plot(eps, sign * s["stress"] / 1e6, "k-")
    ax.set_xlabel(f"{word} strain [%]")
    ax.set_ylabel(f"{word} stress [MPa]")
    ax.set_title(f"{r.attrs.get('mode', '')}: stress-strain")
    ax.grid(alpha=0.3)
    files.append(_save(fig, out / "stress_strain.png"))

    fig, ax = plt.subplots(figsize=(6, 4.2))
    terms = [("W", "external work W"), ("E_internal", "internal E"), ("E_n_bond", "elastic normal (bonds)"),
             ("E_s_bond", "elastic tangential (bonds)"), ("E_n_contact", "elastic normal (contacts)"),
             ("E_s_contact", "elastic tangential (contacts)"), ("dE_kin", "kinetic"),
             ("D_friction", "frictional dissipation"), ("D_damping", "numerical damping"),
             ("D_broken", "released by broken bonds")]
    for key, label in terms:
        if key in s and np.any(np.isfinite(s[key])):
            ax.plot(eps, s[key], label=label, lw=1.2 if key != "W" else 2)
    ax.set_xlabel(f"{word} strain [%]")
    ax.set_ylabel("energy [J]")
    ax.legend(fontsize=7)
    ax.grid(alpha=0.3)
    ax.set_title(f"energies (max balance error {np.nanmax(s['balance_error']) * 100:.2f} %)")
    files.append(_save(fig, out / "energies.png"))

    fig, ax = plt.subplots(figsize=(5.5, 4))
    ax.plot(eps, s["coordination"], "k-", label="coordination number")
    ax.set_xlabel(f"{word} strain [%]")
    ax.set_ylabel("coordination number")
    ax2 = ax.twinx()
    ax2.plot(eps, s["n_bonds_intact"] + s["n_sliding"] + s["n_contacts"], "b--", label="interactions")
    ax2.plot(eps, s["n_broken_tension"], "r-", label="broken: tension")
    ax2.plot(eps, s["n_broken_shear"], "m-", label="broken: shear")
    ax2.set_ylabel("count")
    # one legend for the curves of both axes
    lines = ax.get_lines() + ax2.get_lines()
    ax2.legend(lines, [ln.get_label() for ln in lines], fontsize=7, loc="center right")
    files.append(_save(fig, out / "contacts.png"))

    files += crack_maps(r, out, crack_strains)
    from .loops import loop_figure   # loops and fracture_plots draw with this module's helpers

    if "ligament_area" in r.attrs:   # a bending run
        from .fracture_plots import bending_files

        files += bending_files(path, out)

    from .triaxial import confined_figure

    extra = [loop_figure(path, out, sign, word), confined_figure(path, out)]
    return files + [f for f in extra if f]


def crack_maps(r, out: Path, strains=None) -> list[Path]:
    """Broken bonds (tension red, shear blue) on the specimen outline at the first output at
    each of the given strains (magnitudes; a cyclic run passes one several times), by default at
    the peak and at the last output."""
    plt = _plt()
    s = r.series
    strain = np.abs(s["strain"])
    last = len(strain) - 1
    if strains is None:
        rows = [int(np.argmax(np.abs(s["stress"]))), last]
    else:
        rows = [int(np.argmax(strain >= abs(e))) if abs(e) <= strain.max() else last for e in strains]
    spec = r.attrs.get("scene")
    axis = 1 if int(r.attrs.get("dimension", 2)) == 2 else 2
    files = []
    for k, row in enumerate(rows):
        step, target = s["step"][row], strain[row] if strains is None else abs(strains[k])
        b = r.breaks[r.breaks["step"] <= step] if len(r.breaks) else r.breaks
        fig, ax = plt.subplots(figsize=(4.5, 5))
        _outline(ax, spec)
        if len(b):
            for code, col in ((MODE_CODE["tension"], "r"), (MODE_CODE["shear"], "b")):
                sel = b["mode"] == code
                ax.plot(b["x"][sel] * 1e3, (b["y"] if axis == 1 else b["z"])[sel] * 1e3, ".", color=col, ms=3,
                        label=f"{'tension' if code == 1 else 'shear'} ({sel.sum()})")
            ax.legend(fontsize=7, loc="upper right")
        ax.set_aspect("equal")
        ax.set_xlabel("x [mm]")
        ax.set_ylabel(f"{'y' if axis == 1 else 'z'} (loading axis) [mm]")
        ax.set_title(f"broken bonds at strain {target * 100:.3f} %")
        files.append(_save(fig, out / f"cracks_{k}.png"))
    return files


def _outline(ax, spec):
    """Draw the specimen outline from the scene recorded in the file."""
    from dataclasses import fields

    from ..specimen.geometry import Outline, named_outline

    if not isinstance(spec, dict):
        return
    sp = spec.get("specimen", {})
    try:
        o = named_outline(sp["preset"], sp["dimension"], sp.get("scale", 1.0)) if sp.get("preset") else \
            Outline(**{f.name: sp[f.name] for f in fields(Outline) if f.name in sp})
    except Exception:
        return
    xy = o.kind.boundary(o) * 1e3   # the maps are drawn in mm
    ax.plot(xy[:, 0], xy[:, 1], "k-", lw=1)


def _save(fig, path: Path, dpi: int = 120) -> Path:
    fig.tight_layout()
    fig.savefig(path, dpi=dpi)
    import matplotlib.pyplot as plt

    plt.close(fig)
    return path
