"""Energy bookkeeping: every term of W = E_e + E_k + D_friction + D_damping + D_broken.

W        external work of the plates on the specimen (fix lmpdem/work or lmpdem/platen,
         trapezoid rule)
E_e      elastic energy stored in bonds and contacts, normal and tangential parts, and in the
         grains' contacts with platens (plates.model "wall")
E_k      kinetic energy, translational and rotational (I = 2/5 m r^2; 2D discs 1/2 m r^2),
         counted from its value at the start (the top plate moves from step 0); the axial
         kinetic energy of driven plate grains is left out where their speed changes
         (adaptive loading): the drive sets it, no force of the specimen does work for it
D_*      cumulative dissipation: frictional sliding (sliding bonds and contacts), Cundall
         damping (fix lmpdem/damping), and energy released by broken bonds
D_damping_yade  the damping as YADE's NewtonIntegrator books it (gamma |F_k| |v_k| dt per
         component, the driven components of plate grains included, where the force removed
         does no work): not a term of the balance, the paper's numerical damping D_n as its code
         counted it (``summary``'s ``energy_shares_yade_at_peak``)
The relative balance error is |W - (E_e + dE_k + D)| / max(|W|, E_e + dE_k + D).
Each term comes from the law objects (``engine.laws``): with granular contacts the frictional
dissipation of contacts is not tallied (NaN); with bond_law "bpm-python" the bond terms come
from the Python-side criterion.  SI units (J).
"""
from __future__ import annotations

import math

from ..engine import ids
from ..model.scene import inertia_factor

TERMS = ("W", "E_n_bond", "E_s_bond", "E_n_contact", "E_s_contact", "E_wall", "E_kin_trans",
         "E_kin_rot", "dE_kin", "D_friction", "D_damping", "D_broken", "D_damping_yade", "E_elastic",
         "E_internal", "balance_error")


def energy_commands(dimension: int, mass_2d: str) -> list[str]:
    """Computes the bookkeeping reads (kinetic energies); the plates' work comes from the
    apparatus' fixes."""
    f = inertia_factor(dimension, mass_2d)
    w = f"c_{ids.EROT_OMEGA}"
    return [f"compute {ids.KE} all ke",
            f"compute {ids.EROT_OMEGA} all property/atom omegax omegay omegaz",
            f"variable {ids.EROT_ATOM} atom {f!r}*mass*radius^2*({w}[1]^2+{w}[2]^2+{w}[3]^2)/2",
            f"compute {ids.EROT} all reduce sum v_{ids.EROT_ATOM}"]


class EnergyMeter:
    """Reads every term from a running Simulation (collective under MPI).

    apparatus: None (no plate fixes: W = 0), or the ``lmpdem.apparatus.Apparatus`` of a test."""

    def __init__(self, sim, apparatus=None):
        self.sim = sim
        self.apparatus = apparatus
        self.ke0 = None
        self.v0 = None   # top plate speed at the start [m/s]
        self.m_top = apparatus.driven_mass(sim.scene) if apparatus is not None else 0.0

    def read(self) -> dict:
        sim, eng = self.sim, self.sim.engine
        b = sim.bond_state()
        e = dict.fromkeys(TERMS, 0.0)
        e["E_n_bond"], e["E_s_bond"], e["D_broken"] = b.E_n, b.E_s, b.D_broken
        e["E_n_contact"], e["E_s_contact"], slip = sim.laws.contact.energies(sim)
        e["D_friction"] = b.D_friction + slip   # NaN where the contact law tallies no slip
        e["E_kin_trans"] = eng.global_scalar(ids.KE)
        e["E_kin_rot"] = eng.global_scalar(ids.EROT)
        if sim.model.damping > 0 or sim.model.alpha_angular > 0:
            e["D_damping"] = eng.fix_scalar(ids.DAMP)
            e["D_damping_yade"] = float(eng.fix_vector(ids.DAMP, ids.DAMP_VECTOR.upto("yade"))[-1])
        if self.apparatus is not None:
            e["W"] = self.apparatus.work(eng)
            for term, value in self.apparatus.energies(eng, sim.model.damping).items():
                e[term] += value
        ke = e["E_kin_trans"] + e["E_kin_rot"]
        v = 0.0
        if self.m_top:
            v = float(eng.fix_vector(ids.PLATE_FIXES["top"], ids.PLATE_VECTOR.upto("velocity"))[-1])
        if self.ke0 is None:
            self.ke0, self.v0 = ke, v
        # zero at constant rate: the driven plate's kinetic energy is no state of the specimen
        e["dE_kin"] = ke - self.ke0 - 0.5 * self.m_top * (v * v - self.v0 * self.v0)
        stored = e["E_n_bond"] + e["E_s_bond"] + e["E_n_contact"] + e["E_s_contact"] + e["E_wall"]
        internal = stored + e["dE_kin"] + e["D_damping"] + e["D_broken"] + \
            (0.0 if math.isnan(e["D_friction"]) else e["D_friction"])
        e["E_elastic"] = stored
        e["E_internal"] = internal
        scale = max(abs(e["W"]), abs(internal))
        e["balance_error"] = abs(e["W"] - internal) / scale if scale > 0 else 0.0
        return e
