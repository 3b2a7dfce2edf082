"""The protocol of a test: its loading program, the stages and the rules that steer or end them.

``Monotonic`` is the paper's: the bottom plate held axially, the top plate driven at
``loading.strain_rate`` up to the final strain, in one stage; with ``loading.adaptive_rate``
the top plate starts fast and follows the specimen's kinetic energy (``reporters.AdaptiveRate``),
the run ending at the final strain (``reporters.StopAtStrain``); with ``loading.stop_fraction``
it ends once the stress has fallen below that fraction of its peak (``reporters.StopBelowPeak``).

``Cyclic`` (``loading.cycle_strains`` or ``loading.cycle_stresses``) loads the top plate to each
target in turn and unloads it, at the same speed the other way, to ``loading.unload_strain`` or
``loading.unload_stress`` (zero stress by default: the plastic strain), ``loading.cycle_repeats``
loops to each target.  Each branch is a stage that ends at the first output where its target is
reached: LAMMPS' ``fix halt`` on the target (``EndAt``, ``reporters.StageEnd``), so a branch
ends on an output row and a deck run by ``lmp`` turns at the same steps.  Where an unloading
ends is not known in advance (the plastic strain), so a stage's step count is only its bound:
the strain the plate can travel to its target, plus two outputs.  The plates' operations are
those of the first stage throughout; a branch sets the top plate's speed (``PlateSpeed``), so
cyclic loading needs an apparatus whose plate follows a speed (``Apparatus.adaptive``).

The apparatus (``lmpdem.apparatus``) turns the plate speeds into operations and fixes.  SI units.
"""
from __future__ import annotations

import json
from dataclasses import dataclass

from ..apparatus import APPARATUS, ROLES
from ..engine import ids
from ..engine.operations import Operation, Stage
from ..errors import ParameterError
from .loading import Gauge, UniaxialLoading, plate_velocity
from .reporters import AdaptiveRate, StageEnd, StopAtStrain, StopBelowPeak, halt

MAX_RUN_STEPS = 2**31 - 1   # LAMMPS keeps output intervals in an int
ADAPTIVE_EVERY = 100        # steps between two decisions of the adaptive loading
ROWS_TO_TARGET = 100        # default outputs of a cyclic run up to its smallest strain target
# the confining stage's bound: the steps of this strain at the loading rate (a pressure strain
# sigma_3 / E of 1e-4 at the servo's cap of 10x the rate takes a hundredth of it; settling at 1 /s
# took 6 000 steps of the 10 000 this gives, on the small 2D prism)
PRESSURE_TRAVEL = 1e-3


def protocol(loading: UniaxialLoading, gauge: Gauge, apparatus=None) -> "Monotonic | Cyclic | Confined":
    """The protocol ``loading`` asks for: ``Cyclic`` where it has cycle targets, ``Confined`` on
    an apparatus that holds a confining pressure (``Apparatus.confining``)."""
    if apparatus is not None and apparatus.confining and not loading.cyclic:
        return Confined(loading, gauge, apparatus)
    return (Cyclic if loading.cyclic else Monotonic)(loading, gauge)


def check_apparatus(loading: UniaxialLoading, apparatus) -> None:
    """Refuse an apparatus that cannot load ``loading`` (before anything is packed)."""
    apparatus.check(loading.mode, loading.adaptive_rate is not None)
    if loading.cyclic and not apparatus.adaptive:
        able = [repr(n) for n, cls in APPARATUS.items() if cls.adaptive]
        key = "cycle_strains" if loading.cycle_strains else "cycle_stresses"
        raise ParameterError(f"loading.{key}: cyclic loading turns the top plate by setting its speed, which "
                             f"plates.model = {apparatus.name!r} cannot follow; use plates.model = {' or '.join(able)}")


def run_steps(strain: float, rate: float, dt: float) -> int:
    """Steps of ``dt`` [s] to travel ``strain`` at ``rate`` [1/s] (at least one)."""
    steps = max(int(round(strain / (rate * dt))), 1)
    if steps > MAX_RUN_STEPS:
        raise ParameterError(
            f"the loading needs {steps:.3g} time steps of {dt:.3g} s, more than LAMMPS runs "
            f"in one command ({MAX_RUN_STEPS}): raise loading.strain_rate or model.density_scaling, "
            "lower loading.final_strain, or check material.E_c and material.density")
    return steps


