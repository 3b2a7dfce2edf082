"""Small builders for the plugin tests: a LAMMPS instance with lmpdem's plugin, the standard
lmpdem setup (SI units, bpm/sphere, newton on off, special_bonds lj 0 1 1 coul 1 1 1), the
verification pair and bonded lattice clusters as decks (the plugin benchmarks, bench/plugin, run
the same lattices), and readers for per-atom arrays and the tally computes."""
from __future__ import annotations

import math
import os
import subprocess
from pathlib import Path

import numpy as np

from lmpdem.engine import runtime
from lmpdem.verify.pair import FC, FT, KN, KS, MAT, RA, RB  # noqa: F401  (the tests take them from here)

# the verification pair (lmpdem.verify.pair) in the deck's spelling: E_c, nu_c, tan(mu), T, C, rho
EC, NUC, TANMU = MAT.E_c, MAT.nu_c, MAT.tan_mu
TSTR, CSTR, RHO = MAT.tensile, MAT.cohesion, MAT.density

BOND_KEYS = ["E_n", "E_s", "E_released", "D_friction", "n_intact", "n_sliding",
             "n_tension", "n_shear", "E_released_tension", "E_released_shear"]
CONTACT_KEYS = ["E_n", "E_s", "D_friction", "n_contacts"]


def sphere_mass(r, dim=3):
    return RHO * (4.0 / 3.0 * math.pi * r**3 if dim == 3 else math.pi * r**2)


def new_lammps():
    L = runtime.new_lammps()
    L.command(f"plugin load {runtime.plugin_path()}")
    return L


def header(dim=3, half_box=0.01, ntypes=2, nbondtypes=2, extra_bonds=8):
    boundary = "f f f" if dim == 3 else "f f p"
    zlo, zhi = (-half_box, half_box) if dim == 3 else (-1e-3, 1e-3)
    return [
        "units si",
        f"dimension {dim}",
        f"boundary {boundary}",
        "atom_style bpm/sphere",
        "atom_modify map array",
        "newton on off",
        "comm_modify vel yes",
        "special_bonds lj 0 1 1 coul 1 1 1",
        f"region box block {-half_box} {half_box} {-half_box} {half_box} {zlo} {zhi}",
        f"create_box {ntypes} box bond/types {nbondtypes} extra/bond/per/atom {extra_bonds} "
        f"extra/special/per/atom {extra_bonds}",
        "neighbor 0.0002 bin",
        "neigh_modify every 1 delay 0 check yes",
    ]


def material_cmds(log=None, bond_type=1, pair=True, style_args=""):
    style = "bond_style lmpdem/cohfrict" + (f" log {log}" if log else "") + \
        (f" {style_args}" if style_args else "")
    cmds = [style, f"bond_coeff * {EC} {NUC} {TANMU} {TSTR} {CSTR}"]
    if pair:
        cmds += ["pair_style lmpdem/contact", f"pair_coeff * * {EC} {NUC} {TANMU}"]
    cmds += ["compute cb all lmpdem/bond", "compute cc all lmpdem/contact"]
    return cmds


def two_spheres(L, gap=0.0, bonded=True, log=None, dim=3, dt=1e-8, pair=True, style_args=""):
    """A (id 1, radius RA) at the origin, B (id 2, radius RB) at x = RA + RB + gap."""
    L.commands_list(header(dim=dim))
    L.commands_list([
        "create_atoms 1 single 0 0 0",
        f"create_atoms 2 single {RA + RB + gap} 0 0",
        f"set atom 1 diameter {2 * RA}",
        f"set atom 2 diameter {2 * RB}",
        f"set atom 1 mass {sphere_mass(RA, dim)}",
        f"set atom 2 mass {sphere_mass(RB, dim)}",
        "group a id 1",
        "group b id 2",
        f"timestep {dt}",
    ])
    if bonded:
        L.commands_list(["bond_style zero", "bond_coeff *", "create_bonds single/bond 1 1 2"])
    L.commands_list(material_cmds(log=log, pair=pair, style_args=style_args))


def per_atom(L, name):
    """Per-atom array ordered by atom ID (copy)."""
    tags = L.numpy.extract_atom("id")
    nlocal = L.extract_global("nlocal")
    arr = np.array(L.numpy.extract_atom(name)[:nlocal])
    return arr[np.argsort(tags[:nlocal])]


#: fix lmpdem/platen's global vector in the platen tests' names (engine.ids.PLATEN_VECTOR)
PLATEN_NAMES = ["W", "F", "v", "u", "E_n", "touching", "E_s", "D_friction", "Fx", "Fy", "Fz", "target",
                "impulse"]


def sphere_under_platen(r, dt, platen_args=""):
    """The commands of one sphere (radius ``r``) at the origin just touching an upper platen
    (fix ``top``) at y = r, with the platen's keywords ``platen_args``; time step ``dt``."""
    return header(dim=3) + [
        "create_atoms 1 single 0 0 0", f"set atom 1 diameter {2 * r}",
        f"set atom 1 mass {sphere_mass(r)}", f"timestep {dt}",
        "pair_style zero 0.003", "pair_coeff * *",
        f"fix top all lmpdem/platen y upper {r} 0.0 {EC} {EC} {platen_args}".rstrip()]


