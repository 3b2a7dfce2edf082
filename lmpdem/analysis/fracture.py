"""Closed forms and reductions of the splitting and bending tests (issue 27), on plain arrays.

* ``work_of_fracture``: the fracture energy G_F of a notched beam by the RILEM work-of-fracture
  method (RILEM TC-50 FMC, 1985): the work of the load on the load-point deflection, the area
  under the load-deflection curve, over the ligament area (H - a) t.
* ``splitting_strength`` and the elastic stresses of a disc loaded on a diameter:
  ``hondros_centre`` (point loads) and ``hondros`` (loads spread over strips, Hondros 1959).
* ``timoshenko_deflection`` / ``timoshenko_stiffness``: a simply supported beam under a central
  load, bending and shear.
* ``stress_from_contacts``: the average stress of a region from its contact forces (Love-Weber).

SI units (N, m, Pa, J); stresses positive in tension.
"""
from __future__ import annotations

import math

import numpy as np

from ..errors import ParameterError

#: the load, as a fraction of its peak, at which the beam counts as separated (the curve's end)
END_FRACTION = 0.01
#: shear coefficient of a rectangular section (Timoshenko)
KAPPA_RECTANGLE = 5.0 / 6.0


def _in_loading_direction(v: np.ndarray) -> np.ndarray:
    """``v`` signed so that its largest magnitude is positive."""
    return v * (1.0 if v[np.argmax(np.abs(v))] >= 0 else -1.0)


