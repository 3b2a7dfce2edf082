"""Verification suite: two-sphere cases with closed-form answers, shipped as a feature.

``lmpdem verify`` runs them; the pytest suite runs the same cases.  Each case compares one
simulated number with its closed form and states the tolerance and why.
"""
from __future__ import annotations

import json
import multiprocessing as mp
from dataclasses import asdict, dataclass, field


@dataclass
class CaseResult:
    name: str
    quantity: str
    simulated: float
    analytic: float
    rel_error: float
    tolerance: float
    passed: bool
    bond_law: str
    why: str = ""
    details: dict = field(default_factory=dict)

    def row(self) -> str:
        mark = "PASS" if self.passed else "FAIL"
        return (f"{self.name:<30} {self.simulated:>14.7g} {self.analytic:>14.7g} "
                f"{self.rel_error:>10.2e} {self.tolerance:>9.1e}  {mark}")


HEADER = f"{'case':<30} {'simulated':>14} {'analytic':>14} {'rel_error':>10} {'tolerance':>9}  result"


def case_names() -> list[str]:
    from .two_spheres import CASES

    return list(CASES)


def run_case(name: str, bond_law: str = "plugin") -> CaseResult:
    from .two_spheres import CASES

    if name not in CASES:
        from ..errors import ParameterError

        raise ParameterError(f"unknown verification case {name!r}; known: {', '.join(CASES)}")
    return CASES[name](bond_law)


def _worker(args):
    return asdict(run_case(*args))


def iter_cases(names=None, bond_law: str = "plugin", isolate: bool = True):
    """The cases' results, each as soon as it is known (an iterator); with ``isolate`` each case
    runs in a fresh process (one LAMMPS instance per process).  Unknown names fail at once."""
    names = list(names or case_names())
    for n in names:
        if n not in case_names():
            run_case(n, bond_law)
    return (run_case(n, bond_law) for n in names) if not isolate else _isolated(names, bond_law)


def _isolated(names, bond_law):
    ctx = mp.get_context("spawn")
    with ctx.Pool(1, maxtasksperchild=1) as pool:
        for d in pool.imap(_worker, [(n, bond_law) for n in names]):
            yield CaseResult(**d)


def run_cases(names=None, bond_law: str = "plugin", isolate: bool = True) -> list[CaseResult]:
    """Run cases (``iter_cases``); the results in case order."""
    return list(iter_cases(names, bond_law, isolate))


def verdict(results: list[CaseResult]) -> str:
    n_fail = sum(not r.passed for r in results)
    return f"{len(results) - n_fail}/{len(results)} cases passed"


def report(results: list[CaseResult], as_json: bool = False) -> str:
    if as_json:
        return json.dumps([asdict(r) for r in results], indent=2)
    return "\n".join([HEADER] + [r.row() for r in results] + [verdict(results)])
