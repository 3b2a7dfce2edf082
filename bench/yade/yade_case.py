"""One YADE run of the benchmark: the exported lmpdem specimen under plate compression.

Run by run_bench.py as
    yade -n -x -j1 bench/yade/yade_case.py SPECIMEN.npz PARAMS.json OUT.json
(-n: no GUI, -x: exit at the end, -j1: one OpenMP thread).

Model: CohFrictMat + Ig2_Sphere_Sphere_ScGeom6D + Ip2_CohFrictMat_CohFrictMat_CohFrictPhys +
Law2_ScGeom6D_CohFrictPhys_CohesionMoment (no moments: momentRotationLaw False), the paper's law.
The cohesive links are exactly the exported bonds: created with utils.createInteraction and
made cohesive by hand (normalAdhesion T R_min^2, shearAdhesion C R_min^2, fragile), with
unp = the initial penetration so that every bond starts stress-free at its initial distance as in
lmpdem (YADE's setCohesionNow keeps the initial overlap as a prestress).  setCohesionNow and
setCohesionOnNewContacts stay False, so every other contact is frictional only.  Plate grains:
CohFrictMat with poisson 0 (K_s = 0, smooth) and friction 0, not cohesive by contact (the exported plate-specimen
bonds are glue: lmpdem's strength 1e15 Pa, K_s 0 as lmpdem's plate bonds); bottom plate blocked,
top plate blocked with a prescribed velocity.  NewtonIntegrator with Cundall damping, no gravity.
The time step is lmpdem's (from PARAMS.json).  Prints and writes the timing of O.run alone; with
"record_every" in PARAMS.json also the series (step, top-plate force, intact bonds) every that
many steps (bench/yade/failure.py; the recording is inside the timed run).
"""
import json
import math
import os
import sys
import time

import numpy as np

spec_path, params_path, out_path = sys.argv[1:4]
P = json.load(open(params_path))
S = np.load(spec_path)
x, r, bonds, role = S["positions"], S["radii"], S["bonds"], S["role"]
bond_T, bond_C = S["bond_tensile"], S["bond_cohesion"]   # per bond, from lmpdem's scene
n = len(r)
m = P["material"]
p = P["plate"]

t_setup = time.perf_counter()
concrete = O.materials.append(CohFrictMat(
    young=m["E_c"], poisson=m["nu_c"], frictionAngle=math.radians(m["friction_deg"]),
    density=m["density"], normalCohesion=m["tensile"], shearCohesion=m["cohesion"],
    isCohesive=True, fragile=True, momentRotationLaw=False, label="concrete"))
plate = O.materials.append(CohFrictMat(
    young=p["E_c"], poisson=0.0, frictionAngle=0.0, density=p["density"],
    normalCohesion=0.0, shearCohesion=0.0, isCohesive=False, fragile=True,
    momentRotationLaw=False, label="plate"))
ids = O.bodies.append([utils.sphere(tuple(map(float, x[k])), float(r[k]),
                                    material=(concrete if role[k] == 0 else plate))
                       for k in range(n)])
assert ids == list(range(n)), "YADE body ids must equal lmpdem's particle indices"
v_top = P["velocity_top"]
# the grains of one plate do not collide with each other (lmpdem: Hold/Move rigid=True): specimen
# mask 1, plates 1|2 and 1|4, the collider avoids pairs of one mask sharing a bit with 2|4
PLATE_MASK = {1: 0b011, 2: 0b101}
for k in range(n):
    if role[k] > 0:
        O.bodies[k].groupMask = PLATE_MASK[int(role[k])]
        st = O.bodies[k].state
        st.blockedDOFs = "xyzXYZ"
        st.vel = (0.0, 0.0, -v_top) if role[k] == 2 else (0.0, 0.0, 0.0)
        st.angVel = (0.0, 0.0, 0.0)

ip2 = Ip2_CohFrictMat_CohFrictMat_CohFrictPhys(setCohesionNow=False, setCohesionOnNewContacts=False)
law = Law2_ScGeom6D_CohFrictPhys_CohesionMoment()
O.engines = [
    ForceResetter(),
    # bonds across a gap (a shrunk specimen) need a detection range beyond R_A + R_B
    InsertionSortCollider([Bo1_Sphere_Aabb(aabbEnlargeFactor=P.get("detection_factor", 1.0))],
                          avoidSelfInteractionMask=0b110),
    InteractionLoop([Ig2_Sphere_Sphere_ScGeom6D(
        interactionDetectionFactor=P.get("detection_factor", 1.0))], [ip2], [law]),
    NewtonIntegrator(damping=P["damping"], gravity=(0, 0, 0)),
]
O.dt = P["timestep"]

pen0 = []
for (a, b), T, C in zip(bonds, bond_T, bond_C):
    a, b = int(a), int(b)
    i = utils.createInteraction(a, b)
    rmin2 = min(r[a], r[b]) ** 2
    i.phys.cohesionBroken = False
    i.phys.fragile = True
    i.phys.normalAdhesion = float(T) * rmin2   # concrete: T; plate glue: 1e15 Pa (never breaks)
    i.phys.shearAdhesion = float(C) * rmin2
    i.phys.unp = i.geom.penetrationDepth   # stress-free at the initial distance (lmpdem's r0)
    pen0.append(i.geom.penetrationDepth)
t_setup = time.perf_counter() - t_setup


def cohesive_count():
    return sum(1 for i in O.interactions if i.isReal and not i.phys.cohesionBroken)


n_cohesive0 = cohesive_count()
top = [k for k in range(n) if role[k] == 2]
steps = int(P["steps"])

series = []   # (step, top-plate force [N], intact bonds): with params "record_every"


def record():
    series.append((int(O.iter), float(sum(O.forces.f(k)[2] for k in top)), cohesive_count()))


if P.get("record_every"):
    O.engines = O.engines + [PyRunner(iterPeriod=int(P["record_every"]), command="record()")]

t0 = time.perf_counter()
O.run(steps, True)
wall = time.perf_counter() - t0

f_top = float(sum(O.forces.f(k)[2] for k in top))
intact = cohesive_count()
real = sum(1 for i in O.interactions if i.isReal)
out = {
    "code": "yade", "version": __import__("yade.config").config.version,
    "threads": int(O.numThreads) if hasattr(O, "numThreads") else None,
    "omp_env": os.environ.get("OMP_NUM_THREADS"),
    "n_particles": n, "n_bonds": int(len(bonds)), "steps": int(O.iter), "timestep": O.dt,
    "wall_s": wall, "setup_s": t_setup,
    "particle_steps_per_s": n * steps / wall,
    "intact_bonds_start": n_cohesive0, "intact_bonds": intact,
    "broken_bonds": int(len(bonds)) - intact,
    "real_interactions": real,
    "top_plate_force_N": f_top,   # +z: the specimen pushes the top plate up
    "top_plate_displacement_m": v_top * steps * O.dt,
    "max_initial_bond_overlap_m": float(max(pen0)) if pen0 else 0.0,
    "series": series,
}
print("YADE_RESULT", json.dumps(out))
json.dump(out, open(out_path, "w"), indent=1)
