"""The loops of a cyclic run (``protocol.Cyclic``), read from its series.

A branch is a run of rows in which the top plate moves one way (the sign of ``velocity_top``;
a confined run's rows before its ``drive`` count as its first);
a branch after the first starts at the row where the last one turned, which a cyclic program
records (its stages end on outputs).  Per cycle (a loading branch and the unloading after it):
the turning point; the unloading stiffness E_unload, the slope of a least-squares line through
the points of the unloading branch whose stress lies within UNLOAD_WINDOW of the turning
point's (the whole branch where fewer than MIN_ROWS do); the damage d = 1 - E_unload / E_0, E_0
the initial loading modulus (the summary's Young's modulus, over the first loading branch); and
the plastic strain, where the unloading branch crosses zero stress (NaN where it ends before).

The fit refuses a branch that says nothing of the unloading stiffness (``fit_unloading``):
E_unload and d are NaN there and ``cycle_unloading_fit`` says why (``FITTED`` where it fits):
fewer than MIN_ROWS rows; a stress range of the fitted rows below MIN_STRESS_RANGE of the
turning stress (a run ended just after its turn); a stress that does not fall; and a line
steeper than MAX_STIFFENING above E_0 allows, a stress that fell faster than any elastic
unloading: the specimen failed while being unloaded.  Measured: with
``output.checkpoint_every = 20000`` the last loop of inputs/cyclic_compression_quick.toml
unloads from 9.3 MPa to 2.7 MPa over 0.032 % of strain, a line of 20.9 GPa against E_0 = 7.0
GPa (d = -1.99; `lmpdem run inputs/cyclic_compression_quick.toml --set
output.checkpoint_every=20000`); an elastic loop gives d = -0.004 (tests/run/test_cyclic.py).
The stiffnesses are not clipped: a fitted branch stiffer than the one before stays as fitted.

Why the window starts below the turning point: a specimen unloaded past its peak goes on
cracking after the turn.  Measured on the third loop of inputs/cyclic_compression_quick.toml
(`lmpdem run` it; the loop turns at 0.19 %, past the peak at 0.186 %): 38 of the 48 bonds that
broke on its unloading branch broke before its stress had fallen by 10 %, and a line
through the first half of the fall is stiffer than the second loop's (5.92 against 5.55 GPa),
the window's is not (4.22 against 5.44 GPa).  Strains and stresses signed (tension positive);
SI units.
"""
from __future__ import annotations

import math

import numpy as np

UNLOAD_WINDOW = (0.3, 0.7)   # fractions of the turning point's stress
MIN_ROWS = 3                 # rows a fitted line needs
MIN_STRESS_RANGE = 0.2       # the fitted rows' stress range, a fraction of the turning stress
MAX_STIFFENING = 0.1         # E_unload at most (1 + this) E_0: d >= -0.1
FITTED = "fitted"


def branches(series: dict) -> list[np.ndarray]:
    """The row indices of each branch (one branch: a monotonic run, or a file without
    ``velocity_top``)."""
    n = len(series["strain"])
    v = np.sign(np.asarray(series.get("velocity_top", np.ones(n)), float))
    drive = np.asarray(series.get("drive", np.ones(n))) > 0.5
    if drive.any():   # a confined run's top platen turns as its servo applies the pressure: no branch
        v[~drive] = v[np.argmax(drive)]
    turns = np.flatnonzero(v[1:] * v[:-1] < 0)
    edges = [0, *turns.tolist(), n - 1]
    return [np.arange(a, b + 1) for a, b in zip(edges[:-1], edges[1:])]


