"""Contact laws of unbonded pairs: lmpdem's pair style (``plugin``) and pair_style granular
(``granular``)."""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ... import portable
from ...errors import ParameterError
from ..ids import CONTACT_TALLY, GRANULAR_PAIRS, GRANULAR_TYPES, SNAP_CONTACTS
from ..commands import num
from .records import MAX_ATOM_TYPES, SLOTS_GAP, SLOTS_MIN, SLOTS_SPARE


# -- contact laws --------------------------------------------------------------------------------
@dataclass(frozen=True)
class AtomTypes:
    """Atom type of every particle: one per phase (plugin contact) or per (phase, radius)."""

    of_particle: np.ndarray     # (N,) 1-based
    phase: np.ndarray           # (ntypes,) phase of each type
    radius: np.ndarray          # (ntypes,) radius of each type (nan if radii vary in the type)

    @property
    def count(self) -> int:
        return len(self.phase)


class ContactLaw:
    name = ""
    #: LAMMPS' newton_pair: "on" where the pair style adds forces to ghost atoms, which the
    #: reverse communication of every step then sends to their owners
    newton_pair = "on"

    def __init__(self, scene, model):
        self.scene = scene
        self.model = model

    def types(self) -> AtomTypes:
        nphase = len(self.scene.phases)
        return AtomTypes(self.scene.phase + 1, np.arange(nphase), np.full(nphase, np.nan))

    def pair_style(self, stages) -> str:
        raise NotImplementedError

    def coeffs(self, types: AtomTypes) -> list[str]:
        raise NotImplementedError

    def after_coeffs(self) -> list[str]:
        return []

    def energy_commands(self) -> list[str]:
        """What ``energies`` reads besides the deck's own computes."""
        return []

    def elastic_energy_expression(self) -> str | None:
        """The contacts' stored elastic energy as a LAMMPS formula (None: not known to LAMMPS)."""
        return None

    def energies(self, sim) -> tuple[float, float, float]:
        """(normal, tangential) elastic energy of the contacts [J] and their cumulative slip
        dissipation [J] (NaN where the law tallies none)."""
        raise NotImplementedError

    def count(self, engine) -> int:
        """Number of unbonded contacts (0 where the law does not count them)."""
        return 0

    def snapshot_commands(self) -> list[str]:
        return []

    def snapshot(self, engine) -> dict:
        return {}


class PluginContact(ContactLaw):
    """lmpdem/contact: K_n from the actual radii, the bond's tangential law, Coulomb friction."""

    name = "plugin"
    # required by the style (half list without newton: forces on owned atoms only, nothing to
    # send back; with newton_bond off too LAMMPS skips the reverse communication of every step)
    newton_pair = "off"

    def pair_style(self, stages):
        return f"pair_style lmpdem/contact slots {self.model.contact_slots or contact_slots_for(self.scene, stages)}"

    def coeffs(self, types):
        out = []
        for a in range(types.count):
            for b in range(a, types.count):
                it = self.scene.interactions(int(types.phase[a]), int(types.phase[b]))
                out.append(f"pair_coeff {a + 1} {b + 1} {num(it.E_c)} {num(it.nu_c)} {num(it.tan_mu)}")
        return out

    def after_coeffs(self):
        return [f"compute {CONTACT_TALLY} all lmpdem/contact"]

    def elastic_energy_expression(self):
        return f"c_{CONTACT_TALLY}[1]+c_{CONTACT_TALLY}[2]"

    def energies(self, sim):
        c = sim.engine.global_vector(CONTACT_TALLY)
        return float(c[0]), float(c[1]), float(c[2])

    def count(self, engine):
        return int(engine.global_vector(CONTACT_TALLY)[3])

    def snapshot_commands(self):
        return [f"compute {SNAP_CONTACTS} all lmpdem/contact/local"]

    def snapshot(self, engine):
        c = engine.local_array(SNAP_CONTACTS)
        return {"contacts": c[:, 0:2].astype(np.int64), "contact_force": c[:, 2:4]}


