"""The one source of truth for what LAMMPS is told: a scene, a model and stages become a Deck.

A Deck is an ordered list of entries (LAMMPS lines tagged with their phase, ``commands.Command``,
and ``Steps`` markers) plus the text of a data file and of any included files.  The Python API (``simulation``) executes exactly this list;
the exporter (``io.export``) writes exactly this list as an input deck for the ``lmp`` binary.
What depends on the bond and contact law comes from the law objects (``laws``).
SI units (``units si``).
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ..errors import ParameterError, check_choice
from ..model.scene import Scene, sphere_volume
from . import ghosts, ids
from .commands import Command, num, tagged
from .laws import AtomTypes, Laws, pick
from .operations import Operation, Stage
from .runtime import PLUGIN_NAME
from .settings import Numerics, Timestep, resolve_timestep

#: the deck's plugin line: an exported deck loads the copy beside it (``./``: dlopen() searches
#: no folder for a bare name), the API the installed one
PLUGIN_LINE = f"plugin load ./{PLUGIN_NAME}"
DATA_NAME = "scene.data"


@dataclass(frozen=True)
class Steps:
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


@dataclass(frozen=True)
class DeckMeta:
    """What the run loop needs to know about a deck (not told to LAMMPS): the parts it was
    built from and the one set of law objects the run uses."""

    scene: Scene
    model: Numerics
    stages: tuple
    timestep: Timestep
    types: AtomTypes
    laws: Laws
    total_steps: int

    @property
    def n_particles(self) -> int:
        return self.scene.n_particles

    @property
    def n_bonds(self) -> int:
        return self.scene.n_bonds


@dataclass
class Deck:
    """The setup (tagged ``Command`` lines) and the program (each stage's operations, then a
    ``Steps``) of a run, with the text of the data file and of any included files.  ``resume``:
    the deck continues a run from a restart file; its setup is the fresh one's selected by tag
    (``Command.on_resume``) and its program starts in the restart's stage."""

    setup: list
    data: str                # text of DATA_NAME
    files: dict[str, str] = field(default_factory=dict)  # other files the commands include
    meta: DeckMeta | None = None
    resume: Resume | None = None

    def __post_init__(self):
        lines = self.setup
        if self.resume is not None:
            lines = [c for line in lines if (c := line.on_resume(self.resume.restart)) is not None]
        self.entries = lines + _program(self.meta.scene, self.meta.stages, self.resume)

    def resumed(self, resume: Resume) -> "Deck":
        """This deck continued from restart file ``resume`` (the same law objects)."""
        return Deck(self.setup, self.data, self.files, self.meta, resume)

    @property
    def commands(self) -> list[str]:
        """The entries as LAMMPS input lines (a Steps marker becomes ``run N``)."""
        return [e.command() if isinstance(e, Steps) else e for e in self.entries]

    def text(self) -> str:
        return "\n".join(self.commands) + "\n"


def _data_file(scene: Scene, types: AtomTypes, bond_types: np.ndarray, box_lo, box_hi,
               n_bond_types: int) -> str:
    n, m = scene.n_particles, scene.n_bonds
    lines = ["lmpdem scene (units si)", "", f"{n} atoms", f"{types.count} atom types"]
    if m:
        lines += [f"{m} bonds", f"{n_bond_types} bond types"]
    lines += ["",
             f"{num(box_lo[0])} {num(box_hi[0])} xlo xhi",
             f"{num(box_lo[1])} {num(box_hi[1])} ylo yhi",
             f"{num(box_lo[2])} {num(box_hi[2])} zlo zhi", ""]
    # LAMMPS turns the density column into mass with the sphere volume, also in 2D
    rho = scene.masses() / sphere_volume(scene.radii)
    lines += ["Atoms # bpm/sphere", ""]
    x = scene.positions
    for k in range(n):
        lines.append(f"{k + 1} {int(scene.role[k])} {int(types.of_particle[k])} "
                     f"{num(2 * scene.radii[k])} {num(rho[k])} {num(x[k, 0])} {num(x[k, 1])} {num(x[k, 2])}")
    if scene.velocities is not None or scene.omegas is not None:
        v = np.zeros((n, 3)) if scene.velocities is None else scene.velocities
        w = np.zeros((n, 3)) if scene.omegas is None else scene.omegas
        lines += ["", "Velocities", ""]
        lines += [f"{k + 1} " + " ".join(num(c) for c in (*v[k], *w[k])) for k in range(n)]
    if m:
        lines += ["", "Bonds", ""]
        lines += [f"{b + 1} {int(bond_types[b])} {int(i) + 1} {int(j) + 1}"
                  for b, (i, j) in enumerate(scene.bonds)]
    return "\n".join(lines) + "\n"


