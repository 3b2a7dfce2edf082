"""What a confined run (``plates.model = "confined"``) records and says in numbers.

``Confinement`` (an observable) records per row sigma_1 and sigma_3 (the platens' measured
mean pushes over the output interval, over their current faces, compression positive), the deviator sigma_1 - sigma_3, the
specimen's axial, lateral and volumetric strain from the platens' positions (tension
positive: a dilating specimen's volumetric strain is positive) and ``drive`` (0 while the
confining pressure is applied, 1 from the axial drive on).  ``confined_summary`` reads them:
the strains of the drive are counted from its start (the confined state), Poisson's ratio
-d(lateral)/d(axial) and the modulus d(deviator)/d(-axial) over the drive's points whose
deviator lies in ``summary.E_WINDOW`` of the peak deviator before it, the post-peak drop of
the deviator over DROP_STRAIN of axial strain past the peak, or to the end of a run that stops
before (brittle: it falls to the stop rule; ductile: it holds a residual strength), and the bulk
modulus of the confined state: the mean pressure over the volumetric strain where the confining
stage ended (3D p = (sigma_1 + 2 sigma_3) / 3; 2D, a plane of discs, p = (sigma_1 + sigma_3) / 2
over the area strain).  SI units.
"""
from __future__ import annotations

import math

import numpy as np

from .observables import Observable

#: the post-peak drop of the deviator is read this far (axial strain) past the peak
DROP_STRAIN = 5e-3


class Confinement(Observable):
    """The confined apparatus' stresses and size at an output (see the module docstring): the
    stresses from each platen's mean push over the output interval (the difference of its
    impulse over the time; at the first output its push then), which a single grain's rattle
    at a face does not swing."""

    def __init__(self, apparatus):
        self.apparatus = apparatus
        self.first_drive = 1 if apparatus.confinement else 0   # the stage index of the drive
        self.last = None   # (time, impulses) at the last output

    def read(self, sim, row):
        eng = sim.engine
        now = (eng.time, self.apparatus.impulses(eng))
        pushes = None
        if self.last is not None and now[0] > self.last[0]:
            dt = now[0] - self.last[0]
            pushes = {f: abs(j - self.last[1][f]) / dt for f, j in now[1].items()}
        self.last = now
        s = self.apparatus.stresses(eng, pushes)
        return {**s, "deviator": s["sigma_1"] - s["sigma_3"],
                "drive": int(sim.stage_index >= self.first_drive)}

    def state(self):
        return {"last": self.last}

    def restore(self, state):
        self.last = None if state["last"] is None else (state["last"][0], dict(state["last"][1]))


def _relative(size, size0):
    return (1.0 + size) / (1.0 + size0) - 1.0


def confined_summary(series: dict, attrs: dict) -> dict:
    """The numbers of a confined run's series (``{}`` for a run without them)."""
    if "deviator" not in series or not np.any(series["drive"] > 0.5):
        return {}
    drive = np.flatnonzero(series["drive"] > 0.5)
    i0 = drive[0]
    q = series["deviator"][drive]
    ax = _relative(series["axial_strain_walls"][drive], series["axial_strain_walls"][i0])
    lat = _relative(series["lateral_strain_walls"][drive], series["lateral_strain_walls"][i0])
    vol = _relative(series["volumetric_strain_walls"][drive], series["volumetric_strain_walls"][i0])
    target = float(attrs.get("confinement", math.nan))
    s3 = series["sigma_3"][drive]
    ip = int(np.argmax(q))
    out = {"confinement": target, "sigma_3_mean": float(np.mean(s3)),
           "sigma_3_error_max": float(np.max(np.abs(s3 - target)) / target) if target > 0 else math.nan,
           "peak_deviator": float(q[ip]), "sigma_1_at_peak": float(series["sigma_1"][drive][ip]),
           "axial_strain_at_peak_deviator": float(ax[ip]),
           "volumetric_strain_at_peak_deviator": float(vol[ip]),
           "deviator_drop": _drop(q, ax, ip),
           **_elastic(ax, lat, q, ip)}
    if i0 > 0:
        out["bulk_modulus_confined"] = _bulk(series, i0 - 1, int(attrs.get("dimension", 3)))
    return out


def _drop(q, ax, ip) -> float:
    """The deviator's fall over DROP_STRAIN of axial strain past its peak (or to the end of a
    run that stops before), over the peak."""
    past = np.flatnonzero((np.arange(len(q)) > ip) & (ax <= ax[ip] - DROP_STRAIN))
    j = int(past[0]) if len(past) else len(q) - 1
    return float((q[ip] - q[j]) / q[ip]) if q[ip] > 0 else math.nan


def _elastic(ax, lat, q, ip, window=None) -> dict:
    """Modulus and Poisson's ratio of the drive over the deviator window before the peak."""
    from .summary import E_WINDOW

    lo, hi = window or E_WINDOW
    sel = np.zeros(len(q), bool)
    sel[: ip + 1] = (q[: ip + 1] >= lo * q[ip]) & (q[: ip + 1] <= hi * q[ip])
    if sel.sum() < 2 or q[ip] <= 0:
        return {"young_modulus_confined": math.nan, "poisson_ratio_confined": math.nan}
    return {"young_modulus_confined": float(-np.polyfit(ax[sel], q[sel], 1)[0]),
            "poisson_ratio_confined": float(-np.polyfit(ax[sel], lat[sel], 1)[0])}


def _bulk(series: dict, i: int, dimension: int) -> float:
    """The mean pressure over the (negative) volumetric strain at row ``i`` (module docstring)."""
    s1, s3 = series["sigma_1"][i], series["sigma_3"][i]
    p = (s1 + s3) / 2 if dimension == 2 else (s1 + 2 * s3) / 3
    ev = series["volumetric_strain_walls"][i]
    return float(-p / ev) if ev < 0 else math.nan