def loops(series: dict, rows: list[np.ndarray], E0: float) -> dict:
    """Per cycle (lists, in order): its turning point (``cycle_peak_strain``,
    ``cycle_peak_stress``), ``cycle_unloading_modulus`` [Pa], ``cycle_damage``,
    ``cycle_plastic_strain`` and ``cycle_unloading_fit`` (``FITTED`` or why the branch was
    refused); ``rows``: the run's ``branches``, E0 [Pa] its initial modulus."""
    strain = np.asarray(series["strain"], float)
    stress = np.asarray(series["stress"], float)
    sign = _sign(series)
    out: dict[str, list] = {k: [] for k in ("cycle_peak_strain", "cycle_peak_stress", "cycle_unloading_modulus",
                                            "cycle_damage", "cycle_plastic_strain", "cycle_unloading_fit")}
    for down, (modulus, _, note) in zip(rows[1::2], unloading_lines(series, rows, E0)):
        out["cycle_peak_strain"].append(float(strain[down[0]]))
        out["cycle_peak_stress"].append(float(stress[down[0]]))
        out["cycle_unloading_modulus"].append(modulus)
        out["cycle_damage"].append(1.0 - modulus / E0 if E0 else math.nan)
        out["cycle_plastic_strain"].append(_at_zero_stress(strain[down], sign * stress[down]))
        out["cycle_unloading_fit"].append(note)
    return out


def unloading_lines(series: dict, rows: list[np.ndarray], E0: float) -> list[tuple[float, float, str]]:
    """(slope [Pa], intercept [Pa], ``FITTED`` or the reason) of the line of stress against
    strain fitted to each unloading branch (``fit_unloading``; E0 [Pa]: the initial modulus)."""
    strain = np.asarray(series["strain"], float)
    stress = np.asarray(series["stress"], float)
    sign = _sign(series)
    return [fit_unloading(strain[down], stress[down], sign, E0) for down in rows[1::2]]


def fit_unloading(strain: np.ndarray, stress: np.ndarray, sign: float, E0: float) -> tuple[float, float, str]:
    """(slope [Pa], intercept [Pa], note) of one unloading branch's rows: the least-squares line
    through its UNLOAD_WINDOW (the whole branch where fewer than MIN_ROWS rows lie in it), or
    NaN and the reason it was refused (the module docstring); ``sign``: the loading direction."""
    no = (math.nan, math.nan)
    s = sign * stress   # the stress falls along an unloading branch
    if len(s) < MIN_ROWS:
        return (*no, f"too few rows ({len(s)} < {MIN_ROWS})")
    if not s[0] > 0:
        return (*no, "not an unloading: it turns at no stress in the loading direction")
    sel = (s >= UNLOAD_WINDOW[0] * s[0]) & (s <= UNLOAD_WINDOW[1] * s[0])
    if sel.sum() < MIN_ROWS:
        sel[:] = True
    span = float(np.ptp(s[sel])) / s[0]
    if span < MIN_STRESS_RANGE:
        return (*no, f"a stress range of {span:.1%} of the turning stress (below {MIN_STRESS_RANGE:.0%})")
    slope, intercept = (float(c) for c in np.polyfit(strain[sel], stress[sel], 1))
    if not slope > 0:
        return (*no, "not an unloading: the stress does not fall with the strain")
    if E0 > 0 and slope > (1 + MAX_STIFFENING) * E0:
        return (*no, f"{slope / E0:.3g} x E_0, steeper than an elastic unloading: the specimen failed "
                     "while being unloaded")
    return slope, intercept, FITTED


def _sign(series: dict) -> float:
    """The loading direction: +1 where the top plate starts away from the bottom one (tension)."""
    return math.copysign(1.0, series["velocity_top"][0])


def _at_zero_stress(strain: np.ndarray, falling: np.ndarray) -> float:
    """The strain where ``falling`` (the stress of an unloading branch in the loading direction)
    first reaches zero, interpolated between the rows around it (NaN: it does not)."""
    below = np.flatnonzero(falling <= 0.0)
    if len(below) == 0:
        return math.nan
    j = int(below[0])
    if j == 0:
        return float(strain[0])
    f0, f1 = falling[j - 1], falling[j]
    return float(strain[j - 1] + (strain[j] - strain[j - 1]) * f0 / (f0 - f1))
