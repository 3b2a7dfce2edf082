"""``lmpdem analyze OUT.h5 [--strain S ...] -o DIR``: every micro-level analysis of a results
file as PNG figures laid out like the paper's Figs. 7 and 13-23 and one JSON of the numbers
(``analysis.json``).  The file is only read.  What the file lacks (window positions,
orientations, force lists) is skipped with a note naming the option that produces it.
"""
from __future__ import annotations

import json
from pathlib import Path

import numpy as np

from . import curves, damage, fluctuations, forces, localization, maps, rotations, voids
from .readers import WINDOW_HINT, displacement, load

RASTER_PER_DMIN = 10      # raster cell = d_min / 10 (error: docs/analysis.md)


def peak_strain(rec) -> float:
    """Strain magnitude at the largest stress of the run."""
    s = rec.series
    return abs(s["strain"][int(np.argmax(np.abs(s["stress"])))]) if len(s.get("stress", [])) else 0.0


def nearest_strains(rec, targets) -> list[float]:
    """The snapshot strains (magnitudes, above 0) nearest each target, without repeats."""
    have = sorted({abs(f.strain) for f in rec.frames if abs(f.strain) > 0}) or [abs(rec.frames[-1].strain)]
    return sorted({min(have, key=lambda e: abs(e - t)) for t in targets})


def default_strains(rec) -> list[float]:
    """Up to three snapshot strains like the paper's maps: a third of the peak strain
    ("initially"), the peak, and twice the peak strain ("after the peak")."""
    peak = peak_strain(rec)
    return nearest_strains(rec, (peak / 3, peak, 2 * peak))


def analyze(path, outdir, strains=None, sections=None, profile_strain=None) -> tuple[dict, list[Path]]:
    """Run every analysis of results file ``path`` into folder ``outdir``: the maps at
    ``strains`` (default ``default_strains``), the displacement profiles at ``profile_strain``
    (default: the snapshot nearest 4/3 of the peak strain, as the paper's 0.2 % / 0.15 % and
    0.02 % / 0.015 %) along ``sections`` ((start, end) pairs [m]; default: across the main
    crack).  Returns (the numbers, the files written)."""
    rec = load(path)
    out = Path(outdir)
    out.mkdir(parents=True, exist_ok=True)
    frames = [rec.frame_at(e) for e in (strains or default_strains(rec))]
    profile = rec.frame_at(profile_strain if profile_strain is not None else
                           nearest_strains(rec, [4 / 3 * peak_strain(rec)])[0])
    sections = [(np.asarray(a, float), np.asarray(b, float)) for a, b in sections or []]
    ctx = {"rec": rec, "frames": frames, "out": out, "notes": [], "files": [], "sections": sections,
           "profile": profile,
           "aspect": _aspect(rec), "word": "compressive" if rec.attrs.get("mode") == "compression" else "tensile"}
    numbers = {"file": str(path), "mode": rec.attrs.get("mode"), "dimension": rec.dimension,
               "d50_m": rec.d50, "d_min_m": rec.d_min,
               "reference_strain": abs(rec.reference.strain),
               "map_strains": [abs(f.strain) for f in frames]}
    if abs(rec.reference.strain) > 0:
        ctx["notes"].append("no snapshot at strain 0: displacements and e0 are measured from "
                            f"strain {abs(rec.reference.strain):g}; add 0.0 to output.snapshots")
    for step in (_cracks, _voids, _rotations, _fluctuations, _forces, _localization):
        numbers[step.__name__[1:]] = step(ctx)
    numbers["notes"] = ctx["notes"]
    (out / "analysis.json").write_text(json.dumps(_plain(numbers), indent=1))
    return numbers, ctx["files"] + [out / "analysis.json"]


def _aspect(rec) -> float:
    x = rec.reference.x
    span = np.ptp(x, axis=0)
    return float(span[1] / span[0])


def _plain(v):
    """JSON-ready: arrays to lists, numpy scalars to Python numbers, NaN to None."""
    if isinstance(v, dict):
        return {k: _plain(w) for k, w in v.items()}
    if isinstance(v, (list, tuple, np.ndarray)):
        return [_plain(w) for w in v]
    if isinstance(v, (np.integer, np.floating, float)):
        return None if not np.isfinite(v) else (int(v) if isinstance(v, np.integer) else float(v))
    return v


def _cracks(ctx) -> dict:
    """Figs. 13 and 15: crack faces at the map strains, interaction and coordination numbers."""
    rec, frames = ctx["rec"], ctx["frames"]
    faces, modes, counts = [], [], []
    for f in frames:
        b = rec.breaks_until(f.step)
        faces.append(damage.frame_crack_faces(rec, f, b) if len(b) else np.zeros((0, 2, 2)))
        modes.append(b["mode"] if len(b) else np.zeros(0, int))
        counts.append({"strain": abs(f.strain), "tension": int(np.sum(modes[-1] == 1)),
                       "shear": int(np.sum(modes[-1] == 2)),
                       "grains_lost_bonds": int(damage.damaged(f, b).sum())})
    ctx["files"].append(maps.crack_map(frames, faces, modes, ctx["out"] / "micro_cracks.png", ctx["aspect"]))
    inter = damage.interaction_series(rec.series)
    ctx["files"].append(curves.interaction_curves(inter, ctx["out"] / "micro_contacts.png", ctx["word"]))
    return {"at_strains": counts,
            "interactions_first_last": [float(inter["interactions"][0]), float(inter["interactions"][-1])],
            "coordination_first_last": [float(inter["coordination"][0]), float(inter["coordination"][-1])]}


