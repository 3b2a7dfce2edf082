"""Calibration of the micro-parameters to a concrete's measured properties (``lmpdem
calibrate``): the targets and free parameters (``targets``), the standard tests of one
parameter set at K packing seeds (``trials``), the search (``search``) and what it writes
(``report``: the calibrated scene file, a report, the path of the search, the sensitivities).
Every run is an ``lmpdem run`` with its results file in ``OUT/points/`` (a study's point), so
an interrupted calibration resumes, on any sweep executor.  SI units.
"""
from __future__ import annotations

import time
from pathlib import Path

from .search import Outcome, Search
from .targets import FREE, TARGETS, parse_free, parse_targets
from .trials import Trials


def calibrate(scene, targets: dict, outdir, free=None, seeds: int = 1, tolerance: float = 0.05,
              budget: int = 20, sets=(), executor=None) -> tuple[Outcome, list[Path]]:
    """Calibrate ``free`` parameters of ``scene`` (default: E_c, T, C as the targets need) to
    ``targets`` ({name: value}, SI: E, nu, f_c, f_t, f_sp, G_F), each evaluation the mean over
    ``seeds`` packings, within ``tolerance`` (relative) or the packing spread, in at most
    ``budget`` evaluations; writes the report into ``outdir``; returns the outcome and the
    report's files.  ``sets``: ``section.key=value`` overrides of every run."""
    from ..errors import ParameterError
    from . import report

    if seeds < 1:
        raise ParameterError(f"--seeds = {seeds} is outside the allowed range [1, inf)")
    free = tuple(free) if free else parse_free(None, targets)
    parse_free(",".join(free), targets)   # the same checks as on the command line
    t0 = time.perf_counter()
    trials = Trials(scene, targets, seeds, outdir, sets, executor)
    full = trials.spec.full()
    start = {n: float(full[FREE[n].key.split(".")[0]][FREE[n].key.split(".")[1]]) for n in free}
    outcome = Search(trials, targets, free, tolerance, budget).run(start)
    files = report.write(outcome, trials, outdir, time.perf_counter() - t0)
    return outcome, files


__all__ = ["FREE", "TARGETS", "Outcome", "calibrate", "parse_free", "parse_targets"]
