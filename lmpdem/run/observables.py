"""Observables of a run: each brings the LAMMPS commands it needs (groups, computes; they go
into the deck, so an exported deck defines them too) and reads named quantities back at an
output step.  ``read(sim, row)`` gets the quantities read so far at this step (observables are
read in order) and returns its own.  A user adds one to a test with
``UniaxialTest.add_observable``.  SI units.
"""
from __future__ import annotations

import math

import numpy as np

from ..model.scene import sphere_volume
from ..engine import ids
from .energy import TERMS, EnergyMeter, energy_commands


class Observable:
    def commands(self) -> list[str]:
        return []

    def read(self, sim, row: dict) -> dict:
        raise NotImplementedError

    def state(self) -> dict:
        """What a checkpoint must keep of this observable to resume it (JSON-able)."""
        return {}

    def restore(self, state: dict) -> None:
        pass


class PlateGauge(Observable):
    """Time, strain, stress, the plates' axial reactions and their relative displacement (from the
    apparatus' plate fixes, ``ids.PLATE_VECTOR``); see ``run.loading``."""

    def __init__(self, gauge):
        self.gauge = gauge

    def read(self, sim, row):
        eng, n, at = sim.engine, ids.PLATE_VECTOR.upto("displacement"), ids.PLATE_VECTOR.index
        top = eng.fix_vector(ids.PLATE_FIXES["top"], n)
        bot = eng.fix_vector(ids.PLATE_FIXES["bottom"], n)
        disp = float(top[at("displacement")]) - float(bot[at("displacement")])
        f_top, f_bot = float(top[at("force")]), float(bot[at("force")])
        return {"step": eng.step, "time": eng.time, "strain": disp / self.gauge.length,
                "stress": 0.5 * (-f_top + f_bot) / self.gauge.area,
                "force_top": f_top, "force_bottom": f_bot, "displacement": disp,
                "velocity_top": float(top[at("velocity")])}


class StressPeaks(Observable):
    """The largest |stress| and the first peak (``run.summary``'s definition) over every step,
    kept by LAMMPS (plugin fix ``lmpdem/peaks``), so neither depends on ``output.every``; the
    last row holds the run's values (and the steps they were reached at)."""

    def __init__(self, gauge):
        self.gauge = gauge

    def commands(self):
        from .summary import FIRST_PEAK_DROP, FIRST_PEAK_FLOOR

        top, bot = (ids.PLATE_VECTOR.ref(ids.PLATE_FIXES[end], "force") for end in ("top", "bottom"))
        return [f"variable {ids.STRESS_NOW} equal 0.5*(-{top}+{bot})/{self.gauge.area!r}",
                # plate forces only: no energy tally needed on every step
                f"fix {ids.PEAKS} all lmpdem/peaks 1 v_{ids.STRESS_NOW} {FIRST_PEAK_DROP!r} {FIRST_PEAK_FLOOR!r} "
                "tallies no"]

    def read(self, sim, row):
        peak, peak_step, first, first_step = sim.engine.fix_vector(ids.PEAKS, ids.PEAKS_VECTOR.upto("first_peak_step"))
        return {"peak_stress_every_step": peak, "peak_step": peak_step,
                "first_peak_stress_every_step": first, "first_peak_step": first_step}


def _id_list(ids) -> str:
    return " ".join(str(int(i)) for i in ids)


class _Gap(Observable):
    """The distance along x between the mean positions of two groups of grains (``ids``
    ``names``), and its start ``gap0`` [m]."""

    def __init__(self, names, sides, x):
        self.names, self.sides = names, sides
        self.gap0 = float(x[sides[1]].mean() - x[sides[0]].mean())

    def commands(self):
        cmds = []
        for name, sel in zip(self.names, self.sides):
            cmds += [f"group {name} id {_id_list(np.flatnonzero(sel) + 1)}",
                     f"compute {name} {name} reduce ave x"]
        return cmds

    def gap(self, sim) -> float:
        return sim.engine.global_scalar(self.names[1]) - sim.engine.global_scalar(self.names[0])


class LateralStrain(_Gap):
    """Mean lateral position of the specimen grains along both sides of the middle half of the
    height (a band of ``band`` from each side): lateral strain = change of the distance of the
    two means over its start; volumetric strain = axial + (dimension - 1) x lateral."""

    def __init__(self, scene, outline, band: float):
        x, h = scene.positions[:, 0], scene.positions[:, outline.axis]
        mid = (np.abs(h - 0.5 * outline.height) < 0.25 * outline.height) & (scene.role == 0)
        half = 0.5 * outline.width_at(h)
        centre = 0.5 * outline.width
        super().__init__(ids.EDGE_GROUPS, (mid & (x < centre - half + band), mid & (x > centre + half - band)), x)
        self.dimension = scene.dimension

    def read(self, sim, row):
        lateral = (self.gap(sim) - self.gap0) / self.gap0
        return {"lateral_strain": lateral,
                "volumetric_strain": row["strain"] + (self.dimension - 1) * lateral}