def platen_vector(L, fix="top"):
    """The global vector of platen ``fix``, by PLATEN_NAMES."""
    from lammps import LMP_STYLE_GLOBAL, LMP_TYPE_VECTOR

    return {name: L.extract_fix(fix, LMP_STYLE_GLOBAL, LMP_TYPE_VECTOR, k) for k, name in enumerate(PLATEN_NAMES)}


def tallies(L, cid="cb"):
    from lammps import LMP_STYLE_GLOBAL, LMP_TYPE_VECTOR
    vec = np.array(L.numpy.extract_compute(cid, LMP_STYLE_GLOBAL, LMP_TYPE_VECTOR))
    keys = BOND_KEYS if cid == "cb" else CONTACT_KEYS
    return dict(zip(keys, vec))


def read_breaks(path):
    """Break log lines as dicts (all rank files when several ranks wrote)."""
    path = Path(path)
    files = [path] if path.exists() else sorted(path.parent.glob(path.name + ".*"))
    rows = []
    for f in files:
        for line in f.read_text().splitlines():
            if line.startswith("#") or not line.strip():
                continue
            w = line.split()
            rows.append(dict(step=int(w[0]), time=float(w[1]), id_a=int(w[2]), id_b=int(w[3]),
                             mode=w[4], x=np.array([float(v) for v in w[5:8]]), fn=float(w[8]),
                             fs=float(w[9]), energy=float(w[10])))
    return sorted(rows, key=lambda r: (r["step"], r["id_a"], r["id_b"]))


def run_lmp(deck: str, workdir: Path, nprocs=1, timeout=120):
    """Run a deck with the wheel's lmp binary (under mpiexec when nprocs > 1)."""
    workdir = Path(workdir)
    (workdir / "in.deck").write_text(deck)
    cmd = [str(runtime.lmp_executable()), "-in", "in.deck", "-log", "log.lammps", "-screen", "none"]
    if nprocs > 1:
        cmd = [str(runtime.mpiexec_executable()), "-n", str(nprocs)] + cmd
    env = dict(os.environ)
    proc = subprocess.run(cmd, cwd=workdir, env=env, capture_output=True, text=True, timeout=timeout)
    if proc.returncode != 0:
        log = (workdir / "log.lammps").read_text() if (workdir / "log.lammps").exists() else ""
        raise RuntimeError(f"lmp failed ({proc.returncode}):\n{proc.stdout}\n{proc.stderr}\n{log[-3000:]}")
    return proc


def cluster_data(path, n=(6, 6, 6), spacing=2.0e-3, seed_phase=12.9898, diagonals=True,
                 rmean=0.995e-3, ramp=0.004e-3, bonded=True):
    """Write a LAMMPS data file of a bonded lattice cluster (deterministic, no RNG): radii
    rmean +- ramp on a 2 mm lattice (default 0.991-0.999 mm: bonded neighbours start with small
    gaps; rmean 1 mm gives overlaps and gaps).  Type 2 = bottom and top
    layers (plates).  bonded=False: no bonds.  Returns (natoms, nbonds)."""
    nx, ny, nz = n
    idx = {}
    atoms = []
    for k in range(nz):
        for j in range(ny):
            for i in range(nx):
                tag = len(atoms) + 1
                idx[(i, j, k)] = tag
                r = rmean + ramp * math.sin(seed_phase * tag)
                typ = 2 if k in (0, nz - 1) else 1
                atoms.append((tag, typ, 2 * r, RHO, i * spacing, j * spacing, k * spacing))
    offsets = [(1, 0, 0), (0, 1, 0), (0, 0, 1)] if bonded else []
    if diagonals and bonded:
        offsets += [(1, 1, 0), (1, -1, 0), (1, 0, 1), (1, 0, -1), (0, 1, 1), (0, 1, -1)]
    bonds = []
    for (i, j, k), a in idx.items():
        for d in offsets:
            b = idx.get((i + d[0], j + d[1], k + d[2]))
            if b is not None:
                bonds.append((a, b))
    lo = -3 * spacing
    hi = [(m - 1) * spacing + 3 * spacing for m in n]
    lines = ["lmpdem plugin test cluster", "", f"{len(atoms)} atoms", f"{len(bonds)} bonds",
             "2 atom types", "1 bond types", "", f"{lo} {hi[0]} xlo xhi", f"{lo} {hi[1]} ylo yhi",
             f"{lo} {hi[2]} zlo zhi", "", "Atoms # bpm/sphere", ""]
    # bpm/sphere data line: id molecule type diameter density x y z
    lines += [f"{t} 0 {ty} {d!r} {rho!r} {x!r} {y!r} {z!r}" for t, ty, d, rho, x, y, z in atoms]
    if bonds:
        lines += ["", "Bonds", ""]
        lines += [f"{m + 1} 1 {a} {b}" for m, (a, b) in enumerate(bonds)]
    Path(path).write_text("\n".join(lines) + "\n")
    return len(atoms), len(bonds)


