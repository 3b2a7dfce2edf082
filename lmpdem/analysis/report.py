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
from ..errors import ParameterError
from .readers import WINDOW_HINT, displacement, load

RASTER_PER_DMIN = 20      # raster cell = d_min / 20 (its error: docs/analysis.md)
BAND_D50 = 5              # profile strip across the zone: the paper's 5 d50 cells
NARROW_D50 = 2            # and a narrower one (less of a meandering crack inside it)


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


class Context:
    """What the steps of ``analyze`` share: the record, the map frames, the profile frame,
    the output folder, the files written and the notes."""

    def __init__(self, rec, frames, profile, out: Path, sections):
        self.rec, self.frames, self.profile, self.out = rec, frames, profile, out
        self.sections = sections
        self.files: list[Path] = []
        self.notes: list[str] = []
        span = np.ptp(rec.reference.x, axis=0)
        self.aspect = float(span[1] / span[0])
        self.word = "compressive" if rec.attrs.get("mode") == "compression" else "tensile"

    def path(self, name: str) -> Path:
        """Where figure ``name`` goes; it is listed as written."""
        self.files.append(self.out / name)
        return self.out / name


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
    if profile_strain is None:
        profile_strain = nearest_strains(rec, [4 / 3 * peak_strain(rec)])[0]
    sections = [(np.asarray(a, float), np.asarray(b, float)) for a, b in sections or []]
    ctx = Context(rec, frames, rec.frame_at(profile_strain), out, sections)
    numbers = {"file": str(path), "mode": rec.attrs.get("mode"), "dimension": rec.dimension,
               "d50_m": rec.d50, "d_min_m": rec.d_min, "reference_strain": abs(rec.reference.strain),
               "map_strains": [abs(f.strain) for f in frames]}
    if abs(rec.reference.strain) > 0:
        ctx.notes.append("no snapshot at strain 0: displacements and e0 are measured from "
                         f"strain {abs(rec.reference.strain):g}; add 0.0 to output.snapshots")
    for step in (_cracks, _voids, _rotations, _fluctuations, _forces, _localization):
        numbers[step.__name__[1:]] = step(ctx)
    numbers["notes"] = ctx.notes
    (out / "analysis.json").write_text(json.dumps(_plain(numbers), indent=1))
    return numbers, ctx.files + [out / "analysis.json"]


def _plain(v):
    """JSON-ready: arrays to lists, numpy scalars to Python numbers, NaN to None."""
    if isinstance(v, dict):
        return {k: _plain(w) for k, w in v.items()}
    if isinstance(v, (list, tuple, np.ndarray)):
        return [_plain(w) for w in v]
    if isinstance(v, (np.integer, np.floating, float)):
        return None if not np.isfinite(v) else (int(v) if isinstance(v, np.integer) else float(v))
    return v


def _first_last(a) -> list[float]:
    return [float(a[0]), float(a[-1])]


def _cracks(ctx) -> dict:
    """Figs. 13 and 15: crack faces at the map strains, interaction and coordination numbers."""
    rec = ctx.rec
    faces, modes, counts = [], [], []
    for f in ctx.frames:
        b = rec.breaks_until(f.step)
        faces.append(damage.frame_crack_faces(rec, f, b) if len(b) else np.zeros((0, 2, 2)))
        modes.append(b["mode"] if len(b) else np.zeros(0, int))
        counts.append({"strain": abs(f.strain), "tension": int(np.sum(modes[-1] == 1)),
                       "shear": int(np.sum(modes[-1] == 2)),
                       "grains_lost_bonds": int(damage.damaged(f, b).sum())})
    maps.crack_map(ctx.frames, faces, modes, ctx.path("micro_cracks.png"), ctx.aspect)
    inter = damage.interaction_series(rec.series)
    existing = {"strain": [abs(f.strain) for f in rec.frames],
                "interactions": [damage.existing_interactions(f) for f in rec.frames]}
    curves.interaction_curves(inter, ctx.path("micro_contacts.png"), ctx.word, existing)
    return {"at_strains": counts, "interactions_first_last": _first_last(inter["interactions"]),
            "coordination_first_last": _first_last(inter["coordination"]),
            "existing_interactions": existing,
            "existing_interactions_first_last": _first_last(existing["interactions"])}