class _Protocol:
    name = ""
    finished = ""   # the stop reason of a run that went through its whole program
    in_yade = False   # the YADE script runs this program

    def __init__(self, loading: UniaxialLoading, gauge: Gauge):
        self.loading = loading
        self.gauge = gauge

    @property
    def velocity(self) -> float:
        """The top plate's loading speed [m/s] at the strain rate (the slowest, if adaptive)."""
        return plate_velocity(self.loading, self.gauge)

    def check(self, apparatus) -> None:
        """Refuse an apparatus that cannot load this program (before anything is packed)."""
        check_apparatus(self.loading, apparatus)

    def attrs(self) -> dict:
        """What the results file records of the program."""
        return {"protocol": self.name}

    def yade(self) -> None:
        """Refuse a program the YADE script (``io.yade_script``: one monotonic stage) cannot run."""
        if not self.in_yade:
            raise ParameterError(f"export-yade writes a monotonic test; a {self.name} program "
                                 "(loading.cycle_strains / cycle_stresses) has no YADE script yet")


class Monotonic(_Protocol):
    """Monotonic uniaxial loading (``loading``) of the gauge ``gauge`` (see the module docstring)."""

    name = "monotonic"
    finished = "final strain"
    in_yade = True

    @property
    def adaptive(self) -> bool:
        return self.loading.adaptive_rate is not None

    def describe(self) -> str:
        lo = self.loading
        stop = f", stop below {lo.stop_fraction:g} x peak" if lo.stop_fraction > 0 else ""
        return f"{lo.mode} at {lo.strain_rate:g} /s to {lo.strain_limit * 100:.3g} %{stop}"

    def steps(self, dt: float) -> int:
        """The planned steps of time step ``dt`` [s] (adaptive: at the slowest rate)."""
        return run_steps(self.loading.strain_limit, self.loading.strain_rate, dt)

    def travel(self, expected_end: float) -> tuple[float, str]:
        """The strain the top plate is expected to travel [-] and why (``lmpdem plan``): with a
        stop rule to ``expected_end`` (where the rule is expected to end the run, a magnitude)
        if that comes first, else to the final strain."""
        lo = self.loading
        if lo.stop_fraction > 0 and expected_end < lo.strain_limit:
            return expected_end, f"the stop rule's expected end {expected_end:.3g}"
        return lo.strain_limit, "the final strain"

    def longest_every(self, dt: float) -> int:
        """The longest output interval [steps] that resolves the program: any."""
        return MAX_RUN_STEPS

    def stages(self, apparatus, dimension: int, dt: float, damping: float = 0.0, every: int = 1) -> list[Stage]:
        """One stage until the final strain; ``damping``: the model's Cundall damping (of the
        free components of driven grains); ``every``: the output interval (unused here)."""
        fast = plate_velocity(self.loading, self.gauge, self.loading.adaptive_rate) if self.adaptive else None
        ops = apparatus.operations(self.velocity, self.gauge.axis, dimension, damping, fast)
        return [Stage(self.steps(dt), ops, name=self.loading.mode)]

    def steering(self, every: int) -> list:
        """The reporters that steer the plate and end an adaptive run (outputs every ``every``)."""
        lo = self.loading
        if not self.adaptive:
            return []
        speeds = [plate_velocity(lo, self.gauge, r) for r in (lo.adaptive_rate, lo.strain_rate)]
        return [AdaptiveRate(min(every, ADAPTIVE_EVERY), lo.adaptive_target, *speeds),
                StopAtStrain(every, lo.strain_limit, self.gauge.length)]

    def stop(self, every: int) -> StopBelowPeak | None:
        """The stop rule past the peak (None: the run goes to the final strain)."""
        fraction = self.loading.stop_fraction
        return StopBelowPeak(every, fraction, self.gauge.area) if fraction > 0 else None


class _Replaced(Operation):
    """An operation whose fix the next stage's of the same name replaces (LAMMPS redefines a
    fix of an existing id in place): never released, so no stage removes it, and a run resumed
    in any stage re-creates the plates' operations of its first stage and this stage's own."""

    def release(self, fix_id):
        return []


