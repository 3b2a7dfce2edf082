"""Pack, bond and cache one specimen of a scene file, timed (issue 12: packing at scale, e.g.
the paper's 10 cm cube), in its own process so that its peak memory is its own.

    .venv/bin/python -m bench.pack_one SCENE [--set KEY=VALUE ...] --out RESULT.json

Writes {n_particles, n_bonds, coordination, wall_s, cpu_s, placement_s, settle_steps, peak_rss_MB,
cached, messages: [[t_s, text], ...]} to RESULT.json; the packing lands in the cache
($LMPDEM_CACHE) like any run's.  Wall and CPU seconds: the whole build (placement in Python,
settling in LAMMPS, bonding); placement_s: the random placement (packing.place) alone.
"""
from __future__ import annotations

import argparse
import json
import logging
import resource
import sys
import time
from pathlib import Path


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("scene")
    ap.add_argument("--set", action="append", default=[], metavar="SECTION.KEY=VALUE")
    ap.add_argument("--out", required=True)
    a = ap.parse_args(argv)

    from lmpdem.io import scenefile
    from lmpdem.specimen import packing
    from lmpdem.specimen.builder import build_specimen

    placed = []
    place = packing.place

    def timed_place(*args, **kw):    # the placement's share of the packing time
        t = time.perf_counter()
        pos = place(*args, **kw)
        placed.append(time.perf_counter() - t)
        return pos

    packing.place = timed_place

    t0, c0 = time.perf_counter(), time.process_time()
    messages: list = []

    class Progress(logging.Handler):    # how the build goes: logger "lmpdem", INFO
        def emit(self, record):
            messages.append([round(time.perf_counter() - t0, 2), record.getMessage()])
            print(f"[{messages[-1][0]:9.1f} s] {messages[-1][1]}", file=sys.stderr, flush=True)

    logger = logging.getLogger("lmpdem")
    logger.addHandler(Progress())
    logger.setLevel(logging.INFO)
    spec = scenefile.load(a.scene, a.set).specimen_spec()
    sp = build_specimen(spec)
    wall, cpu = time.perf_counter() - t0, time.process_time() - c0
    children = resource.getrusage(resource.RUSAGE_CHILDREN)
    out = {"scene": a.scene, "set": a.set, "n_particles": sp.stats["n_particles"],
           "n_bonds": sp.stats["n_bonds"], "coordination": sp.stats["coordination"],
           "coordination_bonds_specimen": sp.stats["coordination_bonds_specimen"],
           "volume_ratio": sp.stats["volume_ratio"], "settle_steps": sp.stats["settle_steps"],
           "cached": sp.stats["packing_cached"], "wall_s": wall,
           "cpu_s": cpu + children.ru_utime + children.ru_stime,
           "placement_s": placed[0] if placed else None, "peak_rss_MB": max(resource.getrusage(resource.RUSAGE_SELF).ru_maxrss,
                                                      children.ru_maxrss) / 1024.0,
           "messages": messages}
    Path(a.out).write_text(json.dumps(out, indent=1))
    print(json.dumps({k: v for k, v in out.items() if k != "messages"}))
    return 0


if __name__ == "__main__":
    sys.exit(main())
