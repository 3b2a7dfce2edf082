"""The protocol of a test: its loading program, the stages and the rules that steer or end them.

``Monotonic`` is the paper's: the bottom plate held axially, the top plate driven at
``loading.strain_rate`` up to the final strain, in one stage; with ``loading.adaptive_rate``
the top plate starts fast and follows the specimen's kinetic energy (``reporters.AdaptiveRate``),
the run ending at the final strain (``reporters.StopAtStrain``); with ``loading.stop_fraction``
it ends once the stress has fallen below that fraction of its peak (``reporters.StopBelowPeak``).
The apparatus (``lmpdem.apparatus``) turns the plate speeds into operations and fixes.  SI units.
"""
from __future__ import annotations

from ..engine.operations import Stage
from ..errors import ParameterError
from .loading import Gauge, UniaxialLoading, plate_velocity
from .reporters import AdaptiveRate, StopAtStrain, StopBelowPeak

MAX_RUN_STEPS = 2**31 - 1   # LAMMPS keeps output intervals in an int
ADAPTIVE_EVERY = 100        # steps between two decisions of the adaptive loading


class Monotonic:
    """Monotonic uniaxial loading (``loading``) of the gauge ``gauge`` (see the module docstring)."""

    def __init__(self, loading: UniaxialLoading, gauge: Gauge):
        self.loading = loading
        self.gauge = gauge

    @property
    def adaptive(self) -> bool:
        return self.loading.adaptive_rate is not None

    @property
    def velocity(self) -> float:
        """The top plate's speed [m/s] at the strain rate (the slowest, if adaptive)."""
        return plate_velocity(self.loading, self.gauge)

    def check(self, apparatus) -> None:
        """Refuse an apparatus that cannot load this program (before anything is packed)."""
        apparatus.check(self.loading.mode, self.adaptive)

    def steps(self, dt: float) -> int:
        """The planned steps of time step ``dt`` [s] (adaptive: at the slowest rate)."""
        lo = self.loading
        steps = max(int(round(lo.strain_limit / (lo.strain_rate * dt))), 1)
        if steps > MAX_RUN_STEPS:
            raise ParameterError(
                f"the loading needs {steps:.3g} time steps of {dt:.3g} s, more than LAMMPS runs "
                f"in one command ({MAX_RUN_STEPS}): raise loading.strain_rate or model.density_scaling, "
                "lower loading.final_strain, or check material.E_c and material.density")
        return steps

    def stages(self, apparatus, dimension: int, dt: float, damping: float = 0.0) -> list[Stage]:
        """One stage until the final strain; ``damping``: the model's Cundall damping (of the
        free components of driven grains)."""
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
