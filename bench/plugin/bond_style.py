"""Throughput of bond_style lmpdem/cohfrict vs bpm/rotational on a bonded lattice cluster.

Not a test (pytest collects test_*.py only).  Run:  .venv/bin/python -m bench.plugin.bond_style [--diagonals] [--repeat N] [--plugin SO]
Each case: 16^3 = 4096 spheres (radius 0.991-0.999 mm on a 2 mm lattice), bonds to the 3 axial
neighbours (+ 6 face diagonals with --diagonals), bottom layer fixed, top layer pressed slowly
(no breaks), inner particles nve/bpm/sphere + damping/cundall, 1 MPI rank.  Reported: atom-steps
per second of the whole loop and of the Bond section alone (LAMMPS timing breakdown)."""
import re
import sys
import tempfile
from pathlib import Path

from lmpdem.engine import runtime
from lmpdem.verify.pair import FC, FT, KN, KS, MAT
# the plugin tests' lattice clusters as decks
from tests.plugin.plugin_helpers import cluster_data, lattice_press, lattice_setup, run_lmp

NSTEPS = 2000

COMMON = lattice_setup(2)

RUN = lattice_press(0.01) + f"""
thermo 1000
thermo_style custom step bonds
run {NSTEPS}
"""

STYLES = {
    "lmpdem/cohfrict + lmpdem/contact": f"""
bond_style lmpdem/cohfrict
bond_coeff 1 {MAT.E_c} {MAT.nu_c} {MAT.tan_mu} {MAT.tensile} {MAT.cohesion}
pair_style lmpdem/contact
pair_coeff * * {MAT.E_c} {MAT.nu_c} {MAT.tan_mu}
compute cb all lmpdem/bond
""",
    "bpm/rotational + lmpdem/contact": f"""
bond_style bpm/rotational smooth no
bond_coeff 1 {KN} {KS} 1e-3 1e-3 {FT} {FC} 1e3 1e3 0 0 0 0
pair_style lmpdem/contact
pair_coeff * * {MAT.E_c} {MAT.nu_c} {MAT.tan_mu}
""",
    "bpm/rotational + granular": f"""
bond_style bpm/rotational smooth no
bond_coeff 1 {KN} {KS} 1e-3 1e-3 {FT} {FC} 1e3 1e3 0 0 0 0
pair_style granular
pair_coeff * * hooke {KN} 0.0 tangential linear_history {KS} 0.0 {MAT.tan_mu} damping mass_velocity
""",
    "lmpdem/cohfrict + granular": f"""
bond_style lmpdem/cohfrict
bond_coeff 1 {MAT.E_c} {MAT.nu_c} {MAT.tan_mu} {MAT.tensile} {MAT.cohesion}
pair_style granular
pair_coeff * * hooke {KN} 0.0 tangential linear_history {KS} 0.0 {MAT.tan_mu} damping mass_velocity
""",
}


def main():
    diag = "--diagonals" in sys.argv
    repeat = int(sys.argv[sys.argv.index("--repeat") + 1]) if "--repeat" in sys.argv else 1
    # --plugin SO: another build of the plugin (before/after comparisons)
    plugin = sys.argv[sys.argv.index("--plugin") + 1] if "--plugin" in sys.argv else runtime.plugin_path()
    with tempfile.TemporaryDirectory() as tmp:
        w = Path(tmp)
        natoms, nbonds = cluster_data(w / "cluster.data", n=(16, 16, 16), diagonals=diag)
        print(f"{natoms} atoms, {nbonds} bonds, {NSTEPS} steps, 1 rank, best of {repeat}")
        for name, phys in STYLES.items():
            deck = f"plugin load {plugin}\n" + COMMON + phys + RUN
            best = None
            for _ in range(repeat):       # the machine may be shared: keep the fastest run
                run_lmp(deck, w, timeout=600)
                log = (w / "log.lammps").read_text()
                loop = float(re.findall(r"Loop time of ([0-9.eE+-]+)", log)[-1])
                bond = float(re.findall(r"^Bond\s*\|\s*([0-9.eE+-]+)", log, re.M)[-1])
                pair = float(re.findall(r"^Pair\s*\|\s*([0-9.eE+-]+)", log, re.M)[-1])
                nb = re.findall(r"^\s*\d+\s+(\d+)\s*$", log, re.M)[-1]
                if best is None or loop < best[0]:
                    best = (loop, bond, pair, nb)
            loop, bond, pair, nb = best
            print(f"{name:36s} loop {natoms * NSTEPS / loop / 1e6:5.2f} M atom-steps/s   "
                  f"bond section {natoms * NSTEPS / bond / 1e6:6.2f} M   pair {pair:.2f} s   "
                  f"bond {bond:.2f} s  loop {loop:.2f} s  bonds left {nb}")


if __name__ == "__main__":
    main()
