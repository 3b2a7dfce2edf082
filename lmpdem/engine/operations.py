"""Loading operations: what drives particles during a stage (fixes), and stages themselves.

Each operation turns into LAMMPS commands acting on one role group.  A driven role is taken out
of time integration (and of damping) while the operation is active.  SI units throughout.
"""
from __future__ import annotations

from dataclasses import dataclass, field

from ..errors import ParameterError, check_int, check_positive
from . import ids
from .commands import Command, num


def _state(line: str) -> Command:
    """A line that sets particle state (velocities, positions), which a restart file restores."""
    return Command(line, "program", restored=True)


@dataclass(frozen=True)
class Operation:
    """Base class: an operation has a LAMMPS fix id and acts on the particles of one role."""

    role: str

    #: True if the operation prescribes the motion of its particles (they leave nve and damping).
    kinematic = False
    #: True if the grains of each of its roles do not interact with each other.
    separates = False

    @property
    def roles(self) -> tuple:
        """Roles the operation acts on."""
        return (self.role,)

    def commands(self, fix_id: str, step0: int) -> list[str]:
        """Commands that start the operation at time step ``step0`` (its ``separation`` aside)."""
        raise NotImplementedError

    def separation(self) -> list[str]:
        """With ``separates``: the grains of each role are left out of each other's neighbour
        lists (molecule id = role); LAMMPS keeps exclusions for the rest of the simulation."""
        return [f"neigh_modify exclude molecule/intra {r}" for r in self.roles] if self.separates else []

    def release(self, fix_id: str) -> list[str]:
        return [f"unfix {fix_id}"]


@dataclass(frozen=True)
class Move(Operation):
    """Constant velocity [m/s] of every particle of ``role``; a None component is left free.

    Orientation is held (the particles leave time integration).  ``rigid``: the role is one
    rigid body of grains (every component prescribed), so contacts between its own grains act
    on nothing and are not computed (neigh_modify exclude molecule/intra), for the rest of the
    simulation: a grain-layer plate held or driven as YADE blocks its bodies."""

    velocity: tuple = (0.0, 0.0, 0.0)
    rigid: bool = False
    kinematic = True

    def __post_init__(self):
        if len(self.velocity) != 3:
            raise ParameterError(f"Move.velocity must have 3 components, got {self.velocity!r}")
        if self.rigid and any(c is None for c in self.velocity):
            raise ParameterError(f"Move(rigid=True) needs every velocity component (a free one lets the "
                                 f"grains of {self.role!r} push each other), got {self.velocity!r}")

    @property
    def separates(self) -> bool:
        return self.rigid

    def commands(self, fix_id, step0):
        v = " ".join(num(c) for c in self.velocity)
        return [f"fix {fix_id} {self.role} move linear {v} units box"]


def Hold(role: str, rigid: bool = False) -> Move:
    """Particles of ``role`` fixed in place and orientation (``rigid``: as for ``Move``)."""
    return Move(role, (0.0, 0.0, 0.0), rigid)


@dataclass(frozen=True)
class Orbit(Operation):
    """Particles of ``role`` travel on a circle of their current radius about ``center`` [m], in
    the x-y plane, at ``angular_velocity`` [rad/s], without spinning.

    Keeps the distance to a particle at ``center`` exactly constant: shear at a held normal force."""

    center: tuple = (0.0, 0.0, 0.0)
    radius: float = 1.0
    angular_velocity: float = 1.0
    phase0: float = 0.0
    kinematic = True

    def __post_init__(self):
        check_positive("Orbit.radius", self.radius, "m")

    def commands(self, fix_id, step0):
        r, w, p = num(self.radius), num(self.angular_velocity), num(self.phase0)
        # fix move variable takes displacements from the positions the fix starts with; the
        # clock starts at the fix definition (elapsed steps), not at time zero.
        t = f"((step-{int(step0)})*dt)"
        return [
            f"variable {fix_id}_dx equal {r}*(cos({p}+{w}*{t})-cos({p}))",
            f"variable {fix_id}_dy equal {r}*(sin({p}+{w}*{t})-sin({p}))",
            f"variable {fix_id}_vx equal -{r}*{w}*sin({p}+{w}*{t})",
            f"variable {fix_id}_vy equal {r}*{w}*cos({p}+{w}*{t})",
            f"fix {fix_id} {self.role} move variable v_{fix_id}_dx v_{fix_id}_dy NULL "
            f"v_{fix_id}_vx v_{fix_id}_vy NULL",
        ]


@dataclass(frozen=True)
class Force(Operation):
    """Constant external force [N] added to each particle of ``role`` (particles stay dynamic)."""

    force: tuple = (0.0, 0.0, 0.0)

    def commands(self, fix_id, step0):
        f = " ".join(num(c if c is not None else 0.0) for c in self.force)
        return [f"fix {fix_id} {self.role} addforce {f}"]


