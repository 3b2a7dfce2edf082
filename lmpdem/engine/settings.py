"""How the paper's law is put on LAMMPS, and the integration settings: ``Numerics``; and the one
place a run's time step is chosen (``resolve_timestep``).  SI units."""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..model.timestep import DEFAULT_SAFETY, StabilityLimit, choose_timestep, network_limit
from ..params import check, param
from .laws import BOND_LAWS, CONTACT_LAWS, default_contact


#: one core's throughput with the plugin law, as the benchmark measured it (bench/report.md;
#: tests/engine/test_settings.py holds these to its files): 2D the median particle-steps/s of the
#: paper-count speed-against-error runs, whole processes two at a time (bench/results/
#: speed_error.json, cases cL and tL); 3D the time per step A N^b fitted over the sizes of
#: bench/results/scaling.json, no faster than at its smallest size
THROUGHPUT_2D = 5.23e6
STEP_TIME_3D = (1.2367e-08, 1.2937, 6021)


def particle_steps_per_s(dimension: int, particles: float) -> float:
    """One core's throughput [particle-steps/s] for a specimen of ``particles`` (``THROUGHPUT_2D``,
    ``STEP_TIME_3D``)."""
    if dimension == 2:
        return THROUGHPUT_2D
    a, b, smallest = STEP_TIME_3D
    n = max(float(particles), smallest)
    return n / (a * n ** b)


def one_core_seconds(dimension: int, particles: float, steps: float) -> float:
    """Wall time [s] of ``steps`` steps of ``particles`` particles on one core."""
    return particles * steps / particle_steps_per_s(dimension, particles)


@dataclass(frozen=True)
class Numerics:
    """The numerical settings of a run, a scene file's ``[model]`` section (the physics is in
    the scene's materials, ``lmpdem.model``).

    bond_law "plugin": lmpdem's bond style lmpdem/cohfrict, the exact law checked every step
    inside LAMMPS; "bpm-python": bpm/rotational with its own criterion disabled, the exact
    criterion checked from Python every ``check_every`` steps (a failing bond is broken through
    BPM's own path at the next step).  contact_law "plugin": lmpdem/contact (K_n from the actual
    radii, the bond's tangential law); "granular": pair_style granular, hooke + linear_history
    (exact because every distinct radius gets its own atom type)."""

    bond_law: str = param("plugin", "exact bond law inside LAMMPS (plugin) or bpm/rotational "
                          "checked from Python (bpm-python, one rank)", choices=tuple(BOND_LAWS))
    contact_law: str | None = param(None, "unbonded contacts: plugin (lmpdem/contact, the "
                                    "default of both bond laws) or granular", choices=tuple(CONTACT_LAWS))
    damping: float = param(0.08, "Cundall local damping alpha of forces (and torques unless "
                           "damping_angular is given); the paper's 0.08 (0.1 in its tension "
                           "energy study)", lo=0, hi=1, hi_open=True)
    damping_angular: float | None = param(None, "Cundall damping of torques; default: damping",
                                          lo=0, hi=1, hi_open=True)
    timestep: float | None = param(None, "time step; default timestep_safety x 2/omega_max of the "
                                   "initial bond and contact network", "s", lo=0, lo_open=True)
    timestep_safety: float = param(DEFAULT_SAFETY, "fraction of the stability limit 2/omega_max",
                                   lo=0, hi=1, lo_open=True, hi_open=True)
    check_every: int = param(1, "bpm-python: steps between checks of the exact criterion", lo=1)
    skin: float | None = param(None, "neighbour-list skin; default 0.2 x R_min", "m", lo=0,
                               lo_open=True)
    contact_slots: int | None = param(None, "plugin contacts: most unbonded contacts of one grain; "
                                      "default from the packing (lmpdem.engine.laws.contact_slots_for)",
                                      lo=1, hi=1000)
    tension_break: str = param("contact", "plugin: after a tension break an overlapping pair stays "
                               "a contact from r0 (contact) or is handed to the pair style at once "
                               "(end, YADE's literal rule)", choices=("contact", "end"))
    density_scaling: float = param(1.0, "specimens: every mass multiplied by this factor (dt grows "
                                   "by its square root; recorded in the results)", lo=1, hi=1e12)
    contact_classes: int | None = param(None, "granular: radii binned into this many atom types "
                                        "(settling only)", lo=1, hi=2000, scene=False)
    dynamic_radius: bool = param(False, "radii change during the run (packing growth)", scene=False)
    orientation: bool = param(False, "integrate each grain's orientation (quaternion: fix "
                              "nve/bpm/sphere); a uniaxial run turns it on when it writes snapshots or "
                              "a dump (their rotations); the paper's law has no bending or twisting "
                              "and needs none (off: fix lmpdem/nve/sphere, same trajectories, faster)")

    def __post_init__(self):
        if self.contact_law is None:
            if self.bond_law in BOND_LAWS:
                object.__setattr__(self, "contact_law", default_contact(self.bond_law))
        check(self, "model")

    @property
    def alpha_angular(self) -> float:
        return self.damping if self.damping_angular is None else self.damping_angular


@dataclass(frozen=True)
class Timestep:
    """The time step of a run [s] and the stability limit it was chosen against."""

    dt: float
    limit: StabilityLimit


def resolve_timestep(scene, model: Numerics, ground=None) -> Timestep:
    """``model.timestep`` checked against the stability limit of the scene's initial network
    (bonds, touching pairs, ``ground`` springs to walls), or safety x the limit if None."""
    limit = network_limit(scene, ground)
    return Timestep(choose_timestep(limit, model.timestep, model.timestep_safety), limit)


def settling_timestep(radii, E_c: float, dimension: int, masses) -> float:
    """The time step [s] of a packing's frictionless settling, whose network changes all the
    time: 0.2 x 2/omega with omega^2 = 2 z K_n(r, r)/m per particle (z = 6 in 2D, 12 in 3D)."""
    z = 6 if dimension == 2 else 12
    omega = np.sqrt(2 * z * (E_c * radii) / masses).max()
    return float(0.2 * 2.0 / omega)