def _voids(ctx) -> dict:
    """Figs. 7 and 16: global void ratio of every snapshot, maps of e - e0 at the map strains."""
    rec = ctx["rec"]
    cell, probe = rec.d_min / RASTER_PER_DMIN, rec.d50
    box = _common_box(rec, margin=2 * probe)
    rasters = {f.step: voids.rasterise(*_discs(rec, f), cell, box, probe) for f in rec.frames}
    strain = [abs(f.strain) for f in rec.frames]
    e = [rasters[f.step].void_ratio for f in rec.frames]
    ctx["files"].append(curves.void_ratio_curve(strain, e, ctx["out"] / "micro_void_ratio.png", ctx["word"]))
    xs, ys, e0 = voids.local_void_ratio(rasters[rec.reference.step], 5 * rec.d50, rec.d50)
    fields = []
    for f in ctx["frames"]:
        _, _, ef = voids.local_void_ratio(rasters[f.step], 5 * rec.d50, rec.d50)
        fields.append((f.strain, xs, ys, ef - e0))
    ctx["files"].append(maps.void_map(fields, ctx["out"] / "micro_void_maps.png", ctx["aspect"]))
    return {"cell_m": cell, "probe_m": probe, "window_m": 5 * rec.d50, "step_m": rec.d50,
            "strain": strain, "e": e,
            "map_range": [[float(np.nanmin(m[3])), float(np.nanmax(m[3]))] for m in fields]}


def _discs(rec, frame):
    """Specimen grains as discs in the plane (3D: cut by the mid-depth plane)."""
    keep = frame.specimen
    if rec.dimension == 2:
        return frame.x[keep], frame.radius[keep]
    return voids.section_discs(frame.x[keep], frame.depth[keep], frame.radius[keep])


def _common_box(rec, margin):
    boxes = np.array([voids.box_of(*_discs(rec, f)) for f in rec.frames])
    return (boxes[:, 0].min() - margin, boxes[:, 1].max() + margin,
            boxes[:, 2].min() - margin, boxes[:, 3].max() + margin)


def _rotations(ctx) -> dict:
    """Figs. 17 and 18: rotation maps, the rotation of the three most rotated grains."""
    rec, frames = ctx["rec"], ctx["frames"]
    if any(f.quat is None for f in rec.frames):
        ctx["notes"].append("no orientations in the snapshots: rerun with this lmpdem for rotations")
        return {}
    rots = [rotations.frame_rotations(f, rec.dimension) for f in frames]
    ctx["files"].append(maps.rotation_map(frames, rots, ctx["out"] / "micro_rotation_maps.png", ctx["aspect"]))
    ids = rotations.most_rotated(frames[-1], rec.dimension)
    strain, series = rotations.rotation_series(rec.frames, ids, rec.dimension)
    ctx["files"].append(curves.series_curves(strain, np.degrees(series), [f"{c}: grain {i}" for c, i in zip("abc", ids)],
                                             ctx["out"] / "micro_rotation_series.png", ctx["word"], "rotation [deg]"))
    spec = [r[f.specimen] for r, f in zip(rots, frames)]
    return {"max_abs_deg": [float(np.degrees(np.abs(r).max())) for r in spec],
            "mean_abs_deg": [float(np.degrees(np.abs(r).mean())) for r in spec],
            "grains": ids, "series_strain": strain, "series_deg": np.degrees(series)}


def _fluctuations(ctx) -> dict:
    """Fig. 19: fluctuations and vortices at the windowed snapshot nearest the peak, vortex
    rotation against strain."""
    rec = ctx["rec"]
    windowed = rec.windowed()
    if not windowed:
        ctx["notes"].append(f"no window positions in the snapshots: run with {WINDOW_HINT} for "
                            "displacement fluctuations and vortices")
        return {}
    peak = peak_strain(rec)
    f = min(windowed, key=lambda w: abs(abs(w.strain) - peak))
    x, du = fluctuations.frame_fluctuations(f)
    found = fluctuations.vortices(x, du, rec.d50)
    ctx["files"].append(maps.fluctuation_map(f, x, du, found, ctx["out"] / "micro_fluctuations.png",
                                             ctx["aspect"], rec.d50))
    strain, strongest = fluctuations.vortex_series(windowed, rec.d50)
    rot = [np.degrees(v["rotation"]) if v else np.nan for v in strongest]
    ctx["files"].append(curves.series_curves(strain, rot, ["strongest vortex"], ctx["out"] / "micro_vortex_rotation.png",
                                             ctx["word"], f"vortex rotation over {f.window_steps} steps [deg]"))
    return {"strain": abs(f.strain), "window_steps": f.window_steps,
            "window_strain_increment": abs(f.window_strain - f.strain),
            "rms_fluctuation_m": float(np.sqrt(np.mean(np.sum(du ** 2, axis=1)))),
            "vortices": [_vortex(v) for v in found],
            "series_strain": strain, "series_rotation_deg": rot,
            "series_diameter_m": [v["diameter"] if v else np.nan for v in strongest]}


