"""``lmpdem plan``: what a scene will cost, without packing anything heavy.

Counts come from the grading curve and the recipe in closed form (``Recipe.expected_count``), or
from the imported packing file; bonds from the coordination numbers lmpdem's settled packings
show (measured on the paper's 2D and 3D presets, docs/specimens.md), or those of the imported
packing, counted; the time step from the stiffest contact of the smallest spheres (a Gershgorin
bound with ``Z_MAX`` neighbours, as lmpdem's exact limit is not known before packing); the steps
over the strain the protocol's plate travels (``run.protocol``'s ``travel``): to the final
strain, with a stop rule to the strain where it is expected to end the run (``PEAK_STRAIN``
scaled by T / E_c, times ``STOP_OVER_PEAK``), a cyclic program's branches each to its target; memory and wall time from
measured figures (``engine.settings.particle_steps_per_s``: the benchmark's throughput).

Documented limits (``limit_warnings``): beyond any of them ``lmpdem plan`` warns, naming the scene
keys to change, and ``lmpdem run`` refuses without ``--force``, before anything is allocated:

* ``MAX_STEPS`` planned loading steps: 1e9, 20 x the count at which a run already warns
  (``run.prechecks.MANY_STEPS``, 5e7, about what the paper's 2D compression plans) and half of
  what LAMMPS runs in one command (2^31 - 1); what the paper's scenes and the demo at 1e-6 /s
  plan: bench/notes.md.
* ``MAX_WALL_H`` hours on one core at the measured throughput: 100 h, four days, more than
  the paper's 2D specimens plan and less than its 3D cube at 1e-3 /s (bench/notes.md); beyond,
  raise the strain rate or the density scaling, or use MPI ranks deliberately.
* ``MAX_MEMORY_FRACTION`` of this machine's RAM (``machine_ram_bytes``: /proc/meminfo, else
  sysconf, else ``FALLBACK_RAM_BYTES``): 0.5, as building a specimen (packing, bonding, the
  time step) holds copies beside the resident run the estimate counts.
* ``MAX_PARTICLES``: 1e6, 7x the paper's 3D specimen (about 150 000); the packing alone
  (random placement in Python, bench/notes.md; settling up to about 5e4 steps) takes hours
  beyond it, which the wall time of the loading does not count.
* ``PLAUSIBLE`` material values (contact modulus, grain density): ranges wider than any
  material (E_c 1 MPa .. 10 TPa: rubber-like .. beyond diamond's 1.2 TPa; density 100 ..
  25 000 kg/m^3: foams .. osmium); a value outside is a wrong unit or a typo (E_c = 1e30 passes
  the declared range (0, inf) Pa).
"""
from __future__ import annotations

import math
import os

from ..specimen.grading import measure_coeff
from ..engine.settings import one_core_seconds, particle_steps_per_s
from ..run.loading import Gauge
from ..run.protocol import protocol
from ..model.scene import element_mass, inertia_factor

#: bonds per particle (2 x bonds / particles) of settled frictionless packings at V_I ~ 0.9
COORDINATION = {2: 4.0, 3: 6.2}
#: strain at the peak of the paper's one-phase concrete (T = 25 MPa, E_c = 15 GPa) at the
#: paper's 2D counts, the mean of 3 packing seeds (bench/validation.json: compression_2dL and
#: tension_2dL runs, 0.176 % and 0.022 %); another material's scales by T / E_c (the
#: strength follows T, the stiffness E_c: docs/paper_reproduction.md)
PEAK_STRAIN = {"compression": 1.76e-3, "tension": 2.2e-4}
PEAK_BASIS = (25e6, 15e9)
#: where the stop rule (0.3 x peak) ended those runs, over their strain at the peak: 1.09-1.38
#: in compression, 1.01 in tension; the larger is planned for
STOP_OVER_PEAK = {"compression": 1.4, "tension": 1.02}
#: neighbours of the most crowded small sphere (Gershgorin bound of the time step)
Z_MAX = {2: 6, 3: 12}
#: resident memory per particle and per bond (LAMMPS arrays, neighbour lists, Python copies)
BYTES_PER_PARTICLE = 2500
BYTES_PER_BOND = 400

