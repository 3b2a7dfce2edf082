"""Run an exported lmpdem deck with the exact bond criterion, needing only the lammps module.

Copied by ``lmpdem export`` next to a bpm-python deck as ``run_exact.py`` (with bondcheck.py and
bondcheck.json).  It executes ``in.lmpdem`` line by line exactly as lmpdem's Simulation does:
every ``run N`` becomes a setup (``run 0 post no``) followed by chunks ``run k pre no post no``
that end on every multiple of ``check_every``, where the criterion is applied.  Usage, in the
deck's folder:  python run_exact.py [-screen]
"""
import ctypes
import json
import os
import sys


def _preload_mpi():
    """The wheel's liblammps needs libmpi.so.12 of the mpich wheel on the loader path."""
    try:
        from importlib import metadata

        for f in metadata.files("mpich") or []:
            if str(f).endswith("libmpi.so.12"):
                ctypes.CDLL(str(f.locate()), mode=ctypes.RTLD_GLOBAL)
                return
    except Exception:
        pass


def run(deck_dir=".", screen=False):
    deck_dir = os.path.abspath(deck_dir)
    os.chdir(deck_dir)
    sys.path.insert(0, deck_dir)
    _preload_mpi()
    from lammps import lammps

    import bondcheck

    with open("bondcheck.json") as fh:
        cfg = json.load(fh)
    args = ["-log", "log.run_exact", "-nocite"] + ([] if screen else ["-screen", "none"])
    lmp = lammps(cmdargs=args)
    every = int(cfg["check_every"])
    checker = None
    last = None
    with open("in.lmpdem") as fh:
        lines = [ln.strip() for ln in fh]
    for line in lines:
        if not line.startswith("run "):
            if line:
                lmp.command(line)
            continue
        steps = int(line.split()[1])
        if checker is None and cfg["arrays"]["kn"]:
            checker = bondcheck.BondChecker(lmp, **cfg["arrays"], log_path="breaks.log")
        lmp.command("run 0 post no")
        step = int(lmp.extract_global("ntimestep"))
        end = step + steps
        if checker is not None and step % every == 0 and step != last:
            checker.check()
        last = step
        while step < end:
            target = min(end, (step // every + 1) * every)
            lmp.command(f"run {target - step} pre no post no")
            step = int(lmp.extract_global("ntimestep"))
            if checker is not None and step % every == 0:
                checker.check()
            last = step
    if checker is not None:
        checker.close()
    lmp.close()


if __name__ == "__main__":
    run(os.path.dirname(os.path.abspath(__file__)), screen="-screen" in sys.argv)
