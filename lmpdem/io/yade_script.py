"""The equivalent YADE script of a specimen scene (``lmpdem export-yade SCENE -o SCRIPT``), to
check a result in YADE 2023.02a.

The script (``yade -n -x -j1 SCRIPT [RESULTS.csv] [steps=N] [every=N] [stop_fraction=F]``)
rebuilds the uniaxial test of the scene on the same spheres, bonds, masses, time step, damping,
plates and plate velocity, and writes step, time, strain, stress, plate forces and intact bonds
every output and at the last step, with the wall time of ``O.run`` alone (``read_yade_series``
reads that file, ``read_yade_results`` turns it into E, the peak and the broken bonds at the peak,
as ``lmpdem summary`` does).  The ``KEY=VALUE`` arguments (``RUN_KEYS``) change how long the
run goes and how often it records, never its physics: a short run, a timing.

Mapping (docs/interop.md): CohFrictMat + Ig2_Sphere_Sphere_ScGeom6D +
Ip2_CohFrictMat_CohFrictMat_CohFrictPhys + Law2_ScGeom6D_CohFrictPhys_CohesionMoment (no
moments).  Every bond of lmpdem's scene is made by hand (utils.createInteraction) with lmpdem's
own coefficients: kn = E_c 2R_AR_B/(R_A+R_B), ks = nu_c kn, tan(mu), normalAdhesion = T R_min^2,
shearAdhesion = C R_min^2, fragile, unp = the initial penetration (stress-free at its initial
distance); new contacts are frictional only (setCohesionNow / setCohesionOnNewContacts False),
their coefficients from one CohFrictMat per phase (young E_c, poisson nu_c, frictionAngle).
Masses and rotational inertias are lmpdem's (2D cylinders, density scaling).  NewtonIntegrator
damping = Cundall alpha, no gravity.  Plates "grains": the plate grains with blockedDOFs along
the axis (and their rotations) and a prescribed velocity, free across it; grains of one plate do
not interact (groupMask + avoidSelfInteractionMask).  Plates "wall": two boxes, the top one
moving, of friction angle atan(plates.friction) (frictionless at 0; YADE takes the smaller angle
of two materials, so a platen rougher than the grains is refused) and poisson 1 (ks = nu_c kn
with friction); a grain crossing a platen at the start gets unp = its overlap (lmpdem's delta_0;
made cohesive without strength and not fragile, so that YADE keeps it: unp follows a grain that
leaves the platen, lmpdem's delta_0 does not).  Plates "rigid" has no counterpart here and is refused.  2D: every body keeps
z = 0 and turns about z only.  SI units.
"""
from __future__ import annotations

import math
import pprint
import re
import string
from pathlib import Path

import numpy as np

from .._version import __version__
from ..errors import ParameterError
from ..engine.commands import num
from ..model.scene import inertia_factor

PLATEN_STIFFNESS_FACTOR = 1e6   # platen young / grain E_c: K_n = 2 E_c R (1 - 1e-6), lmpdem's
RESULT_COLUMNS = ("step", "time", "strain", "stress", "force_bottom", "force_top", "intact_bonds")
RUN_KEYS = ("steps", "every", "stop_fraction")   # what the script's command line may set
# a results file's first line (older files have no steps)
HEADER = re.compile(r"# yade (?P<yade>\S+), (?:steps (?P<steps>\d+), )?wall time (?P<wall>\S+) s.*"
                    r"bonds (?P<bonds>\d+)")

