"""The figures of the splitting and bending tests (issue 27): load-CMOD and load-deflection
curves (load in kN, openings and deflections in mm, the work of fracture G_F in the title) and
a DIC-like map of the strain per cell (``strain_field``).  They take series arrays in SI, those
of a results file: the load on the specimen pressed between the top plate (the loading pin or
strip) and the bottom one (the supports) is ``pressed_load``, the load-point deflection
``pressed_deflection``; ``cmod`` is the crack-mouth opening [m]."""
from __future__ import annotations

from pathlib import Path

import numpy as np

from . import plots   # its helpers looked up when drawing (tests replace plots._save)
from ..run.strengths import work_of_fracture


def pressed_load(series: dict) -> np.ndarray:
    """The load [N] pressing the specimen, positive: the mean of the two plates' reactions
    (as ``run.observables.PlateGauge``'s stress)."""
    return 0.5 * (np.asarray(series["force_top"], float) - np.asarray(series["force_bottom"], float))


def pressed_deflection(series: dict) -> np.ndarray:
    """How far the top plate has come towards the bottom one [m], positive."""
    return -np.asarray(series["displacement"], float)


def load_deflection_figure(deflection, force, ligament_area: float, out: Path) -> tuple[Path, dict]:
    """load_deflection.png: the curve (both positive: ``pressed_load``, ``pressed_deflection``),
    the part ``work_of_fracture`` integrates shaded, G_F in the title; returns the file and the
    work of fracture's dict."""
    wf = work_of_fracture(deflection, force, ligament_area)
    d, f = np.asarray(deflection, float), np.asarray(force, float)
    plt = plots._plt()
    fig, ax = plt.subplots(figsize=(5.5, 4))
    ax.plot(d * 1e3, f / 1e3, "k-", lw=1.2, label="load")
    cut = d - d[0] <= wf["end_deflection"] * (1 + 1e-12)
    ax.fill_between(d[cut] * 1e3, f[cut] / 1e3, color="tab:blue", alpha=0.2, label="work of fracture")
    ip = int(np.argmax(f))
    ax.plot(d[ip] * 1e3, f[ip] / 1e3, "rv", ms=6, label=f"peak {f[ip] / 1e3:.3g} kN")
    ax.set_xlabel("deflection [mm]")
    ax.set_ylabel("load [kN]")
    tail = "" if wf["complete"] else f" (stopped at {wf['tail_fraction']:.0%} of the peak: a lower bound)"
    ax.set_title(f"G_F = {wf['G_F']:.4g} N/m{tail}", fontsize=10)
    ax.legend(fontsize=7)
    ax.grid(alpha=0.3)
    return plots._save(fig, out / "load_deflection.png"), wf


def load_cmod_figure(cmod, force, out: Path, G_F: float | None = None) -> Path:
    """load_cmod.png: the load against the crack-mouth opening, ``G_F`` [J/m^2] in the title
    where given."""
    plt = plots._plt()
    fig, ax = plt.subplots(figsize=(5.5, 4))
    ax.plot(np.asarray(cmod, float) * 1e3, np.asarray(force, float) / 1e3, "k-", lw=1.2)
    ax.set_xlabel("CMOD [mm]")
    ax.set_ylabel("load [kN]")
    ax.set_title("load-CMOD" + (f", G_F = {G_F:.4g} N/m" if G_F is not None else ""), fontsize=10)
    ax.grid(alpha=0.3)
    return plots._save(fig, out / "load_cmod.png")


def bending_figures(series: dict, ligament_area: float, outdir) -> list[Path]:
    """The load-deflection figure of a bending run's series (and load-CMOD where it has
    ``cmod``) in ``outdir``."""
    out = Path(outdir)
    out.mkdir(parents=True, exist_ok=True)
    load = pressed_load(series)
    path, wf = load_deflection_figure(pressed_deflection(series), load, ligament_area, out)
    files = [path]
    if "cmod" in series:
        files.append(load_cmod_figure(series["cmod"], load, out, wf["G_F"]))
    return files


