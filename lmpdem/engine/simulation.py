"""Simulation: executes a Deck in LAMMPS, with observers called on their triggers.

Order within a step at which anything is due: (1) the bond law's Python-side work (bond_law
"bpm-python": the exact criterion every ``check_every`` steps), (2) observers in the order they
were added.  An observer is ``fn(sim)``; returning True ends the current stage early.  Each
stage starts with LAMMPS' setup (``run 0``) and calls the observers due at its first step once;
between due steps LAMMPS runs uninterrupted (``run N pre no post no``), so the trajectory
equals one ``run`` command.
"""
from __future__ import annotations

import os
import tempfile
from dataclasses import dataclass
from pathlib import Path
from typing import Callable

from . import deck as deckmod
from .deck import Deck, Resume, Run
from .instance import Engine
from .laws import BondState, BreakEvent
from .operations import Stage
from .settings import Model, Timestep
from .triggers import Periodic, Trigger
from ..model.scene import Scene


@dataclass
class Observer:
    fn: Callable
    trigger: Trigger


class Simulation:
    """A scene under a model and a program of stages, run through the LAMMPS Python module.

    workdir: where the data file, included files and logs go (a temporary folder if None);
    timestep: the run's time step if already chosen (``settings.resolve_timestep``); resume:
    continue from a restart file in ``workdir`` (``deck.Resume``): the observers due at the
    restart's step were called by the run that wrote it and are not called again."""

    def __init__(self, scene: Scene, model: Model, stages: list[Stage], workdir=None,
                 outputs: list[str] | None = None, engine_args: list[str] | None = None, comm=None,
                 timestep: Timestep | None = None, resume: Resume | None = None):
        self.scene = scene
        self.model = model
        self.stages = list(stages)
        self._tmp = None
        if workdir is None:
            self._tmp = tempfile.TemporaryDirectory(prefix="lmpdem-")
            workdir = self._tmp.name
        self.workdir = Path(workdir)
        self.workdir.mkdir(parents=True, exist_ok=True)
        self._outputs, self._args, self._comm = outputs, engine_args, comm
        self.deck: Deck = deckmod.build(scene, model, self.stages, outputs, timestep=timestep,
                                        resume=resume)
        self._resumed = resume is not None
        self._reload: Resume | None = None
        self.laws = self.deck.meta.laws
        write_files(self.deck, self.workdir)
        self.engine = Engine(self.workdir, engine_args, comm)
        self.observers: list[Observer] = []
        self.stage_index = -1
        self.stage_start = 0
        self._entry = 0
        self._last_due = None
        self.timestep = self.deck.meta.timestep.dt

    def reload(self, resume: Resume) -> None:
        """Go on from restart file ``resume`` with a new LAMMPS instance, as a run resumed in
        another process would (asked for by an observer; done once every observer of this
        step has run).  A checkpointed run and its resumed copy then take the same path."""
        self._reload = resume

    def _do_reload(self) -> None:
        resume, self._reload = self._reload, None
        self.laws.bond.close()
        self.engine.close()
        self.deck = deckmod.build(self.scene, self.model, self.stages, self._outputs,
                                  timestep=self.deck.meta.timestep, resume=resume)
        self.laws = self.deck.meta.laws
        self.engine = Engine(self.workdir, self._args, self._comm)
        self._entry, self._resumed = 0, True

    # -- API --------------------------------------------------------------------------------
    def observe(self, fn: Callable, every: int = 1, trigger: Trigger | None = None) -> None:
        """Call ``fn(sim)`` at the steps of ``trigger`` (default: every ``every`` steps)."""
        self.observers.append(Observer(fn, trigger or Periodic(every)))

    @property
    def lmp(self):
        return self.engine.lmp

    @property
    def step(self) -> int:
        return self.engine.step

    def run(self) -> None:
        """Execute the whole deck (or what is left of it)."""
        while self._entry < len(self.deck.entries):
            entry = self.deck.entries[self._entry]
            self._entry += 1
            if isinstance(entry, Run):
                self._run_stage(entry)
            else:
                self.engine.command(entry, where=f"deck line {self._entry}")

    def break_events(self) -> list[BreakEvent]:
        """Breaks so far, in step order."""
        return self.laws.bond.breaks(self)

    def bond_state(self) -> BondState:
        """Bond energies and counts now (bpm-python: the bonds of this rank)."""
        return self.laws.bond.state(self)

    def close(self) -> None:
        self.laws.bond.close()
        self.engine.close()
        if self._tmp is not None:
            self._tmp.cleanup()
            self._tmp = None

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()

    # -- internals --------------------------------------------------------------------------
    def _due(self, step: int) -> bool:
        if step == self._last_due:  # a stage starting where the last one ended
            return False
        self._last_due = step
        self.laws.bond.check(self)
        stop = False
        for ob in self.observers:
            if ob.trigger.due(step) and ob.fn(self):
                stop = True
        if self._reload is not None and not stop:
            self._do_reload()   # the new deck holds the rest of this stage
            return True
        return stop

    def _run_stage(self, run: Run) -> None:
        self.stage_index = run.stage
        eng = self.engine
        eng.run(0, where=f"deck line {self._entry} (stage {run.stage} setup)")  # forces of the current state
        self.laws.bond.start(self)
        start = eng.step
        self.stage_start = start - (self.stages[run.stage].steps - run.steps)  # a resumed stage began earlier
        if self._resumed:
            self._last_due, self._resumed = start, False
        end = start + run.steps
        if self._due(start) or run.steps == 0:
            return
        step = start
        while step < end:
            nxt = [end] + [ob.trigger.next_after(step) for ob in self.observers]
            check = self.laws.bond.next_check(step)
            if check is not None:
                nxt.append(check)
            eng.run(min(nxt) - step, where=f"deck line {self._entry} (stage {run.stage})")
            step = eng.step
            if self._due(step):
                return


def write_files(deck: Deck, directory: Path) -> None:
    """The data file and included files of ``deck`` in ``directory`` (the plugin is loaded from
    the installed package: ``Engine``).  Each is written to a new file and renamed over its
    name, so a symbolic link planted there is replaced, never written through."""
    directory = Path(directory)
    directory.mkdir(parents=True, exist_ok=True)
    for name, text in {deckmod.DATA_NAME: deck.data, **deck.files}.items():
        replace_file(directory / name, text.encode())


def default_mode(fd: int) -> None:
    """Give a file made by ``mkstemp`` (mode 0600) the mode a plain ``open()`` would."""
    umask = os.umask(0)
    os.umask(umask)
    os.fchmod(fd, 0o666 & ~umask)


def replace_file(path: Path, data: bytes) -> Path:
    """Write ``data`` to ``path`` through a new file renamed over it (atomic, link-safe)."""
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", dir=path.parent)
    default_mode(fd)
    with open(fd, "wb") as f:
        f.write(data)
    Path(tmp).replace(path)
    return path