SCRIPT = string.Template('''\
"""$title

Written by lmpdem $version (`lmpdem export-yade`) from $source.  Run with YADE 2023.02a:
    yade -n -x -j1 $script [RESULTS.csv] [steps=N] [every=N] [stop_fraction=F]
(default RESULTS: $results beside this script; steps, every, stop_fraction: P's).  Spheres and
bonds: $spheres, $bonds.
Stress positive in tension = (-F_top + F_bottom) / 2 / area; strain = change of the top minus
the bottom plate position along the axis / gauge length.  SI units.
$notes"""
import math
import os
import sys
import time

HERE = os.path.dirname(os.path.abspath(sys.argv[0]))
P = $params
files = [a for a in sys.argv[1:] if "=" not in a]
for key, _, value in (a.partition("=") for a in sys.argv[1:] if "=" in a):
    if key not in $run_keys:   # how long and how often, never the physics
        sys.exit("%s=: only %s can be set on the command line" % (key, ", ".join($run_keys)))
    P[key] = type(P[key])(value)
if P["steps"] < 1:
    sys.exit("steps must be at least 1 (O.run(0) would not stop)")
OUT = files[0] if files else os.path.join(HERE, P["results"])
AXIS = P["axis"]


def rows(name):
    with open(os.path.join(HERE, name)) as f:
        return [[float(v) for v in line.split()] for line in f if line.strip() and line[0] != "#"]


mats = [O.materials.append(CohFrictMat(
    young=m["young"], poisson=m["poisson"], frictionAngle=m["friction"], density=m["density"],
    normalCohesion=0.0, shearCohesion=0.0, isCohesive=False, fragile=True,
    momentRotationLaw=False, label=m["name"])) for m in P["materials"]]
MASK = {0: 1, 1: 3, 2: 5}   # grains of one plate (same mask, & 6 != 0) never interact
plate_ids = {1: [], 2: []}
for x, y, z, r, role, mat, mass, inertia in rows(P["spheres"]):
    b = utils.sphere((x, y, z), r, material=mats[int(mat)])
    b.state.mass = mass
    b.state.inertia = Vector3(inertia, inertia, inertia)
    b.mask = MASK[int(role)]
    k = O.bodies.append(b)
    if int(role) and P["driven_grains"]:
        b.state.blockedDOFs = P["plate_dofs"]
        plate_ids[int(role)].append(k)
        if int(role) == 2:
            v = [0.0, 0.0, 0.0]
            v[AXIS] = P["velocity"]
            b.state.vel = Vector3(*v)
    else:
        b.state.blockedDOFs = P["free_dofs"]
if P["platens"]:
    platen = O.materials.append(CohFrictMat(
        young=P["platen_young"], poisson=P["platen_poisson"], frictionAngle=P["platen_friction"], density=7850.0,
        isCohesive=False, momentRotationLaw=False, label="platen"))
    for role, centre in ((1, P["platen_bottom"]), (2, P["platen_top"])):
        k = O.bodies.append(utils.box(centre, P["platen_extents"], fixed=True, material=platen))
        plate_ids[role].append(k)
    v = [0.0, 0.0, 0.0]
    v[AXIS] = P["velocity"]
    O.bodies[plate_ids[2][0]].state.vel = Vector3(*v)

O.engines = [
    ForceResetter(),
    InsertionSortCollider([Bo1_Sphere_Aabb(aabbEnlargeFactor=P["detection_factor"]), Bo1_Box_Aabb()],
                          avoidSelfInteractionMask=6),
    InteractionLoop(
        [Ig2_Sphere_Sphere_ScGeom6D(interactionDetectionFactor=P["detection_factor"]),
         Ig2_Box_Sphere_ScGeom6D()],
        [Ip2_CohFrictMat_CohFrictMat_CohFrictPhys(setCohesionNow=False, setCohesionOnNewContacts=False)],
        [Law2_ScGeom6D_CohFrictPhys_CohesionMoment()]),
    NewtonIntegrator(damping=P["damping"], gravity=(0, 0, 0)),
    PyRunner(iterPeriod=P["every"], command="record()"),
]
O.dt = P["timestep"]
for a, b, kn, ks, tan_mu, fn_max, fs_max in rows(P["bonds"]):
    i = utils.createInteraction(int(a), int(b))
    i.phys.kn, i.phys.ks, i.phys.tangensOfFrictionAngle = kn, ks, tan_mu
    i.phys.normalAdhesion, i.phys.shearAdhesion = fn_max, fs_max
    i.phys.cohesionBroken = False
    i.phys.fragile = True
    i.phys.unp = i.geom.penetrationDepth   # stress-free at the initial distance (lmpdem's r0)
if P["platens"]:   # a grain crossing a platen starts stress-free too (lmpdem's delta_0)
    for b in list(O.bodies):
        if isinstance(b.shape, Sphere):
            h, r = b.state.pos[AXIS], b.shape.radius
            for role in [role for role, cross in ((1, h - r < 0), (2, h + r > P["height"])) if cross]:
                i = utils.createInteraction(plate_ids[role][0], b.id)
                # "cohesive" without strength and not fragile: kept (plastic) when it separates,
                # not recreated at the full overlap
                i.phys.cohesionBroken, i.phys.fragile = False, False
                i.phys.normalAdhesion = i.phys.shearAdhesion = 0.0
                i.phys.unp = i.geom.penetrationDepth


def plate(role):
    ids = plate_ids[role]
    return (sum(O.bodies[k].state.pos[AXIS] for k in ids) / len(ids),
            sum(O.forces.f(k)[AXIS] for k in ids))


def intact():
    return sum(1 for i in O.interactions if i.isReal and not i.phys.cohesionBroken and i.phys.fragile)


start = {role: plate(role)[0] for role in (1, 2)}
series = []
peak = [0.0]


def record(lag=0):
    """A row (lag 1: after the run, the row of its last iteration, as the PyRunner would see it:
    O.iter and O.time have moved on by one step)."""
    (hb, fb), (ht, ft) = plate(1), plate(2)
    strain = ((ht - start[2]) - (hb - start[1])) / P["gauge_length"]
    stress = 0.5 * (-ft + fb) / P["area"]
    series.append((O.iter - lag, O.time - lag * O.dt, strain, stress, fb, ft, intact()))
    peak[0] = max(peak[0], abs(stress))
    if P["stop_fraction"] > 0 and abs(stress) < P["stop_fraction"] * peak[0]:
        O.pause()


record()
t0 = time.perf_counter()
O.run(P["steps"], True)
wall = time.perf_counter() - t0
if series[-1][0] < O.iter - 1:   # the run ended between outputs: the series ends where it does
    record(1)
with open(OUT, "w") as f:
    f.write("# yade %s, steps %d, wall time %.6f s (O.run alone), bonds %d\\n"
            % (yade.config.version, O.iter, wall, P["n_bonds"]))
    f.write(",".join(P["columns"]) + "\\n")
    f.writelines(",".join(repr(v) for v in row) + "\\n" for row in series)
print("wrote", OUT, "steps", O.iter, "wall", wall)
''')


