"""1 against 2 MPI ranks on one 3D specimen of 30 000+ spheres (issue 12): parallel efficiency
of the exported deck under `mpiexec -n N lmp`, with and without `balance`, and with what earlier
decks did: one ghost reach for every grain (now one per size collection) and `newton on off`
(forces sent back from ghost atoms every step).

Specimen: the paper's 3D compression cube scaled to 65 mm (inputs/compression_3d.toml,
specimen.scale 0.65: about 34 000 spheres, d 1/2/12 mm), packed once (cached), compressed at
1 /s for ``--steps`` time steps of the planned size (the packed specimen's is smaller, so fewer
run); timed: LAMMPS' loop time.  The machine's speed drifts within minutes (the 1-rank run
between 10.8 and 14.4 s in one session: bench/results/ranks.json), so the 1-rank run alternates
with the others, ``--repeats`` rounds, and each run is set against the mean of the 1-rank runs
just before and after it: the efficiency is the median of those ratios.  A last variant runs
two 1-rank decks at once, one on each core: a 2-rank run advances at the pace of the slower core
at every step, so alone / the slower of the two is what any decomposition can reach here.
Writes bench/results/ranks.json and the goal two_ranks_efficiency (the plain 2-rank deck, what
`mpiexec -n 2 lmpdem run` runs); ``--probes``: variants that did not pay, for the record, into
bench/results/ranks_probes.json.

    .venv/bin/python -m bench.ranks [--steps 2000] [--repeats 4] [--probes]
"""
from __future__ import annotations

import argparse
import json
import os
import re
import shutil
import subprocess
from pathlib import Path

import numpy as np

from lmpdem.engine import runtime

from . import goals
from .bench_env import ENV
from .provenance import write_result

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent

OUT = ROOT / "out" / "ranks"
SCENE = "inputs/compression_3d.toml"
# outputs as often as the full run's default (about 400 over its 62 878 steps at 1 /s); a short
# deck's default would be one every few steps, and every output step evaluates the energies
SETS = ["specimen.scale=0.65", "loading.strain_rate=1.0", "loading.stop_fraction=0", "output.progress=false",
        "output.every=100"]
LOOP = re.compile(r"^Loop time of ([0-9.eE+-]+) on (\d+) procs for (\d+) steps with (\d+) atoms")
SECTION = re.compile(r"^(\w+)\s+\|\s+\S+\s+\|\s+([0-9.eE+-]+)", re.M)    # name | min | avg ...
BALANCE = "balance 1.0 shift xyz 10 1.05"


def _before_loading(text: str, line: str) -> str:
    """``line`` inserted before the loading run (the last run command of the deck)."""
    head, sep, tail = text.rpartition("\nrun ")
    return head + f"\n{line}" + sep + tail


def _one_reach(text: str) -> str:
    """The deck with one ghost reach for every grain (its largest collection's) and bin-sorted
    lists, as lmpdem's decks were before the collections of lmpdem/engine/ghosts.py."""
    reach = max(float(v) for v in re.findall(r"cutoff/multi \d+ (\S+)", text))
    text = re.sub(r"^comm_modify cutoff/multi .*\n", "", text, flags=re.M)
    text = re.sub(r"^(neighbor \S+) multi$", r"\1 bin", text, flags=re.M)
    text = re.sub(r" collection/interval .*$", "", text, flags=re.M)
    return text.replace("comm_modify mode multi vel yes", f"comm_modify vel yes cutoff {reach!r}")


# what each variant changes in the exported deck
EDITS = {"balance": lambda t: _before_loading(t, BALANCE),
         "newton on off": lambda t: re.sub(r"^newton .*$", "newton on off", t, count=1, flags=re.M),
         "one ghost reach": _one_reach,
         # probes: the cut across the loading axis, the cut balanced by neighbour counts instead
         # of atom counts
         "processors 1 1 2": lambda t: re.sub(r"^(newton .*)$", r"\1\nprocessors 1 1 2", t, count=1, flags=re.M),
         "balance weight neigh": lambda t: _before_loading(t, "balance 1.0 shift xyz 20 1.0 weight neigh 1.0")}
