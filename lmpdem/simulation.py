"""Simulation: executes a Deck in LAMMPS, with observers called on a schedule.

Order within a step at which anything is due: (1) the Python-side bond criterion (bond_law
"bpm-python", every ``check_every`` steps), (2) observers in the order they were added.  An
observer is ``fn(sim)``; returning True ends the current stage early.  Between due steps LAMMPS
runs uninterrupted (``run N pre no post no``), so the trajectory equals one ``run`` command.
"""
from __future__ import annotations

import tempfile
from dataclasses import dataclass
from pathlib import Path
from typing import Callable

import numpy as np

from . import deck as deckmod
from .bondcheck import BondChecker
from .deck import Deck, Model, Run
from .engine import Engine
from .errors import LmpdemError, check_int
from .loading import Stage
from .scene import Scene

from .deck import BOND_TALLY, BREAK_LOG, PLUGIN_FILE


@dataclass
class Observer:
    fn: Callable
    every: int

    def due(self, step: int) -> bool:
        return step % self.every == 0

    def next_after(self, step: int) -> int:
        return (step // self.every + 1) * self.every


class Simulation:
    """A scene under a model and a program of stages, run through the LAMMPS Python module.

    workdir: where the data file, included files and logs go (a temporary folder if None)."""

    def __init__(self, scene: Scene, model: Model, stages: list[Stage], workdir=None,
                 outputs: list[str] | None = None, engine_args: list[str] | None = None, comm=None,
                 limit=None):
        self.scene = scene
        self.model = model
        self.stages = list(stages)
        self._tmp = None
        if workdir is None:
            self._tmp = tempfile.TemporaryDirectory(prefix="lmpdem-")
            workdir = self._tmp.name
        self.workdir = Path(workdir)
        self.workdir.mkdir(parents=True, exist_ok=True)
        self.deck: Deck = deckmod.build(scene, model, self.stages, outputs, limit=limit)
        write_files(self.deck, self.workdir)
        self.engine = Engine(self.workdir, engine_args, comm)
        self.observers: list[Observer] = []
        self.checker: BondChecker | None = None
        self.stage_index = -1
        self._entry = 0
        self._last_due = None
        self.timestep = self.deck.meta["timestep"]

    # -- API --------------------------------------------------------------------------------
    def observe(self, fn: Callable, every: int = 1) -> None:
        self.observers.append(Observer(fn, check_int("every", every, 1)))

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
                self.engine.command(entry)

    # -- bonds, whichever law -----------------------------------------------------------------
    def break_events(self) -> list[tuple]:
        """Breaks so far: (step, time, id_A, id_B, mode, x, y, z, F_n, F_s, energy_released)."""
        if self.checker is not None:
            return list(self.checker.events)
        if self.model.bond_law != "plugin" or not self.scene.n_bonds:
            return []
        return read_break_log(self.workdir / BREAK_LOG)

    def bond_tally(self) -> dict:
        """Bond state now: intact, sliding, broken by mode, elastic energies and cumulative
        energy released [J] (bpm-python: energies of the bonds of this rank)."""
        keys = ("E_n", "E_s", "D_broken", "D_friction", "intact", "sliding", "n_tension", "n_shear")
        if not self.scene.n_bonds:
            return dict.fromkeys(keys, 0.0)
        if self.checker is not None:
            c = self.checker
            en, es = c.elastic_energy()
            modes = [e[4] for e in c.events]
            return {"E_n": en, "E_s": es, "D_broken": float(sum(e[10] for e in c.events)),
                    "D_friction": 0.0, "intact": len(c.state()["index"]), "sliding": 0,
                    "n_tension": modes.count("tension"), "n_shear": modes.count("shear")}
        v = self.engine.global_vector(BOND_TALLY)
        return dict(zip(keys, [float(v[0]), float(v[1]), float(v[2]), float(v[3]),
                               int(v[4]), int(v[5]), int(v[6]), int(v[7])]))

    def close(self) -> None:
        if self.checker is not None:
            self.checker.close()
        self.engine.close()
        if self._tmp is not None:
            self._tmp.cleanup()
            self._tmp = None

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()

    # -- internals --------------------------------------------------------------------------
    def _make_checker(self) -> BondChecker:
        if self.engine.nprocs > 1:
            raise LmpdemError("bond_law='bpm-python' checks bonds from one Python process; "
                              "run it on 1 rank (MPI runs use bond_law='plugin')")
        return BondChecker(self.lmp, **checker_arrays(self.scene), log_path=self.workdir / BREAK_LOG)

    def _due(self, step: int) -> bool:
        if step == self._last_due:  # a stage starting where the last one ended
            return False
        self._last_due = step
        stop = False
        if self.checker is not None and step % self.model.check_every == 0:
            self.checker.check()
        for ob in self.observers:
            if ob.due(step) and ob.fn(self):
                stop = True
        return stop

    def _run_stage(self, run: Run) -> None:
        self.stage_index = run.stage
        if self.checker is None and self.model.bond_law == "bpm-python" and self.scene.n_bonds:
            self.checker = self._make_checker()
        eng = self.engine
        eng.run(0)  # setup: forces of the current state
        start = eng.step
        end = start + run.steps
        if self._due(start) or run.steps == 0:
            return
        step = start
        while step < end:
            nxt = [end]
            if self.checker is not None:
                nxt.append((step // self.model.check_every + 1) * self.model.check_every)
            nxt += [ob.next_after(step) for ob in self.observers]
            target = min(nxt)
            eng.run(target - step)
            step = eng.step
            if self._due(step):
                return


def checker_arrays(scene: Scene) -> dict:
    """Per-bond arrays of the exact criterion (BondChecker keyword arguments), deck bond order."""
    a = np.minimum(scene.bonds[:, 0], scene.bonds[:, 1])
    b = np.maximum(scene.bonds[:, 0], scene.bonds[:, 1])
    inter = scene.bond_interactions()
    ra, rb = scene.radii[a], scene.radii[b]
    rmin2 = np.minimum(ra, rb) ** 2
    return dict(
        id_a=(a + 1).tolist(), id_b=(b + 1).tolist(), ra=ra.tolist(), rb=rb.tolist(),
        kn=[float(it.kn(x, y)) for it, x, y in zip(inter, ra, rb)],
        ks=[float(it.ks(x, y)) for it, x, y in zip(inter, ra, rb)],
        f_tension=(np.array([it.tensile for it in inter]) * rmin2).tolist(),
        f_cohesion=(np.array([it.cohesion for it in inter]) * rmin2).tolist(),
        tan_mu=[float(it.tan_mu) for it in inter])


def read_break_log(path: Path) -> list[tuple]:
    """Break records of the plugin's log (and its per-rank files FILE.<rank>), in step order."""
    path = Path(path)
    rows = []
    for f in [path] + sorted(path.parent.glob(path.name + ".*")):
        if not f.is_file():
            continue
        for line in f.read_text().splitlines():
            if not line or line.startswith("#"):
                continue
            p = line.split()
            if len(p) < 11:  # a line cut by a killed run
                continue
            rows.append((int(p[0]), float(p[1]), int(p[2]), int(p[3]), p[4],
                         *(float(v) for v in p[5:11])))
    rows.sort(key=lambda r: (r[0], r[2], r[3]))
    return rows


def write_files(deck: Deck, directory: Path) -> None:
    """Data file, included files and a copy of lmpdem's plugin, next to each other."""
    import shutil

    from .runtime import plugin_path

    directory = Path(directory)
    directory.mkdir(parents=True, exist_ok=True)
    (directory / deckmod.DATA_NAME).write_text(deck.data)
    target = directory / PLUGIN_FILE
    src = plugin_path()
    if not target.exists() or target.stat().st_mtime < src.stat().st_mtime:
        shutil.copy2(src, target)
    for name, text in deck.files.items():
        (directory / name).write_text(text)
