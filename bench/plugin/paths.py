"""Whole-step throughput of lmpdem's two bond paths on the same bonded specimen, run through the
production API (lmpdem.simulation.Simulation, i.e. the decks lmpdem really runs).

Not a test (pytest collects test_*.py only).  Run:

    .venv/bin/python -m bench.plugin.paths [--steps 2000] [--repeat 3] [--diagonals]
        [--check-every 20] [--paths plugin,bpm] [--baseline OLD.so] [--breakdown]

Specimen: a 16^3 = 4096-sphere lattice (2 mm spacing, radii 0.991-0.999 mm in 9 classes, so
that the granular path needs only 9 atom types), bonds to the 3 axial neighbours (11 520;
--diagonals adds the 6 face diagonals: 33 120), bottom layer held, top layer pressed at
0.01 m/s (no breaks), damping 0.1, dt = 5e-8 s, 1 MPI rank.

  plugin: bond_style lmpdem/cohfrict + pair_style lmpdem/contact + nve/bpm/sphere
          + damping/cundall + lmpdem/damping/tally (exact criterion every step, inside LAMMPS)
  bpm:    bond_style bpm/rotational (one bond type per bond) + pair_style granular (hooke +
          linear_history, one atom type per radius) + nve/bpm/sphere + damping/cundall, the exact
          criterion checked from Python every --check-every steps (bond/local + property/local)

Timed: wall time from the end of the setup (run 0) to the end of the stage, Python-side checks
included; each run in its own process.  The machine may be shared: runs of the paths are interleaved, the best of --repeat
is reported with the spread.
"""
import argparse
import os
import re
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

from lmpdem import Hold, Move, Numerics, Scene, Simulation, Stage
from lmpdem.verify.pair import MAT

ROOT = Path(__file__).resolve().parents[2]


def lattice(n=16, spacing=2.0e-3, rmean=0.995e-3, ramp=0.004e-3, diagonals=False):
    idx = np.arange(n ** 3)
    k, j, i = np.unravel_index(idx, (n, n, n))
    pos = np.stack([i, j, k], axis=1) * spacing
    # the radii of tests/plugin/plugin_helpers.cluster_data, rounded to 9 classes
    s = np.round(4 * np.sin(12.9898 * (idx + 1))) / 4
    radii = rmean + ramp * s
    offsets = [(1, 0, 0), (0, 1, 0), (0, 0, 1)]
    if diagonals:
        offsets += [(1, 1, 0), (1, -1, 0), (1, 0, 1), (1, 0, -1), (0, 1, 1), (0, 1, -1)]
    bonds = []
    for d in offsets:
        ii, jj, kk = i + d[0], j + d[1], k + d[2]
        ok = (ii >= 0) & (ii < n) & (jj >= 0) & (jj < n) & (kk >= 0) & (kk < n)
        partner = (kk * n + jj) * n + ii
        bonds.append(np.stack([idx[ok], partner[ok]], axis=1))
    bonds = np.concatenate(bonds)
    role = np.where(k == 0, 1, np.where(k == n - 1, 2, 0))
    return Scene(pos, radii, (MAT,), bonds=bonds, roles=("specimen", "bottom", "top"), role=role)


def model_of(path, check_every):
    if path.startswith("plugin"):
        return Numerics(bond_law="plugin", damping=0.1, timestep=5e-8)
    return Numerics(bond_law="bpm-python", damping=0.1, timestep=5e-8, check_every=check_every)


def stages_of(steps):
    return [Stage(steps, {"hold": Hold("bottom"), "press": Move("top", (0.0, 0.0, -0.01))})]


class plugin_override:
    """LMPDEM_PLUGIN=so while the block runs (None: the installed plugin)."""

    def __init__(self, so):
        self.so = so

    def __enter__(self):
        self.old = os.environ.get("LMPDEM_PLUGIN")
        if self.so:
            os.environ["LMPDEM_PLUGIN"] = str(self.so)

    def __exit__(self, *exc):
        if self.old is None:
            os.environ.pop("LMPDEM_PLUGIN", None)
        else:
            os.environ["LMPDEM_PLUGIN"] = self.old


def run_path(scene, path, steps, check_every, so=None):
    """Wall time of the stage through Simulation (after its setup force call)."""
    with plugin_override(so), Simulation.of(scene, model_of(path, check_every), stages_of(steps)) as sim:
        eng = sim.engine
        t0 = []
        orig = eng.run

        def timed_run(n, **kw):
            orig(n, **kw)
            if n == 0 and not t0:
                t0.append(time.perf_counter())    # after the setup force call

        eng.run = timed_run
        sim.run()
        wall = time.perf_counter() - t0[0]
        nb = sim.bond_state().intact
    return wall, nb


SECTIONS = ("Pair", "Bond", "Neigh", "Comm", "Modify", "Other")


