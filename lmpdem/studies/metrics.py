"""The numbers a study compares, per run and per point (mean and spread over packing seeds).

Per run: the summary's E, peak and first peak, the post-peak shape, plus the pre-peak
non-linearity E eps_peak / sigma_peak (1: linear up to the peak), the stress fluctuation
before the peak (the sum of every fall of |stress| before the peak over the peak: 0 for a
smooth rise), the energy shares of the external work W at the peak and at the end of the run
(the paper's plastic dissipation is friction; bonds breaking release their elastic energy,
counted apart), the largest kinetic share after the peak, W itself, and the work done after
the peak.  SI units.
"""
from __future__ import annotations

import math

import numpy as np

#: energy terms of the results file's series and the paper's names for them
SHARES = {"elastic": "E_elastic", "plastic": "D_friction", "damping": "D_damping",
          "broken": "D_broken", "kinetic": "dE_kin"}
#: a confined run's numbers (``run.confinement``; NaN for the others)
CONFINED = ("sigma_1_at_peak", "peak_deviator", "deviator_drop", "sigma_3_error_max",
            "axial_strain_at_peak_deviator", "volumetric_strain_at_peak_deviator", "poisson_ratio_confined")
#: the per-run numbers that are averaged over seeds (summary keys and the ones made here)
KEYS = ("young_modulus", "peak_stress", "strain_at_peak", "first_peak_stress", "ductility",
        "nonlinearity", "prepeak_fluctuation", "kinetic_max_after_peak", "n_particles", "coordination", "work_at_peak", "work_at_end",
        "work_after_peak", "wall_time_s", "energy_balance_error",
        *(f"{k}_at_peak" for k in SHARES), *(f"{k}_at_end" for k in SHARES), *CONFINED)


def run_metrics(path) -> dict:
    """The numbers of one results file (magnitudes: compression is positive here)."""
    from ..run.reader import read
    from ..run.summary import summary

    d = summary(path)
    s = read(path).series
    stress = np.abs(s["stress"])
    ip = int(np.argmax(stress))
    falls = np.clip(-np.diff(stress[: ip + 1]), 0.0, None)
    out = {k: d[k] for k in ("young_modulus", "peak_stress", "first_peak_stress", "n_particles",
                             "wall_time_s", "energy_balance_error", "status")}
    out["strain_at_peak"] = abs(d["strain_at_peak"])
    # softened-at / peak strain: 1 is a sudden drop, larger a slower decline (the paper's ductility)
    out["ductility"] = d["post_peak"]["softened_over_peak_strain"]
    out["nonlinearity"] = d["young_modulus"] * out["strain_at_peak"] / d["peak_stress"] \
        if d["peak_stress"] > 0 else math.nan
    out["prepeak_fluctuation"] = float(falls.sum() / stress[ip]) if stress[ip] > 0 else math.nan
    out["coordination"] = float(s["coordination"][0])
    out.update({k: d.get(k, math.nan) for k in CONFINED})
    W = s["W"]
    out.update(work_at_peak=float(W[ip]), work_at_end=float(W[-1]), work_after_peak=float(W[-1] - W[ip]))
    after = s["dE_kin"][ip:] / np.where(W[ip:] != 0, W[ip:], np.nan)
    out["kinetic_max_after_peak"] = float(np.nanmax(after)) if np.any(np.isfinite(after)) else math.nan
    for name, key in SHARES.items():
        out[f"{name}_at_peak"] = float(s[key][ip] / W[ip]) if W[ip] else math.nan
        out[f"{name}_at_end"] = float(s[key][-1] / W[-1]) if W[-1] else math.nan
    return out


def curves(path) -> dict:
    """Strain [%] and stress [MPa] magnitudes, and every energy term [J], of a results file (a
    confined run's: the axial strain of its drive and the deviator)."""
    from ..run.reader import read

    s = read(path).series
    out = {"strain": np.abs(s["strain"]) * 100, "stress": np.abs(s["stress"]) / 1e6}
    if "deviator" in s:   # a confined run: the deviator over the drive, from the confined state
        drive = s["drive"] > 0.5
        ax = s["axial_strain_walls"][drive]
        out = {"strain": np.abs((1 + ax) / (1 + ax[0]) - 1) * 100, "stress": s["deviator"][drive] / 1e6}
        s = {k: v[drive] for k, v in s.items()}
    for key in ("W", *SHARES.values()):
        out[key] = s[key]
    return out


def aggregate(runs: list[dict]) -> dict:
    """Per key: mean, sample standard deviation, spread ((max - min) / |mean|) over seeds, n."""
    out = {"n": len(runs)}
    for k in KEYS:
        vals = np.array([r[k] for r in runs if r.get(k) is not None], float)
        vals = vals[np.isfinite(vals)]
        if len(vals) == 0:
            out[k] = {"mean": math.nan, "sd": math.nan, "spread": math.nan, "n": 0}
            continue
        mean = float(vals.mean())
        out[k] = {"mean": mean, "sd": float(vals.std(ddof=1)) if len(vals) > 1 else math.nan,
                  "spread": float((vals.max() - vals.min()) / abs(mean)) if len(vals) > 1 and mean else math.nan,
                  "n": int(len(vals))}
    return out


def loglog_slope(x, y) -> float:
    """Slope of log y against log x (1: proportional)."""
    x, y = np.asarray(x, float), np.asarray(y, float)
    ok = (x > 0) & (y > 0)
    if ok.sum() < 2:
        return math.nan
    return float(np.polyfit(np.log(x[ok]), np.log(y[ok]), 1)[0])


def spearman(x, y) -> float:
    """Rank correlation of y with x (+1: y grows with x throughout)."""
    from scipy.stats import spearmanr

    x, y = np.asarray(x, float), np.asarray(y, float)
    ok = np.isfinite(x) & np.isfinite(y)
    if ok.sum() < 2 or np.all(y[ok] == y[ok][0]):
        return math.nan
    return float(spearmanr(x[ok], y[ok]).statistic)