VARIANTS = {"1 rank": (1, ()), "2 ranks": (2, ()), "2 ranks + balance": (2, ("balance",)),
            "2 ranks, one ghost reach": (2, ("one ghost reach",)),
            "2 ranks, newton on off": (2, ("newton on off",))}
PAIR = "two 1-rank runs at once"
PROBES = {f"2 ranks, {e}": (2, (e,)) for e in ("processors 1 1 2", "balance weight neigh")}


def export(steps: int, sets=SETS, out: Path = OUT) -> Path:
    """The deck of the case (``SCENE`` with ``sets``) in ``out``/deck, its final strain set so that
    the loading run takes ``steps`` steps at the 1 /s of ``sets``."""
    deck = out / "deck"
    shutil.rmtree(deck, ignore_errors=True)
    plan = subprocess.run([str(ROOT / ".venv" / "bin" / "lmpdem"), "plan", SCENE, "--json"]
                          + [x for s in sets for x in ("--set", s)], cwd=ROOT, env=ENV, check=True,
                          capture_output=True, text=True).stdout
    dt = json.loads(plan)["timestep_s"]
    final = f"loading.final_strain={steps * dt * 1.0!r}"
    subprocess.run([str(ROOT / ".venv" / "bin" / "lmpdem"), "export", SCENE, "-o", str(deck)]
                   + [x for s in list(sets) + [final] for x in ("--set", s)], cwd=ROOT, env=ENV, check=True)
    return deck


def _copy(deck: Path, name: str, edits: tuple = ()) -> Path:
    """A copy of the deck beside it, changed by ``edits`` (keys of EDITS)."""
    d = deck.parent / name
    shutil.rmtree(d, ignore_errors=True)
    shutil.copytree(deck, d)
    text = (d / "in.lmpdem").read_text()
    for e in edits:
        text = EDITS[e](text)
    (d / "in.lmpdem").write_text(text)
    return d


def _loading_run(d: Path) -> dict:
    """LAMMPS' loop time of the loading run (the last run) in d/log.lammps, its steps, atoms,
    time step and timer sections averaged over the ranks [s]."""
    log = (d / "log.lammps").read_text()
    m = [m for line in log.splitlines() if (m := LOOP.match(line))][-1]
    breakdown = log.rsplit("MPI task timing breakdown", 1)[1].split("\nNlocal")[0]
    dt = float(re.search(r"^timestep (\S+)", (d / "in.lmpdem").read_text(), re.M).group(1))
    return {"loop_s": float(m.group(1)), "steps": int(m.group(3)), "atoms": int(m.group(4)), "timestep_s": dt,
            "sections_s": {k: float(v) for k, v in SECTION.findall(breakdown)}}


def run(deck: Path, ranks: int, edits: tuple = ()) -> dict:
    """Run the deck, changed by ``edits``, under ``mpiexec -n ranks lmp`` in a copy beside it: what
    ``_loading_run`` reads and the peak resident memory of the largest rank [MB]."""
    d = _copy(deck, "_".join([f"n{ranks}"] + [e.replace(" ", "") for e in edits]), edits)
    proc = subprocess.Popen([str(runtime.mpiexec_executable()), "-n", str(ranks), str(runtime.lmp_executable()),
                             "-in", "in.lmpdem", "-log", "log.lammps", "-screen", "none"], cwd=d, env=ENV)
    _, status, usage = os.wait4(proc.pid, 0)     # this child's own peak memory (ru_maxrss: largest descendant)
    proc.returncode = os.waitstatus_to_exitcode(status)
    if proc.returncode:
        raise subprocess.CalledProcessError(proc.returncode, proc.args)
    return dict(_loading_run(d), peak_rss_MB=usage.ru_maxrss / 1024.0)


def run_pair(deck: Path) -> dict:
    """Two 1-rank runs of the deck at once, one pinned to each core: their loop times.  A 2-rank
    run advances at the pace of the slower core at every step, so alone / max of these two bounds
    what a decomposition can reach on this machine."""
    procs, dirs = [], []
    for cpu in (0, 1):
        dirs.append(_copy(deck, f"pair{cpu}"))
        procs.append(subprocess.Popen([str(runtime.lmp_executable()), "-in", "in.lmpdem", "-log", "log.lammps",
                                       "-screen", "none"], cwd=dirs[-1], env=ENV,
                                      preexec_fn=lambda c=cpu: os.sched_setaffinity(0, {c})))
    for p in procs:
        if p.wait():
            raise subprocess.CalledProcessError(p.returncode, p.args)
    loops = [_loading_run(d)["loop_s"] for d in dirs]
    return {"loop_s": max(loops), "each_s": loops}