def build(scene: Scene, model: Numerics, stages: list[Stage], commands: list[str] | None = None,
          box_margin: float | None = None, timestep: Timestep | None = None,
          laws: Laws | None = None) -> Deck:
    """Turn scene + model + stages into the Deck (see module docstring).

    commands: the test's own LAMMPS lines (its apparatus' fixes, observables' computes,
    reporters' outputs; a plain string counts as an output), placed after the setup, before the
    integrator and damping fixes.  timestep: the run's time step if already chosen
    (``settings.resolve_timestep``), else chosen here.  laws: the law objects if the caller
    already holds them (``laws.pick``), so a run has one set."""
    dim = scene.dimension
    timestep = resolve_timestep(scene, model) if timestep is None else timestep
    laws = pick(scene, model) if laws is None else laws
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
                                               fixed_radii=not model.dynamic_radius, fmt=num)
    kept = {"restored": True}   # a restart file holds the system definition
    e = [
        Command("units si", "system", **kept),
        Command(f"dimension {dim}", "system", **kept),
        Command("boundary m m m" if dim == 3 else "boundary m m p", "system", **kept),
        Command("atom_style bpm/sphere 1" if model.dynamic_radius else "atom_style bpm/sphere", "system", **kept),
        Command("atom_modify map array", "system"),
        # newton_bond off: every rank sees all bonds of its atoms.  Not restored: read_restart
        # keeps the input's newton_pair (default on), so a resumed deck says it again
        Command(f"newton {laws.contact.newton_pair} off", "system"),
        # ghost atoms must carry velocities (contacts, damping) and reach across any bond
        *tagged(ghost_setup, "system"),
        # bonded pairs: no pair force while bonded (the bond carries compression and tension)
        Command("special_bonds lj 0 1 1 coul 1 1 1", "system", **kept),
        # lmpdem's styles and energy tallies (the file sits next to the deck)
        Command(PLUGIN_LINE, "system"),
        Command(laws.contact.pair_style(stages), "styles"),
        Command(f"read_data {DATA_NAME}", "data", restored=True, resumed="read_restart {restart}"),
        *tagged(ghost_reach, "data"),
    ]
    if scene.n_bonds:
        # bond styles with history create their fix at bond_style time: the box must exist
        e += tagged([laws.bond.style()], "styles")
        e += tagged([f"bond_coeff {c}" for c in bond_coeffs], "coefficients")
    e += tagged([f"group {name} molecule {k}" for k, name in enumerate(scene.roles)], "coefficients")
    e += tagged(laws.contact.coeffs(types), "coefficients")
    # what the run loop reads: defined before the test's commands, which may refer to them
    e += tagged(laws.bond.after_coeffs() + laws.contact.after_coeffs(), "computes")
    e.append(Command(f"timestep {num(timestep.dt)}", "coefficients"))
    # the test's commands come before the integrator and damping fixes: a force they add (a
    # platen) is then damped like contact forces, since fixes act in the order they are defined
    e += tagged(commands or [], "output")
    disc = dim == 2 and scene.mass_2d == "cylinder"
    # the quaternion update costs a sixth of a step and only orientation readers need it
    integrator = "nve/bpm/sphere" if model.orientation or laws.bond.needs_orientation else "lmpdem/nve/sphere"
    e += [Command(f"group {ids.MOBILE} union all", "integration"),
          Command(f"fix {ids.NVE} {ids.MOBILE} {integrator}" + (" disc" if disc else ""), "integration")]
    if dim == 2:
        e.append(Command(f"fix {ids.ENFORCE_2D} all enforce2d", "integration"))
    if model.damping > 0 or model.alpha_angular > 0:
        a, b = num(model.damping), num(model.alpha_angular)
        # damping/cundall and its dissipation in one pass (same bits as the two fixes)
        e.append(Command(f"fix {ids.DAMP} {ids.MOBILE} lmpdem/damping {a} {b}" + (" disc" if disc else ""),
                         "integration"))
    steps = sum(s.steps for s in stages)
    return Deck(e, data, files, DeckMeta(scene, model, tuple(stages), timestep, types, laws, steps))


def _program(scene: Scene, stages, resume: Resume | None = None) -> list:
    """The stages: operations started and stopped, then a Steps marker each.  Resumed: stages
    before ``resume.stage`` only keep their books; the operations active in that stage are
    re-created without what the restart file restores, and it runs the steps it has left."""
    e: list = []
    active: dict[str, tuple[Operation, int]] = {}
    step = 0
    first = 0 if resume is None else resume.stage
    for s_index, stage in enumerate(stages):
        quiet = s_index < first
        for name in stage.remove:
            if name not in active:
                raise ParameterError(f"stage {s_index}: cannot remove operation {name!r}: not active")
            released = active.pop(name)[0].release(name)
            # a resumed stage's own removals happened before its checkpoint: nothing to unfix
            e += [] if quiet or (resume is not None and s_index == first) else tagged(released, "program")
        for name, op in stage.add.items():
            if name in active:
                raise ParameterError(f"stage {s_index}: operation {name!r} is already active")
            for role in op.roles:
                check_choice(f"stage {s_index} operation {name!r} role", role, scene.roles)
            if s_index > first or resume is None:
                e += tagged(op.separation() + op.commands(name, step), "program")
            if op.release(name):
                active[name] = (op, step)
            elif s_index == first and resume is not None:
                e += _restarted(op, name, step)
        if s_index == first and resume is not None:
            for name, (op, step0) in active.items():
                e += _restarted(op, name, step0)
        if not quiet:
            driven = sorted({r for op, _ in active.values() if op.kinematic for r in op.roles})
            # driven particles leave time integration and damping (fixes keep their group bit)
            e += tagged([f"group {ids.MOBILE} clear", f"group {ids.MOBILE} union all"], "program")
            if driven:
                e.append(Command(f"group {ids.MOBILE} subtract {ids.MOBILE} " + " ".join(driven), "program"))
            done = resume.done if resume is not None and s_index == first else 0
            e.append(Steps(stage.steps - done, s_index, stage.name))
        step += stage.steps
    return e


def _restarted(op: Operation, name: str, step0: int) -> list[Command]:
    """Operation ``name`` re-created on a run restarted from a restart file: fixes of the same
    id take their state back from it, what sets the state (velocities) it holds already."""
    return [c for c in tagged(op.separation() + op.commands(name, step0), "program") if not c.restored]
