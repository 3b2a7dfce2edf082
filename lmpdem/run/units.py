"""The unit of every number lmpdem writes (SI; "1": dimensionless, a count, an index or a code):
the one table behind the results file's ``unit`` attributes, the printed summary and the unit
columns of docs/results.md (tests/run/test_units.py holds the file and the docs to it)."""
from __future__ import annotations

import math

_J = "J"
#: /series/<name>
SERIES = {
    "step": "1", "time": "s", "strain": "1", "stress": "Pa", "force_top": "N", "force_bottom": "N",
    "displacement": "m", "cmod": "m", "lateral_strain": "1", "volumetric_strain": "1", "n_contacts": "1",
    "n_bonds_intact": "1", "n_sliding": "1", "n_broken_tension": "1", "n_broken_shear": "1",
    "coordination": "1", "W": _J, "E_n_bond": _J, "E_s_bond": _J, "E_n_contact": _J, "E_s_contact": _J,
    "E_kin_trans": _J, "E_kin_rot": _J, "dE_kin": _J, "D_friction": _J, "D_damping": _J, "D_broken": _J,
    "D_damping_yade": _J, "E_elastic": _J, "E_internal": _J, "E_wall": _J, "balance_error": "1",
    "inertial_number": "1", "kinetic_elastic_ratio": "1", "peak_stress_every_step": "Pa", "peak_step": "1",
    "first_peak_stress_every_step": "Pa", "first_peak_step": "1", "wall_time": "s", "velocity_top": "m/s",
    "sigma_1": "Pa", "sigma_3": "Pa", "deviator": "Pa", "axial_strain_walls": "1", "lateral_strain_walls": "1",
    "volumetric_strain_walls": "1", "drive": "1",
}
#: /snapshots/NNNNN/<name> (datasets and attributes)
SNAPSHOT = {
    "id": "1", "x": "m", "v": "m/s", "omega": "rad/s", "quat": "1", "radius": "m", "type": "1", "role": "1",
    "phase": "1", "x_window": "m", "bonds": "1", "bond_force": "N", "bond_state": "1", "contacts": "1",
    "contact_force": "N", "step": "1", "time": "s", "strain": "1", "stress": "Pa", "window_step": "1",
    "window_time": "s", "window_strain": "1",
}
#: the fields of /breaks
BREAKS = {"step": "1", "time": "s", "id_a": "1", "id_b": "1", "mode": "1", "x": "m", "y": "m", "z": "m",
          "F_n": "N", "F_s": "N", "energy": _J}
#: the numeric attributes of /
ATTRS = {
    "area": "m^2", "area_end": "m^2", "area_neck": "m^2", "complete": "1", "confinement": "Pa", "damping": "1", "density_scaling": "1",
    "depth_2d": "m", "dimension": "1", "energy_balance_error_max": "1", "error_step": "1", "final_strain": "1",
    "gauge_length": "m", "n_bonds": "1", "n_particles": "1", "output_every": "1", "plate_thickness": "m",
    "resumed_from_step": "1", "rows_dropped_disk_full": "1", "stability_limit_dt": "s",
    "stability_limit_exact": "1", "steps": "1", "stop_fraction": "1", "strain_rate": "1/s", "timestep": "s",
    "timestep_safety": "1", "wall_time_s": "s", "diameter": "m", "ligament_area": "m^2", "span": "m",
}
#: the summary (``lmpdem.summary``; nested keys joined by '.'), beyond what ATTRS names
SUMMARY = {
    **ATTRS, "young_modulus": "Pa", "young_modulus_strain_window": "1", "peak_stress": "Pa", "strain_at_peak": "1",
    "poisson_ratio": "1", "volumetric_strain_at_peak": "1", "cycle_peak_strain": "1", "cycle_peak_stress": "Pa",
    "cycle_unloading_modulus": "Pa", "cycle_damage": "1", "cycle_plastic_strain": "1",
    "first_peak_stress": "Pa", "strain_at_first_peak": "1", "peak_stress_every_step": "Pa",
    "peak_stress_over_neck": "Pa", "peak_stress_over_end": "Pa", "n_bonds_broken": "1", "n_broken_tension": "1",
    "n_broken_shear": "1", "energy_balance_error": "1", "particle_steps_per_s": "1/s",
    "post_peak.stress_before_first_drop": "Pa", "post_peak.strain_at_first_drop": "1",
    "post_peak.rehardening": "1", "post_peak.strain_softened": "1", "post_peak.softened_over_peak_strain": "1",
    "inertial_number_max_prepeak": "1", "kinetic_elastic_ratio_at_peak": "1", "work_at_peak": _J,
    "coordination_initial": "1", "bond_coordination_specimen": "1",
    "splitting_strength": "Pa", "force_max": "N", "flexural_strength": "Pa", "fracture_energy": "J/m^2", "fracture_energy_with_tail": "J/m^2", "separated": "1",
    "work_of_fracture": _J, "deflection_at_peak": "m", "cmod_at_peak": "m", "tail_force_fraction": "1",
    "sigma_3_mean": "Pa", "sigma_3_error_max": "1", "peak_deviator": "Pa",
    "sigma_1_at_peak": "Pa", "axial_strain_at_peak_deviator": "1", "volumetric_strain_at_peak_deviator": "1",
    "deviator_drop": "1", "young_modulus_confined": "Pa", "poisson_ratio_confined": "1",
    "bulk_modulus_confined": "Pa",
}
PREFIXES = {-12: "p", -9: "n", -6: "µ", -3: "m", 0: "", 3: "k", 6: "M", 9: "G", 12: "T"}


def is_strain(key: str) -> bool:
    return "strain" in key and "rate" not in key and "over" not in key


def shown(key: str, value: float) -> str:
    """``value`` of summary ``key`` for people: an engineering prefix on its unit (6.06 GPa), a
    strain in %, stresses and strains as magnitudes but the volumetric strain, whose sign says
    compaction or dilation (``format_summary`` says so once)."""
    unit = SUMMARY.get(key)
    magnitude = ("stress" in key or is_strain(key)) and not key.startswith("volumetric")
    v = abs(value) if magnitude else value
    if unit == "1" and is_strain(key):
        return f"{v * 100:.4g} %"
    slow = unit == "1/s" and math.isfinite(v) and abs(v) < 1   # 1e-3 /s, not "1 m/s" (a speed)
    if unit in (None, "1", "m^2") or slow or not math.isfinite(v) or v == 0:
        return f"{v:.4g}" + (f" {unit.removeprefix('1')}" if unit not in (None, "1") else "")
    power = min(max(3 * math.floor(math.log10(abs(v)) / 3), -12), 12)
    return f"{v / 10.0 ** power:.3g} {PREFIXES[power]}{unit.removeprefix('1')}"
