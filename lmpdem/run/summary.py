"""What a results file says in numbers (``lmpdem summary``).

Young's modulus is the slope of a least-squares line through the stress-strain points whose
stress magnitude lies between 10 % and 40 % of the first peak, before it (the linear elastic
start; the window is returned with the value), of the first loading branch (a cyclic run's:
``cycles``); Poisson's ratio -d(lateral strain)/d(axial strain) over the same points.  A cyclic
run's summary adds its loops (``cycles.loops``).  Stresses are positive in tension; peak_stress
is a magnitude.  The first peak is the running maximum of |stress| at the first output where
|stress| has fallen FIRST_PEAK_DROP below it, counting only outputs after the running maximum
has reached FIRST_PEAK_FLOOR of the global peak (start-up transients of the plate are no peak):
the first softening, which differs from the global peak when a cracked specimen re-hardens
between the plates.  LAMMPS keeps the first peak over every step (plugin fix ``lmpdem/peaks``),
so ``first_peak_stress`` does not depend on ``output.every``; ``peak_stress`` (and E) are read
from the outputs, ``peak_stress_every_step`` over every step.  SI units.
"""
from __future__ import annotations

import math

import numpy as np

from . import strengths
from .confinement import confined_summary
from .cycles import branches, loops
from .results import MODE_CODE
from .reader import read
from .units import shown

E_WINDOW = (0.10, 0.40)  # fractions of the first peak used for Young's modulus
FIRST_PEAK_DROP = 0.05   # relative fall below the running maximum that marks the first peak
FIRST_PEAK_FLOOR = 0.25  # fraction of the global peak the running maximum must have reached
FIRST_DROP = 0.10        # post-peak shape: the first fall of 10 % below the running maximum ...
SOFTENED = 0.80          # ... and the first stress below 80 % of the peak after the peak


def elastic_window(stress, window=E_WINDOW) -> np.ndarray | None:
    """The points Young's modulus is fitted over: |stress| in window x the first peak, before it
    (every point up to the peak where fewer than two are); None without load."""
    s = np.abs(stress)
    if len(s) < 3 or s.max() <= 0:
        return None
    ip = first_peak(s)
    sel = np.zeros(len(s), bool)
    sel[: ip + 1] = (s[: ip + 1] >= window[0] * s[ip]) & (s[: ip + 1] <= window[1] * s[ip])
    if sel.sum() < 2:
        sel[: ip + 1] = True
    return sel


def young_modulus(strain, stress, window=E_WINDOW) -> tuple[float, tuple[float, float]]:
    """Slope [Pa] through points with |stress| in window x first peak before it; the strain range."""
    sel = elastic_window(stress, window)
    if sel is None:
        return math.nan, (math.nan, math.nan)
    slope = np.polyfit(strain[sel], stress[sel], 1)[0] if sel.sum() >= 2 else math.nan
    return float(slope), (float(strain[sel].min()), float(strain[sel].max()))


def poisson_ratio(strain, lateral, stress, window=E_WINDOW) -> float:
    """-d(lateral strain)/d(axial strain) through the points of Young's modulus (``elastic_window``)."""
    sel = elastic_window(stress, window)
    if sel is None or sel.sum() < 2:
        return math.nan
    return float(-np.polyfit(strain[sel], lateral[sel], 1)[0])


def first_peak(stress, drop=FIRST_PEAK_DROP, floor=FIRST_PEAK_FLOOR) -> int:
    """Index of the first peak of |stress| (the global peak when it never falls by ``drop``)."""
    s = np.abs(np.asarray(stress, float))
    if len(s) == 0:
        raise ValueError("stress: empty series")
    if not 0.0 < drop < 1.0:
        raise ValueError(f"drop must be in (0, 1), got {drop}")
    running = np.maximum.accumulate(s)
    fallen = np.nonzero((s < (1.0 - drop) * running) & (running >= floor * s.max()))[0]
    if len(fallen) == 0:
        return int(np.argmax(s))
    return int(np.argmax(s[: fallen[0]]))


