"""One evaluation of a calibration: the standard tests its targets need, run for one set of
micro-parameters at K packing seeds, each an ``lmpdem run`` with its results file (a study's
point, ``studies.sweep``: a set that was run before is read back, so a calibration resumes).

The tests are made from the user's scene: compression is the scene's specimen pushed, tension
the same specimen pulled (a paper preset becomes the paper's dog-bone, ``specimen.preset =
"tension"``, with the paper's tension damping 0.1); splitting and bending are the package's
disc and notched beam (``inputs/splitting_2d.toml`` ...) made of the scene's concrete (its
grading, materials, bond range and 2D conventions).  Each runs at the rate the speed-against-
error study found within the packing scatter (``studies.definitions.RATE``) unless the scene
sets one through ``--set``.  SI units.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from ..studies.definitions import INPUTS, RATE, Point, Study, toml_value as _toml
from .targets import FREE, TARGETS

#: the concrete's keys a disc or a beam takes from the user's scene (sections whole, and these)
CONCRETE_SECTIONS = ("grading", "material", "phases", "aggregate", "cement", "itz", "packing")
CONCRETE_KEYS = {"specimen": ("bond_range", "size_class_ratio", "measure_2d", "layer_depth"),
                 "output": ("depth_2d",), "model": ("damping",)}
#: the paper's tension damping (its tension test could not run with less)
TENSION_DAMPING = 0.1
#: loading to this multiple of the targets' strain (f/E) at least: past the peak, where the
#: stop rule ends the run
STRAIN_REACH = 4.0
#: significant digits of a parameter value: the same search gives the same values, the same
#: results files (resumption)
DIGITS = 6


def rounded(v: float) -> float:
    return float(f"{v:.{DIGITS}g}")


@dataclass
class Evaluation:
    """The targets' values at one parameter set: mean and relative spread (sample standard
    deviation over the seeds / mean; 0 with one seed) per target, and the runs."""

    params: dict
    mean: dict
    spread: dict
    values: dict                       # per target, one value per seed
    files: list = field(default_factory=list)
    wall_s: float = 0.0                # the runs' own wall time, summed
    failed: list = field(default_factory=list)

    def error(self, targets: dict) -> dict:
        """Relative error of each target: value / target - 1."""
        return {k: self.mean[k] / v - 1.0 for k, v in targets.items()}

    def to_json(self) -> dict:
        return {"params": self.params, "mean": self.mean, "spread": self.spread,
                "values": self.values, "files": self.files, "wall_s": self.wall_s}


class Trials:
    """Runs evaluations of ``scene`` (with ``sets``) at ``seeds`` packing seeds into ``outdir``
    (``outdir/points/``) through a sweep executor; remembers every evaluation it made."""

    def __init__(self, scene, targets: dict, seeds: int, outdir, sets=(), executor=None):
        from ..io import scenefile

        self.scene = Path(scene).resolve()
        self.spec = scenefile.load(self.scene, list(sets))
        if not self.spec.is_specimen:
            from ..errors import ParameterError
            raise ParameterError(f"{scene}: calibrate needs a concrete specimen, not a test scene")
        self.targets, self.seeds, self.sets = targets, seeds, tuple(sets)
        self.outdir, self.executor = Path(outdir), executor
        self.tests = sorted({TARGETS[t].test for t in targets}, key=list(RATE_ORDER).index)
        self.history: list[Evaluation] = []

    def points(self, params: dict) -> list[Point]:
        """The runs of one parameter set (one point per test)."""
        values = tuple(f"{FREE[n].key}={rounded(v):.{DIGITS}g}" for n, v in sorted(params.items()))
        out = []
        for t in self.tests:
            scene, sets = self._test(t)
            out.append(Point(t, 0.0, t, str(scene), sets + values))
        return out

    def _test(self, test: str) -> tuple[Path, tuple[str, ...]]:
        """(scene file, overrides) of ``test`` on the user's concrete, before the parameters."""
        spec = self.spec
        given = spec.values
        if test in ("compression", "tension"):
            sets = [*self.sets, f"loading.mode={test}"]
            if given.get("specimen", {}).get("preset"):
                sets.append(f"specimen.preset={test}")
            if test == "tension":
                sets.append(f"model.damping={TENSION_DAMPING:g}")
            sets.append(f"loading.final_strain={_up(self._final_strain(test))!r}")
            return self.scene, (*sets, *self._rate(test))
        dim = spec.dimension()
        template = INPUTS / f"{test}_{dim}d.toml"
        sets = [f"{sec}.{k}={_toml(v)}" for sec in CONCRETE_SECTIONS for k, v in given.get(sec, {}).items()
                if sec != "packing" or k != "seed"]
        sets += [f"{sec}.{k}={_toml(given[sec][k])}" for sec, keys in CONCRETE_KEYS.items()
                 for k in keys if k in given.get(sec, {})]
        return template, tuple(sets)

    def _own_rate(self) -> bool:
        return any(s.startswith("loading.strain_rate=") for s in self.sets)

    def _rate(self, test: str) -> tuple[str, ...]:
        return () if self._own_rate() else (f"loading.strain_rate={RATE[test]:g}",)

    def _final_strain(self, test: str) -> float:
        """The scene's final strain, or further if the targets' peak lies beyond a quarter of it."""
        own = self.spec.loading().strain_limit
        E = self.targets.get("E")
        f = self.targets.get("f_c" if test == "compression" else "f_t")
        return max(own if test == "compression" else 0.0, STRAIN_REACH * f / E) if E and f else own

    def new(self, sets_of_params: list[dict]) -> int:
        """How many of these parameter sets have not been evaluated yet."""
        known = {_key(e.params) for e in self.history}
        return len({_key({k: rounded(v) for k, v in p.items()}) for p in sets_of_params} - known)

    def evaluate(self, sets_of_params: list[dict]) -> list[Evaluation]:
        """Evaluations of several parameter sets, their runs all in one sweep (parallel)."""
        from ..studies import sweep

        rounded_sets = [{k: rounded(v) for k, v in p.items()} for p in sets_of_params]
        known = {_key(e.params): e for e in self.history}
        todo = [p for p in rounded_sets if _key(p) not in known]
        studies = {_key(p): Study("calibration", "", "", "", tuple(self.points(p))) for p in todo}
        tasks = {k: sweep.tasks(s, self.outdir, self.seeds) for k, s in studies.items()}
        every = [t for ts in tasks.values() for t in ts]
        if every:
            sweep.run(every, executor=self.executor)
        for p in todo:
            e = self._read(p, tasks[_key(p)])
            self.history.append(e)
            known[_key(p)] = e
        return [known[_key(p)] for p in rounded_sets]

    def _read(self, params: dict, tasks) -> Evaluation:
        from ..run.summary import summary

        values = {k: [] for k in self.targets}
        files, wall, failed = [], 0.0, []
        by_test = {}
        for t in tasks:
            files.append(str(t.path.relative_to(self.outdir)))
            if t.state() != "complete":
                failed.append(f"{t.path.name}: {t.state()} {t.error()}".strip())
                continue
            d = summary(t.path)
            wall += float(d.get("wall_time_s", 0.0) or 0.0)
            by_test.setdefault(t.point.mode, []).append(d)
        for name in self.targets:
            target = TARGETS[name]
            values[name] = [abs(float(d.get(target.key, math.nan))) for d in by_test.get(target.test, [])]
        mean = {k: float(np.mean(v)) if v else math.nan for k, v in values.items()}
        spread = {k: float(np.std(v, ddof=1) / abs(np.mean(v))) if len(v) > 1 else 0.0
                  for k, v in values.items()}
        return Evaluation(params, mean, spread, values, files, wall, failed)


#: the tests in the order they are run and reported
RATE_ORDER = ("compression", "tension", "splitting", "bending")


def _up(v: float, digits: int = 4) -> float:
    """``v`` rounded up to ``digits`` significant digits (a final strain: never short of it)."""
    m = 10.0 ** (math.floor(math.log10(v)) - digits + 1)
    return float(f"{math.ceil(v / m - 1e-9) * m:.{digits}g}")


def _key(params: dict) -> tuple:
    return tuple(sorted(params.items()))
