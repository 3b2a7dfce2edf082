"""Running a study: one ``lmpdem run`` process per point and packing seed (one LAMMPS instance
per process), run by an executor (``executors``: processes on this machine, or the workers of a
Dask cluster); a point whose results file is complete is not run again, so an interrupted sweep
resumes where it stopped, under either executor.

Results files live in ``OUT/points/``, named by the scene file, a hash of every scene value the
point runs with (given or default, the seed excepted) and the seed: two studies that share a
point (the paper's V_I = 90 % specimen is a point of most of them) share its file, and a point
whose settings changed gets a new file.  An incomplete file is continued from its checkpoint
(``lmpdem run OUT.h5 --resume``) where it has one, else run again (``--overwrite``).
"""
from __future__ import annotations

import hashlib
import json
import logging
import sys
from dataclasses import dataclass
from pathlib import Path

from ..errors import LmpdemError
from ..run.signals import handle_sigterm, restore_sigterm
from .definitions import Point, Study
from .executors import Local, Progress

log = logging.getLogger(__name__)
#: settings every point runs with (no progress bar in a log file)
FIXED = ("output.progress=false",)


@dataclass(frozen=True)
class Task:
    """A point of a study at one packing seed, and its results file."""

    point: Point
    seed: int
    path: Path
    sets: tuple[str, ...]    # every override of the run, seed included
    ranks: int = 1           # MPI ranks (under mpiexec from 2 on), a core each

    def args(self) -> list[str]:
        """``lmpdem run`` arguments of a fresh run."""
        out = ["run", str(self.point.scene_path), "-o", str(self.path)]
        for s in self.sets:
            out += ["--set", s]
        return out

    def argv(self, resume: bool = False) -> list[str]:
        """The process of this run: afresh (replacing its results file) or resumed from its
        checkpoint; from 2 ranks on under the venv's mpiexec."""
        from ..engine.runtime import mpiexec_executable

        args = ["run", str(self.path), "--resume"] if resume else self.args() + ["--overwrite"]
        mpi = self._mpi(str(mpiexec_executable())) if self.ranks > 1 else []
        return [*mpi, sys.executable, "-m", "lmpdem.cli", *args]

    def command(self, root: Path | None = None) -> str:
        """The shell command that reproduces this run (paths relative to ``root``)."""
        text = " ".join([*self._mpi("mpiexec"), "lmpdem", *(f"'{a}'" if " " in a else a for a in self.args())])
        return text.replace(f"{root}/", "") if root else text

    def _mpi(self, mpiexec: str) -> list[str]:
        return [mpiexec, "-n", str(self.ranks)] if self.ranks > 1 else []

    def error(self) -> str:
        """The last error line of this run's log ('' if none)."""
        log = self.path.with_suffix(".log")
        lines = log.read_text().splitlines() if log.is_file() else []
        return next((ln for ln in reversed(lines) if ln.startswith("lmpdem: ") and "error" in ln), "")

    def state(self) -> str:
        """'complete', 'resumable' (incomplete, with a checkpoint), 'incomplete' or 'missing'."""
        from ..run.reader import checkpoint_of, read

        if not self.path.is_file():
            return "missing"
        try:
            if read(self.path).attrs.get("complete"):
                return "complete"
            return "resumable" if checkpoint_of(self.path) else "incomplete"
        except (LmpdemError, OSError, KeyError):   # a file cut short by a kill: run it again
            return "incomplete"


def point_hash(point: Point, extra=()) -> str:
    """Hash of every scene value of ``point`` (with ``extra`` overrides), the seed excepted;
    loading the scene also checks every key and value before anything runs."""
    from ..io import scenefile

    full = scenefile.load(point.scene_path, [*point.sets, *extra, *FIXED]).full()
    full["packing"].pop("seed")
    return hashlib.sha256(json.dumps(full, sort_keys=True).encode()).hexdigest()[:10]


def tasks(study: Study, outdir, seeds: int = 1, extra=()) -> list[Task]:
    """Every run of ``study`` at seeds 1..``seeds`` (seed-major: all points of seed 1 first),
    with ``extra`` overrides after each point's own."""
    folder = Path(outdir) / "points"
    hashes = [point_hash(p, extra) for p in study.points]
    return [Task(p, seed, folder / f"{p.scene_path.stem}-{h}-s{seed}.h5",
                 (*p.sets, *extra, *FIXED, f"packing.seed={seed}"))
            for seed in range(1, seeds + 1) for p, h in zip(study.points, hashes)]


def done_seeds(task: Task) -> list[Task]:
    """The complete runs of ``task``'s point at any seed (what a report can use)."""
    stem = task.path.name.rsplit("-s", 1)[0]
    found = []
    for f in sorted(task.path.parent.glob(f"{stem}-s*.h5")):
        seed = f.stem.rsplit("-s", 1)[1]
        if seed.isdigit():
            t = Task(task.point, int(seed), f, task.sets[:-1] + (f"packing.seed={seed}",))
            if t.state() == "complete":
                found.append(t)
    return sorted(found, key=lambda t: t.seed)


def run(todo: list[Task], jobs: int | None = None, executor=None) -> dict[Task, str]:
    """Run the tasks that are not complete, in order, with ``executor`` (default
    ``executors.Local(jobs)``: ``jobs`` cores of this machine, default every core); returns each
    task's state afterwards.  Ctrl-C or SIGTERM stops every running point (each marks its file
    interrupted) and is raised again."""
    executor = executor or Local(jobs)
    pending = [t for t in todo if t.state() != "complete"]
    head = f"{len(todo) - len(pending)} of {len(todo)} runs complete already; {len(pending)} to run"
    if not pending:
        log.info(head)
        return {t: t.state() for t in todo}
    old = handle_sigterm()   # SIGTERM raises Interrupted here: the executor stops the points
    try:
        with executor:       # a scheduler that is not there: said before anything is written
            for t in pending:
                t.path.parent.mkdir(parents=True, exist_ok=True)
            log.info(f"{head}, {executor.describe()}")
            progress = Progress(pending, executor.cores())
            try:
                executor.run(pending, progress)
            finally:
                progress.close()
    finally:
        restore_sigterm(old)
    return {t: t.state() for t in todo}