def post_peak_shape(strain, stress) -> dict:
    """How the curve behaves after its peak (magnitudes; NaN where a point is not reached).

    stress_before_first_drop: the running maximum of |stress| where it first falls FIRST_DROP
      below it (counted once the running maximum has reached FIRST_PEAK_FLOOR of the peak);
    rehardening: peak / stress_before_first_drop (1: the first drop comes at the peak);
    strain_softened: |strain| where |stress| first falls below SOFTENED x peak after the peak;
    softened_over_peak_strain: strain_softened / |strain at peak| (brittleness: near 1 is a
      sudden drop, large values a slow decline)."""
    s = np.abs(np.asarray(stress, float))
    e = np.abs(np.asarray(strain, float))
    ip = int(np.argmax(s))
    running = np.maximum.accumulate(s)
    drops = np.nonzero((s < (1.0 - FIRST_DROP) * running) & (running >= FIRST_PEAK_FLOOR * s[ip]))[0]
    before = float(running[drops[0]]) if len(drops) else math.nan
    after = np.nonzero(s[ip:] < SOFTENED * s[ip])[0]
    soft = float(e[ip + after[0]]) if len(after) else math.nan
    return {"stress_before_first_drop": before,
            "strain_at_first_drop": float(e[drops[0]]) if len(drops) else math.nan,
            "rehardening": float(s[ip] / before) if len(drops) else math.nan,
            "strain_softened": soft,
            "softened_over_peak_strain": soft / float(e[ip]) if e[ip] > 0 else math.nan}


def run_status(attrs: dict, series: dict) -> dict:
    """How the run of a results file ended: status (finished, stopped, failed, interrupted, or
    incomplete: no final record, the run was killed or is still going), complete, and one line
    that says it."""
    status = attrs.get("status", "incomplete")
    last = int(series["step"][-1]) if len(series.get("step", [])) else None
    if status == "incomplete":
        line = f"incomplete: no final record (killed, or still running); last output at step {last}"
    elif status in ("failed", "interrupted"):
        line = f"{status} at step {attrs.get('error_step')}: {attrs.get('error_message', '')}".rstrip(": ")
    else:
        line = f"{status}: {attrs.get('stop_reason', '')} at step {attrs.get('steps', last)}"
    out = {"status": status, "complete": bool(attrs.get("complete", 0)), "status_line": line,
           "stop_reason": attrs.get("stop_reason", "incomplete (no final record)")}
    if attrs.get("untrustworthy"):
        out["untrustworthy"] = attrs["untrustworthy"]
        out["status_line"] = f"{status} (untrustworthy: {attrs['untrustworthy']}): {line.split(': ', 1)[-1]}"
    return out


def summary(path) -> dict:
    """The numbers of a results file (see the module docstring), and how its run ended."""
    r = read(path)
    s = r.series
    out = {"file": str(path), **run_status(r.attrs, s)}
    if not s or len(s.get("strain", [])) == 0:
        out["error"] = "no outputs recorded"
        return out
    strain, stress = s["strain"], s["stress"]
    rows = branches(s)
    first = rows[0]   # the first loading branch: the whole of a monotonic run
    E, win = young_modulus(strain[first], stress[first])
    ip = int(np.argmax(np.abs(stress)))
    i1 = first_peak(stress)
    modes = r.breaks["mode"] if len(r.breaks) else np.zeros(0)
    err = s.get("balance_error", np.array([np.nan]))
    out.update({
        "young_modulus": E,
        "young_modulus_strain_window": list(win),
        "poisson_ratio": poisson_ratio(strain[first], s["lateral_strain"][first], stress[first])
        if "lateral_strain" in s else math.nan,
        "peak_stress": float(abs(stress[ip])),
        "strain_at_peak": float(strain[ip]),
        "volumetric_strain_at_peak": float(s["volumetric_strain"][ip]) if "volumetric_strain" in s else math.nan,
        **_first_peak(s, stress, strain, i1),
        **_peak_over_sections(r.attrs, float(abs(stress[ip]))),
        "n_particles": int(r.attrs.get("n_particles", 0)),
        "n_bonds": int(r.attrs.get("n_bonds", 0)),
        "n_bonds_broken": int(len(r.breaks)),
        "n_broken_tension": int(np.sum(modes == MODE_CODE["tension"])),
        "n_broken_shear": int(np.sum(modes == MODE_CODE["shear"])),
        "steps": int(r.attrs.get("steps", s["step"][-1])),
        "wall_time_s": float(r.attrs.get("wall_time_s", s.get("wall_time", [np.nan])[-1])),
        "energy_balance_error": float(np.nanmax(err)) if np.any(np.isfinite(err)) else math.nan,
        "mode": r.attrs.get("mode", ""),
        "bond_law": r.attrs.get("bond_law", ""),
        "timestep": float(r.attrs.get("timestep", math.nan)),
        "density_scaling": float(r.attrs.get("density_scaling", 1.0)),
        "strain_rate": float(r.attrs.get("strain_rate", math.nan)),
        "final_strain": float(strain[-1]),
    })
    out.update(strengths.numbers(r.attrs, s))
    out.update(confined_summary(s, r.attrs))
    if len(rows) > 1:
        out.update(loops(s, rows, E))
    steps = out["steps"]
    if out["wall_time_s"] > 0:
        out["particle_steps_per_s"] = out["n_particles"] * steps / out["wall_time_s"]
    if len(rows) == 1:   # a cyclic run's unloadings are no softening
        out["post_peak"] = post_peak_shape(strain, stress)
    ie = s.get("inertial_number")
    if ie is not None and np.any(np.isfinite(ie[: ip + 1])):
        out["inertial_number_max_prepeak"] = float(np.nanmax(ie[: ip + 1]))
    kr = s.get("kinetic_elastic_ratio")
    if kr is not None and np.any(np.isfinite(kr[: ip + 1])):
        out["kinetic_elastic_ratio_at_peak"] = float(kr[ip])
    if "W" in s and s["W"][ip] != 0:
        W = s["W"][ip]
        out["energy_shares_at_peak"] = {
            "elastic": float(s["E_elastic"][ip] / W), "kinetic": float(s["dE_kin"][ip] / W),
            "friction": float(s["D_friction"][ip] / W), "damping": float(s["D_damping"][ip] / W),
            "broken": float(s["D_broken"][ip] / W)}
        out.update(_yade_books(s, ip))
    return out


