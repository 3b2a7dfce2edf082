"""The one place that speaks to LAMMPS: execute commands, advance time, read numpy views.

Thin by design (like the lammps module itself): everything it executes comes from a Deck.
"""
from __future__ import annotations

import contextlib
import os
import re
from pathlib import Path

import numpy as np

from . import ids, runtime
from ..errors import LmpdemError


#: (type 0 int / 1 double, values per atom) of the per-atom arrays gathered under MPI
GATHER = {"x": (1, 3), "v": (1, 3), "f": (1, 3), "omega": (1, 3), "torque": (1, 3), "quat": (1, 4),
          "radius": (1, 1), "rmass": (1, 1), "type": (0, 1), "molecule": (0, 1)}


class LammpsError(LmpdemError):
    """LAMMPS refused a command of the deck: the message names the command and its place, and
    the setting to change where the cause is known (``HINTS``)."""


#: LAMMPS messages whose cause a model setting controls, and what to change
HINTS = (
    (re.compile(r"has more than (\d+) contacts"),
     "raise model.contact_slots (a grain met more unbonded neighbours than it has history slots)"),
    (re.compile(r"Lost atoms|Out of range atoms|Bond atoms? .*missing|Bond extent|Non-numeric atom coords"),
     "the run became unstable: lower model.timestep_safety (or model.timestep), or the loading rate"),
)


def lammps_message(exc: Exception) -> str:
    """LAMMPS' error as one line: without its ERROR prefix, source location and echo of the
    input line, with the model setting to change where one is known."""
    text = str(exc).strip().splitlines()[0] if str(exc).strip() else type(exc).__name__
    text = re.sub(r"^ERROR( on proc \d+)?:\s*", "", text)
    text = re.sub(r"\s*\([^()]*\.(cpp|h):\d+\)\s*$", "", text)
    for pattern, hint in HINTS:
        if pattern.search(text):
            return f"{text}; {hint}"
    return text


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
        """Execute one LAMMPS command; ``where`` names its place in the deck for errors.  The
        deck's plugin line loads the installed, verified plugin (``runtime.plugin_path``),
        never a file of that name in the run folder."""
        from .deck import PLUGIN_LINE

        executed = f'plugin load "{runtime.plugin_path()}"' if line == PLUGIN_LINE else line
        with working_directory(self.workdir):
            try:
                self.lmp.command(executed)
            except Exception as exc:  # the lammps module raises plain Exception
                at = f" at {where}" if where else ""
                raise LammpsError(f"LAMMPS stopped{at} `{line}`: {lammps_message(exc)}") from None
        self.journal.append(line)
        if not line.startswith(("run ", "bond_coeff ")):
            self._setup_done = False  # anything else may need LAMMPS' init/setup again

    def run(self, steps: int, where: str = "") -> None:
        """Advance ``steps`` steps; setup only when something changed since the last run."""
        if steps <= 0 and self._setup_done:
            return
        if self._setup_done:
            self.command(f"run {steps} pre no post no", where)
        else:
            self.command(f"run {steps} post no", where)
            self._setup_done = True

    def barrier(self) -> None:
        """Wait until every rank gets here (a collective reduction: a group count)."""
        if self.nprocs > 1:
            self.lmp.command(f"variable {ids.BARRIER} equal count(all)")
            self.lmp.extract_variable(ids.BARRIER)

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
    def nprocs(self) -> int:
        return int(self.lmp.extract_setting("world_size"))

    def atoms(self, name: str) -> np.ndarray:
        """Copy of a per-atom array of every atom, sorted by atom id (collective under MPI)."""
        return self.snapshot(name)[name]

    def snapshot(self, *names: str) -> dict[str, np.ndarray]:
        """Copies of several per-atom arrays of every atom, sorted by atom id; under MPI
        gathered from all ranks (collective: every rank must call it)."""
        if self.nprocs > 1:
            return self._gathered(names)
        tags = self.lmp.numpy.extract_atom("id")
        order = np.argsort(tags)
        n = len(tags)
        out = {"id": np.array(tags[order])}
        for name in names:
            out[name] = np.array(self.lmp.numpy.extract_atom(name)[:n][order])
        return out

    def _gathered(self, names) -> dict[str, np.ndarray]:
        n = int(self.lmp.get_natoms())
        out = {"id": np.arange(1, n + 1)}   # atom ids are 1..N (atom_modify map array)
        for name in names:
            dtype, count = GATHER[name]
            a = np.ctypeslib.as_array(self.lmp.gather_atoms(name, dtype, count))
            out[name] = a.reshape(n, count) if count > 1 else a.copy()
        return out

    def local_array(self, compute_id: str) -> np.ndarray:
        """Local array (rows: bonds/pairs) of a compute; empty (0, k) if none.  Under MPI the
        rows of every rank, gathered by LAMMPS through a local dump, on rank 0 (the other ranks
        get none); collective: every rank must call it."""
        from lammps.constants import LMP_SIZE_COLS, LMP_STYLE_LOCAL, LMP_TYPE_ARRAY, LMP_TYPE_VECTOR

        ncols = self.lmp.extract_compute(compute_id, LMP_STYLE_LOCAL, LMP_SIZE_COLS)
        if self.nprocs > 1:
            return self._gathered_local(compute_id, ncols)
        if ncols == 0:
            a = self.lmp.numpy.extract_compute(compute_id, LMP_STYLE_LOCAL, LMP_TYPE_VECTOR)
            return np.zeros((0, 1)) if a is None else np.array(a, dtype=float).reshape(-1, 1)
        a = self.lmp.numpy.extract_compute(compute_id, LMP_STYLE_LOCAL, LMP_TYPE_ARRAY)
        if a is None:
            return np.zeros((0, ncols))
        return np.array(a, dtype=float).reshape(-1, ncols)

    def _gathered_local(self, compute_id: str, ncols: int) -> np.ndarray:
        cols = " ".join(f"c_{compute_id}[{k}]" for k in range(1, ncols + 1)) if ncols else f"c_{compute_id}"
        name = f"{ids.GATHER}{compute_id}.txt"
        self.command(f"write_dump all local {name} {cols} modify format float %.17g")
        if self.rank != 0:
            return np.zeros((0, max(ncols, 1)))
        text = (self.workdir / name).read_text().split("ITEM: ENTRIES")[-1].split("\n", 1)[-1]
        rows = np.array([[float(v) for v in ln.split()] for ln in text.splitlines() if ln.strip()])
        return rows.reshape(-1, max(ncols, 1))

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

    def variable(self, name: str) -> float:
        """The value of equal-style variable ``name`` now."""
        return float(self.lmp.extract_variable(name))

    @property
    def lammps_version(self) -> int:
        return int(self.lmp.version())

    def fix_scalar(self, fix_id: str) -> float:
        from lammps.constants import LMP_STYLE_GLOBAL, LMP_TYPE_SCALAR

        return float(self.lmp.numpy.extract_fix(fix_id, LMP_STYLE_GLOBAL, LMP_TYPE_SCALAR))
