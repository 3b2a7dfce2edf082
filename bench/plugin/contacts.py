"""The contact pair style in a contact-rich state: lmpdem/contact of this build against another
build (--baseline SO) and against pair_style granular (hooke + linear_history, half list).

Not a test.  Run:  .venv/bin/python -m bench.plugin.contacts [--repeat N] [--baseline SO]
Deck: 16^3 = 4096 unbonded spheres, radii 1.001-1.005 mm on a 2 mm lattice, so that every axial
pair starts in contact (11 520 contacts; the cluster then spreads and they open), bottom layer held,
top layer pressed at 0.01 m/s, nve/bpm/sphere + damping/cundall, 1 MPI rank, 400 steps.  The variants run interleaved (the
machine may be shared); reported: the Pair section of LAMMPS' timers per 1000 steps and the
whole loop, median and best of the repeats, and the contact counts at the start and the end."""
import argparse
import re
import statistics
import tempfile
from pathlib import Path

from lmpdem.engine import runtime
from lmpdem.verify.pair import KN, KS, MAT
# the plugin tests' lattice clusters as decks
from tests.plugin.plugin_helpers import cluster_data, lattice_press, lattice_setup, run_lmp

NSTEPS = 400

LMPDEM = f"""
pair_style lmpdem/contact
pair_coeff * * {MAT.E_c} {MAT.nu_c} {MAT.tan_mu}
compute cc all lmpdem/contact
thermo_style custom step c_cc[4]
"""

GRANULAR = f"""
pair_style granular
pair_coeff * * hooke {KN} 0.0 tangential linear_history {KS} 0.0 {MAT.tan_mu} damping mass_velocity
thermo_style custom step
"""


def deck(plugin: str, physics: str, newton: str) -> str:
    setup = lattice_setup(2).replace("newton on off", f"newton {newton}")
    return (f"plugin load {plugin}\n" + setup + physics + lattice_press(0.01)
            + f"thermo {NSTEPS}\nrun {NSTEPS}\n")


def timed(text: str, workdir: Path) -> tuple[float, float, str]:
    run_lmp(text, workdir, timeout=600)
    log = (workdir / "log.lammps").read_text()
    loop = float(re.findall(r"Loop time of ([0-9.eE+-]+)", log)[-1])
    pair = float(re.findall(r"^Pair\s*\|\s*([0-9.eE+-]+)", log, re.M)[-1])
    if "c_cc" not in text:
        return loop, pair, ""
    counts = [re.findall(rf"^\s*{n}\s+(\d+)\s*$", log, re.M)[-1] for n in (0, NSTEPS)]
    return loop, pair, " -> ".join(counts)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=5)
    ap.add_argument("--baseline", default=None, help="another build of the plugin to compare")
    args = ap.parse_args()
    variants = {"lmpdem/contact, newton off off": (runtime.plugin_path(), LMPDEM, "off off"),
                "lmpdem/contact, newton on off": (runtime.plugin_path(), LMPDEM, "on off")}
    if args.baseline:
        variants["lmpdem/contact, baseline build"] = (args.baseline, LMPDEM, "on off")
    variants["granular (newton on off)"] = (runtime.plugin_path(), GRANULAR, "on off")
    times = {k: [] for k in variants}
    with tempfile.TemporaryDirectory() as tmp:
        w = Path(tmp)
        natoms, _ = cluster_data(w / "cluster.data", n=(16, 16, 16), rmean=1.003e-3,
                                 ramp=0.002e-3, bonded=False)
        print(f"{natoms} unbonded spheres, {NSTEPS} steps, 1 rank, {args.repeat} interleaved repeats")
        for _ in range(args.repeat):
            for name, (so, phys, newton) in variants.items():
                times[name].append(timed(deck(so, phys, newton), w))
    scale = 1000 / NSTEPS
    for name, runs in times.items():
        pair = [p * scale for _, p, _ in runs]
        loop = [l * scale for l, _, _ in runs]
        count = runs[-1][2]
        print(f"{name:34s} Pair per 1000 steps: median {statistics.median(pair) * 1e3:6.1f} ms "
              f"(best {min(pair) * 1e3:6.1f})   loop median {statistics.median(loop):.3f} s"
              + (f"   contacts {count}" if count else ""))


if __name__ == "__main__":
    main()
