"""The paper's parametric studies (``lmpdem study``): named sweeps of scene files (``definitions``),
run point by point in parallel processes with resume (``sweep``), on this machine or a Dask
cluster's workers (``executors``), compared in a table and a
figure (``report``, ``figures``, ``metrics``).  This layer sits above ``io``: it composes scene
files and runs them through ``lmpdem run``.
"""
from __future__ import annotations

from pathlib import Path

from .definitions import STUDIES, Point, Study, custom, study
from .sweep import Task, tasks


def run_study(name: str, outdir, quick: bool = False, seeds: int = 1, jobs: int | None = None,
              sets=(), values=(), vary: str | None = None, executor=None) -> tuple[dict, list[Path]]:
    """Run a named study (or, with ``vary``, a sweep of scene file ``name``) with ``executor``
    (default ``executors.Local(jobs)``), then write its report into ``outdir``; returns each
    run's state and the report's files (how the runs go: logger "lmpdem.studies", INFO)."""
    from . import report, sweep

    s = custom(name, vary, sets) if vary else study(name, quick).only(values)
    extra = () if vary else tuple(sets)
    todo = tasks(s, outdir, seeds, extra)
    states = sweep.run(todo, jobs, executor)
    label = s.name + ("-quick" if quick else "")
    return states, report.write(s, todo[: len(s.points)], outdir, label)


__all__ = ["STUDIES", "Point", "Study", "Task", "custom", "run_study", "study", "tasks"]