@dataclass(frozen=True)
class EndAt(_Replaced):
    """The end of a stage: ``fix halt`` every ``every`` steps once ``condition`` (a LAMMPS
    formula) holds and the gate of ``reporters.StageEnd`` is open.  An operation of its stage,
    so the deck's program carries it; ``reporters.StageEnd`` ends the API run's stage on the
    same variable (``ids.CYCLE_END``)."""

    condition: str = "0"
    every: int = 1

    def commands(self, fix_id, step0):
        return [f"variable {ids.CYCLE_END} equal ({self.condition})*v_{ids.CYCLE_GATE}",
                halt(fix_id, self.every, ids.CYCLE_END)]


@dataclass(frozen=True)
class PlateSpeed(_Replaced):
    """The top plate's speed [m/s] during a stage, for an apparatus that drives it at the speed
    of fix lmpdem/adaptive (``ids.ADAPT``; ``Apparatus.adaptive``): that fix with fast = slow,
    whose indicator (the strain) never passes its target, so the speed stays.  Only this fix
    changes between branches; the plates' operations, and the damping tallies of their grains
    (which a fix created again would start from zero), go on."""

    speed: float = 0.0
    every: int = 1

    def commands(self, fix_id, step0):
        v = repr(self.speed)
        return [f"fix {fix_id} all lmpdem/adaptive {self.every} v_{ids.STRAIN_NOW} 1e300 {v} {v} tallies no"]


@dataclass(frozen=True)
class Branch:
    """One branch of a cyclic program: loading (or unloading) until ``quantity`` ("strain" or
    "stress") reaches the magnitude ``target`` in the loading direction; ``travel``: the most
    strain it can take to get there."""

    loading: bool
    quantity: str
    target: float
    travel: float


