"""A benchmark's own runs as the package's study tasks (``lmpdem.studies.sweep``): each one a
scene file of inputs/ with ``--set`` overrides into a results file named for the run
(out/PART/NAME.h5: the names the results files cite).  The sweep runs the ones not complete,
one ``lmpdem run`` process each (resumed from its checkpoint where it left one), in the
benchmark's environment (``bench_env``)."""
from __future__ import annotations

import logging
import os
from pathlib import Path

from lmpdem.studies import Point, Task, sweep

from .bench_env import ROOT, SETTINGS
from .provenance import record_beside


def task(path: Path, scene: str, sets=(), mode: str = "", ranks: int = 1) -> Task:
    """The run of ``scene`` (a file name of inputs/) with ``sets`` into ``path`` on ``ranks`` MPI
    ranks; ``mode`` (compression, tension) names it in the sweep's log."""
    seed = next((int(s.split("=", 1)[1]) for s in sets if s.startswith("packing.seed=")), 1)
    return Task(Point(mode, 0.0, path.stem, scene, tuple(sets)), seed, path, (*sets, *sweep.FIXED), ranks)


def command(t: Task) -> str:
    """The command that reproduces ``t``, from the repository root."""
    return t.command(ROOT)


def run(todo, jobs: int = 1, record: bool = False) -> dict[Task, str]:
    """Run the tasks of ``todo`` that are not complete on ``jobs`` cores, with ``record`` after
    writing each one's provenance beside its results file (``provenance.recorded_beside``);
    each task's state, and a line for each that did not complete."""
    os.environ.update(SETTINGS)
    logging.basicConfig(level=logging.INFO, format="%(message)s")
    if record:
        for t in todo:
            if t.state() != "complete":
                record_beside(t.path)
    states = sweep.run(list(todo), jobs)
    for t, state in states.items():
        if state != "complete":
            print(f"{t.path.relative_to(ROOT)}: {state} {t.error()}".rstrip(), flush=True)
    return states
