"""The one source of truth for what LAMMPS is told: a scene, a model and stages become a Deck.

A Deck is an ordered list of entries (LAMMPS command strings, and ``Run`` markers) plus the text of
a data file and of any included files.  The Python API (``simulation``) executes exactly this list;
the exporter (``io.export``) writes exactly this list as an input deck for the ``lmp`` binary.
What depends on the bond and contact law comes from the law objects (``laws``).
SI units (``units si``).
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ..errors import ParameterError, check_choice
from ..model.scene import Scene, sphere_volume
from . import ghosts
from .laws import AtomTypes, Laws, pick
from .laws.records import _g
from .operations import Operation, Stage
from .settings import Model, Timestep, resolve_timestep

PLUGIN_FILE = "lmpdemplugin.so"     # copied next to an exported deck
#: the deck's plugin line: an exported deck loads the copy beside it, the API the installed one
PLUGIN_LINE = f"plugin load ./{PLUGIN_FILE}"   # dlopen() searches no folder for a bare name
DATA_NAME = "scene.data"


@dataclass(frozen=True)
class Run:
    """Marker in a deck: advance ``steps`` time steps (stage ``stage`` of the program)."""

    steps: int
    stage: int = 0
    name: str = ""

    def command(self) -> str:
        return f"run {self.steps}"


@dataclass(frozen=True)
class Resume:
    """Where a run restarted from a LAMMPS restart file picks up: the file (relative to the run
    folder), the stage it was written in and the steps of that stage already done."""

    restart: str
    stage: int
    done: int


#: what a restart file holds, so a resumed deck does not say it again (LAMMPS refuses or
#: warns otherwise): the system definition and the special-bond weights.  Not ``newton``:
#: read_restart keeps the input's newton_pair (default on), so the resumed deck says it again.
_RESTORED = ("units ", "dimension ", "boundary ", "atom_style ", "special_bonds ", "read_data ")


def resumed_header(entries: list[str], restart: str) -> list[str]:
    """The deck's setup for a resumed run: ``read_restart`` in place of the system definition
    and the data file, after ``plugin load`` (the restart names lmpdem's styles); the bond
    style re-opens its break log for appending."""
    out = []
    for line in entries:
        if line.startswith("read_data "):
            out.append(f"read_restart {restart}")
        elif not line.startswith(_RESTORED):
            out.append(line.replace(" log ", " log/append ", 1) if line.startswith("bond_style ") else line)
    return out


@dataclass(frozen=True)
class DeckMeta:
    """What the run loop needs to know about a deck (not told to LAMMPS)."""

    timestep: Timestep
    types: AtomTypes
    laws: Laws
    total_steps: int
    n_particles: int
    n_bonds: int


@dataclass
class Deck:
    entries: list            # str commands and Run markers, in execution order
    data: str                # text of DATA_NAME
    files: dict[str, str] = field(default_factory=dict)  # other files the commands include
    meta: DeckMeta | None = None

    @property
    def commands(self) -> list[str]:
        """The entries as LAMMPS input lines (a Run becomes ``run N``)."""
        return [e.command() if isinstance(e, Run) else e for e in self.entries]

    def text(self) -> str:
        return "\n".join(self.commands) + "\n"


def _data_file(scene: Scene, types: AtomTypes, bond_types: np.ndarray, box_lo, box_hi,
               n_bond_types: int) -> str:
    n, m = scene.n_particles, scene.n_bonds
    lines = ["lmpdem scene (units si)", "", f"{n} atoms", f"{types.count} atom types"]
    if m:
        lines += [f"{m} bonds", f"{n_bond_types} bond types"]
    lines += ["",
             f"{_g(box_lo[0])} {_g(box_hi[0])} xlo xhi",
             f"{_g(box_lo[1])} {_g(box_hi[1])} ylo yhi",
             f"{_g(box_lo[2])} {_g(box_hi[2])} zlo zhi", ""]
    # LAMMPS turns the density column into mass with the sphere volume, also in 2D
    rho = scene.masses() / sphere_volume(scene.radii)
    lines += ["Atoms # bpm/sphere", ""]
    x = scene.positions
    for k in range(n):
        lines.append(f"{k + 1} {int(scene.role[k])} {int(types.of_particle[k])} "
                     f"{_g(2 * scene.radii[k])} {_g(rho[k])} {_g(x[k, 0])} {_g(x[k, 1])} {_g(x[k, 2])}")
    if scene.velocities is not None or scene.omegas is not None:
        v = np.zeros((n, 3)) if scene.velocities is None else scene.velocities
        w = np.zeros((n, 3)) if scene.omegas is None else scene.omegas
        lines += ["", "Velocities", ""]
        lines += [f"{k + 1} " + " ".join(_g(c) for c in (*v[k], *w[k])) for k in range(n)]
    if m:
        lines += ["", "Bonds", ""]
        lines += [f"{b + 1} {int(bond_types[b])} {int(i) + 1} {int(j) + 1}"
                  for b, (i, j) in enumerate(scene.bonds)]
    return "\n".join(lines) + "\n"


def build(scene: Scene, model: Model, stages: list[Stage], outputs: list[str] | None = None,
          box_margin: float | None = None, timestep: Timestep | None = None,
          resume: Resume | None = None) -> Deck:
    """Turn scene + model + stages into the Deck (see module docstring).

    outputs: extra LAMMPS commands (computes, walls, thermo, dumps) placed after the setup,
    before the integrator and damping fixes.  timestep: the run's time step if already chosen
    (``settings.resolve_timestep``), else chosen here.  resume: the deck of the same run
    continued from a restart file (``resumed_header``; the stages from ``resume.stage``)."""
    dim = scene.dimension
    timestep = resolve_timestep(scene, model) if timestep is None else timestep
    laws = pick(scene, model)
    types = laws.contact.types()
    rmax, rmin = float(scene.radii.max()), float(scene.radii.min())
    skin = model.skin if model.skin is not None else 0.2 * rmin
    margin = box_margin if box_margin is not None else 2.0 * rmax
    lo = scene.positions.min(axis=0) - margin
    hi = scene.positions.max(axis=0) + margin
    if dim == 2:
        lo[2], hi[2] = -rmax, rmax

    bond_types, bond_coeffs, files = laws.bond.types_and_coeffs()
    n_bond_types = int(bond_types.max()) if scene.n_bonds else 0
    data = _data_file(scene, types, bond_types, lo, hi, n_bond_types)
    ghost_setup, ghost_reach = ghosts.commands(scene.positions, scene.radii, scene.bonds, skin,
                                               fixed_radii=not model.dynamic_radius, fmt=_g)

    e: list = [
        "units si",
        f"dimension {dim}",
        "boundary m m m" if dim == 3 else "boundary m m p",
        "atom_style bpm/sphere 1" if model.dynamic_radius else "atom_style bpm/sphere",
        "atom_modify map array",
        f"newton {laws.contact.newton_pair} off",   # newton_bond off: every rank sees all bonds of its atoms
        # ghost atoms must carry velocities (contacts, damping) and reach across any bond
        *ghost_setup,
        # bonded pairs: no pair force while bonded (the bond carries compression and tension)
        "special_bonds lj 0 1 1 coul 1 1 1",
        # lmpdem's styles and energy tallies (the file sits next to the deck)
        PLUGIN_LINE,
        laws.contact.pair_style(stages),
        f"read_data {DATA_NAME}",
        *ghost_reach,
    ]
    if scene.n_bonds:
        # bond styles with history create their fix at bond_style time: the box must exist
        e.append(laws.bond.style())
        e += [f"bond_coeff {c}" for c in bond_coeffs]
    for k, name in enumerate(scene.roles):
        e.append(f"group {name} molecule {k}")
    e += laws.contact.coeffs(types)
    # what the run loop reads: defined before the extra commands, which may refer to them
    e += laws.bond.after_coeffs() + laws.contact.after_coeffs()
    e.append(f"timestep {_g(timestep.dt)}")
    # extra commands come before the integrator and damping fixes: a force they add (a wall) is
    # then damped like contact forces, since fixes act in the order they are defined
    e += list(outputs or [])
    disc = dim == 2 and scene.mass_2d == "cylinder"
    # the quaternion update costs a sixth of a step and only orientation readers need it
    integrator = "nve/bpm/sphere" if model.orientation or laws.bond.needs_orientation else "lmpdem/nve/sphere"
    e += [
        "group lmpdem_mobile union all",
        f"fix lmpdem_nve lmpdem_mobile {integrator}" + (" disc" if disc else ""),
    ]
    if dim == 2:
        e.append("fix lmpdem_2d all enforce2d")
    if model.damping > 0 or model.alpha_angular > 0:
        a, b = _g(model.damping), _g(model.alpha_angular)
        # damping/cundall and its dissipation in one pass (same bits as the two fixes)
        e.append(f"fix lmpdem_damp lmpdem_mobile lmpdem/damping {a} {b}" + (" disc" if disc else ""))
    if resume is not None:
        e = resumed_header(e, resume.restart)
    steps = _program(e, scene, stages, resume)
    return Deck(e, data, files, DeckMeta(timestep, types, laws, steps, scene.n_particles, scene.n_bonds))


def _program(e: list, scene: Scene, stages: list[Stage], resume: Resume | None = None) -> int:
    """Append the stages (operations started and stopped, then a Run each) to ``e``; returns the
    total number of steps of the program.  Resumed: stages before ``resume.stage`` only keep
    their books; the operations active in that stage are re-created (``resume_commands``) and
    it runs the steps it has left."""
    active: dict[str, tuple[Operation, int]] = {}
    step = 0
    first = 0 if resume is None else resume.stage
    for s_index, stage in enumerate(stages):
        quiet = s_index < first
        for name in stage.remove:
            if name not in active:
                raise ParameterError(f"stage {s_index}: cannot remove operation {name!r}: not active")
            released = active.pop(name)[0].release(name)
            e += [] if quiet else released
        for name, op in stage.add.items():
            if name in active:
                raise ParameterError(f"stage {s_index}: operation {name!r} is already active")
            for role in op.roles:
                check_choice(f"stage {s_index} operation {name!r} role", role, scene.roles)
            if s_index > first or resume is None:
                e += op.separation() + op.commands(name, step)
            if op.release(name):
                active[name] = (op, step)
            elif s_index == first and resume is not None:
                e += op.resume_commands(name, step)
        if s_index == first and resume is not None:
            for name, (op, step0) in active.items():
                e += op.resume_commands(name, step0)
        if not quiet:
            driven = sorted({r for op, _ in active.values() if op.kinematic for r in op.roles})
            # driven particles leave time integration and damping (fixes keep their group bit)
            e += ["group lmpdem_mobile clear", "group lmpdem_mobile union all"]
            if driven:
                e.append("group lmpdem_mobile subtract lmpdem_mobile " + " ".join(driven))
            done = resume.done if resume is not None and s_index == first else 0
            e.append(Run(stage.steps - done, s_index, stage.name))
        step += stage.steps
    return step
