"""The search for the micro-parameters that give the targets.

1. One evaluation at the scene's own parameters.
2. The structure step (``targets``): E_c times E_target / E, T and C times the common factor
   the strengths ask for; one evaluation.
3. What is left (the split between T and C that sets f_c/f_t, and any other free parameter) by
   scipy's trust-region least squares (``least_squares``, method 'trf') in the logarithms of the
   parameters, with the residuals log(value / target) / tolerance.  Chosen over a Gaussian-
   process search (scikit-optimize is no longer maintained; a GP spends its first dozen
   evaluations exploring) because the problem is small, smooth and nearly linear in the
   logarithms: a trust region with bounds converges in a few steps.  The Jacobian is not left
   to scipy's finite differences (a run per column per step, at steps the packing's noise
   swamps): the structure's columns are known, T's follows from C's (the strengths are of
   degree one in T and C together), and only the unknown columns are measured, with 30 % steps,
   on the same packings as the point itself (common random numbers: the difference of two runs
   on one packing is smooth even where the runs scatter).
4. It stops when every target is within the tolerance or within the packing spread (the
   sample standard deviation over the seeds), whichever is larger, or when the budget of
   evaluations is spent, or when the trust region cannot improve any more: then the targets
   left are out of reach of the free parameters, and the outcome says which.
"""
from __future__ import annotations

import logging
import math
from dataclasses import dataclass, field

import numpy as np

from ..errors import ParameterError
from .targets import FREE, TARGETS
from .trials import Evaluation, Trials

log = logging.getLogger(__name__)

#: forward step of a measured Jacobian column, in the logarithm of the parameter (30 %)
STEP = math.log(1.3)
#: a change of every target by less than this (in log) is no change: nothing broke otherwise
FLAT = 0.005
#: the search's bounds: this factor either way of the structure step's point, within the
#: parameter's declared range
SPAN = 20.0


class _Stop(Exception):
    """Raised inside the least-squares loop when the search is done."""


@dataclass
class Outcome:
    """Where the search ended: ``best`` (the evaluation closest to the targets), whether every
    target is met, why it stopped, the measured sensitivities at the result (d log target /
    d log parameter: rows ``targets``, columns ``free``) and every evaluation made."""

    targets: dict
    free: tuple
    tolerance: float
    best: Evaluation
    met: bool
    reason: str
    history: list
    jacobian: np.ndarray | None = None
    unreachable: str = ""
    stages: list = field(default_factory=list)   # per evaluation: 'start', 'structure', 'search', ...

    def misfit(self, e: Evaluation) -> dict:
        """|error| / allowed of each target at ``e`` (1 or less: met)."""
        return misfit(e, self.targets, self.tolerance)


def misfit(e: Evaluation, targets: dict, tolerance: float) -> dict:
    err = e.error(targets)
    return {k: abs(err[k]) / max(tolerance, e.spread.get(k, 0.0)) for k in targets}