def _voids(ctx) -> dict:
    """Figs. 7 and 16: global void ratio of every snapshot, maps of e - e0 at the map strains."""
    rec = ctx.rec
    cell, probe = rec.d_min / RASTER_PER_DMIN, rec.d50
    box = _common_box(rec, margin=2 * probe)
    rasters = {f.step: voids.rasterise(*_discs(rec, f), cell, box, probe) for f in rec.frames}
    strain = [abs(f.strain) for f in rec.frames]
    e = [rasters[f.step].void_ratio for f in rec.frames]
    curves.void_ratio_curve(strain, e, ctx.path("micro_void_ratio.png"), ctx.word)
    xs, ys, e0 = voids.local_void_ratio(rasters[rec.reference.step], 5 * rec.d50, rec.d50)
    fields = []
    for f in ctx.frames:
        _, _, ef = voids.local_void_ratio(rasters[f.step], 5 * rec.d50, rec.d50)
        fields.append((f.strain, xs, ys, ef - e0))
    maps.void_map(fields, ctx.path("micro_void_maps.png"), ctx.aspect)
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
    """Figs. 17 and 18: rotation maps, the rotation of the three grains held by intact bonds
    that turned most by the snapshot of largest stress (later a fragment may spin as a whole);
    numbers over the specimen's grains held by at least two bonds or contacts."""
    rec = ctx.rec
    if any(f.quat is None for f in rec.frames):
        ctx.notes.append("no orientations in the snapshots: rerun with this lmpdem for rotations")
        return {}
    rots = [rotations.frame_rotations(f, rec.dimension) for f in ctx.frames]
    maps.rotation_map(ctx.frames, rots, ctx.path("micro_rotation_maps.png"), ctx.aspect)
    ids = rotations.most_rotated(max(rec.frames, key=lambda f: abs(f.stress)), rec.dimension)
    strain, series = rotations.rotation_series(rec.frames, ids, rec.dimension)
    curves.series_curves(strain, np.degrees(series), [f"{c}: grain {i}" for c, i in zip("abc", ids)],
                         ctx.path("micro_rotation_series.png"), ctx.word, "rotation [deg]")
    held = [np.degrees(np.abs(r[f.specimen & (f.interactions() >= 2)])) for r, f in zip(rots, ctx.frames)]
    return {"held_max_deg": [float(r.max()) for r in held],
            "held_p99_deg": [float(np.percentile(r, 99)) for r in held],
            "held_mean_deg": [float(r.mean()) for r in held],
            "any_max_deg": [float(np.degrees(np.abs(r[f.specimen]).max())) for r, f in zip(rots, ctx.frames)],
            "grains": ids, "series_strain": strain, "series_deg": np.degrees(series)}


def _fluctuations(ctx) -> dict:
    """Fig. 19: fluctuations and vortices at the windowed snapshot nearest the peak, vortex
    rotation against strain."""
    rec = ctx.rec
    windowed = rec.windowed()
    if not windowed:
        ctx.notes.append(f"no window positions in the snapshots: run with {WINDOW_HINT} for "
                         "displacement fluctuations and vortices")
        return {}
    f = min(windowed, key=lambda w: abs(abs(w.strain) - peak_strain(rec)))
    x, du = fluctuations.frame_fluctuations(f)
    found = fluctuations.vortices(x, du, rec.d50)
    maps.fluctuation_map(f, x, du, found, ctx.path("micro_fluctuations.png"), ctx.aspect, rec.d50)
    strain, strongest = fluctuations.vortex_series(windowed, rec.d50)
    rot = [np.degrees(v["rotation"]) if v else np.nan for v in strongest]
    curves.series_curves(strain, rot, ["strongest vortex"], ctx.path("micro_vortex_rotation.png"),
                         ctx.word, f"vortex rotation over {f.window_steps} steps [deg]")
    return {"strain": abs(f.strain), "window_steps": f.window_steps,
            "window_strain_increment": abs(f.window_strain - f.strain),
            "rms_fluctuation_m": float(np.sqrt(np.mean(np.sum(du ** 2, axis=1)))),
            "vortices": [_vortex(v) for v in found],
            "series_strain": strain, "series_rotation_deg": rot,
            "series_diameter_m": [v["diameter"] if v else np.nan for v in strongest]}


