"""``lmpdem plan``: what a scene will cost, without packing anything heavy.

Counts come from the grading curve and the recipe in closed form (``Recipe.expected_count``), or
from the imported packing file;
bonds from the coordination numbers lmpdem's settled packings show (measured on the paper's 2D
and 3D presets, docs/specimens.md); the time step from the stiffest contact of the smallest
spheres (a Gershgorin bound with ``Z_MAX`` neighbours, as lmpdem's exact limit is not known before
packing); memory and wall time from measured per-particle figures of this machine.
"""
from __future__ import annotations

import math

from ..specimen.grading import measure_coeff
from ..engine.settings import PARTICLE_STEPS_PER_S
from ..run.loading import Gauge
from ..model.scene import element_mass, inertia_factor

#: bonds per particle (2 x bonds / particles) of settled frictionless packings at V_I ~ 0.9
COORDINATION = {2: 4.0, 3: 6.2}
#: neighbours of the most crowded small sphere (Gershgorin bound of the time step)
Z_MAX = {2: 6, 3: 12}
#: resident memory per particle and per bond (LAMMPS arrays, neighbour lists, Python copies)
BYTES_PER_PARTICLE = 2500
BYTES_PER_BOND = 400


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
    if sp.source.file:   # an imported packing: its own count
        from ..specimen.imported import read_packing

        n = float(len(read_packing(sp.source, o).radii))
    else:
        n = sp.expected_count()
    dim = o.dimension
    z = COORDINATION[dim]
    n_bonds = 0.5 * z * n
    mat = sp.phases.materials[0]
    e_max = max(m.E_c for m in sp.phases.materials[:-1])
    r = 0.5 * g.d_min
    m = float(element_mass(r, mat.density, dim, "cylinder")) * model.density_scaling
    kn = e_max * r
    # normal and tangential-rotational modes of a small sphere among Z_MAX equal neighbours
    nu = max(m2.nu_c for m2 in sp.phases.materials[:-1])
    k_mode = max(1.0, nu * (1 + 1 / inertia_factor(dim)))
    omega = math.sqrt(2 * Z_MAX[dim] * kn * k_mode / m)
    dt = model.timestep or model.timestep_safety * 2.0 / omega
    gauge = Gauge.of(o, sp.plate_t, spec.output().depth_2d or g.d50)
    lo = spec.loading()
    steps = int(round(lo.strain_limit / (lo.strain_rate * dt)))
    c, p = measure_coeff(dim)
    return {
        "scene": spec.source,
        "dimension": dim,
        "shape": o.shape,
        "size_m": [o.width, o.height] + ([o.depth] if dim == 3 else []),
        "expected_particles": int(round(n)),
        "expected_bonds": int(round(n_bonds)),
        "coordination_assumed": z,
        "timestep_s": dt,
        "timestep_basis": "safety x 2/omega, omega^2 = 2 Z_max K_n(d_min) / m(d_min)",
        "mode": lo.mode,
        "strain_rate": lo.strain_rate,
        "final_strain": lo.strain_limit,
        "plate_velocity_m_s": lo.sign * lo.strain_rate * gauge.length,
        "steps": steps,
        "memory_MB": (n * BYTES_PER_PARTICLE + n_bonds * BYTES_PER_BOND) / 1e6,
        "wall_time_h_1core": n * steps / PARTICLE_STEPS_PER_S[dim] / 3600,
        "throughput_assumed_particle_steps_per_s": PARTICLE_STEPS_PER_S[dim],
        "density_scaling": model.density_scaling,
        "mean_particle_measure": o.measure() * sp.recipe.volume_ratio / n if n else math.nan,
        "measure_per_particle_equivalent_d_m": (o.measure() * sp.recipe.volume_ratio / n / c) ** (1 / p)
        if n else math.nan,
    }
