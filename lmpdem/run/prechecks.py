"""What makes a planned test untrustworthy or too long, before it runs: each warning names the
setting to change (docs/reliability.md has the cases).  SI units."""
from __future__ import annotations

from pathlib import Path

from ..engine.settings import one_core_seconds
from .reporters import Checkpoint
from .results import free_bytes

SAFE_TIMESTEP = 0.7    # dt / stability limit above which the balance error passes 1e-3 (measured:
                       # docs/reliability.md)
MANY_STEPS = 50_000_000  # planned steps that earn a warning with the estimated wall time


def estimated_bytes(test) -> int:
    """Disk space the run's outputs will take, roughly (``warnings``): series, snapshots,
    breaks, checkpoints (two restart files) and dumps."""
    n, m = test.scene.n_particles, test.scene.n_bonds
    rows = test.total_steps // test.every + 1
    out = rows * 64 * 8 + len(test.output.snapshots) * (n * 40 + m * 8) * 8 + m * 200
    if _checkpoints(test):
        out += 2 * (n * 2000 + m * 100)
    if test.output.dump_every:
        out += test.total_steps // test.output.dump_every * n * 200
    return out


def warnings(test, results=None) -> list[str]:
    """What makes ``test`` (``run.uniaxial.UniaxialTest``) untrustworthy or too long, each
    naming the setting to change; with the path of its ``results`` file also too little free
    space there."""
    out = []
    ratio = test.timestep.dt / test.timestep.limit.dt_limit
    if ratio > SAFE_TIMESTEP:
        out.append(f"the time step is {ratio:.2f} x the stability limit 2/omega_max (above "
                   f"{SAFE_TIMESTEP:g} the energy balance degrades): lower model.timestep_safety "
                   "or model.timestep")
    if test.total_steps > MANY_STEPS:
        hours = one_core_seconds(test.scene.dimension, test.scene.n_particles, test.total_steps) / 3600
        out.append(f"{test.total_steps:.3g} planned steps (more than {MANY_STEPS:.0e}), about "
                   f"{hours:.3g} h on one core: raise loading.strain_rate or model.density_scaling, "
                   "or lower loading.final_strain")
    st, pk = test.specimen.stats, test.specimen.spec.packing
    if st["unbalanced_force"] > pk.unbalanced_tol:
        out.append(f"the packing is not settled (unbalanced force ratio {st['unbalanced_force']:.3g} > "
                   f"packing.unbalanced_tol = {pk.unbalanced_tol:g}): raise packing.max_relax_steps")
    z = st["coordination_bonds_specimen"]
    if z < test.scene.dimension + 1:
        out.append(f"the specimen has {z:.2f} bonds per grain, below {test.scene.dimension + 1} "
                   "(too few to carry load): raise grading.volume_ratio or specimen.bond_range")
    beyond = [e for e in test.output.snapshots if abs(e) > test.loading.strain_limit]
    if beyond:
        out.append(f"output.snapshots {beyond} lie beyond the final strain "
                   f"{test.loading.strain_limit:g}: they will not be written")
    folder = Path(results).parent if results is not None else None
    need, free = estimated_bytes(test), folder and _free_space(folder)
    if free and need > free:
        out.append(f"the run's outputs may need about {need / 1e6:.3g} MB, {free / 1e6:.3g} MB "
                   f"are free in {folder}: free space or write elsewhere (a full disk ends "
                   "the run, its file kept up to the last output)")
    if test.laws.bond.no_resume and _checkpoints(test):
        out.append(f"checkpoints are written but cannot be resumed: {test.laws.bond.no_resume}")
    return out


def _checkpoints(test) -> bool:
    return any(isinstance(r, Checkpoint) for r in test.reporters)


def _free_space(folder) -> int | None:
    try:
        return free_bytes(folder)
    except OSError:   # the folder does not exist yet: nothing to compare
        return None