def lattice_setup(extra_bonds: int = 4) -> str:
    """Header of the decks that read cluster.data (written by cluster_data)."""
    return f"""
units si
boundary f f f
atom_style bpm/sphere
atom_modify map array
newton on off
comm_modify vel yes cutoff 0.0035
special_bonds lj 0 1 1 coul 1 1 1
read_data cluster.data extra/bond/per/atom {extra_bonds} extra/special/per/atom 24
"""


CLUSTER_SETUP = lattice_setup(4)

# Strong in tension, weak in cohesion (T = 500 MPa, C = 20 MPa): with the spins below the
# cluster shows shear breaks, sliding bonds and pair contacts within a couple of thousand steps.
CLUSTER_PHYSICS = """
bond_style lmpdem/cohfrict {log}
bond_coeff 1 {EC} {NUC} {TANMU} 500e6 20e6
pair_style lmpdem/contact
pair_coeff * * {EC} {NUC} {TANMU}
"""

CLUSTER_FIXES = """
neighbor 0.0002 bin
neigh_modify every 1 delay 0 check yes
compute cb all lmpdem/bond
compute cc all lmpdem/contact
fix integ inner nve/bpm/sphere
fix damp inner damping/cundall 0.1 0.1
fix dtally inner lmpdem/damping/tally 0.1 0.1
fix mbot bottom move linear 0 0 0 units box
fix mtop top move linear 0.05 0 -0.2 units box
fix wtop top lmpdem/work z
fix wtopx top lmpdem/work x
thermo_style custom step c_cb[5] c_cb[6] c_cb[7] c_cb[8] c_cc[4] f_dtally
thermo 500
"""

CLUSTER_START = """
timestep 5e-8
variable zmax equal bound(all,zmax)-1e-4
region top block INF INF INF INF ${zmax} INF
group top region top
group bottom type 2
group bottom subtract bottom top
group inner type 1
variable wx atom 30000*sin(id*7.1)
variable wy atom 30000*sin(id*3.3)
variable wz atom 30000*sin(id*5.7)
set group inner omega v_wx v_wy v_wz
"""



def lattice_press(v_top: float) -> str:
    """Loading of the lattice decks: the bottom layer held, the top layer moved down at v_top
    [m/s], the inner spheres integrated with Cundall damping 0.1; dt 5e-8 s."""
    return f"""
neighbor 0.0002 bin
neigh_modify every 1 delay 0 check yes
timestep 5e-8
variable zmax equal bound(all,zmax)-1e-4
region top block INF INF INF INF ${{zmax}} INF
group top region top
group bottom type 2
group bottom subtract bottom top
group inner type 1
fix integ inner nve/bpm/sphere
fix damp inner damping/cundall 0.1 0.1
fix mbot bottom move linear 0 0 0 units box
fix mtop top move linear 0 0 {-v_top} units box
"""

def cluster_deck(log="log breaks.txt", nsteps=2000, processors=None, extra_end=""):
    """Bonded 6x6x6 cluster (cluster_data(..., diagonals=False, rmean=1e-3, ramp=8e-7)), bottom
    layer fixed, top layer driven, spinning inner particles."""
    fmt = dict(EC=EC, NUC=NUC, TANMU=TANMU, log=log)
    deck = f"plugin load {runtime.plugin_path()}\n"
    if processors:
        deck += f"processors {processors}\n"
    deck += CLUSTER_SETUP + CLUSTER_PHYSICS.format(**fmt) + CLUSTER_START + CLUSTER_FIXES
    deck += f"run {nsteps}\n" + extra_end
    return deck


def write_cluster(path):
    return cluster_data(path, diagonals=False, rmean=1e-3, ramp=0.0008e-3)


DUMP_FINAL = """
write_dump all custom final.dump id x y z vx vy vz omegax omegay omegaz fx fy fz modify sort id format float %.17g
print "$(c_cb[1]:%.17g) $(c_cb[2]:%.17g) $(c_cb[3]:%.17g) $(c_cb[4]:%.17g) $(c_cb[5]) $(c_cb[6]) $(c_cb[7]) $(c_cb[8]) $(c_cc[1]:%.17g) $(c_cc[2]:%.17g) $(c_cc[3]:%.17g) $(c_cc[4]) $(f_dtally:%.17g) $(bonds) $(f_wtop:%.17g) $(f_wtopx:%.17g) $(f_wtop[2]:%.17g)" file tallies.txt screen no
"""


def read_dump(path):
    lines = Path(path).read_text().splitlines()
    start = next(i for i, l in enumerate(lines) if l.startswith("ITEM: ATOMS")) + 1
    return np.array([[float(v) for v in l.split()] for l in lines[start:]])