def strain_map_figure(field, out: Path, component=(0, 0), title: str = "") -> Path:
    """strain_map.png: E_ij (``component``) of a 2D ``strain_field.StrainField`` per cell in %,
    as DIC figures show it (cells without a fit left blank), positions in mm."""
    i, j = component
    plt = plots._plt()
    fig, ax = plt.subplots(figsize=(6, 4))
    ex, ey = field.edges[0] * 1e3, field.edges[1] * 1e3
    values = np.ma.masked_invalid(field.component(i, j).T * 100)   # rows: y, columns: x
    # the colours over the 2nd-98th percentile: a few cells of a grain pair torn apart would
    # leave the rest of the map one colour
    lo, hi = np.percentile(values.compressed(), [2, 98]) if values.count() else (None, None)
    mesh = ax.pcolormesh(ex, ey, values, cmap="turbo", shading="flat", vmin=lo, vmax=hi)
    names = "xyz"
    bar = fig.colorbar(mesh, ax=ax, label=f"E_{names[i]}{names[j]} [%]")
    bar.formatter.set_useOffset(False)   # a nearly uniform field: its values, not an offset
    bar.update_ticks()
    ax.set_aspect("equal")
    ax.set_xlabel("x [mm]")
    ax.set_ylabel("y [mm]")
    ax.set_title(title or f"Green-Lagrange strain E_{names[i]}{names[j]}, cells of "
                 f"{(ex[1] - ex[0]):.3g} mm", fontsize=10)
    return plots._save(fig, out / "strain_map.png")


def bending_files(path, out: Path) -> list[Path]:
    """The figures of a bending run's results file (``plots.plot_all`` draws them where the file
    has a ligament area): load-deflection, load-CMOD, and where it has two snapshots or more,
    the strain map of the last one against the least strained (cells of d_max, the largest
    grain: a cell smaller than a grain holds too few grains for a gradient), with the width of
    the localized zone across the ligament (``ligament_zones``) in its title."""
    from .readers import load
    from .strain_field import strain_field

    rec = load(path)
    files = bending_figures(rec.series, rec.attrs["ligament_area"], out)
    zones = ligament_zones(rec)
    if not zones:
        return files
    ref, last = rec.reference, rec.frames[-1]
    X, x = _positions(ref, last)
    field = strain_field(X, x, 2 * float(ref.radius[ref.specimen].max()))
    w = zones[-1]["width"]
    zone = "no localized zone across the ligament" if w is None else \
        f"localized zone {w * 1e3:.3g} mm wide across the ligament"
    files.append(strain_map_figure(field, out, title=f"E_xx at {abs(last.strain) * 100:.3g} % strain\n{zone}"))
    return files


def ligament_zones(rec) -> list[dict]:
    """The width of the localized zone across the ligament at each snapshot after the least
    strained one of a bending run's record (``readers.load``): ``strain_field.zone_width`` of
    the grains' horizontal displacement along the horizontal line at the ligament's mid-height
    over the middle 30 % of the length, in cells of 2 d50 moved by d50 / 2 (the grading's d50,
    else the median grain diameter); per frame its strain, the pin's deflection [m] and, where the profile is a
    jump (``localization_width``'s ``localized``), the ``width`` [m] and the crack's ``x`` [m]
    (None before a crack crosses the line)."""
    from .strain_field import zone_width

    if len(rec.frames) < 2:
        return []
    ref = rec.reference
    scene = rec.attrs.get("scene") if isinstance(rec.attrs.get("scene"), dict) else {}
    sp = scene.get("specimen", {})
    d50 = float(scene.get("grading", {}).get("d50", 2 * np.median(ref.radius[ref.specimen])))
    length = float(ref.x[:, 0].max())
    a, H = float(sp.get("notch_depth", 0.0)), float(sp.get("height", ref.x[:, 1].max()))
    h = a + 0.5 * (H - a)
    out = []
    for fr in rec.frames:
        if fr is ref:
            continue
        X, x = _positions(ref, fr)
        row = {"strain": float(fr.strain), "deflection": float(abs(fr.strain) * rec.attrs["gauge_length"]),
               "width": None, "x": None, "localized": False}
        try:
            fit = zone_width(X, x, (0.35 * length, h), (0.65 * length, h), 2 * d50, 0.5 * d50)
        except Exception:   # no erf fit
            fit = None
        if fit is not None and fit["localized"]:   # a jump: a crack across the line
            row.update(width=float(fit["width"]), x=0.35 * length + float(fit["x0"]), localized=True)
        out.append(row)
    return out


def _positions(ref, frame):
    """The specimen grains' positions in ``ref`` and, row for row, in ``frame``."""
    keep = ref.specimen
    return ref.x[keep], frame.x[frame.index(ref.ids[keep])]
