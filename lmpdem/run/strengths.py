"""The numbers of the splitting and the bending tests, from a run's series and attributes
(``summary`` adds them by the specimen's shape).  SI units.

Splitting (a disc between loading strips): the gauge divides the mean strip force by pi D t / 2,
so the stress series is 2F/(pi D t) and its peak is the splitting strength f_sp (ASTM C496,
EN 12390-6).  Bending (a notched beam on two supports, a central pin): the gauge divides by
2 t (H - a)^2 / (3 S), so the stress is the nominal flexural stress of the net section; the
fracture energy is RILEM TC-50's work of fracture (``work_of_fracture``), the area under the
load against the pin's deflection over the ligament area (H - a) t.  A DEM beam has no
self-weight, so RILEM's m g d0 term is zero.
"""
from __future__ import annotations

import numpy as np

from ..errors import ParameterError

#: the load, as a fraction of its peak, at which the beam counts as separated (the curve's end)
END_FRACTION = 0.01


def _in_loading_direction(v: np.ndarray) -> np.ndarray:
    """``v`` signed so that its largest magnitude is positive."""
    return v * (1.0 if v[np.argmax(np.abs(v))] >= 0 else -1.0)


def work_of_fracture(deflection, force, ligament_area: float, end_fraction: float = END_FRACTION) -> dict:
    """G_F [J/m^2] of a load-deflection curve (deflection [m], force [N], either sign: each is
    taken in its loading direction, the deflection from its first row) over ``ligament_area``
    [m^2], (H - a) t.  The area (trapezoids) runs from the first row to where the load, after
    its peak, falls to ``end_fraction`` of the peak for good (interpolated), or to the last row.
    For good: a DEM beam's load swings as its crack runs, through zero for a step and back to
    over half its peak (bench/results/standard_tests.json's bending_2d_seed2), so the curve
    ends where it stays below.

    RILEM TC-50 integrates the whole curve, to the beam's separation.  A run that stopped
    before (``complete`` False, ``tail_fraction`` = the last load over the peak above
    ``end_fraction``) gives the measured area, a lower bound; ``tail_estimate`` is the work
    beyond the last row of a tail P = A / delta^2 through it (Elices, Guinea and Planas 1992),
    P_end delta_end, which ``G_F_with_tail`` adds.  Returned: ``G_F``, ``work`` [J],
    ``tail_fraction``, ``complete``, ``peak_force`` [N], ``deflection_at_peak``,
    ``end_deflection`` [m], ``tail_estimate`` [J], ``G_F_with_tail``."""
    d = np.asarray(deflection, float).ravel()
    f = np.asarray(force, float).ravel()
    if len(d) != len(f) or len(d) < 2:
        raise ParameterError(f"a load-deflection curve needs two arrays of the same length >= 2, got {len(d)} and {len(f)}")
    if not ligament_area > 0:
        raise ParameterError(f"ligament_area = {ligament_area!r} m^2 must be > 0: (H - a) t")
    if not 0 < end_fraction < 1:
        raise ParameterError(f"end_fraction = {end_fraction!r} must be in (0, 1)")
    d = _in_loading_direction(d - d[0])
    f = _in_loading_direction(f)
    ip = int(np.argmax(f))
    peak = float(f[ip])
    above = np.flatnonzero(f > end_fraction * peak)
    j = int(above[-1]) + 1   # the first row of the end, where the load stays below
    complete = j < len(f)
    if complete:   # cut at the crossing, interpolated between the rows around it
        t = (f[j - 1] - end_fraction * peak) / (f[j - 1] - f[j])
        d = np.append(d[:j], d[j - 1] + t * (d[j] - d[j - 1]))
        f = np.append(f[:j], end_fraction * peak)
    work = float(np.trapezoid(f, d))
    tail = 0.0 if complete else max(float(f[-1] * d[-1]), 0.0)
    return {"G_F": work / ligament_area, "work": work, "tail_fraction": float(f[-1] / peak),
            "complete": complete, "peak_force": peak, "deflection_at_peak": float(d[ip]),
            "end_deflection": float(d[-1]), "tail_estimate": tail,
            "G_F_with_tail": (work + tail) / ligament_area}


def splitting(attrs: dict, series: dict) -> dict:
    stress = np.abs(series["stress"])
    return {"splitting_strength": float(stress.max()), "force_max": float(stress.max() * attrs["area"])}


def bending(attrs: dict, series: dict) -> dict:
    # signed: a swing of the load through zero is no load in the direction of the push
    force = np.asarray(series["stress"], float) * attrs["area"]
    wf = work_of_fracture(series["displacement"], force, attrs["ligament_area"])
    ip = int(np.argmax(np.abs(force)))
    out = {"fracture_energy": wf["G_F"], "fracture_energy_with_tail": wf["G_F_with_tail"],
           "work_of_fracture": wf["work"], "separated": wf["complete"], "tail_force_fraction": wf["tail_fraction"],
           "force_max": wf["peak_force"], "deflection_at_peak": wf["deflection_at_peak"],
           "flexural_strength": float(abs(series["stress"][ip]))}
    if "cmod" in series:
        out["cmod_at_peak"] = float(series["cmod"][ip])
    return out


#: specimen shape -> its test's numbers
BY_SHAPE = {"disc": splitting, "beam": bending}


def numbers(attrs: dict, series: dict) -> dict:
    """The numbers of the test the specimen's shape makes (none for a prism or dog-bone)."""
    fn = BY_SHAPE.get(attrs.get("shape", ""))
    return fn(attrs, series) if fn and len(series.get("stress", ())) else {}
