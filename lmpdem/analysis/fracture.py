"""Closed forms and reductions of the splitting and bending tests (issue 27), on plain arrays.

* ``work_of_fracture`` (in ``run.strengths``, where the summary computes G_F): the fracture energy
  G_F of a notched beam by the RILEM work-of-fracture method (RILEM TC-50 FMC, 1985).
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

#: shear coefficient of a rectangular section (Timoshenko)
KAPPA_RECTANGLE = 5.0 / 6.0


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