class CrackMouth(_Gap):
    """The crack-mouth opening displacement ``cmod`` [m] of a notched beam: the change of the
    distance between the specimen grains within ``band`` of the bottom face and of either edge
    of the mouth (``Outline.mouth``), as a clip gauge across the notch measures it."""

    def __init__(self, scene, outline, band: float):
        x, h = scene.positions[:, 0], scene.positions[:, outline.axis]
        lo, hi = outline.mouth()
        low = (h < band) & (scene.role == 0)
        super().__init__(ids.MOUTH_GROUPS, (low & (x <= lo) & (x > lo - band), low & (x >= hi) & (x < hi + band)), x)

    def read(self, sim, row):
        return {"cmod": self.gap(sim) - self.gap0}


class Interactions(Observable):
    """Unbonded contacts, intact and sliding bonds, broken bonds by mode, and the coordination
    number 2 x (bonds + contacts) / particles."""

    def read(self, sim, row):
        b = sim.bond_state()
        n_contacts = sim.laws.contact.count(sim.engine)
        interactions = b.intact + b.sliding + n_contacts
        return {"n_contacts": n_contacts, "n_bonds_intact": b.intact, "n_sliding": b.sliding,
                "n_broken_tension": b.n_tension, "n_broken_shear": b.n_shear,
                "coordination": 2.0 * interactions / sim.scene.n_particles}


class Energies(Observable):
    """Every term of the energy balance (``energy``) and its relative error."""

    TERMS = TERMS

    def __init__(self, scene, apparatus, laws):
        self.scene = scene
        self.apparatus = apparatus
        self.laws = laws
        self.meter = None

    def commands(self):
        return energy_commands(self.scene.dimension, self.scene.mass_2d) + self.laws.contact.energy_commands()

    def read(self, sim, row):
        if self.meter is None:
            self.meter = EnergyMeter(sim, self.apparatus)
            self.meter.ke0, self.meter.v0 = self.ke0, self.v0
        return self.meter.read()

    ke0 = v0 = None   # kinetic energy and top plate speed at the start (restored on resume)

    def state(self):
        m = self.meter if self.meter is not None else self
        return {"ke0": m.ke0, "v0": m.v0}

    def restore(self, state):
        self.ke0, self.v0 = state["ke0"], state["v0"]


class QuasiStatic(Observable):
    """Indicators of a quasi-static run: the inertial number I = rate x d50 x sqrt(rho / p), p the
    mean stress (NaN below 1 kPa), and the ratio of the kinetic energy gained to the elastic
    energy stored."""

    def __init__(self, scene, strain_rate: float, d50: float):
        self.rho = float(np.mean(scene.masses() / sphere_volume(scene.radii)))
        self.strain_rate = strain_rate
        self.d50 = d50
        self.dimension = scene.dimension

    def read(self, sim, row):
        p = abs(row["stress"]) / self.dimension
        inertial = self.strain_rate * self.d50 * math.sqrt(self.rho / p) if p > 1e3 else math.nan
        ratio = row["dE_kin"] / row["E_elastic"] if row["E_elastic"] > 0 else math.nan
        return {"inertial_number": inertial, "kinetic_elastic_ratio": ratio}


class Snapshot:
    """Full state at one step: per-atom arrays (ids, positions, velocities, spins, orientations
    (unit quaternions w, i, j, k: the rotation since the start), radii, types, roles, phases) and
    the bond and contact lists with their forces, as the laws supply them."""

    def commands(self, laws) -> list[str]:
        return laws.bond.snapshot_commands() + laws.contact.snapshot_commands()

    def arrays(self, sim) -> dict:
        a = sim.engine.snapshot("x", "v", "omega", "quat", "radius", "type", "molecule")
        out = {"id": a["id"], "x": a["x"], "v": a["v"], "omega": a["omega"], "quat": a["quat"],
               "radius": a["radius"], "type": a["type"], "role": a["molecule"],
               "phase": sim.scene.phase[a["id"] - 1]}
        out.update(sim.laws.bond.snapshot(sim.engine))
        out.update(sim.laws.contact.snapshot(sim.engine))
        return out
