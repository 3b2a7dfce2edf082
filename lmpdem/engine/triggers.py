"""When something runs during a simulation (HOOMD-blue's triggers): a trigger says whether a
step is due and which step is due next, so the run loop advances LAMMPS uninterrupted between
due steps."""
from __future__ import annotations

from dataclasses import dataclass

from ..errors import check_int


class Trigger:
    def due(self, step: int) -> bool:
        raise NotImplementedError

    def next_after(self, step: int) -> int:
        """The first due step after ``step``."""
        raise NotImplementedError


@dataclass(frozen=True)
class Periodic(Trigger):
    """Every ``period`` steps (steps that are multiples of it, step 0 included)."""

    period: int = 1

    def __post_init__(self):
        check_int("every", self.period, 1)

    def due(self, step):
        return step % self.period == 0

    def next_after(self, step):
        return (step // self.period + 1) * self.period


class Scheduled(Trigger):
    """Every ``period`` steps and at the single steps added while the run goes on (``add``):
    e.g. k steps after an output, to record what changed over k steps."""

    def __init__(self, period: int):
        self.periodic = Periodic(period)
        self.extra: set[int] = set()

    def add(self, step: int) -> None:
        self.extra.add(int(step))

    def due(self, step):
        return self.periodic.due(step) or step in self.extra

    def next_after(self, step):
        return min([self.periodic.next_after(step)] + [s for s in self.extra if s > step])
