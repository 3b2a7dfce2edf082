"""The one place that speaks to LAMMPS: execute commands, advance time, read numpy views.

Thin by design (like the lammps module itself): everything it executes comes from a Deck.
"""
from __future__ import annotations

import contextlib
import os
from pathlib import Path

import numpy as np

from . import runtime
from ..errors import LmpdemError


class LammpsError(LmpdemError):
    """LAMMPS refused a command of the deck: the message names the command and its place."""


@contextlib.contextmanager
def working_directory(path: Path):
    """LAMMPS resolves file names against the process' working directory."""
    old = os.getcwd()
    os.chdir(path)
    try:
        yield
    finally:
        os.chdir(old)


class Engine:
    """One LAMMPS instance working in ``workdir``; every executed command is journaled."""

    def __init__(self, workdir: Path, args: list[str] | None = None, comm=None):
        self.workdir = Path(workdir).resolve()
        self.workdir.mkdir(parents=True, exist_ok=True)
        self.lmp = runtime.new_lammps(args, comm)
        self.journal: list[str] = []
        self._setup_done = False

    # -- commands -----------------------------------------------------------------------
    def command(self, line: str, where: str = "") -> None:
        """Execute one LAMMPS command; ``where`` names its place in the deck for errors."""
        with working_directory(self.workdir):
            try:
                self.lmp.command(line)
            except Exception as exc:  # the lammps module raises plain Exception
                message = str(exc).strip().removeprefix("ERROR:").strip()
                at = f" at {where}" if where else ""
                raise LammpsError(f"LAMMPS stopped{at} `{line}`: {message}") from None
        self.journal.append(line)
        if not line.startswith(("run ", "bond_coeff ")):
            self._setup_done = False  # anything else may need LAMMPS' init/setup again

    def commands(self, lines) -> None:
        for line in lines:
            self.command(line)

    def run(self, steps: int, where: str = "") -> None:
        """Advance ``steps`` steps; setup only when something changed since the last run."""
        if steps <= 0 and self._setup_done:
            return
        if self._setup_done:
            self.command(f"run {steps} pre no post no", where)
        else:
            self.command(f"run {steps} post no", where)
            self._setup_done = True

    def close(self) -> None:
        if self.lmp is not None:
            self.lmp.close()
            self.lmp = None

    # -- state ----------------------------------------------------------------------------
    @property
    def step(self) -> int:
        return int(self.lmp.extract_global("ntimestep"))

    @property
    def time(self) -> float:
        return float(self.lmp.extract_global("atime"))

    @property
    def dt(self) -> float:
        return float(self.lmp.extract_global("dt"))

    @property
    def nprocs(self) -> int:
        return int(self.lmp.extract_setting("world_size"))

    def atoms(self, name: str) -> np.ndarray:
        """Copy of a per-atom array of the local atoms, sorted by atom id."""
        return self.snapshot(name)[name]

    def snapshot(self, *names: str) -> dict[str, np.ndarray]:
        """Copies of several per-atom arrays of the local atoms, sorted by atom id."""
        tags = self.lmp.numpy.extract_atom("id")
        order = np.argsort(tags)
        n = len(tags)
        out = {"id": np.array(tags[order])}
        for name in names:
            out[name] = np.array(self.lmp.numpy.extract_atom(name)[:n][order])
        return out

    def ids(self) -> np.ndarray:
        return np.sort(np.array(self.lmp.numpy.extract_atom("id")))

    def local_array(self, compute_id: str) -> np.ndarray:
        """Local array (rows: bonds/pairs of this rank) of a compute; empty (0, k) if none."""
        from lammps.constants import LMP_SIZE_COLS, LMP_STYLE_LOCAL, LMP_TYPE_ARRAY, LMP_TYPE_VECTOR

        ncols = self.lmp.extract_compute(compute_id, LMP_STYLE_LOCAL, LMP_SIZE_COLS)
        if ncols == 0:
            a = self.lmp.numpy.extract_compute(compute_id, LMP_STYLE_LOCAL, LMP_TYPE_VECTOR)
            return np.zeros((0, 1)) if a is None else np.array(a, dtype=float).reshape(-1, 1)
        a = self.lmp.numpy.extract_compute(compute_id, LMP_STYLE_LOCAL, LMP_TYPE_ARRAY)
        if a is None:
            return np.zeros((0, ncols))
        return np.array(a, dtype=float).reshape(-1, ncols)

    def global_scalar(self, compute_id: str) -> float:
        from lammps.constants import LMP_STYLE_GLOBAL, LMP_TYPE_SCALAR

        return float(self.lmp.numpy.extract_compute(compute_id, LMP_STYLE_GLOBAL, LMP_TYPE_SCALAR))

    def global_vector(self, compute_id: str) -> np.ndarray:
        from lammps.constants import LMP_STYLE_GLOBAL, LMP_TYPE_VECTOR

        return np.array(self.lmp.numpy.extract_compute(compute_id, LMP_STYLE_GLOBAL, LMP_TYPE_VECTOR))

    @property
    def rank(self) -> int:
        return int(self.lmp.extract_setting("world_rank"))

    def fix_vector(self, fix_id: str, n: int) -> np.ndarray:
        """First n elements of a fix's global vector."""
        from lammps.constants import LMP_STYLE_GLOBAL, LMP_TYPE_VECTOR

        return np.array([self.lmp.extract_fix(fix_id, LMP_STYLE_GLOBAL, LMP_TYPE_VECTOR, i)
                         for i in range(n)], dtype=float)

    def fix_scalar(self, fix_id: str) -> float:
        from lammps.constants import LMP_STYLE_GLOBAL, LMP_TYPE_SCALAR

        return float(self.lmp.numpy.extract_fix(fix_id, LMP_STYLE_GLOBAL, LMP_TYPE_SCALAR))