def breakdown(scene, path, steps, check_every, so, workdir):
    """LAMMPS' timer breakdown of the same deck run by `lmp` (the bpm deck then runs without
    the Python-side criterion).  Returns {section: seconds, 'Loop': seconds}."""
    from lmpdem.engine.deck import build
    from lmpdem.engine.runtime import lmp_executable
    from lmpdem.io.export import export_deck

    d = workdir / path
    with plugin_override(so):
        export_deck(build(scene, model_of(path, check_every), stages_of(steps), None), d)
    subprocess.run([str(lmp_executable()), "-in", "in.lmpdem", "-log", "log.lammps", "-screen",
                    "none"], cwd=d, check=True, capture_output=True)
    log = (d / "log.lammps").read_text()
    out = {"Loop": float(re.findall(r"Loop time of ([0-9.eE+-]+)", log)[-1])}
    for sec in SECTIONS:    # the avg column ("Other" has no min/max)
        m = re.findall(rf"^{sec}\s*\|\s*[0-9.eE+-]*\s*\|\s*([0-9.eE+-]+)", log, re.M)
        out[sec] = float(m[-1]) if m else 0.0
    return out


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--steps", type=int, default=2000)
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--check-every", type=int, default=20)
    ap.add_argument("--diagonals", action="store_true")
    ap.add_argument("--paths", default="plugin,bpm")
    ap.add_argument("--baseline", default=None,
                    help="another build of the plugin, run as path 'plugin-base' (before/after)")
    ap.add_argument("--breakdown", action="store_true",
                    help="also run the exported decks with lmp and print LAMMPS' timer sections")
    ap.add_argument("--one", default=None, help=argparse.SUPPRESS)    # internal: one timed run
    ap.add_argument("--so", default=None, help=argparse.SUPPRESS)
    a = ap.parse_args()
    scene = lattice(diagonals=a.diagonals)
    if a.one:
        wall, nb = run_path(scene, a.one, a.steps, a.check_every, a.so)
        print(f"RESULT {wall!r} {nb}")
        return 0
    natoms, nbonds = len(scene.radii), len(scene.bonds)
    paths = a.paths.split(",")
    if a.baseline:
        paths.insert(1, "plugin-base")
    sos = {p: (a.baseline if p == "plugin-base" else None) for p in paths}
    print(f"{natoms} atoms, {nbonds} bonds, {a.steps} steps, 1 rank, check every "
          f"{a.check_every} (bpm), best of {a.repeat}", flush=True)
    times = {p: [] for p in paths}
    for _ in range(a.repeat):
        for p in paths:
            # one process per run: two builds of the plugin must not meet in one process
            cmd = [sys.executable, "-m", "bench.plugin.paths", "--one", p, "--steps", str(a.steps),
                   "--check-every", str(a.check_every)] + (["--diagonals"] if a.diagonals else [])
            if sos[p]:
                cmd += ["--so", str(sos[p])]
            res = subprocess.run(cmd, cwd=ROOT, capture_output=True, text=True, check=True).stdout
            wall, nb = res.split("RESULT ")[-1].split()
            wall, nb = float(wall), int(nb)
            times[p].append(wall)
            print(f"  {p:11s} {wall:7.2f} s  {natoms * a.steps / wall / 1e6:5.2f} M atom-steps/s"
                  f"  intact bonds {nb}", flush=True)
    best = {p: min(t) for p, t in times.items()}
    for p in paths:
        t = times[p]
        print(f"{p:11s} best {natoms * a.steps / best[p] / 1e6:5.2f} M atom-steps/s "
              f"(worst {natoms * a.steps / max(t) / 1e6:5.2f})")
    for p in paths:
        if p != "bpm" and "bpm" in best:
            print(f"{p} / bpm (best / best): {best['bpm'] / best[p]:.2f}")
    if a.breakdown:
        with tempfile.TemporaryDirectory() as tmp:
            res = {p: [] for p in paths}
            for _ in range(a.repeat):
                for p in paths:
                    res[p].append(breakdown(scene, p, a.steps, a.check_every, sos[p], Path(tmp)))
        print("lmp -in (no Python): best loop of the repeats, seconds per section")
        print(f"{'path':11s} {'Loop':>7s} " + " ".join(f"{s:>7s}" for s in SECTIONS)
              + "   M atom-steps/s  ns/bond-step (Bond)")
        for p in paths:
            r = min(res[p], key=lambda x: x["Loop"])
            print(f"{p:11s} {r['Loop']:7.3f} " + " ".join(f"{r[s]:7.3f}" for s in SECTIONS)
                  + f"   {natoms * a.steps / r['Loop'] / 1e6:8.2f}"
                  + f"   {r['Bond'] / (nbonds * a.steps) * 1e9:8.1f}")


if __name__ == "__main__":
    sys.exit(main())