def work_of_fracture(deflection, force, ligament_area: float, end_fraction: float = END_FRACTION) -> dict:
    """G_F [J/m^2] of a load-deflection curve (deflection [m], force [N], either sign: each is
    taken in its loading direction, the deflection from its first row) over ``ligament_area``
    [m^2], (H - a) t.  The area (trapezoids) runs from the first row to where the load, after
    its peak, first falls to ``end_fraction`` of the peak (interpolated), or to the last row.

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
    low = np.flatnonzero(f[ip:] <= end_fraction * peak)
    if len(low):   # cut at the crossing, interpolated between the rows around it
        j = ip + int(low[0])
        t = (f[j - 1] - end_fraction * peak) / (f[j - 1] - f[j])
        d = np.append(d[:j], d[j - 1] + t * (d[j] - d[j - 1]))
        f = np.append(f[:j], end_fraction * peak)
    work = float(np.trapezoid(f, d))
    complete = bool(len(low))
    tail = 0.0 if complete else max(float(f[-1] * d[-1]), 0.0)
    return {"G_F": work / ligament_area, "work": work, "tail_fraction": float(f[-1] / peak),
            "complete": complete, "peak_force": peak, "deflection_at_peak": float(d[ip]),
            "end_deflection": float(d[-1]), "tail_estimate": tail,
            "G_F_with_tail": (work + tail) / ligament_area}


def splitting_strength(F_max: float, D: float, t: float) -> float:
    """The splitting tensile strength f_sp = 2 F_max / (pi D t) [Pa] of a disc or cylinder of
    diameter ``D`` and thickness (length) ``t`` [m]."""
    return 2.0 * F_max / (math.pi * D * t)


def hondros_centre(F: float, D: float, t: float) -> tuple[float, float]:
    """(sigma_x, sigma_y) [Pa] at the centre of a disc under point loads ``F`` on its vertical
    diameter: 2F/(pi D t) across the load, -6F/(pi D t) along it."""
    s = F / (math.pi * D * t)
    return 2.0 * s, -6.0 * s


def hondros(F: float, D: float, t: float, b: float, r, diameter: str = "horizontal"):
    """Hondros' (1959) elastic stresses of a disc of diameter ``D``, thickness ``t`` [m] under
    the load ``F`` [N] spread as a uniform radial pressure over two arcs of chord ``b`` [m]
    at the ends of its vertical diameter, at the relative positions ``r`` = 2 (distance from
    the centre) / D in [-1, 1] along the ``diameter`` "horizontal" or "loaded" (vertical).
    Returns (sigma_x, sigma_y) [Pa]: horizontal and vertical.  The half angle of the arcs is
    alpha = asin(b / D); the pressure p = F / (b t), whose resultant is F (Hondros' F / (alpha
    D t) gives F sin(alpha) / alpha, 1.0012 F at b = D / 12)."""
    if not 0 < b < D:
        raise ParameterError(f"the strip width b = {b!r} m must be in (0, D = {D!r} m)")
    if diameter not in ("horizontal", "loaded"):
        raise ParameterError(f"diameter = {diameter!r}: 'horizontal' or 'loaded'")
    r2 = np.asarray(r, float) ** 2
    if np.any(r2 > 1):
        raise ParameterError("the relative positions r must lie in [-1, 1]")
    a = math.asin(b / D)
    p = F / (b * t)
    c = 2.0 * p / math.pi
    with np.errstate(divide="ignore"):
        if diameter == "horizontal":
            first = (1 - r2) * math.sin(2 * a) / (1 + 2 * r2 * math.cos(2 * a) + r2 ** 2)
            angle = np.arctan((1 - r2) / (1 + r2) * math.tan(a))
            return c * (first - angle), -c * (first + angle)
        first = (1 - r2) * math.sin(2 * a) / (1 - 2 * r2 * math.cos(2 * a) + r2 ** 2)
        angle = np.arctan((1 + r2) / (1 - r2) * math.tan(a))   # pi/2 at the rim: under the strip
    return c * (first - angle), -c * (first + angle)


def timoshenko_deflection(F: float, span: float, height: float, depth: float, E: float, nu: float,
                          kappa: float = KAPPA_RECTANGLE) -> float:
    """Midspan deflection [m] of a simply supported beam of rectangular section (``height`` x
    ``depth``) over ``span`` [m] under a central load ``F`` [N]: bending F S^3 / (48 E I) plus
    shear F S / (4 kappa G A), G = E / (2 (1 + nu))."""
    if not (span > 0 and height > 0 and depth > 0 and E > 0 and -1 < nu < 0.5 and kappa > 0):
        raise ParameterError(f"a beam needs span, height, depth, E > 0, nu in (-1, 0.5), kappa > 0; got "
                             f"{span!r}, {height!r}, {depth!r}, {E!r}, {nu!r}, {kappa!r}")
    inertia = depth * height ** 3 / 12.0
    G = E / (2.0 * (1.0 + nu))
    return F * span ** 3 / (48.0 * E * inertia) + F * span / (4.0 * kappa * G * depth * height)


def timoshenko_stiffness(span: float, height: float, depth: float, E: float, nu: float,
                         kappa: float = KAPPA_RECTANGLE) -> float:
    """The load over the midspan deflection [N/m] of ``timoshenko_deflection``'s beam."""
    return 1.0 / timoshenko_deflection(1.0, span, height, depth, E, nu, kappa)


def stress_from_contacts(points, forces, branches, volume: float) -> np.ndarray:
    """The average stress tensor [Pa] of a region of ``volume`` [m^3] (in 2D: area times the
    depth): sigma_ij = (1/V) sum_c f_i l_j (Love-Weber), one row per contact (or bond) c,
    ``forces`` (C, d) the force on grain a from grain b [N], ``branches`` (C, d) l = x_b - x_a
    [m]: tension positive (a pulled towards b).  ``points`` (C, d): where the contacts are,
    only checked for shape (select the region's contacts before).  Returns (d, d); symmetric
    where the grains are in moment balance."""
    f, l = np.atleast_2d(np.asarray(forces, float)), np.atleast_2d(np.asarray(branches, float))
    if f.shape != l.shape or np.shape(points) != f.shape:
        raise ParameterError(f"points, forces and branches need the same (C, d) shape, got "
                             f"{np.shape(points)}, {f.shape}, {l.shape}")
    if not volume > 0:
        raise ParameterError(f"volume = {volume!r} m^3 must be > 0")
    return np.einsum("ci,cj->ij", f, l) / volume