def _vortex(v) -> dict:
    return {"centre_m": v["centre"], "diameter_m": v["diameter"],
            "rotation_deg": float(np.degrees(v["rotation"])),
            **{k: v[k] for k in ("grains", "swirl", "coherence", "opening")}}


def _forces(ctx) -> dict:
    """Figs. 20 and 21: force networks at the map strains, forces along three neighbouring
    chains (chosen at the snapshot of largest stress) against strain."""
    rec = ctx.rec
    if any("bonds" not in f.pairs for f in rec.frames):
        ctx.notes.append("no force lists in the snapshots (model.bond_law = 'plugin' writes them)")
        return {}
    nets = [forces.network(f.x, *f.all_pairs()) for f in ctx.frames]
    maps.force_map(ctx.frames, nets, ctx.path("micro_forces.png"), ctx.aspect)
    sign = 1 if rec.attrs.get("mode") == "compression" else -1
    peak = max(rec.frames, key=lambda f: abs(f.stress))
    chains = [peak.ids[c] for c in forces.force_chains(peak.x, *peak.all_pairs(), sign=sign)]
    strain, series = forces.chain_series(rec.frames, chains)
    colours = ["red", "darkred", "salmon"] if sign > 0 else ["blue", "navy", "skyblue"]
    curves.series_curves(strain, sign * series, [f"chain {c}" for c in "abc"[:len(chains)]],
                         ctx.path("micro_chain_forces.png"), ctx.word,
                         f"mean {'compressive' if sign > 0 else 'tensile'} force [N]", colours)
    return {"extremes": [{"strain": abs(f.strain), **forces.extremes(n[1])} for f, n in zip(ctx.frames, nets)],
            "chains_ids": chains, "chain_strain": strain, "chain_force_N": series}


def _localization(ctx) -> dict:
    """Figs. 22 and 23 at the profile strain: erf fits of the displacement along sections
    across the main crack (or the given ones), the damage-zone width along the same sections."""
    rec, f = ctx.rec, ctx.profile
    b = rec.breaks_until(f.step)
    sections = ctx.sections
    if not sections:
        if len(b) < 3:
            ctx.notes.append(f"fewer than 3 broken bonds at strain {abs(f.strain):g}: no crack "
                             "to lay sections across (give --section)")
            return {}
        sections = localization.crack_sections(rec.break_points(b), rec.d50)
    return _profiles(ctx, f, b, sections)


def _narrow_fit(x, u, start, end, d50) -> dict:
    """The erf fit of the grains in the narrow strip ({} if it holds too few of them)."""
    try:
        return localization.localization_width(*localization.grain_profile(x, u, start, end, NARROW_D50 * d50))
    except ParameterError:
        return {}


def _profiles(ctx, f, b, sections) -> dict:
    rec = ctx.rec
    u = displacement(f, rec.reference)
    keep = f.specimen & (f.interactions() >= 2)     # loose grains move on their own
    band = BAND_D50 * rec.d50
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
                     "grains_narrow": _narrow_fit(f.x[keep], u[keep], start, end, rec.d50),
                     "damage_zone": zone})
    maps.displacement_map(f, u, sections, ctx.path("micro_displacements.png"), ctx.aspect)
    curves.profile_curves(profiles, ctx.path("micro_profiles.png"))
    maps.damage_map(f, damage.damaged(f, b), sections, ctx.path("micro_damage.png"), ctx.aspect)
    jumps = [r for r in rows if r["grains"]["localized"]]
    return {"strain": abs(f.strain), "band_m": band, "sections": rows,
            "width_m": [r["grains"]["width"] for r in jumps],
            "width_resolved": [r["grains"]["width"] >= r["grains"]["gap"] for r in jumps],
            "narrow_band_m": NARROW_D50 * rec.d50,
            "narrow_width_m": [r["grains_narrow"]["width"] for r in rows
                               if r["grains_narrow"].get("localized")],
            "cell_width_m": [r["cells"]["width"] for r in rows if r["cells"]["localized"]],
            "damage_zone_width_m": [r["damage_zone"]["width"] for r in jumps],
            "contact_spread_m": [r["damage_zone"]["contact_spread"] for r in jumps]}
