"""The YADE benchmarks' problem, one for both codes: a 3D bonded specimen compressed between the
package's plates, as an lmpdem uniaxial test whose YADE side is the package's own translation
(``lmpdem.io.yade_script.write_yade``, the script of ``lmpdem export-yade``).

Specimen (built with lmpdem's API, cached in bench/yade/cache or $LMPDEM_CACHE): 30 mm
compression prism, grading d 1/2/8 mm, V_I 0.9, one-phase concrete, plates 2 mm of grains
(``plates.model = "grains"``): every plate grain driven axially (bottom at rest, top at the plate
velocity), free across, without rotating, glued to the specimen by smooth bonds that never fail,
grains of one plate never touching each other.  Cundall damping ``DAMPING``, no gravity, lmpdem's
time step.  lmpdem runs the test's scene, model, plate operations and plate fixes in a bare
``Simulation`` (no outputs: only the run is timed) and reads the top-plate force from its plate
fix, as the test does (the plate grains' atom forces are scaled by their Cundall damping, by
1 +- alpha along the axis too); YADE runs the exported script with ``steps=`` and ``every=`` on
its command line.  Used by run_bench.py (speed) and failure.py (through failure).
"""
from __future__ import annotations

import dataclasses
import os
import subprocess
import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent.parent
OUT = HERE / "out"

SCALE = 0.3          # 0.03 m cube
GRADING = dict(d_min=1e-3, d50=2e-3, d_max=8e-3)
PLATE_THICKNESS = 2e-3
DAMPING = 0.08

ONE_CORE_ENV = {"OMP_NUM_THREADS": "1", "OPENBLAS_NUM_THREADS": "1", "MKL_NUM_THREADS": "1"}


def specimen(shrink: bool = False):
    """The benchmark specimen and its radius factor; shrink: every radius scaled by 0.999 x the
    smallest r0 / (R_A + R_B) of the bonds, so that no bonded pair overlaps (bonds keep their r0
    across a gap; ``bond_range``, YADE's detection factor, reaches them)."""
    import numpy as np

    from lmpdem import Plates, build_specimen
    from lmpdem.specimen.builder import SpecimenSpec
    from lmpdem.specimen.geometry import named_outline
    from lmpdem.specimen.grading import GradingCurve

    os.environ.setdefault("LMPDEM_CACHE", str(HERE / "cache"))
    sp = build_specimen(SpecimenSpec(outline=named_outline("compression", 3, scale=SCALE),
                                     grading=GradingCurve(**GRADING), plates=Plates(thickness=PLATE_THICKNESS)))
    if not shrink:
        return sp, 1.0
    sc = sp.scene
    a, b = sc.bonds[:, 0], sc.bonds[:, 1]
    r0 = np.linalg.norm(sc.positions[a] - sc.positions[b], axis=1)
    s = 0.999 * float(np.min(r0 / (sc.radii[a] + sc.radii[b])))
    scene = dataclasses.replace(sc, radii=sc.radii * s, interactions=sc.interactions)
    return dataclasses.replace(sp, scene=scene, spec=dataclasses.replace(sp.spec, bond_range=1.0 / s + 0.01)), s


def uniaxial_test(velocity: float, sp=None):
    """The compression test of specimen ``sp`` (default ``specimen()``'s) whose top plate moves
    at ``velocity`` [m/s] (no stop rule: a run goes its steps)."""
    from lmpdem import Numerics, RunOutput, UniaxialLoading, UniaxialTest
    from lmpdem.run.loading import Gauge

    sp = sp or specimen()[0]
    rate = velocity / Gauge.of(sp.spec.outline, sp.spec.plate_t).length
    return UniaxialTest(sp, UniaxialLoading("compression", strain_rate=rate), Numerics(damping=DAMPING),
                        RunOutput(progress=False))


