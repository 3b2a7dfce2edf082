"""The one source of truth for what LAMMPS is told: a scene, a model and stages become a Deck.

A Deck is an ordered list of entries (LAMMPS command strings, and ``Run`` markers) plus the text of
a data file and of any included files.  The Python API (``simulation``) executes exactly this list;
the exporter (``export``) writes exactly this list as an input deck for the ``lmp`` binary.
SI units (``units si``).
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from .errors import ParameterError, check_choice, check_int, check_range
from .loading import Operation, Stage
from .scene import Scene, inertia_factor, touching_pairs
from .timestep import DEFAULT_SAFETY, StabilityLimit, choose_timestep, stability_limit

BOND_LAWS = ("plugin", "bpm-python")
CONTACT_LAWS = ("plugin", "granular")
PLUGIN_FILE = "lmpdemplugin.so"     # copied next to every deck
BREAK_LOG = "breaks.log"
BOND_TALLY = "lmpdem_bond_tally"    # compute lmpdem/bond
CONTACT_TALLY = "lmpdem_contact_tally"
DATA_NAME = "scene.data"
BUILTIN_COEFFS_NAME = "bond_coeffs_builtin.lmp"
HUGE = 1e300          # disables a BPM breaking threshold
MAX_ATOM_TYPES = 2000  # one type per (phase, radius) for the granular pair style


@dataclass(frozen=True)
class Model:
    """How the paper's law is put on LAMMPS, and integration settings (SI units).

    bond_law: "plugin" (default: lmpdem's bond style lmpdem/cohfrict, the exact law checked
      every step inside LAMMPS) or "bpm-python" (bpm/rotational with its own criterion
      disabled; the exact criterion is checked from Python every ``check_every`` steps and a
      failing bond is broken through BPM's own path at the next step).
    contact_law: "plugin" (lmpdem/contact: K_n from the actual radii, same tangential law as the
      bond) or "granular" (pair_style granular, hooke + linear_history; exact only because
      every distinct radius gets its own atom type).  Default: plugin with plugin bonds,
      granular with bpm-python.
    damping: Cundall local damping coefficient alpha in [0, 1) for forces (and torques unless
      damping_angular is given).
    timestep: [s]; None picks timestep_safety * 2/omega_max of the initial bond/contact network.
    """

    bond_law: str = "plugin"
    contact_law: str | None = None   # default: "plugin" with plugin bonds, "granular" with BPM
    damping: float = 0.0
    damping_angular: float | None = None
    timestep: float | None = None
    timestep_safety: float = DEFAULT_SAFETY
    check_every: int = 1
    skin: float | None = None
    contact_classes: int | None = None  # granular: bin radii into this many types (settling only)
    dynamic_radius: bool = False        # radii change during the run (packing growth)
    contact_slots: int | None = None    # lmpdem/contact: most contacts of one atom (None: auto)
    tension_break: str = "contact"      # plugin: "contact" (from r0 while overlapping) or "end"

    def __post_init__(self):
        check_choice("bond_law", self.bond_law, BOND_LAWS)
        if self.contact_law is None:
            object.__setattr__(self, "contact_law", "plugin" if self.bond_law == "plugin" else "granular")
        check_choice("contact_law", self.contact_law, CONTACT_LAWS)
        check_range("damping", self.damping, 0.0, 1.0, hi_open=True)
        if self.damping_angular is not None:
            check_range("damping_angular", self.damping_angular, 0.0, 1.0, hi_open=True)
        check_range("timestep_safety", self.timestep_safety, 0.0, 1.0, lo_open=True, hi_open=True)
        check_int("check_every", self.check_every, 1)
        if self.timestep is not None:
            check_range("timestep", self.timestep, 0.0, lo_open=True, unit="s")
        if self.skin is not None:
            check_range("skin", self.skin, 0.0, lo_open=True, unit="m")
        if self.contact_slots is not None:
            check_int("contact_slots", self.contact_slots, 1, 1000)
        check_choice("tension_break", self.tension_break, ("contact", "end"))
        if self.contact_classes is not None:
            check_int("contact_classes", self.contact_classes, 1, MAX_ATOM_TYPES)

    @property
    def alpha_angular(self) -> float:
        return self.damping if self.damping_angular is None else self.damping_angular


@dataclass(frozen=True)
class Run:
    """Marker in a deck: advance ``steps`` time steps (stage ``stage`` of the program)."""

    steps: int
    stage: int = 0
    name: str = ""

    def command(self) -> str:
        return f"run {self.steps}"


@dataclass
class Deck:
    entries: list            # str commands and Run markers, in execution order
    data: str                # text of DATA_NAME
    files: dict[str, str] = field(default_factory=dict)  # other files the commands include
    meta: dict = field(default_factory=dict)             # facts the run loop needs (not told to LAMMPS)

    @property
    def commands(self) -> list[str]:
        """The entries as LAMMPS input lines (a Run becomes ``run N``)."""
        return [e.command() if isinstance(e, Run) else e for e in self.entries]

    def text(self) -> str:
        return "\n".join(self.commands) + "\n"


def _g(x: float) -> str:
    return repr(float(x))


@dataclass(frozen=True)
class AtomTypes:
    """Atom type of every particle: one per phase (plugin contact) or per (phase, radius)."""

    of_particle: np.ndarray     # (N,) 1-based
    phase: np.ndarray           # (ntypes,) phase of each type
    radius: np.ndarray          # (ntypes,) radius of each type (nan if radii vary in the type)

    @classmethod
    def build(cls, scene: Scene, per_radius: bool, classes: int | None = None) -> "AtomTypes":
        if per_radius and classes is not None:
            # approximate stiffness: radii binned in log space, K_n from each bin's mean radius
            r = scene.radii
            edges = np.geomspace(r.min(), r.max() * (1 + 1e-12), classes + 1)
            b = np.clip(np.searchsorted(edges, r, side="right") - 1, 0, classes - 1)
            keys = scene.phase * classes + b
            uniq, inv = np.unique(keys, return_inverse=True)
            rep = np.array([np.exp(np.mean(np.log(r[keys == k]))) for k in uniq])
            return cls(inv.reshape(-1) + 1, uniq // classes, rep)
        if per_radius:
            keys = np.stack([scene.phase.astype(float), scene.radii], axis=1)
            uniq, inv = np.unique(keys, axis=0, return_inverse=True)
            if len(uniq) > MAX_ATOM_TYPES:
                raise ParameterError(
                    f"the granular contact law needs one atom type per distinct radius: {len(uniq)} "
                    f"(phase, radius) pairs exceed {MAX_ATOM_TYPES}; snap radii to size classes "
                    "(packing size_class_ratio) or use contact_law='plugin'")
            return cls(inv.reshape(-1) + 1, uniq[:, 0].astype(int), uniq[:, 1])
        nphase = len(scene.phases)
        return cls(scene.phase + 1, np.arange(nphase), np.full(nphase, np.nan))

    @property
    def count(self) -> int:
        return len(self.phase)


def network_limit(scene: Scene, ground=None) -> StabilityLimit:
    """Stability limit of the initial network: bonds plus touching unbonded pairs, and
    ``ground`` springs (particle indices, stiffnesses, axis) to walls."""
    pairs = touching_pairs(scene.positions, scene.radii)
    if scene.n_bonds:
        pairs = np.unique(np.concatenate([pairs, np.sort(scene.bonds, axis=1)]), axis=0)
    if len(pairs) == 0 and ground is None:
        return StabilityLimit(0.0, True)
    ra, rb = scene.radii[pairs[:, 0]], scene.radii[pairs[:, 1]]
    inter = [scene.interactions(int(scene.phase[i]), int(scene.phase[j])) for i, j in pairs]
    kn = np.array([it.E_c for it in inter]) * 2 * ra * rb / (ra + rb)
    ks = np.array([it.nu_c for it in inter]) * kn
    return stability_limit(scene.positions, scene.radii, scene.masses(), pairs, kn, ks,
                           inertia_factor(scene.dimension, scene.mass_2d), scene.dimension,
                           ground=ground)


def _data_file(scene: Scene, types: AtomTypes, bond_types: np.ndarray, box_lo, box_hi,
               n_bond_types: int) -> str:
    n, m = scene.n_particles, scene.n_bonds
    nb = np.bincount(scene.bonds.ravel(), minlength=n) if m else np.zeros(n, int)
    lines = ["lmpdem scene (units si)", "", f"{n} atoms", f"{types.count} atom types"]
    if m:
        lines += [f"{m} bonds", f"{n_bond_types} bond types"]
    lines += ["",
             f"{_g(box_lo[0])} {_g(box_hi[0])} xlo xhi",
             f"{_g(box_lo[1])} {_g(box_hi[1])} ylo yhi",
             f"{_g(box_lo[2])} {_g(box_hi[2])} zlo zhi", ""]
    # LAMMPS turns the density column into mass with the sphere volume, also in 2D
    rho = scene.masses() / (4.0 / 3.0 * math.pi * scene.radii**3)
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


def bpm_bond_coeffs(scene: Scene, builtin: bool) -> list[str]:
    """One bpm/rotational bond type per bond: K_r, K_s from the radii; no bending/twisting.

    builtin=False disables BPM's criterion (the exact one runs in Python); builtin=True sets
    BPM's own sum criterion F_r/F_rc + |F_s|/F_sc >= 1 with F_rc = T R^2, F_sc = C R^2."""
    out = []
    for b, ((i, j), it) in enumerate(zip(scene.bonds, scene.bond_interactions())):
        ra, rb = scene.radii[i], scene.radii[j]
        kn = float(it.kn(ra, rb))
        ks = float(it.ks(ra, rb))
        rmin2 = min(ra, rb) ** 2
        frc = it.tensile * rmin2 if builtin else HUGE
        fsc = it.cohesion * rmin2 if builtin else HUGE
        if builtin:  # zero strength would divide by zero inside BPM
            frc, fsc = max(frc, 1e-300), max(fsc, 1e-300)
        out.append(f"{b + 1} {_g(kn)} {_g(ks)} 0 0 {_g(frc)} {_g(fsc)} {HUGE:g} {HUGE:g} 0 0 0 0")
    return out


def plugin_bond_types(scene: Scene) -> tuple[np.ndarray, list[tuple[int, int]]]:
    """Bond type of every bond for lmpdem/cohfrict: one type per pair of phases."""
    pa = np.minimum(scene.phase[scene.bonds[:, 0]], scene.phase[scene.bonds[:, 1]])
    pb = np.maximum(scene.phase[scene.bonds[:, 0]], scene.phase[scene.bonds[:, 1]])
    keys, inv = np.unique(np.stack([pa, pb], axis=1), axis=0, return_inverse=True)
    return inv.reshape(-1) + 1, [tuple(int(v) for v in k) for k in keys]


def build(scene: Scene, model: Model, stages: list[Stage], outputs: list[str] | None = None,
          box_margin: float | None = None, limit: StabilityLimit | None = None) -> Deck:
    """Turn scene + model + stages into the Deck (see module docstring).

    outputs: extra LAMMPS commands (dumps, thermo, walls) placed after the setup, before the
    integrator and damping fixes.  limit: the scene's stability limit if already known."""
    dim = scene.dimension
    limit = network_limit(scene) if limit is None else limit
    dt = choose_timestep(limit, model.timestep, model.timestep_safety)
    types = AtomTypes.build(scene, per_radius=model.contact_law == "granular",
                            classes=model.contact_classes)
    rmax, rmin = float(scene.radii.max()), float(scene.radii.min())
    skin = model.skin if model.skin is not None else 0.2 * rmin
    margin = box_margin if box_margin is not None else 2.0 * rmax
    lo = scene.positions.min(axis=0) - margin
    hi = scene.positions.max(axis=0) + margin
    if dim == 2:
        lo[2], hi[2] = -rmax, rmax

    bpm = model.bond_law == "bpm-python" and scene.n_bonds > 0
    files = {}
    if bpm:
        bond_coeffs = bpm_bond_coeffs(scene, builtin=False)
        bond_types = np.arange(1, scene.n_bonds + 1)
        files[BUILTIN_COEFFS_NAME] = "\n".join(
            f"bond_coeff {c}" for c in bpm_bond_coeffs(scene, builtin=True)) + "\n"
    elif scene.n_bonds:
        bond_types, pairs = plugin_bond_types(scene)
        bond_coeffs = []
        for k, (a, b) in enumerate(pairs):
            it = scene.interactions(a, b)
            bond_coeffs.append(f"{k + 1} {_g(it.E_c)} {_g(it.nu_c)} {_g(it.tan_mu)} "
                               f"{_g(it.tensile)} {_g(it.cohesion)}")
    else:
        bond_coeffs, bond_types = [], np.zeros(0, int)
    n_bond_types = int(bond_types.max()) if scene.n_bonds else 0
    data = _data_file(scene, types, bond_types, lo, hi, n_bond_types)

    e: list = [
        "units si",
        f"dimension {dim}",
        "boundary m m m" if dim == 3 else "boundary m m p",
        "atom_style bpm/sphere 1" if model.dynamic_radius else "atom_style bpm/sphere",
        "atom_modify map array",
        "newton on off",
        # ghost atoms must carry velocities (contacts, damping) and reach across any bond
        f"comm_modify vel yes cutoff {_g(2.2 * rmax + skin)}",
        f"neighbor {_g(skin)} bin",
        "neigh_modify every 1 delay 0 check yes",
        # bonded pairs: no pair force while bonded (the bond carries compression and tension)
        "special_bonds lj 0 1 1 coul 1 1 1",
        # lmpdem's styles and energy tallies (the file sits next to the deck)
        f"plugin load ./{PLUGIN_FILE}",  # dlopen() searches no folder for a bare name
        "pair_style granular" if model.contact_law == "granular" else
        f"pair_style lmpdem/contact slots {model.contact_slots or contact_slots_for(scene, stages)}",
        f"read_data {DATA_NAME}",
    ]
    if scene.n_bonds:
        # bond styles with history create their fix at bond_style time: the box must exist
        e.append("bond_style bpm/rotational smooth no break yes" if bpm else
                 f"bond_style lmpdem/cohfrict log {BREAK_LOG} tension {model.tension_break}")
        e += [f"bond_coeff {c}" for c in bond_coeffs]
    for k, name in enumerate(scene.roles):
        e.append(f"group {name} molecule {k}")
    e += _granular_coeffs(scene, types) if model.contact_law == "granular" else \
        _plugin_contact_coeffs(scene, types)
    if bpm:
        # the pure-lmp deck can switch to BPM's own (approximate) criterion: -var lmpdem_bpm_builtin 1
        e += ["variable lmpdem_bpm_builtin index 0",
              f'if "${{lmpdem_bpm_builtin}} == 1" then "include {BUILTIN_COEFFS_NAME}"']
    # what the run loop reads: defined before the extra commands, which may refer to them
    if bpm:
        from .bondcheck import bond_commands

        e += bond_commands()  # what the Python-side criterion reads
    elif scene.n_bonds:
        e.append(f"compute {BOND_TALLY} all lmpdem/bond")
    if model.contact_law == "plugin":
        e.append(f"compute {CONTACT_TALLY} all lmpdem/contact")
    e.append(f"timestep {_g(dt)}")
    # extra commands come before the integrator and damping fixes: a force they add (a wall) is
    # then damped like contact forces, since fixes act in the order they are defined
    e += list(outputs or [])
    disc = dim == 2 and scene.mass_2d == "cylinder"
    e += [
        "group lmpdem_mobile union all",
        "fix lmpdem_nve lmpdem_mobile nve/bpm/sphere" + (" disc" if disc else ""),
    ]
    if dim == 2:
        e.append("fix lmpdem_2d all enforce2d")
    if model.damping > 0 or model.alpha_angular > 0:
        a, b = _g(model.damping), _g(model.alpha_angular)
        e += [f"fix lmpdem_damp lmpdem_mobile damping/cundall {a} {b}",
              f"fix lmpdem_damp_tally lmpdem_mobile lmpdem/damping/tally {a} {b}" + (" disc" if disc else "")]

    active: dict[str, Operation] = {}
    step = 0
    for s_index, stage in enumerate(stages):
        for name in stage.remove:
            if name not in active:
                raise ParameterError(f"stage {s_index}: cannot remove operation {name!r}: not active")
            e += active.pop(name).release(name)
        for name, op in stage.add.items():
            if name in active:
                raise ParameterError(f"stage {s_index}: operation {name!r} is already active")
            for role in op.roles:
                check_choice(f"stage {s_index} operation {name!r} role", role, scene.roles)
            e += op.commands(name, step)
            if op.release(name):
                active[name] = op
        driven = sorted({r for op in active.values() if op.kinematic for r in op.roles})
        # driven particles leave time integration and damping (fixes keep their group bit)
        e += ["group lmpdem_mobile clear", "group lmpdem_mobile union all"]
        if driven:
            e.append("group lmpdem_mobile subtract lmpdem_mobile " + " ".join(driven))
        e.append(Run(stage.steps, s_index, stage.name))
        step += stage.steps

    meta = {"timestep": dt, "limit": limit, "types": types, "total_steps": step}
    return Deck(e, data, files, meta)


SLOTS_MIN = 24     # history slots of lmpdem/contact per atom, at least
SLOTS_GAP = 0.1    # unbonded pairs closer than this x R_min to touching count as contacts ...
SLOTS_SPARE = 16   # ... plus this many for contacts made later


def contact_slots_for(scene: Scene, stages: list[Stage]) -> int:
    """History slots per atom for pair lmpdem/contact: the most unbonded pairs of one atom that
    touch or nearly touch (gap below SLOTS_GAP x R_min) at the start, plus SLOTS_SPARE, at least
    SLOTS_MIN.  Pairs inside one plate never interact (neigh_modify exclude: operations that
    ``separate`` their roles) and do not count.  Dense polydisperse 3D packings (V_I > 64 %:
    spheres overlap) need far more than 24 where specimen grains meet an unbonded plate."""
    near = touching_pairs(scene.positions, scene.radii, SLOTS_GAP)
    if len(near) and scene.n_bonds:
        n = np.int64(scene.n_particles)
        b = np.sort(scene.bonds, axis=1)
        near = near[~np.isin(near[:, 0] * n + near[:, 1], b[:, 0] * n + b[:, 1])]
    rigid = {scene.roles.index(r) for st in stages for op in st.add.values()
             if op.separates for r in op.roles}
    if len(near) and rigid:
        ra, rb = scene.role[near[:, 0]], scene.role[near[:, 1]]
        near = near[~((ra == rb) & np.isin(ra, list(rigid)))]
    most = int(np.bincount(near.ravel()).max()) if len(near) else 0
    return max(SLOTS_MIN, most + SLOTS_SPARE)


def _plugin_contact_coeffs(scene: Scene, types: AtomTypes) -> list[str]:
    """pair_coeff of lmpdem/contact for every pair of phase types (K_n from actual radii)."""
    out = []
    for a in range(types.count):
        for b in range(a, types.count):
            it = scene.interactions(int(types.phase[a]), int(types.phase[b]))
            out.append(f"pair_coeff {a + 1} {b + 1} {_g(it.E_c)} {_g(it.nu_c)} {_g(it.tan_mu)}")
    return out


def _granular_coeffs(scene: Scene, types: AtomTypes) -> list[str]:
    """pair_coeff of every type pair: hooke K_n of the two class radii, linear_history K_s, mu."""
    out = []
    for a in range(types.count):
        for b in range(a, types.count):
            it = scene.interactions(int(types.phase[a]), int(types.phase[b]))
            ra, rb = types.radius[a], types.radius[b]
            kn = float(it.kn(ra, rb))
            out.append(f"pair_coeff {a + 1} {b + 1} hooke {_g(kn)} 0 tangential linear_history "
                       f"{_g(it.nu_c * kn)} 0 {_g(it.tan_mu)} damping mass_velocity")
    return out