#: planned loading steps beyond which plan warns and run refuses (module docstring)
MAX_STEPS = 1_000_000_000
#: hours of the loading on one core beyond which plan warns and run refuses
MAX_WALL_H = 100.0
#: share of this machine's RAM the estimated memory may take
MAX_MEMORY_FRACTION = 0.5
#: RAM assumed where neither /proc/meminfo nor sysconf tells [bytes]
FALLBACK_RAM_BYTES = 8 * 2**30
#: particles beyond which plan warns (the packing alone takes hours beyond)
MAX_PARTICLES = 1_000_000
#: plausible ranges of the material keys (lo, hi, unit): outside is a unit error or a typo
PLAUSIBLE = {"E_c": (1e6, 1e13, "Pa"), "density": (100.0, 25_000.0, "kg/m^3")}


def machine_ram_bytes() -> int:
    """Physical memory of this machine: /proc/meminfo's MemTotal, else sysconf, else
    ``FALLBACK_RAM_BYTES``."""
    try:
        with open("/proc/meminfo") as f:
            for line in f:
                if line.startswith("MemTotal:"):
                    return int(line.split()[1]) * 1024
    except (OSError, ValueError, IndexError):
        pass
    try:
        return int(os.sysconf("SC_PAGE_SIZE")) * int(os.sysconf("SC_PHYS_PAGES"))
    except (AttributeError, OSError, ValueError):
        return FALLBACK_RAM_BYTES


def _material_sections(phases) -> dict:
    """{scene-file section: Material} of the specimen's phases."""
    if phases.kind == "one":
        return {"material": phases.concrete}
    return {"aggregate": phases.aggregate, "cement": phases.cement, "itz": phases.itz}


def limit_warnings(estimate: dict) -> list[str]:
    """One line per documented limit (module docstring) that ``estimate`` (``plan``'s dict)
    exceeds, each naming the scene keys to change and the estimate; [] within every limit."""
    out = []
    e = estimate
    size_keys = "specimen.width, specimen.height" + (", specimen.depth" if e.get("dimension") == 3 else "")
    fewer = ("use a file with fewer spheres (import.file) or cut it (import.cut_to_outline)"
             if e.get("packing_file") else f"raise grading.d_min or make the specimen smaller ({size_keys})")
    for section, values in (e.get("materials") or {}).items():
        for key, (lo, hi, unit) in PLAUSIBLE.items():
            v = values.get(key)
            if v is not None and not lo <= v <= hi:
                out.append(f"{section}.{key} = {v:g} {unit} is outside the plausible range "
                           f"[{lo:g}, {hi:g}] {unit}: check the value and its unit (SI)")
    n = e.get("expected_particles", 0)
    if n > MAX_PARTICLES:
        out.append(f"{n:.3g} particles expected (more than {MAX_PARTICLES:.0e}; packing them alone "
                   f"takes hours): {fewer}")
    ram = machine_ram_bytes()
    mem = e.get("memory_MB", 0.0) * 1e6
    if not mem <= MAX_MEMORY_FRACTION * ram:
        out.append(f"about {mem / 1e9:.3g} GB of memory expected, more than "
                   f"{MAX_MEMORY_FRACTION:.0%} of this machine's {ram / 1e9:.3g} GB: {fewer}")
    steps = e.get("steps", 0)
    if not steps <= MAX_STEPS:
        out.append(f"{steps:.3g} planned steps (more than {MAX_STEPS:.0e}; time step "
                   f"{e.get('timestep_s', math.nan):.3g} s): raise loading.strain_rate or "
                   "model.density_scaling, or lower loading.final_strain")
    hours = e.get("wall_time_h_1core", 0.0)
    if not hours <= MAX_WALL_H:
        out.append(f"about {hours:.3g} h on one core (more than {MAX_WALL_H:g} h): raise "
                   f"loading.strain_rate or model.density_scaling, or {fewer}")
    return out


def expected_peak_strain(mode: str, materials) -> float:
    """The strain magnitude at which a specimen of ``materials`` (its concrete phases) is expected
    to peak: ``PEAK_STRAIN`` scaled by the weakest T / E_c against the paper's."""
    t0, e0 = PEAK_BASIS
    return PEAK_STRAIN[mode] * min(m.tensile / m.E_c for m in materials) / (t0 / e0)