class Cyclic(_Protocol):
    """Cyclic uniaxial loading (``loading``) of the gauge ``gauge`` (see the module docstring)."""

    name = "cyclic"
    finished = "last cycle"

    def targets(self) -> list[float]:
        lo = self.loading
        return [t for t in (lo.cycle_strains or lo.cycle_stresses) for _ in range(lo.cycle_repeats)]

    def branches(self) -> list[Branch]:
        """Loading and unloading branches in turn, one pair per target."""
        lo = self.loading
        up = "strain" if lo.cycle_strains else "stress"
        down = ("strain", lo.unload_strain) if lo.unload_strain is not None else ("stress", lo.unload_stress)
        low = lo.unload_strain or 0.0   # the smallest strain an unloading ends at (zero stress: at least 0)
        out, start = [], 0.0
        for t in self.targets():
            top = t if lo.cycle_strains else lo.strain_limit   # a stress target not reached: the final strain
            out += [Branch(True, up, t, top - start), Branch(False, *down, top - low)]
            start = low
        return out

    def condition(self, branch: Branch) -> str:
        """The LAMMPS formula true once ``branch`` reached its target."""
        sign = self.loading.sign
        var = ids.STRAIN_NOW if branch.quantity == "strain" else ids.STRESS_NOW
        rule = f"{sign}*v_{var}{'>=' if branch.loading else '<='}{branch.target!r}"
        if branch.loading and branch.quantity == "stress":
            rule = f"({rule})||({sign}*v_{ids.STRAIN_NOW}>={self.loading.strain_limit!r})"
        return rule

    def describe(self) -> str:
        lo = self.loading
        unit, scale = ("%", 100) if lo.cycle_strains else ("MPa", 1e-6)
        down = (f"{lo.unload_strain * 100:.3g} %" if lo.unload_strain is not None
                else f"{lo.unload_stress / 1e6:.3g} MPa")
        return (f"cyclic {lo.mode} at {lo.strain_rate:g} /s: {len(self.targets())} loops to "
                f"{', '.join(f'{t * scale:.3g}' for t in self.targets())} {unit}, unloading to {down}")

    def steps(self, dt: float) -> int:
        """The planned steps of time step ``dt`` [s]: each branch's whole travel."""
        return sum(run_steps(b.travel, self.loading.strain_rate, dt) for b in self.branches())

    def travel(self, expected_end: float) -> tuple[float, str]:
        """The strain the top plate travels over the program (``lmpdem plan``): the sum of its
        branches' travels, a bound, as an unloading to zero stress is counted back to the
        strain it started from and the loading after it from there (the plastic strain is not
        known in advance); ``expected_end``: unused (no stop rule)."""
        return (sum(b.travel for b in self.branches()),
                f"the {len(self.branches())} branches of the cyclic program, each its whole travel")

    def longest_every(self, dt: float) -> int:
        """The longest output interval [steps] that resolves the program: ROWS_TO_TARGET outputs
        up to the smallest strain target (a branch overshoots its target by less than one)."""
        lo = self.loading
        if not lo.cycle_strains:
            return MAX_RUN_STEPS
        return max(1, run_steps(min(lo.cycle_strains), lo.strain_rate, dt) // ROWS_TO_TARGET)

    def stages(self, apparatus, dimension: int, dt: float, damping: float = 0.0, every: int = 1) -> list[Stage]:
        """A stage per branch, ended by its ``EndAt`` checked every ``every`` steps (the outputs);
        ``damping``: the model's Cundall damping (of the free components of driven grains)."""
        # the plates' operations of the first stage go on to the end, at PlateSpeed's speed
        plates = apparatus.operations(self.velocity, self.gauge.axis, dimension, damping, self.velocity)
        stages = []
        for k, b in enumerate(self.branches()):
            ops = {ids.ADAPT: PlateSpeed(ROLES[0], self.velocity if b.loading else -self.velocity, every),
                   ids.CYCLE_HALT: EndAt(ROLES[0], self.condition(b), every)}
            steps = run_steps(b.travel, self.loading.strain_rate, dt) + 2 * every
            stages.append(Stage(steps, {**(plates if k == 0 else {}), **ops},
                                name=f"{'loading' if b.loading else 'unloading'} {k // 2 + 1}"))
        return stages

    def steering(self, every: int) -> list:
        """The reporter that ends each branch where its target is reached."""
        return [StageEnd(every)]

    def stop(self, every: int) -> None:
        """No stop rule: the program ends after its last unloading."""
        return None

    def attrs(self) -> dict:
        lo = self.loading
        keys = ("cycle_strains", "cycle_stresses", "cycle_repeats", "unload_strain", "unload_stress")
        return {**super().attrs(), "cycles": json.dumps({k: getattr(lo, k) for k in keys})}


class Confined(Monotonic):
    """Confined compression (``apparatus.confined``): the confining pressure sigma_3 first, on
    every face (the apparatus' ``pressure`` operations), in a stage that ends at the first output
    where every servo platen has settled (``EndAt`` on the apparatus' ``settled`` rule; at most
    the steps of PRESSURE_TRAVEL at the loading rate), then ``Monotonic``'s drive with the lateral platens
    holding sigma_3.  Without confinement (0) only the drive."""

    name = "confined"
    in_yade = False

    def __init__(self, loading: UniaxialLoading, gauge: Gauge, apparatus):
        super().__init__(loading, gauge)
        self.confinement = apparatus.confinement

    def describe(self) -> str:
        return f"confined at {self.confinement / 1e6:.4g} MPa, then {super().describe()}"

    def stages(self, apparatus, dimension: int, dt: float, damping: float = 0.0, every: int = 1) -> list[Stage]:
        drive = super().stages(apparatus, dimension, dt, damping, every)
        if not self.confinement:
            return drive
        v = self.velocity
        bound = max(run_steps(PRESSURE_TRAVEL, self.loading.strain_rate, dt), 2 * every)
        pressure = Stage(bound, {**apparatus.pressure(v), ids.CYCLE_HALT: EndAt(ROLES[0], apparatus.settled(v), every)},
                         name="confinement")
        drive[0].add[ids.CYCLE_HALT] = EndAt(ROLES[0], "0", every)   # the drive ends as Monotonic's
        return [pressure, *drive]

    def travel(self, expected_end: float) -> tuple[float, str]:
        """The strain the top plate is expected to travel (``lmpdem plan``): the confining stage's
        bound and the final strain, a bound (a confined specimen peaks later than the stop rule's
        uniaxial ``expected_end``, or not at all)."""
        pressure = PRESSURE_TRAVEL if self.confinement else 0.0
        return (pressure + self.loading.strain_limit,
                "the confining stage's bound and the final strain" if pressure else "the final strain")

    def steering(self, every: int) -> list:
        """The reporter that ends the confining stage (and what ``Monotonic`` steers)."""
        return super().steering(every) + ([StageEnd(every)] if self.confinement else [])

    def attrs(self) -> dict:
        return {**super().attrs(), "confinement": self.confinement}
