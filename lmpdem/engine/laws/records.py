"""What the laws report (shared by the law objects and the run layer); their LAMMPS ids are
``engine.ids``'.  SI units."""
from __future__ import annotations

import os
from dataclasses import dataclass
from pathlib import Path

BREAK_LOG = "breaks.log"
BUILTIN_COEFFS_NAME = "bond_coeffs_builtin.lmp"
HUGE = 1e300          # disables a BPM breaking threshold
MAX_ATOM_TYPES = 2000  # one type per (phase, radius) for the granular pair style
SLOTS_MIN = 24     # history slots of lmpdem/contact per atom, at least
SLOTS_GAP = 0.1    # unbonded pairs closer than this x R_min to touching count as contacts ...
SLOTS_SPARE = 16   # ... plus this many for contacts made later


@dataclass(frozen=True)
class BreakEvent:
    """One broken bond: when, which pair (A = lower id), how (tension or shear), where (contact
    point x y z [m]), the forces at break [N] (F_n compression positive) and the elastic energy
    it released [J]."""

    step: int
    time: float
    id_a: int
    id_b: int
    mode: str
    x: float
    y: float
    z: float
    F_n: float
    F_s: float
    energy: float


@dataclass(frozen=True)
class BondState:
    """The bonds now: elastic energies [J], cumulative energy released by breaks and dissipated
    by sliding [J], intact and sliding bonds, breaks by mode."""

    E_n: float = 0.0
    E_s: float = 0.0
    D_broken: float = 0.0
    D_friction: float = 0.0
    intact: int = 0
    sliding: int = 0
    n_tension: int = 0
    n_shear: int = 0


class BreakLog:
    """Break records of a log (and of its per-rank files FILE.<rank>), read incrementally:
    ``step time id_A id_B mode x y z F_n F_s energy_released`` per line; ``read()`` returns
    every record so far in step order, parsing only what was added since the last call (a
    line cut by a killed run waits for its end)."""

    def __init__(self, path: Path):
        self.path = Path(path)
        self.offsets: dict[Path, int] = {}
        self.events: list[BreakEvent] = []

    def read(self) -> list[BreakEvent]:
        new = []
        for f in self._files():
            start = self.offsets.get(f, 0)
            try:
                if os.stat(f).st_size <= start:   # nothing added: read every output row, so cheap
                    continue
                with open(f, "rb") as fh:
                    fh.seek(start)
                    data = fh.read()
            except FileNotFoundError:
                continue
            end = data.rfind(b"\n") + 1
            self.offsets[f] = start + end
            for line in data[:end].decode().splitlines():
                p = line.split()
                if len(p) < 11 or line.startswith("#"):
                    continue
                new.append(BreakEvent(int(p[0]), float(p[1]), int(p[2]), int(p[3]), p[4],
                                      *(float(v) for v in p[5:11])))
        new.sort(key=lambda r: (r.step, r.id_a, r.id_b))
        self.events.extend(new)
        return self.events

    def _files(self) -> list[str]:
        """The log and its per-rank files, in that order (one directory scan)."""
        rank = self.path.name + "."
        with os.scandir(self.path.parent) as it:
            ranks = sorted(e.path for e in it if e.name.startswith(rank) and e.is_file())
        return [str(self.path), *ranks]


def read_break_log(path: Path) -> list[BreakEvent]:
    """Every break record of a log (see ``BreakLog``), in step order."""
    return BreakLog(path).read()