def notes(test) -> list[str]:
    """What the script does not express of this test (also printed by the CLI)."""
    out = []
    m, phases = test.model, test.specimen.spec.phases
    if m.tension_break == "contact":
        out.append("model.tension_break = 'contact': YADE deletes a bond broken in tension (lmpdem's "
                   "'end'); an overlapping pair then restarts as a contact from R_A + R_B, so the two "
                   "codes part after the first tension breaks of overlapping bonded pairs")
    if m.alpha_angular != m.damping:
        out.append(f"model.damping_angular = {m.alpha_angular:g}: YADE damps forces and torques with "
                   f"one alpha, {m.damping:g}")
    if phases.kind == "three":
        out.append("three phases: bonds carry lmpdem's coefficients, but contacts formed during the "
                   "run use YADE's mixing of the two materials (no ITZ rule)")
    return out


def _params(test, stem: str) -> dict:
    sc, spec = test.scene, test.specimen.spec
    o, axis = spec.outline, spec.outline.axis
    dofs = "xyz"[axis] + ("z" if o.dimension == 2 else "") + "XYZ"
    width = 10 * max(o.width, o.height, o.depth)
    thick = float(spec.grading.d_max)
    centre = [0.5 * o.width, 0.5 * (o.depth if o.dimension == 3 else 0.0), 0.0]
    centre[axis] = 0.0
    bottom, top = list(centre), list(centre)
    bottom[axis], top[axis] = -0.5 * thick, o.height + 0.5 * thick
    extents = [width, width, width]
    extents[axis] = 0.5 * thick
    platen = test.apparatus.yade()
    rough = min(math.atan(mat.tan_mu) for mat in sc.phases[:-1])
    if platen.get("platen_friction", 0.0) > rough:
        raise ParameterError(f"plates.friction = {test.apparatus.friction:g} is above the grains' "
                             f"tan(mu) = {math.tan(rough):g}: YADE's platen contact takes the smaller "
                             "friction angle of the two materials; export-yade cannot express it")
    return {
        "spheres": f"{stem}_spheres.txt", "bonds": f"{stem}_bonds.txt", "results": f"{stem}.csv",
        "columns": list(RESULT_COLUMNS), "dimension": o.dimension, "axis": axis,
        "plates": spec.plates.model, **platen, "plate_dofs": dofs, "free_dofs": "zXY" if o.dimension == 2 else "",
        "velocity": float(test.protocol.velocity), "timestep": float(test.timestep.dt),
        "steps": int(test.total_steps), "every": int(test.every), "damping": float(test.model.damping),
        "gauge_length": float(test.gauge.length), "area": float(test.gauge.area),
        "stop_fraction": float(test.loading.stop_fraction), "detection_factor": float(spec.bond_range),
        "n_bonds": int(sc.n_bonds),
        "materials": [{"name": mat.name or f"phase{k}", "young": float(mat.E_c), "poisson": float(mat.nu_c),
                       "friction": math.atan(mat.tan_mu), "density": float(mat.density)}
                      for k, mat in enumerate(sc.phases)],
        "platen_young": PLATEN_STIFFNESS_FACTOR * max(float(mat.E_c) for mat in sc.phases),
        "platen_bottom": bottom, "platen_top": top, "platen_extents": extents, "height": float(o.height),
    }


