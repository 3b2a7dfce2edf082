"""The verdicts of docs/paper_reproduction.md by its stated rule, from the committed results:

* reproduced: the paper's direction and, where it gives a magnitude, ours within the larger of
  TOLERANCE and the measured packing spread of that quantity;
* partly: the direction, not the magnitude;
* not reproduced: the opposite direction, or a change smaller than the packing spread where the
  paper states one;
* not decided: a difference below SPREADS packing spreads measured with one seed.

Each comparison records ours, the paper's, the relative difference, the spread it is judged
against and the verdict.  Writes bench/results/verdicts.json.  Run (after bench/validation.py
and bench/studies.py):
    .venv/bin/python -m bench.verdicts
"""
from __future__ import annotations

import json
import sys
from pathlib import Path

from .provenance import write_result

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent

TOLERANCE = 0.15      # the larger of this and the packing spread: a magnitude reproduced
SPREADS = 3           # a difference below this many spreads needs three seeds


def _load(rel: str) -> dict | None:
    p = ROOT / rel
    return json.loads(p.read_text()) if p.exists() else None


def magnitude(ours: float, paper: float, spread: float) -> dict:
    """Ours against a value the paper states: reproduced within max(TOLERANCE, spread)."""
    diff = ours / paper - 1.0
    allowed = max(TOLERANCE, spread)
    return {"ours": ours, "paper": paper, "difference": diff, "allowed": allowed,
            "verdict": "reproduced" if abs(diff) <= allowed else "not reproduced"}


def trend(first: float, last: float, spread: float, paper_sign: int, seeds: int) -> dict:
    """A change from the first to the last point against the paper's direction (+1 up, -1
    down, 0: no change)."""
    change = last / first - 1.0
    within = abs(change) <= spread
    if paper_sign == 0:
        verdict = "reproduced" if within else "not reproduced"
        if within and seeds < 3:
            verdict = "not decided"
    elif within:
        verdict = "not reproduced" if seeds >= 3 or abs(change) < spread else "not decided"
    elif (change > 0) == (paper_sign > 0):
        verdict = "reproduced" if abs(change) > SPREADS * spread or seeds >= 3 else "not decided"
    else:
        verdict = "not reproduced" if abs(change) > SPREADS * spread or seeds >= 3 else "not decided"
    return {"first": first, "last": last, "change": change, "spread": spread, "paper_direction": paper_sign,
            "seeds": seeds, "verdict": verdict}


def _point(study: dict, mode: str, value: float, key: str) -> tuple[float, int] | None:
    for p in study["points"]:
        if p["mode"] == mode and abs(p["value"] - value) < 1e-12 and p["stats"]["n"]:
            return p["stats"][key]["mean"], p["stats"]["n"]
    return None