class Search:
    """The calibration of ``free`` parameters to ``targets`` on ``trials`` (see the module)."""

    def __init__(self, trials: Trials, targets: dict, free: tuple, tolerance: float, budget: int):
        if not 0 < tolerance < 1:
            raise ParameterError(f"--tolerance = {tolerance:g} is outside the allowed range (0, 1)")
        if budget < 2:
            raise ParameterError(f"--budget = {budget} is outside the allowed range [2, inf) evaluations")
        self.trials, self.targets, self.free = trials, targets, free
        self.tolerance, self.budget = tolerance, budget
        self.names = list(targets)
        self.stages: list[str] = []
        self._flat_below = None   # the lowest C/T down to which C was shown to change nothing

    # --- evaluations -------------------------------------------------------------------------
    def _evaluate(self, xs, stage: str) -> list[Evaluation]:
        before = len(self.trials.history)
        params = [dict(self.fixed, **{n: math.exp(v) for n, v in zip(self.free, x)}) for x in xs]
        if before + self.trials.new(params) > self.budget and before >= 2:
            raise _Stop(f"budget spent ({self.budget} evaluations)")
        out = self.trials.evaluate(params)
        self.stages += [stage] * (len(self.trials.history) - before)
        for e in out:
            bad = [k for k in self.names if not math.isfinite(e.mean[k]) or e.mean[k] <= 0]
            if bad:
                why = "; ".join(e.failed) or f"{bad[0]} not measured"
                raise ParameterError(f"calibrate: the runs at {_shown(e.params)} gave no {bad[0]} ({why})")
        for i, e in enumerate(self.trials.history[before:], before + 1):
            got = ", ".join(f"{k} {TARGETS[k].shown(e.mean[k])} ({v:+.1%})" for k, v in e.error(self.targets).items())
            log.info(f"evaluation {i} of at most {self.budget} ({stage}): {_shown(e.params)} -> {got}; "
                     f"misfit {max(misfit(e, self.targets, self.tolerance).values()):.2f} (1 or less: met)")
        return out

    def _x(self, e: Evaluation) -> np.ndarray:
        return np.log([e.params[n] for n in self.free])

    def _residual(self, e: Evaluation) -> np.ndarray:
        return np.array([math.log(e.mean[k] / self.targets[k]) for k in self.names]) / self.tolerance

    def _met(self, e: Evaluation) -> bool:
        return all(v <= 1.0 for v in misfit(e, self.targets, self.tolerance).values())

    def _best(self) -> Evaluation:
        return min(self.trials.history, key=lambda e: max(misfit(e, self.targets, self.tolerance).values()))

    # --- the steps ---------------------------------------------------------------------------
    def run(self, start: dict) -> Outcome:
        """The search from ``start`` (every free parameter's value, SI units)."""
        from scipy.optimize import least_squares

        self.fixed = {k: v for k, v in start.items() if k not in self.free}
        e0, = self._evaluate([np.log([start[n] for n in self.free])], "start")
        reason = ""
        try:
            self._check(e0)
            e1, = self._evaluate([self._structure_step(e0)], "structure")
            self._check(e1)
            x1 = self._x(e1)
            lo, hi = self._bounds(x1)
            fit = least_squares(self._fun, np.clip(x1, lo + 1e-9, hi - 1e-9), jac=self._jac,
                                bounds=(lo, hi), method="trf", x_scale=1.0, xtol=1e-3, ftol=1e-3,
                                gtol=1e-6, max_nfev=10 * self.budget)
            reason = f"the trust region ends at a residual minimum ({fit.message})"
        except _Stop as stop:
            reason = str(stop)
        best = self._best()
        met = self._met(best)
        out = Outcome(self.targets, self.free, self.tolerance, best, met, reason,
                      list(self.trials.history), stages=list(self.stages))
        out.jacobian = self.sensitivity(best)
        out.stages = list(self.stages)
        if not met and not reason.startswith("budget"):
            out.unreachable = self._unreachable(best)
        return out

    def _check(self, e: Evaluation):
        if self._met(e):
            raise _Stop("every target within the tolerance or the packing spread")
        if len(self.trials.history) >= self.budget:
            raise _Stop(f"budget spent ({self.budget} evaluations)")

    def _structure_step(self, e: Evaluation) -> np.ndarray:
        """Log-parameters after the structure step from evaluation ``e``."""
        x = self._x(e).copy()
        col = {n: i for i, n in enumerate(self.free)}
        if "E" in self.targets and "E_c" in col:
            x[col["E_c"]] += math.log(self.targets["E"] / e.mean["E"])
        strengths = [k for k in self.names if TARGETS[k].strength == 1]
        scaled = [n for n in ("T", "C") if n in col]
        if strengths and len(scaled) == 2:
            s = float(np.mean([math.log(self.targets[k] / e.mean[k]) for k in strengths]))
            for n in scaled:
                x[col[n]] += s
        return x

    def _bounds(self, x1: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        from ..model.material import Material
        from ..params import declared
        from ..specimen.builder import SpecimenSpec

        lo, hi = x1 - math.log(SPAN), x1 + math.log(SPAN)
        fields = {f"material.{f.name}": f.metadata for f in declared(Material)}
        fields.update({f"specimen.{f.name}": f.metadata for f in declared(SpecimenSpec)})
        for i, n in enumerate(self.free):
            meta = fields.get(FREE[n].key, {})
            if meta.get("lo") is not None and meta["lo"] > 0:
                lo[i] = max(lo[i], math.log(meta["lo"]))
            if meta.get("hi") is not None:
                hi[i] = min(hi[i], math.log(meta["hi"] * (0.999 if meta.get("hi_open") else 1.0)))
        return lo, hi

    def _fun(self, x) -> np.ndarray:
        e, = self._evaluate([x], "search")
        self._check(e)
        return self._residual(e)

    def _jac(self, x) -> np.ndarray:
        e, = self._evaluate([x], "search")
        J = self.jacobian_at(e, "jacobian")
        for step in self.trials.history[-len(self.free):]:
            self._check(step)   # a measured step may meet the targets, or spend the budget
        return J

    def jacobian_at(self, e: Evaluation, stage: str) -> np.ndarray:
        """d log target / d log parameter at ``e``: the structure's columns, T's from C's, the
        rest measured (all steps in one sweep).  In residual units (per tolerance)."""
        J = np.full((len(self.names), len(self.free)), np.nan)
        for j, n in enumerate(self.free):
            if FREE[n].role == "modulus":
                J[:, j] = [TARGETS[k].modulus for k in self.names]
        measure = [j for j in range(len(self.free)) if np.isnan(J[0, j]) and not self._derived(j)]
        for j, col in zip(measure, self._measured(e, measure, stage)):
            J[:, j] = col
        for j in range(len(self.free)):
            if self._derived(j):
                J[:, j] = [TARGETS[k].strength for k in self.names] - J[:, self.free.index("C")]
        return J / self.tolerance

    def _measured(self, e: Evaluation, columns: list[int], stage: str) -> list[np.ndarray]:
        """Measured columns d log target / d log parameter at ``e``: steps of ``STEP``, up, but
        for C the way f_c/f_t must go (``_c_direction``), and down further (x 1/2, 1/4) while
        nothing changes: above some C/T no bond breaks in shear, and only a step far enough down
        shows where C starts to matter."""
        x, y = self._x(e), np.log([e.mean[k] for k in self.names])
        steps = {j: STEP * (self._c_direction(e) if self.free[j] == "C" else 1) for j in columns}
        out = {}
        j = self.free.index("C") if "C" in self.free else -1
        if j in steps and steps[j] < 0 and self._flat_below is not None and \
                self._ratio(e.params) / 1.3 >= self._flat_below:
            out[j] = np.zeros(len(self.names))   # within C/T already shown to change nothing
            del steps[j]
        while steps:
            points = self._evaluate([x + h * np.eye(len(x))[j] for j, h in steps.items()], stage)
            again = {}
            for (j, h), ej in zip(steps.items(), points):
                col = (np.log([ej.mean[k] for k in self.names]) - y) / h
                flat = np.all(np.abs(col * h) < FLAT)
                if flat and self.free[j] == "C" and h < 0:
                    ratio = self._ratio(ej.params)
                    self._flat_below = ratio if self._flat_below is None else min(self._flat_below, ratio)
                    if h > -math.log(4) + 1e-9:
                        again[j] = -math.log(2) if h > -math.log(2) + 1e-9 else -math.log(4)
                out[j] = col
            steps = again
        return [out[j] for j in columns]

    def _c_direction(self, e: Evaluation) -> int:
        """+1 where f_c/f_t must rise (more C can only keep bonds from breaking in shear: it
        raises f_c or, once none does, changes nothing), else -1 (less C lets bonds break in
        shear, from some C/T on)."""
        if "f_c" in self.targets and "f_t" in self.targets:
            want = math.log(self.targets["f_c"] / self.targets["f_t"])
            return 1 if want > math.log(e.mean["f_c"] / e.mean["f_t"]) else -1
        return -1

    @staticmethod
    def _ratio(params: dict) -> float:
        return params["C"] / params["T"] if "T" in params and "C" in params else params.get("C", 0.0)

    def _derived(self, j: int) -> bool:
        """T's column follows from C's when both are free."""
        return self.free[j] == "T" and "C" in self.free

    def sensitivity(self, best: Evaluation) -> np.ndarray | None:
        """d log target / d log parameter at the result, from the runs made (none is made for
        it): the structure's columns (E_c's; T's from C's), the others a least-squares fit of
        the changes of log value over the evaluations within a factor ``SPAN`` of the result;
        None where those do not span a free direction the structure leaves open."""
        J = np.full((len(self.names), len(self.free)), np.nan)
        for j, n in enumerate(self.free):
            if FREE[n].role == "modulus":
                J[:, j] = [TARGETS[k].modulus for k in self.names]
        x0, y0 = self._x(best), np.log([best.mean[k] for k in self.names])
        near = [e for e in self.trials.history if e is not best
                and np.all(np.abs(self._x(e) - x0) <= math.log(SPAN))]
        if not near:
            return None
        dx = np.array([self._x(e) - x0 for e in near])
        dy = np.array([np.log([e.mean[k] for k in self.names]) - y0 for e in near])
        degree = np.array([TARGETS[k].strength for k in self.names])
        open_ = [j for j in range(len(self.free)) if np.isnan(J[0, j]) and not self._derived(j)]
        rhs = dy - dx[:, [j for j in range(len(self.free)) if not np.isnan(J[0, j])]] @ \
            J[:, [j for j in range(len(self.free)) if not np.isnan(J[0, j])]].T
        cols = dx[:, open_].copy()
        if "T" in self.free and "C" in self.free:   # T's column is degree - C's
            t, c = self.free.index("T"), open_.index(self.free.index("C"))
            rhs -= np.outer(dx[:, t], degree)
            cols[:, c] -= dx[:, t]
        if np.linalg.matrix_rank(cols, tol=0.05 * STEP) < len(open_):
            return None
        fit, *_ = np.linalg.lstsq(cols, rhs, rcond=None)
        for row, j in zip(fit, open_):
            J[:, j] = row
        for j in range(len(self.free)):
            if self._derived(j):
                J[:, j] = degree - J[:, self.free.index("C")]
        return J

    def _unreachable(self, best: Evaluation) -> str:
        """One line naming what the free parameters cannot reach: a target (or the ratio of two
        strengths, which T and C scale together) that lies outside every value the runs gave
        ('' if none: the search stalled in the packings' noise, and more seeds or budget may do)."""
        left = [k for k, v in misfit(best, self.targets, self.tolerance).items() if v > 1.0]
        hist = self.trials.history
        strengths = [k for k in self.names if TARGETS[k].strength == 1]
        if len(strengths) >= 2 and any(k in left for k in strengths):
            a, b = strengths[:2]
            ratios = [e.mean[a] / e.mean[b] for e in hist]
            want = self.targets[a] / self.targets[b]
            if not min(ratios) <= want <= max(ratios):
                return (f"{a}/{b} = {want:.3g} is out of reach with free {', '.join(self.free)}: the "
                        f"{len(hist)} evaluations gave {a}/{b} from {min(ratios):.3g} to {max(ratios):.3g}")
        parts = []
        for k in left:
            vals = [e.mean[k] for e in hist]
            t = TARGETS[k]
            if not min(vals) <= self.targets[k] <= max(vals):
                parts.append(f"{k} = {t.shown(self.targets[k])} (the {len(hist)} evaluations gave "
                             f"{t.shown(min(vals))} to {t.shown(max(vals))})")
        return f"out of reach with free {', '.join(self.free)}: " + "; ".join(parts) if parts else ""


def _shown(params: dict) -> str:
    return ", ".join(f"{n} = {v:.4g}" for n, v in params.items())