def params(test, steps: int, shrink: float = 1.0) -> dict:
    """What a run of ``test`` is, for the results and the lmpdem processes."""
    sc = test.scene
    concrete, plate = sc.phases[0], sc.phases[-1]
    keys = ("E_c", "nu_c", "friction_deg", "cohesion", "tensile", "density")
    return {"steps": steps, "timestep": test.timestep.dt, "damping": test.model.damping,
            "velocity_top": abs(test.protocol.velocity), "plates": test.apparatus.description,
            "material": {k: getattr(concrete, k) for k in keys},
            "plate": {k: getattr(plate, k) for k in keys}, "roles": list(sc.roles), "shrink": shrink,
            "specimen": {"scale": SCALE, "grading_m": GRADING, "plate_thickness_m": PLATE_THICKNESS,
                         **test.specimen.stats}}


def export(test, name: str) -> Path:
    """``write_yade`` of ``test`` into bench/yade/out/NAME/case.py."""
    from lmpdem.io.yade_script import write_yade

    return write_yade(test, OUT / name / "case.py", "bench/yade/problem.py (the benchmark specimen)")[0]


def simulation(test, steps: int, workdir, model=None):
    """lmpdem's side: the test's scene, plate operations and plate fixes for ``steps`` with
    ``model`` (default the test's), no outputs."""
    from lmpdem import Simulation, Stage

    o = test.specimen.spec.outline
    fixes = test.apparatus.fixes(o.axis, o.height, test.protocol.velocity, test.wall_moduli)
    return Simulation.of(test.scene, model or test.model, [Stage(steps, test.stages[0].add)],
                         workdir=workdir, commands=fixes)


def top_force(test, sim) -> float:
    """The top plate's axial reaction [N] (+: the specimen pushes it up) as the test measures it:
    its plate fix, before the Cundall damping of the plate grains scales their atom forces."""
    from lmpdem.run.observables import PlateGauge

    return PlateGauge(test.gauge).read(sim, {})["force_top"]


def one_core(cmd: list[str], out: Path) -> None:
    """Run ``cmd`` in a fresh process on one core, from the root; it must write ``out``."""
    out.unlink(missing_ok=True)
    env = {**os.environ, **ONE_CORE_ENV, "LMPDEM_CACHE": os.environ.get("LMPDEM_CACHE", str(HERE / "cache"))}
    p = subprocess.run(cmd, env=env, capture_output=True, text=True, cwd=ROOT)
    if p.returncode != 0 or not out.exists():
        sys.stderr.write(p.stdout[-3000:] + p.stderr[-3000:])
        raise SystemExit(f"failed (rc {p.returncode}): {' '.join(cmd)}")


def run_yade(test, script: Path, out: Path, steps: int, every: int) -> dict:
    """The exported ``script`` for ``steps``, recording every ``every`` (and at its last step),
    in YADE on one core (``-j1``) into ``out`` (CSV); ``yade_result``."""
    one_core(["yade", "-n", "-x", "-j1", str(script), str(out), f"steps={steps}", f"every={every}"], out)
    return yade_result(test, out)


def yade_result(test, out: Path) -> dict:
    """A YADE run's results file as the benchmarks' result: timing of ``O.run`` alone, intact
    bonds, top-plate force (+: the specimen pushes the top plate up) and the ``series`` (step,
    top-plate force, intact bonds)."""
    from lmpdem.io.yade_script import read_yade_series

    r = read_yade_series(out)
    s, n = r["series"], test.scene.n_particles
    rows = [[int(k), float(f), int(i)] for k, f, i in zip(s["step"], s["force_top"], s["intact_bonds"])]
    return {"code": "yade", "version": r["yade"], "n_particles": n, "n_bonds": r["n_bonds"],
            "steps": r["steps"], "timestep": test.timestep.dt, "wall_s": r["wall_s"],
            "particle_steps_per_s": n * r["steps"] / r["wall_s"], "intact_bonds_start": rows[0][2],
            "intact_bonds": rows[-1][2], "broken_bonds": r["n_bonds"] - rows[-1][2],
            "top_plate_force_N": rows[-1][1],
            "top_plate_displacement_m": abs(test.protocol.velocity) * r["steps"] * test.timestep.dt,
            "series": rows}
