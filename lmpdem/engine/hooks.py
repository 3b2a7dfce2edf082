"""What acts on a running simulation at the steps of a trigger (HOOMD-blue's operations,
OpenMM's reporters): one kind of hook for everything that is not a LAMMPS command.

A hook has a ``trigger`` (``triggers``), is attached once when the first stage starts (after
LAMMPS' setup, so it may read the state), acts at each due step (``act(sim)``; True ends the
current stage) and is detached when the run ends.  ``state()`` / ``restore()`` carry what a
checkpoint must keep of it.  Updaters change the simulation (the Python-side bond criterion)
and act before writers (results, progress, checkpoints), which only read it.
"""
from __future__ import annotations

from typing import Callable

from .triggers import Periodic, Trigger


class Hook:
    trigger: Trigger | None = None
    #: updaters act before writers at a step where both are due
    updater = False

    def attach(self, sim) -> None:
        pass

    def act(self, sim) -> bool | None:
        return None

    def detach(self, sim) -> None:
        pass

    def state(self) -> dict:
        """What a checkpoint must keep of this hook to resume it (JSON-able)."""
        return {}

    def restore(self, state: dict) -> None:
        pass


class Callback(Hook):
    """``fn(sim)`` at the steps of ``trigger`` (``Simulation.observe``)."""

    def __init__(self, fn: Callable, trigger: Trigger | None = None, every: int = 1):
        self.fn = fn
        self.trigger = trigger or Periodic(every)

    def act(self, sim):
        return self.fn(sim)