class GranularContact(ContactLaw):
    """pair_style granular hooke + linear_history: K_n constant per type pair, so every distinct
    (phase, radius) gets its own type (exact), or radii are binned (``Numerics.contact_classes``,
    settling only).  Tallies no slip work."""

    name = "granular"

    def types(self):
        sc, classes = self.scene, self.model.contact_classes
        if classes is not None:
            # approximate stiffness: radii binned in log space, K_n from each bin's mean radius
            r = sc.radii
            edges = portable.geomspace(float(r.min()), float(r.max()) * (1 + 1e-12), classes + 1)
            b = np.clip(np.searchsorted(edges, r, side="right") - 1, 0, classes - 1)
            keys = sc.phase * classes + b
            uniq, inv = np.unique(keys, return_inverse=True)
            rep = portable.exp([np.mean(portable.log(r[keys == k])) for k in uniq])
            return AtomTypes(inv.reshape(-1) + 1, uniq // classes, rep)
        keys = np.stack([sc.phase.astype(float), sc.radii], axis=1)
        uniq, inv = np.unique(keys, axis=0, return_inverse=True)
        if len(uniq) > MAX_ATOM_TYPES:
            raise ParameterError(
                f"the granular contact law needs one atom type per distinct radius: {len(uniq)} "
                f"(phase, radius) pairs exceed {MAX_ATOM_TYPES}; snap radii to size classes "
                "(specimen.size_class_ratio) or use model.contact_law = 'plugin'")
        return AtomTypes(inv.reshape(-1) + 1, uniq[:, 0].astype(int), uniq[:, 1])

    def pair_style(self, stages):
        return "pair_style granular"

    def coeffs(self, types):
        out = []
        for a in range(types.count):
            for b in range(a, types.count):
                it = self.scene.interactions(int(types.phase[a]), int(types.phase[b]))
                kn = float(it.kn(types.radius[a], types.radius[b]))
                out.append(f"pair_coeff {a + 1} {b + 1} hooke {num(kn)} 0 tangential linear_history "
                           f"{num(it.nu_c * kn)} 0 {num(it.tan_mu)} damping mass_velocity")
        return out

    def energy_commands(self):
        # the pair forces and the type ids of each pair (defined only where energies are read:
        # with breaking BPM bonds these two computes crashed LAMMPS in runs that never read them)
        return [f"compute {GRANULAR_PAIRS} all pair/local dist force p1 p2 p3",
                f"compute {GRANULAR_TYPES} all property/local ptype1 ptype2 cutoff radius"]

    def energies(self, sim):
        """F_n^2/2K_n + |F_t|^2/2K_t with the coefficients of each pair's types (NaN if the two
        local lists do not line up); no slip tally (NaN)."""
        eng = sim.engine
        a = eng.local_array(GRANULAR_PAIRS)
        t = eng.local_array(GRANULAR_TYPES)
        touching = a[:, 1] != 0 if len(a) else np.zeros(0, bool)
        if len(a) == 0 or not touching.any():
            return 0.0, 0.0, math.nan
        if len(t) != len(a):
            return math.nan, math.nan, math.nan
        types = sim.deck.meta.types
        ia, ib = t[:, 0].astype(int) - 1, t[:, 1].astype(int) - 1
        inter = [self.scene.interactions(int(types.phase[p]), int(types.phase[q])) for p, q in zip(ia, ib)]
        kn = np.array([it.kn(types.radius[p], types.radius[q]) for it, p, q in zip(inter, ia, ib)])
        nu = np.array([it.nu_c for it in inter])
        fn = a[:, 1]
        ft2 = np.sum(a[:, 2:5] ** 2, axis=1)
        en = float(np.sum(fn**2 / (2 * kn)))
        es = float(np.sum(np.where(nu > 0, ft2 / (2 * np.where(nu > 0, nu * kn, 1.0)), 0.0)))
        return en, es, math.nan


def contact_slots_for(scene, stages) -> int:
    """History slots per atom for pair lmpdem/contact: the most unbonded pairs of one atom that
    touch or nearly touch (gap below SLOTS_GAP x R_min) at the start, plus SLOTS_SPARE, at least
    SLOTS_MIN.  Pairs inside one plate never interact (neigh_modify exclude: operations that
    ``separate`` their roles) and do not count.  Dense polydisperse 3D packings (V_I > 64 %:
    spheres overlap) need far more than 24 where specimen grains meet an unbonded plate."""
    from ...model.scene import touching_pairs

    near = touching_pairs(scene.positions, scene.radii, SLOTS_GAP)
    if len(near) and scene.n_bonds:
        n = np.int64(scene.n_particles)
        b = np.sort(scene.bonds, axis=1)
        near = near[~np.isin(near[:, 0] * n + near[:, 1], b[:, 0] * n + b[:, 1])]
    separate = {scene.roles.index(r) for st in stages for op in st.add.values()
                if op.separates for r in op.roles}
    if len(near) and separate:
        ra, rb = scene.role[near[:, 0]], scene.role[near[:, 1]]
        near = near[~((ra == rb) & np.isin(ra, list(separate)))]
    most = int(np.bincount(near.ravel()).max()) if len(near) else 0
    return max(SLOTS_MIN, most + SLOTS_SPARE)
