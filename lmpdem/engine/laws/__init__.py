"""The paper's bonded-contact law put on LAMMPS: one object per implementation.

A bond law (``plugin``: lmpdem's bond style lmpdem/cohfrict, the exact law inside LAMMPS;
``bpm-python``: bpm/rotational with the exact criterion checked from Python) and a contact law
(``plugin``: pair style lmpdem/contact; ``granular``: pair_style granular, hooke +
linear_history) each supply their deck commands, their tallies, their break events, their
snapshot arrays and what an export must copy.  ``pick(model)`` is the one place that turns the
names of ``Numerics.bond_law`` / ``Numerics.contact_law`` into objects; nothing else branches on them.
One instance per simulation (the Python-side criterion keeps state).  SI units.
"""
from __future__ import annotations

from dataclasses import dataclass

from ...errors import LmpdemError

from .bonds import BondLaw, BpmPythonBond, NoBonds, PluginBond, checker_arrays
from .contacts import AtomTypes, ContactLaw, GranularContact, PluginContact, contact_slots_for
from ..ids import BOND_TALLY, CONTACT_TALLY
from .records import BREAK_LOG, SLOTS_MIN, SLOTS_SPARE, BondState, BreakEvent, read_break_log

__all__ = ["AtomTypes", "BOND_LAWS", "BOND_TALLY", "BREAK_LOG", "BondLaw", "BondState", "BreakEvent",
           "CONTACT_LAWS", "CONTACT_TALLY", "ContactLaw", "Laws", "SLOTS_MIN", "SLOTS_SPARE",
           "checker_arrays", "contact_slots_for", "default_contact", "pick", "read_break_log"]


BOND_LAWS = {law.name: law for law in (PluginBond, BpmPythonBond)}
CONTACT_LAWS = {law.name: law for law in (PluginContact, GranularContact)}


@dataclass(frozen=True)
class Laws:
    bond: BondLaw
    contact: ContactLaw


def default_contact(bond_law: str) -> str:
    return BOND_LAWS[bond_law].default_contact


def check_ranks(model, nprocs: int) -> None:
    """Refuse, before anything runs, a bond law on more MPI ranks than it can use."""
    most = BOND_LAWS[model.bond_law].max_ranks
    if most is not None and nprocs > most:
        raise LmpdemError(f"model.bond_law = {model.bond_law!r} runs on {most} rank(s), this run has "
                          f"{nprocs}: run it without mpiexec, or use model.bond_law = 'plugin'")


def pick(scene, model) -> Laws:
    """The law objects of ``model`` for ``scene`` (a scene without bonds has no bond law)."""
    bond = BOND_LAWS[model.bond_law](scene, model) if scene.n_bonds else NoBonds(scene, model)
    return Laws(bond, CONTACT_LAWS[model.contact_law](scene, model))