@dataclass(frozen=True)
class Displace(Operation):
    """An instantaneous rigid displacement [m] of ``role`` at the start of a stage (no fix)."""

    delta: tuple = (0.0, 0.0, 0.0)

    def commands(self, fix_id, step0):
        d = " ".join(num(c) for c in self.delta)
        return [_state(f"displace_atoms {self.role} move {d} units box")]

    def release(self, fix_id):
        return []


@dataclass
class Stage:
    """Run ``steps`` time steps with ``add`` operations started and ``remove`` (names of
    operations started earlier) stopped at the beginning of the stage.

    ``name`` labels the stage in results.  Operations are named by their key in ``add``."""

    steps: int
    add: dict[str, Operation] = field(default_factory=dict)
    remove: tuple[str, ...] = ()
    name: str = ""

    def __post_init__(self):
        self.steps = check_int("Stage.steps", self.steps, 0)
        for key in self.add:
            if not key.isidentifier():
                raise ParameterError(f"operation name {key!r} must be an identifier")


@dataclass(frozen=True)
class Grow(Operation):
    """Diameters of ``role`` grow linearly by ``factor`` over ``steps`` steps (masses kept).

    Used to densify a packing; neighbor cutoffs are refreshed at each stage start, so keep the
    growth of one stage below the neighbor skin."""

    factor: float = 1.0
    steps: int = 1

    def __post_init__(self):
        check_positive("Grow.factor", self.factor)
        check_int("Grow.steps", self.steps, 1)

    def commands(self, fix_id, step0):
        g = num(float(self.factor) - 1.0)
        n = int(self.steps)
        # ramp (step - step0)/n clamped to [0, 1] without min(): LAMMPS has none in formulas
        t = f"((step-{int(step0)})/{n})"
        return [f"variable {fix_id}_s equal 1+{g}*({t}-({t}-1)*({t}>1))",
                f"fix {fix_id} {self.role} adapt 1 atom diameter v_{fix_id}_s scale yes reset no mass no"]


@dataclass(frozen=True)
class RigidPlates(Operation):
    """The plates (roles ``role`` and ``others``) move as rigid bodies, one per role: each at its
    constant velocity [m/s] along ``axis``, free (driven by the forces on it) in the other
    in-plane directions, without rotation.

    One `fix rigid molecule` (molecule id = role) with the force along ``axis`` and every torque
    switched off keeps each plate's preset axial velocity.  One fix for all plates: pair_style granular allows only one."""

    others: tuple = ()
    velocities: tuple = ()
    axis: int = 2
    dimension: int = 3
    kinematic = True
    separates = True

    @property
    def roles(self) -> tuple:
        return (self.role,) + tuple(self.others)

    def commands(self, fix_id, step0):
        if len(self.velocities) != len(self.roles):
            raise ParameterError("RigidPlates: one velocity per plate role")
        flags = ["on", "on", "on"]
        flags[self.axis] = "off"
        if self.dimension == 2:
            flags[2] = "off"
        group = f"{fix_id}_plates"
        cmds = [f"group {group} union {' '.join(self.roles)}"]
        for role, vel in zip(self.roles, self.velocities):
            v = ["0.0", "0.0", "0.0"]
            v[self.axis] = num(vel)
            cmds.append(_state(f"velocity {role} set {' '.join(v)} units box"))
        cmds.append(f"fix {fix_id} {group} rigid molecule force * {' '.join(flags)} "
                    "torque * off off off")
        return cmds


@dataclass(frozen=True)
class PlateGrains(Operation):
    """Every particle of ``role`` moves at ``velocity`` [m/s] along ``axis`` and is free across
    it, each on its own, without rotating; particles of the role do not interact with each other.

    The paper's smooth, horizontally free plate of grains (``apparatus.grain_plates``).  The free components
    get Cundall damping ``damping`` like every other grain (fix ``<id>_damp``, lmpdem/damping,
    which tallies its dissipation).  The axial velocity is set at the start, so the kinetic energy of the
    driven plate is there from step 0."""

    velocity: float = 0.0
    axis: int = 2
    damping: float = 0.0
    velocity_fix: str = ""   # the axial speed is this fix's global scalar (from ``velocity`` on)
    kinematic = True
    separates = True

    def commands(self, fix_id, step0):
        v = ["NULL", "NULL", "NULL"]
        v[self.axis] = num(self.velocity)
        v = " ".join(v)
        cmds = [_state(f"velocity {self.role} set {v} units box")]
        if self.velocity_fix:
            # not fix move variable: that re-arms every compute on every step (docs/plugin.md)
            cmds.append(f"fix {fix_id} {self.role} lmpdem/move {'xyz'[self.axis]} {self.velocity_fix}")
        else:
            cmds.append(f"fix {fix_id} {self.role} move linear {v} units box")
        if self.damping > 0:
            a = num(self.damping)
            cmds.append(f"fix {ids.tally(fix_id)} {self.role} lmpdem/damping {a} 0.0 driven {'xyz'[self.axis]}")
        return cmds

    def release(self, fix_id):
        extra = [f"unfix {ids.tally(fix_id)}"] if self.damping > 0 else []
        return extra + [f"unfix {fix_id}"]