def main() -> int:
    v = _load("bench/validation.json")
    paper = _load("bench/results/paper.json")["statements"]
    sp, conv = v["spreads"], v["conventions"]["2dL"]
    spread = {"c_peak": sp["compression_2dL_grains_r1e-1"]["peak_stress"]["spread"],
              "t_peak": sp["tension_2dL_grains_r1e-2"]["peak_stress"]["spread"],
              "c_strain": sp["compression_2dL_grains_r1e-1"]["strain_at_peak"]["spread"],
              "t_strain": sp["tension_2dL_grains_r1e-2"]["strain_at_peak"]["spread"],
              "c_E": sp["compression_2dL_grains_r1e-1"]["young_modulus"]["spread"],
              "t_E": sp["tension_2dL_grains_r1e-2"]["young_modulus"]["spread"]}
    t_strain = sp["tension_2dL_grains_r1e-2"]["strain_at_peak"]["mean"] * 100
    c_strain = sp["compression_2dL_grains_r1e-1"]["strain_at_peak"]["mean"] * 100
    out = {"rule": {"tolerance": TOLERANCE, "spreads": SPREADS}, "spreads": spread, "comparisons": {
        "strain_at_compressive_peak": magnitude(c_strain, paper["strain_peak_c"]["value"], spread["c_strain"]),
        "strain_at_tensile_peak_vs_fig13": magnitude(t_strain, paper["strain_peak_t_fig13"]["value"], spread["t_strain"]),
        "strain_at_tensile_peak_vs_energy_section": magnitude(t_strain, paper["strain_peak_t_energy"]["value"],
                                                              spread["t_strain"]),
        "f_c_over_f_t_end": magnitude(conv["f_c_over_f_t_end_seed_mean"], paper["f_c_over_f_t_from_values"]["value"],
                                      max(spread["c_peak"], spread["t_peak"])),
        "f_c_over_f_t_neck": magnitude(conv["f_c_over_f_t_neck_seed_mean"], paper["f_c_over_f_t_from_values"]["value"],
                                       max(spread["c_peak"], spread["t_peak"])),
        "work_ratio_c_t": magnitude(conv["work_ratio_at_peaks"], paper["energy_ratio_c_t"]["value"],
                                    max(spread["c_peak"], spread["t_peak"])),
        "damping_share_c_peak_yade_books": magnitude(conv["shares_c_yade"]["damping"] * 100,
                                                     paper["share_c_peak_damping"]["value"], spread["c_peak"]),
        "elastic_share_c_peak_yade_books": magnitude(conv["shares_c_yade"]["elastic"] * 100,
                                                     paper["share_c_peak_elastic"]["value"], spread["c_peak"])}}
    cm = _load("bench/results/studies/contact-modulus.json")
    if cm:
        e15 = _point(cm, "compression", 15.0, "young_modulus")
        out["comparisons"]["E_over_E_c_layer_depth"] = magnitude(e15[0] / 15e9, paper["E_over_Ec"]["value"], spread["c_E"])
    ms = _load("bench/results/studies/min-size.json")
    if ms:
        a, b = _point(ms, "tension", 1.0, "peak_stress"), _point(ms, "tension", 0.5, "peak_stress")
        if a and b:
            seeds = min(a[1], b[1])
            # section 3: f_t grows with d_min (so falls from 1 to 0.5 mm); Conclusions: the opposite
            out["comparisons"]["f_t_min_size_section3"] = trend(a[0], b[0], spread["t_peak"], -1, seeds)
            out["comparisons"]["f_t_min_size_conclusions"] = trend(a[0], b[0], spread["t_peak"], +1, seeds)
    sr = _load("bench/results/studies/strain-rate.json")
    if sr:
        a, b = _point(sr, "compression", 0.02, "peak_stress"), _point(sr, "compression", 0.3, "peak_stress")
        if a and b:
            # the paper's curves change from about 2e-2 /s up (quasi-static below 1e-2 /s)
            out["comparisons"]["f_c_rate_0.02_to_0.3"] = trend(a[0], b[0], spread["c_peak"], +1, min(a[1], b[1]))
    se = _load("bench/results/studies/size-effect.json")
    if se:
        heights = sorted(p["value"] for p in se["points"] if p["stats"]["n"])
        small, big = (_point(se, "tension", h, "peak_stress") for h in (heights[0], heights[-1])) \
            if len(heights) > 1 else (None, None)
        if small and big:
            # the paper: the smallest (75 mm) 60 % above the largest (600 mm) dog-bone
            out["comparisons"]["size_effect_smallest_over_largest"] = {
                **magnitude(small[0] / big[0] - 1.0, paper["size_effect"]["value"] / 100, spread["t_peak"]),
                "heights_mm": [heights[0], heights[-1]]}
    en = _load("bench/results/studies/energies.json")
    if en:
        c = next(p["stats"] for p in en["points"] if p["mode"] == "compression")
        t = next(p["stats"] for p in en["points"] if p["mode"] == "tension")
        share = lambda st, k: st[k]["mean"] * 100   # noqa: E731
        for key, st, k, pk in (("c_peak_elastic", c, "elastic_at_peak", "share_c_peak_elastic"),
                               ("c_peak_plastic", c, "plastic_at_peak", "share_c_peak_plastic"),
                               ("c_peak_damping", c, "damping_at_peak", "share_c_peak_damping"),
                               ("t_peak_elastic", t, "elastic_at_peak", "share_t_peak_elastic")):
            out["comparisons"][f"energies_{key}"] = magnitude(share(st, k), paper[pk]["value"], spread["c_peak"])
        out["comparisons"]["energies_work_ratio_c_t"] = magnitude(c["work_at_peak"]["mean"] / t["work_at_peak"]["mean"],
                                                                  paper["energy_ratio_c_t"]["value"], spread["c_peak"])
    write_result("verdicts", out)
    return 0


if __name__ == "__main__":
    sys.exit(main())