def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--steps", type=int, default=2000)
    ap.add_argument("--repeats", type=int, default=4)
    ap.add_argument("--probes", action="store_true",
                    help="the plain 2-rank deck and the probe variants (PROBES) instead, into "
                         "bench/results/ranks_probes.json, no goal")
    a = ap.parse_args()
    deck = export(a.steps)
    variants = dict(VARIANTS, **PROBES) if a.probes else VARIANTS
    names = ["2 ranks"] + list(PROBES) if a.probes else list(VARIANTS)[1:] + [PAIR]
    # every other run is the 1-rank one, so each variant has a 1-rank run just before and after it
    schedule = [None] + [v for _ in range(a.repeats) for v in names for v in (v, None)]
    seq = []
    for v in schedule:
        r = run_pair(deck) if v == PAIR else run(deck, *variants[v or "1 rank"])
        seq.append((v or "1 rank", r))
        print(v or "1 rank", r, flush=True)
    rows = {}
    for v in ["1 rank"] + names:
        at = [k for k, (name, _) in enumerate(seq) if name == v]
        ts = [seq[k][1] for k in at]
        loops = [t["loop_s"] for t in ts]
        n = variants[v][0] if v in variants else 1
        # against the mean of the 1-rank runs on either side (the first 1-rank run: its neighbours)
        alone = [np.mean([seq[j][1]["loop_s"] for j in (k - 1, k + 1) if 0 <= j < len(seq) and seq[j][0] == "1 rank"])
                 for k in at] if v != "1 rank" else loops
        paired = [one / loop / n for one, loop in zip(alone, loops)]
        rows[v] = {"loop_s": loops, "median_s": float(np.median(loops)), "efficiency_paired": paired,
                   "efficiency": float(np.median(paired))}
        if v in variants:
            rows[v]["sections_median_s"] = {k: float(np.median([t["sections_s"].get(k, 0.0) for t in ts]))
                                            for k in ts[0]["sections_s"]}
            rows[v]["particle_steps_per_s"] = ts[0]["atoms"] * ts[0]["steps"] / rows[v]["median_s"]
        else:
            rows[v]["each_s"] = [t["each_s"] for t in ts]
    one = rows["1 rank"]["median_s"]
    for r in rows.values():
        r["speedup"] = one / r["median_s"]
    first = seq[0][1]
    data = {"case": {"scene": SCENE, "overrides": SETS, "atoms": first["atoms"], "steps": first["steps"]},
            "load_average": os.getloadavg(), "variants": rows}
    write_result("ranks_probes" if a.probes else "ranks", data)
    for v, r in rows.items():
        print(f"{v:28s} {r['median_s']:7.2f} s  speed-up {r['speedup']:.2f}  efficiency {r['efficiency'] * 100:.1f} % "
              f"(runs {min(r['efficiency_paired']) * 100:.0f}-{max(r['efficiency_paired']) * 100:.0f} %)")
    if a.probes:
        return
    plain = rows["2 ranks"]
    goals.record("two_ranks_efficiency", plain["efficiency"] * 100, "%", ">= 85", plain["efficiency"] >= 0.85,
                 f"python -m bench.ranks --steps {a.steps} --repeats {a.repeats}",
                 f"{first['atoms']} spheres, the exported deck as `mpiexec -n 2 lmpdem run` runs it; loop time "
                 f"against the 1-rank runs just before and after, median of {a.repeats} (rounds "
                 f"{min(plain['efficiency_paired']) * 100:.0f}-{max(plain['efficiency_paired']) * 100:.0f} %); this "
                 f"machine's own bound, two 1-rank runs at once: {rows[PAIR]['efficiency'] * 100:.0f} % "
                 "(issue 12's goal: 85 % or better)", speedup=plain["speedup"])


if __name__ == "__main__":
    main()