def write_yade(test, script, source: str = "", inputs=()) -> tuple[Path, list[str]]:
    """Write the YADE script of ``test`` (``run.uniaxial.UniaxialTest``) and its sphere and
    bond files beside it; returns the script's path and ``notes(test)``.  None of the three may
    be one of ``inputs`` (the files the export reads)."""
    from .outputs import check_file_target

    test.apparatus.yade()   # refuses an apparatus without a YADE counterpart, before any file
    test.protocol.yade()    # and a program it cannot run
    script = Path(script)
    script.parent.mkdir(parents=True, exist_ok=True)
    stem = script.stem
    P = _params(test, stem)
    for path in (script, script.parent / P["spheres"], script.parent / P["bonds"]):
        check_file_target(path, inputs)
    sc = test.scene
    x, r, mass = sc.positions, sc.radii, sc.masses()
    inertia = inertia_factor(sc.dimension, sc.mass_2d) * mass * r**2
    lines = ["# x y z r role material mass inertia (lmpdem export-yade; SI units)"]
    lines += [" ".join(num(v) for v in (*x[k], r[k])) + f" {int(sc.role[k])} {int(sc.phase[k])} "
              f"{num(mass[k])} {num(inertia[k])}" for k in range(sc.n_particles)]
    (script.parent / P["spheres"]).write_text("\n".join(lines) + "\n")
    lines = ["# id_a id_b kn ks tan_mu normalAdhesion shearAdhesion (0-based; N/m, N/m, -, N, N)"]
    for (a, b), it in zip(sc.bonds, sc.bond_interactions()):
        ra, rb = r[a], r[b]
        kn = float(it.kn(ra, rb))
        rmin2 = min(ra, rb) ** 2
        lines.append(f"{int(a)} {int(b)} {num(kn)} {num(it.nu_c * kn)} {num(it.tan_mu)} "
                     f"{num(it.tensile * rmin2)} {num(it.cohesion * rmin2)}")
    (script.parent / P["bonds"]).write_text("\n".join(lines) + "\n")
    found = notes(test)
    text = SCRIPT.substitute(
        title=f"YADE run of the lmpdem uniaxial {test.loading.mode} test: {sc.n_particles} spheres, "
              f"{sc.n_bonds} bonds, plates {test.apparatus.name}",
        version=__version__, source=source or "the Python API", script=script.name,
        results=P["results"], spheres=P["spheres"], bonds=P["bonds"],
        notes="".join(f"Not expressed: {n}.\n" for n in found), params=pprint.pformat(P, width=96),
        run_keys=repr(RUN_KEYS))
    script.write_text(text)
    return script, found


def export_yade(spec, script) -> tuple[Path, list[str]]:
    """``write_yade`` of a scene file's test (``io.scenefile.SceneSpec``; packs or reads the
    cache), never over the scene file or the packing it imports."""
    from .compose import uniaxial_test
    from .outputs import check_file_target

    if Path(script).suffix != ".py":   # YADE runs any other name as nothing, silently, with status 0
        raise ParameterError(f"{script}: a YADE script's name must end in .py (yade -x runs a file "
                             f"without it as nothing, exit status 0): use {Path(script).with_suffix('.py')}")
    check_file_target(script, spec.inputs())   # before packing
    return write_yade(uniaxial_test(spec), script, spec.source, inputs=spec.inputs())


def read_yade_series(path) -> dict:
    """A script's results file: its ``series`` (a column per name of ``RESULT_COLUMNS``), the
    ``yade`` version, the ``steps`` run (None in a file whose header does not say), the
    ``wall_s`` of ``O.run`` alone and the scene's ``n_bonds``."""
    text = Path(path).read_text()
    head = HEADER.match(text)
    if head is None:
        raise ParameterError(f"{path}: not a results file of an export-yade script (no header line)")
    lines = [ln for ln in text.splitlines() if ln and ln[0] != "#"]
    names = lines[0].split(",")
    a = np.array([[float(v) for v in ln.split(",")] for ln in lines[1:]]).reshape(-1, len(names))
    return {"series": {n: a[:, k] for k, n in enumerate(names)}, "yade": head["yade"],
            "steps": int(head["steps"]) if head["steps"] else None, "wall_s": float(head["wall"]),
            "n_bonds": int(head["bonds"])}


def read_yade_results(path) -> dict:
    """The series of a script's results file and its E [Pa], peak |stress| [Pa], strain at the
    peak and broken bonds at the peak (``run.summary``'s definitions)."""
    from ..run.summary import young_modulus

    r = read_yade_series(path)
    s = r["series"]
    E, _ = young_modulus(s["strain"], s["stress"])
    ip = int(np.argmax(np.abs(s["stress"])))
    return {"series": s, "young_modulus": E, "peak_stress": float(abs(s["stress"][ip])),
            "strain_at_peak": float(s["strain"][ip]), "step_at_peak": int(s["step"][ip]),
            "broken_at_peak": r["n_bonds"] - int(s["intact_bonds"][ip])}
