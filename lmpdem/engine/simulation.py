"""Simulation: executes a Deck in LAMMPS, with hooks acting on their triggers.

Order within a step at which anything is due: updaters (the bond law's Python-side criterion,
``model.bond_law`` "bpm-python"), then the other hooks in the order they were added (``hooks``).
Each stage starts with LAMMPS' setup (``run 0``) and acts on the hooks due at its first step
once; between due steps LAMMPS runs uninterrupted (``run N pre no post no``), so the trajectory
equals one ``run`` command.
"""
from __future__ import annotations

import os
import tempfile
from pathlib import Path
from typing import Callable

from . import deck as deckmod
from .deck import Deck, Resume, Steps
from .hooks import Callback, Hook
from .lammps_engine import Engine
from .laws import BondState, BreakEvent
from .operations import Stage
from .settings import Numerics, Timestep
from .triggers import Trigger
from ..model.scene import Scene


class Simulation:
    """A built Deck run through the LAMMPS Python module (``of`` builds one from a scene, a
    model and a program of stages).

    workdir: where the data file, included files and logs go (a temporary folder if None).  A
    deck that resumes from a restart file in ``workdir`` (``Deck.resumed``) does not act on the
    hooks due at the restart's step: the run that wrote it did."""

    def __init__(self, deck: Deck, workdir=None, engine_args: list[str] | None = None, comm=None):
        self._tmp = None
        if workdir is None:
            self._tmp = tempfile.TemporaryDirectory(prefix="lmpdem-")
            workdir = self._tmp.name
        self.workdir = Path(workdir)
        self.workdir.mkdir(parents=True, exist_ok=True)
        self._args, self._comm = engine_args, comm
        self.deck = deck
        meta = deck.meta
        self.scene, self.model, self.stages, self.laws = meta.scene, meta.model, list(meta.stages), meta.laws
        self.dt = meta.timestep.dt   # [s]
        self._resumed = deck.resume is not None
        self._reload: Resume | None = None
        write_files(deck, self.workdir)
        self.engine = Engine(self.workdir, engine_args, comm)
        updater = self.laws.bond.updater()
        self.hooks: list[Hook] = [updater] if updater is not None else []
        self._attached: list[Hook] = []
        self.stage_index = -1
        self.stage_start = 0
        self._entry = 0
        self._last_due = None

    @classmethod
    def of(cls, scene: Scene, model: Numerics, stages: list[Stage], workdir=None,
           commands: list[str] | None = None, engine_args: list[str] | None = None, comm=None,
           timestep: Timestep | None = None) -> "Simulation":
        """The simulation of ``deck.build(scene, model, stages, commands, timestep=timestep)``."""
        return cls(deckmod.build(scene, model, stages, commands, timestep=timestep), workdir,
                   engine_args, comm)

    def reload(self, resume: Resume) -> None:
        """Go on from restart file ``resume`` with a new LAMMPS instance, as a run resumed in
        another process would (asked for by a hook; done once every hook of this step has
        acted).  A checkpointed run and its resumed copy then take the same path."""
        self._reload = resume

    def _do_reload(self) -> None:
        resume, self._reload = self._reload, None
        self.engine.close()
        self.deck = self.deck.resumed(resume)
        self.engine = Engine(self.workdir, self._args, self._comm)
        self._entry, self._resumed = 0, True

    # -- API --------------------------------------------------------------------------------
    def add(self, hook: Hook) -> None:
        """Let ``hook`` act at the steps of its trigger (updaters before the others)."""
        if hook.updater:
            self.hooks.insert(sum(h.updater for h in self.hooks), hook)
        else:
            self.hooks.append(hook)

    def observe(self, fn: Callable, every: int = 1, trigger: Trigger | None = None) -> None:
        """Call ``fn(sim)`` at the steps of ``trigger`` (default: every ``every`` steps)."""
        self.add(Callback(fn, trigger, every))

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
            if isinstance(entry, Steps):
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
        for hook in self._attached:
            hook.detach(self)
        self._attached = []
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
        stop = False
        for hook in self.hooks:
            if hook.trigger.due(step) and hook.act(self):
                stop = True
        if self._reload is not None:
            if stop:   # the stage ends here: the next one starts in this instance
                self._reload = None
                return True
            self._do_reload()   # the new deck holds the rest of this stage
            return True
        return stop

    def _run_stage(self, run: Steps) -> None:
        self.stage_index = run.stage
        eng = self.engine
        eng.run(0, where=f"deck line {self._entry} (stage {run.stage} setup)")  # forces of the current state
        for hook in self.hooks:
            if hook not in self._attached:
                hook.attach(self)
                self._attached.append(hook)
        start = eng.step
        self.stage_start = start - (self.stages[run.stage].steps - run.steps)  # a resumed stage began earlier
        if self._resumed:
            self._last_due, self._resumed = start, False
        end = start + run.steps
        if self._due(start) or run.steps == 0:
            return
        step = start
        while step < end:
            # hooks of one interval share a trigger (equal Periodic triggers are one)
            nxt = min([end] + [trigger.next_after(step) for trigger in {h.trigger for h in self.hooks}])
            eng.run(nxt - step, where=f"deck line {self._entry} (stage {run.stage})")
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