def plan(spec) -> dict:
    """Estimates for a scene file (SceneSpec) of a concrete specimen."""
    from ..errors import ParameterError

    if not spec.is_specimen:
        raise ParameterError(f"[{spec.test_scene}] is a test scene: plan needs a concrete "
                             "specimen (shape 'prism' or 'dogbone', or a preset)")
    sp = spec.specimen_spec()
    model = spec.model()
    o = sp.outline
    g = sp.grading
    r = 0.5 * g.d_min
    dim = o.dimension
    if sp.source.file:   # an imported packing: its own count, bonds and smallest sphere
        from ..specimen.builder import roles_and_bonds
        from ..specimen.imported import read_packing

        pk = read_packing(sp.source, o)
        n, r = float(len(pk.radii)), float(pk.radii.min())
        n_bonds = float(len(roles_and_bonds(sp, pk, pk.radii)[1]))
    else:
        n = sp.expected_count()
        n_bonds = 0.5 * COORDINATION[dim] * n
    mat = sp.phases.materials[0]
    e_max = max(m.E_c for m in sp.phases.materials[:-1])
    m = float(element_mass(r, mat.density, dim, "cylinder")) * model.density_scaling
    kn = e_max * r
    # normal and tangential-rotational modes of a small sphere among Z_MAX equal neighbours
    nu = max(m2.nu_c for m2 in sp.phases.materials[:-1])
    k_mode = max(1.0, nu * (1 + 1 / inertia_factor(dim)))
    # absurd values (E_c = 1e30, density = 1e-300) give inf or 0 here: infinite steps, a warning
    omega = math.sqrt(2 * Z_MAX[dim] * kn * k_mode / m) if m > 0 else math.inf
    dt = model.timestep or (model.timestep_safety * 2.0 / omega if 0 < omega < math.inf else 0.0)
    out = spec.output()
    gauge = Gauge.of(o, sp.plate_t, out.depth_2d or g.d50, out.stress_area, out.strain_length)
    lo = spec.loading()
    peak = expected_peak_strain(lo.mode, sp.phases.materials[:-1])
    # the program knows how far its plate goes; a stop rule is expected to end it past the peak
    strain, basis = protocol(lo, gauge, sp.plates.apparatus).travel(STOP_OVER_PEAK[lo.mode] * peak)
    steps = strain / (lo.strain_rate * dt) if dt > 0 else math.inf
    steps = int(round(steps)) if math.isfinite(steps) else math.inf
    wall_s = one_core_seconds(dim, n, steps)
    c, p = measure_coeff(dim)
    return {
        "scene": spec.source,
        "dimension": dim,
        "shape": o.shape,
        "size_m": [o.width, o.height] + ([o.depth] if dim == 3 else []),
        "expected_particles": int(round(n)) if math.isfinite(n) else math.inf,
        "expected_bonds": int(round(n_bonds)) if math.isfinite(n_bonds) else math.inf,
        "bonds_basis": "counted in the packing file" if sp.source.file else
                       f"coordination {COORDINATION[dim]:g} of settled packings (docs/specimens.md)",
        "timestep_s": dt,
        "timestep_basis": "safety x 2/omega, omega^2 = 2 Z_max K_n(R) / m(R), R the smallest radius "
                          "(grading.d_min / 2, or the packing file's)",
        "mode": lo.mode,
        "strain_rate": lo.strain_rate,
        "final_strain": lo.strain_limit,
        "planned_strain": strain,
        "planned_strain_basis": basis + (f" (STOP_OVER_PEAK x the expected peak strain {peak:.3g})"
                                         if basis.startswith("the stop rule") else ""),
        "plate_velocity_m_s": lo.sign * lo.strain_rate * gauge.length,
        "steps": steps,
        "memory_MB": (n * BYTES_PER_PARTICLE + n_bonds * BYTES_PER_BOND) / 1e6,
        "wall_time_s_1core": wall_s,
        "wall_time_h_1core": wall_s / 3600,
        "throughput_particle_steps_per_s": particle_steps_per_s(dim, n),
        "throughput_basis": "one core, the benchmark's (engine.settings, bench/report.md)",
        "density_scaling": model.density_scaling,
        "smallest_radius_m": r,
        "packing_file": sp.source.file,
        "materials": {k: {"E_c": v.E_c, "density": v.density}
                      for k, v in _material_sections(sp.phases).items()},
        "mean_particle_measure": o.measure() * sp.recipe.volume_ratio / n if n else math.nan,
        "measure_per_particle_equivalent_d_m": (o.measure() * sp.recipe.volume_ratio / n / c) ** (1 / p)
        if n else math.nan,
    }