def _yade_books(s: dict, ip: int) -> dict:
    """The energy shares at the peak as the paper's code keeps its books: E = E_e + E_k + D_p +
    D_n (its Eq. 9; no term for broken bonds), D_n the damping as YADE books it
    (``energy.D_damping_yade``), each share of E; E over the plates' work W beside them."""
    if len(s.get("D_damping_yade", ())) <= ip:
        return {}
    terms = {"elastic": s["E_elastic"][ip], "kinetic": s["dE_kin"][ip],
             "plastic": s["D_friction"][ip], "damping": s["D_damping_yade"][ip]}
    total = sum(float(v) for v in terms.values())
    if not total > 0:
        return {}
    shares = {k: float(v) / total for k, v in terms.items()}
    shares["total_over_work"] = total / float(s["W"][ip])
    return {"energy_shares_yade_at_peak": shares}


def _peak_over_sections(attrs: dict, peak: float) -> dict:
    """The peak over the neck and over the end width (``output.stress_area``), where the two
    differ (a dog-bone): one force, two conventions (the paper's tension stresses are over its
    specimens' top edge)."""
    areas = {k: attrs.get(f"area_{k}") for k in ("neck", "end")}
    if not all(areas.values()) or areas["neck"] == areas["end"] or not attrs.get("area"):
        return {}
    force = peak * attrs["area"]
    return {f"peak_stress_over_{k}": force / a for k, a in areas.items()}


def _first_peak(s: dict, stress, strain, i1: int) -> dict:
    """The first peak over every step where the run kept it (``observables.StressPeaks``: the
    last row holds it, independent of ``output.every``; its strain interpolated between the
    outputs around its step), else at the outputs (files of older runs)."""
    if len(s.get("first_peak_stress_every_step", ())) == 0:
        return {"first_peak_stress": float(abs(stress[i1])), "strain_at_first_peak": float(strain[i1])}
    return {"first_peak_stress": float(s["first_peak_stress_every_step"][-1]),
            "strain_at_first_peak": float(np.interp(s["first_peak_step"][-1], s["step"], strain)),
            "peak_stress_every_step": float(s["peak_stress_every_step"][-1])}


def format_summary(d: dict) -> str:
    """The summary for people: aligned ``key: value`` lines with units and engineering prefixes
    (``units.shown``), strains and energy shares in %; stresses and strains as magnitudes, as
    the first line says (``--json`` keeps the SI values of ``summary``); a cyclic run's values
    per cycle in a row."""
    lines = ["stresses and strains as magnitudes, volumetric strain signed (positive: dilation); "
             "--json: SI values, strains signed (tension positive)"]
    for k, v in d.items():
        if isinstance(v, float):
            v = shown(k, v)
        elif isinstance(v, list) and all(isinstance(x, float) for x in v):
            v = (", " if k.startswith("cycle_") else " .. ").join(shown(k, x) for x in v)
        elif isinstance(v, dict) and k.startswith("energy_shares"):
            v = ", ".join(f"{a} {b * 100:.3g} %" for a, b in v.items())
        elif isinstance(v, dict):
            v = ", ".join(f"{a} {shown(f'{k}.{a}', b)}" for a, b in v.items())
        lines.append(f"{k:>30}: {v}")
    return "\n".join(lines)


def json_safe(obj):
    """The summary with NaN and infinities as None, for standard JSON."""
    if isinstance(obj, dict):
        return {k: json_safe(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [json_safe(v) for v in obj]
    if isinstance(obj, float) and not math.isfinite(obj):
        return None
    return obj