def _vortex(v) -> dict:
    return {"centre_m": v["centre"], "diameter_m": v["diameter"],
            "rotation_deg": float(np.degrees(v["rotation"])), "grains": v["grains"],
            "swirl": v["swirl"], "coherence": v["coherence"]}


def _forces(ctx) -> dict:
    """Figs. 20 and 21: force networks at the map strains, forces along three neighbouring
    chains (chosen at the snapshot nearest the peak) against strain."""
    rec, frames = ctx["rec"], ctx["frames"]
    if any("bonds" not in f.pairs for f in rec.frames):
        ctx["notes"].append("no force lists in the snapshots (model.bond_law = 'plugin' writes them)")
        return {}
    nets = [forces.network(f.x, *f.all_pairs()) for f in frames]
    ctx["files"].append(maps.force_map(frames, nets, ctx["out"] / "micro_forces.png", ctx["aspect"]))
    sign = 1 if rec.attrs.get("mode") == "compression" else -1
    peak = max(rec.frames, key=lambda f: abs(f.stress))
    chains = forces.force_chains(peak.x, *peak.all_pairs(), sign=sign)
    chain_ids = [peak.ids[c] for c in chains]
    strain, series = forces.chain_series(rec.frames, chain_ids)
    ctx["files"].append(curves.series_curves(strain, sign * series, [f"chain {c}" for c in "abc"[:len(chains)]],
                                             ctx["out"] / "micro_chain_forces.png", ctx["word"],
                                             f"mean {'compressive' if sign > 0 else 'tensile'} force [N]",
                                             colors=["red", "darkred", "salmon"] if sign > 0 else ["blue", "navy", "skyblue"]))
    return {"extremes": [{"strain": abs(f.strain), **forces.extremes(n[1])} for f, n in zip(frames, nets)],
            "chains_ids": chain_ids, "chain_strain": strain, "chain_force_N": series}


def _localization(ctx) -> dict:
    """Figs. 22 and 23 at the profile strain: erf fits of the displacement along sections
    across the main crack (or the given ones), the damage-zone width along the same sections."""
    rec = ctx["rec"]
    f = ctx["profile"]
    b = rec.breaks_until(f.step)
    sections = ctx.get("sections")
    if not sections:
        if len(b) < 3:
            ctx["notes"].append(f"fewer than 3 broken bonds at strain {abs(f.strain):g}: no crack "
                                "to lay sections across (give --section)")
            return {}
        sections = localization.crack_sections(rec.break_points(b), rec.d50)
    return _profiles(ctx, f, b, sections)


def _profiles(ctx, f, b, sections) -> dict:
    rec = ctx["rec"]
    u = displacement(f, rec.reference)
    keep = f.specimen & (f.interactions() >= 2)     # loose grains move on their own
    band = 5 * rec.d50
    ia, ib = f.index(b["id_a"]), f.index(b["id_b"])
    profiles, rows = [], []
    for start, end in sections:
        s, v = localization.grain_profile(f.x[keep], u[keep], start, end, band)
        cs, cv = localization.cell_profile(f.x[keep], u[keep], start, end, band, rec.d50)
        fit = localization.localization_width(s, v)
        cell_fit = localization.localization_width(cs[np.isfinite(cv)], cv[np.isfinite(cv)])
        zone = damage.damage_zone_width(f.x[ia], f.x[ib], f.radius[ia], f.radius[ib], start, end,
                                        band, x0=fit["x0"])
        profiles.append({"s": s, "u": v, "cell_s": cs, "cell_u": cv, "fit": fit})
        rows.append({"start_m": start, "end_m": end, "grains": fit, "cells": cell_fit,
                     "damage_zone": zone})
    ctx["files"].append(maps.displacement_map(f, u, sections, ctx["out"] / "micro_displacements.png", ctx["aspect"]))
    ctx["files"].append(curves.profile_curves(profiles, ctx["out"] / "micro_profiles.png"))
    lost = damage.damaged(f, b)
    ctx["files"].append(maps.damage_map(f, lost, sections, ctx["out"] / "micro_damage.png", ctx["aspect"]))
    jumps = [r for r in rows if r["grains"]["localized"]]
    return {"strain": abs(f.strain), "band_m": band, "sections": rows,
            "width_m": [r["grains"]["width"] for r in jumps],
            "width_resolved": [r["grains"]["width"] >= r["grains"]["gap"] for r in jumps],
            "cell_width_m": [r["cells"]["width"] for r in rows if r["cells"]["localized"]],
            "damage_zone_width_m": [r["damage_zone"]["width"] for r in jumps],
            "contact_spread_m": [r["damage_zone"]["contact_spread"] for r in jumps]}
