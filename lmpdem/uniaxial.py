"""Uniaxial compression and tension of a specimen: the main job of the package.

``UniaxialTest(specimen, loading, model, ...).run("out.h5")`` builds the deck (the specimen's
plate model, energy tallies), runs it with an output every ``every`` steps, writes the results file and
returns the summary.  At every output: strain, stress, lateral and volumetric strain, contacts,
intact and broken bonds by mode, coordination number, every energy term and the balance error,
and the quasi-static indicators (inertial number and kinetic/elastic energy ratio).  SI units.
"""
from __future__ import annotations

import dataclasses
import math
import time
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from . import __version__
from .deck import AtomTypes, Model, network_limit
from .energy import EnergyMeter, energy_commands, granular_commands
from .errors import check_int, check_range
from .plates import (PLATE_FIXES, Gauge, UniaxialLoading, plate_commands, plate_velocity,
                     uniaxial_stages, wall_springs)
from .recorders import HDF5Recorder, ProgressBar
from .simulation import Simulation
from .specimen import Specimen
from .timestep import choose_timestep

EDGE_GROUPS = ("lmpdem_edge_lo", "lmpdem_edge_hi")
SNAP_BONDS = ("lmpdem_snap_bond", "lmpdem_snap_bprop")
SNAP_CONTACTS = "lmpdem_snap_contact"


@dataclass(frozen=True)
class RunOutput:
    """every: steps between outputs (default: about 400 outputs over the run);
    snapshots: strains (absolute values) at which full snapshots are stored;
    dump_every: also write a LAMMPS dump (MDAnalysis / OVITO) every N steps (0: none)."""

    every: int | None = None
    snapshots: tuple = ()
    dump_every: int = 0
    progress: bool = True

    def __post_init__(self):
        if self.every is not None:
            check_int("output.every", self.every, 1)
        check_int("output.dump_every", self.dump_every, 0)


def _id_list(ids) -> str:
    return " ".join(str(int(i)) for i in ids)


class UniaxialTest:
    def __init__(self, specimen: Specimen, loading: UniaxialLoading, model: Model,
                 output: RunOutput = RunOutput(), depth_2d: float | None = None,
                 density_scaling: float = 1.0, attrs: dict | None = None):
        self.specimen = specimen
        self.loading = loading
        self.output = output
        self.density_scaling = check_range("model.density_scaling", density_scaling, 1.0, 1e12)
        spec = specimen.spec
        o = spec.outline
        scene = specimen.scene
        if density_scaling != 1.0:
            scene = dataclasses.replace(scene, mass=scene.masses() * density_scaling,
                                        interactions=scene.interactions)
        self.scene = scene
        self.depth_2d = depth_2d if depth_2d is not None else spec.grading.d50
        self.plates = spec.plates
        self.plates.check_mode(loading.mode)
        self.gauge = Gauge.of(o, spec.plate_t, self.depth_2d)
        # E_c of each grain against a platen: the phase's contact with the plate phase
        plate = spec.phases.plate_phase
        wall_e = np.array([scene.interactions(int(p), plate).E_c for p in range(len(scene.phases))])
        ground = wall_springs(self.plates, o, scene.positions, scene.radii, wall_e[scene.phase])
        self.limit = network_limit(scene, None if ground is None else (*ground, o.axis))
        dt = choose_timestep(self.limit, model.timestep, model.timestep_safety)
        self.model = dataclasses.replace(model, timestep=dt)
        types = AtomTypes.build(scene, self.model.contact_law == "granular", self.model.contact_classes)
        self.wall_moduli = wall_e[types.phase].tolist()
        self.stages = uniaxial_stages(loading, self.plates, self.gauge, o.dimension, dt,
                                      self.model.damping)
        self.total_steps = sum(s.steps for s in self.stages)
        self.every = output.every or max(1, self.total_steps // 400)
        self.attrs = dict(attrs or {})

    # -- deck extras ------------------------------------------------------------------------------
    def _extra_commands(self) -> list[str]:
        sc, o = self.scene, self.specimen.spec.outline
        cmds = energy_commands(sc.dimension, sc.mass_2d)
        cmds += plate_commands(self.plates, o, plate_velocity(self.loading, self.gauge),
                               self.wall_moduli)
        if self.model.contact_law == "granular":
            cmds += granular_commands()
        # lateral strain: mean x of the specimen grains along both sides of the middle half
        x, h = sc.positions[:, 0], sc.positions[:, o.axis]
        mid = (np.abs(h - 0.5 * o.height) < 0.25 * o.height) & (sc.role == 0)
        half = 0.5 * o.width_at(h)
        centre = 0.5 * o.width
        band = self.specimen.spec.grading.d_max
        lo = mid & (x < centre - half + band)
        hi = mid & (x > centre + half - band)
        self.edge_width0 = float(x[hi].mean() - x[lo].mean())
        for name, sel in zip(EDGE_GROUPS, (lo, hi)):
            cmds += [f"group {name} id {_id_list(np.flatnonzero(sel) + 1)}",
                     f"compute {name} {name} reduce ave x"]
        if self.scene.n_bonds and self.model.bond_law == "plugin":
            # F_n, |F_s|, state, id_A, id_B of every bond still in the list (intact or sliding)
            cmds.append(f"compute {SNAP_BONDS[0]} all bond/local b1 b2 b3 b5 b6")
        elif self.scene.n_bonds:
            cmds += [f"compute {SNAP_BONDS[0]} all bond/local dist",
                     f"compute {SNAP_BONDS[1]} all property/local batom1 batom2"]
        if self.model.contact_law == "plugin":
            cmds.append(f"compute {SNAP_CONTACTS} all lmpdem/contact/local")
        # the same quantities in LAMMPS' own log, for decks run by lmp (API runs log nothing)
        thermo = ["step", "time"] + [f"f_{fid}[{k}]" for fid in PLATE_FIXES.values() for k in (1, 2, 4)]
        if self.scene.n_bonds and self.model.bond_law == "plugin":
            from .deck import BOND_TALLY

            thermo += [f"c_{BOND_TALLY}[{k}]" for k in (1, 2, 3, 5, 7, 8)]
        cmds += [f"thermo_style custom {' '.join(thermo)}", "thermo_modify format float %.15g",
                 f"thermo {self.every}"]
        if self.output.dump_every:
            cmds += [f"dump lmpdem_dump all custom {self.output.dump_every} dump.lammpstrj "
                     "id type mol x y z radius vx vy vz fx fy fz",
                     "dump_modify lmpdem_dump sort id"]
        return cmds

    # -- state at an output step -------------------------------------------------------------
    def _state(self, sim, meter) -> dict:
        eng = sim.engine
        top = eng.fix_vector(PLATE_FIXES["top"], 4)  # W, reaction, velocity, displacement
        bot = eng.fix_vector(PLATE_FIXES["bottom"], 4)
        disp = float(top[3]) - float(bot[3])
        strain = disp / self.gauge.length
        f_top, f_bot = float(top[1]), float(bot[1])
        stress = 0.5 * (-f_top + f_bot) / self.gauge.area
        width = eng.global_scalar(EDGE_GROUPS[1]) - eng.global_scalar(EDGE_GROUPS[0])
        lateral = (width - self.edge_width0) / self.edge_width0
        dim = self.scene.dimension
        e = meter.read()
        b = sim.bond_tally()
        n_contacts = 0
        if sim.model.contact_law == "plugin":
            from .deck import CONTACT_TALLY

            n_contacts = int(eng.global_vector(CONTACT_TALLY)[3])
        n = self.scene.n_particles
        interactions = b["intact"] + b["sliding"] + n_contacts
        rho = float(np.mean(self.scene.masses() / (4 / 3 * np.pi * self.scene.radii**3)))
        p = abs(stress) / dim
        inertial = self.loading.strain_rate * self.specimen.spec.grading.d50 * math.sqrt(rho / p) \
            if p > 1e3 else math.nan
        row = {"step": eng.step, "time": eng.time, "strain": strain, "stress": stress,
               "force_top": f_top, "force_bottom": f_bot, "displacement": disp,
               "lateral_strain": lateral, "volumetric_strain": strain + (dim - 1) * lateral,
               "n_contacts": n_contacts, "n_bonds_intact": b["intact"], "n_sliding": b["sliding"],
               "n_broken_tension": b["n_tension"], "n_broken_shear": b["n_shear"],
               "coordination": 2.0 * interactions / n,
               "inertial_number": inertial,
               "kinetic_elastic_ratio": e["dE_kin"] / e["E_elastic"] if e["E_elastic"] > 0 else math.nan}
        for k in ("W", "E_n_bond", "E_s_bond", "E_n_contact", "E_s_contact", "E_wall", "E_kin_trans",
                  "E_kin_rot", "dE_kin", "D_friction", "D_damping", "D_broken", "E_elastic",
                  "E_internal", "balance_error"):
            row[k] = e[k]
        return row

    def _snapshot(self, sim, rec, row):
        a = sim.engine.snapshot("x", "v", "omega", "radius", "type", "molecule")
        arrays = {"id": a["id"], "x": a["x"], "v": a["v"], "omega": a["omega"], "radius": a["radius"],
                  "type": a["type"], "role": a["molecule"]}
        if self.scene.n_bonds and self.model.bond_law == "plugin":
            b = sim.engine.local_array(SNAP_BONDS[0])
            b = b[b[:, 2] > 0]
            arrays["bonds"] = b[:, 3:5].astype(np.int64)
            arrays["bond_force"] = b[:, 0:2]
            arrays["bond_state"] = b[:, 2].astype(np.int8)
        elif self.scene.n_bonds:
            arrays["bonds"] = sim.engine.local_array(SNAP_BONDS[1]).astype(np.int64).reshape(-1, 2)
        if self.model.contact_law == "plugin":
            c = sim.engine.local_array(SNAP_CONTACTS)
            arrays["contacts"] = c[:, 0:2].astype(np.int64)
            arrays["contact_force"] = c[:, 2:4]
        rec.snapshot({"step": row["step"], "time": row["time"], "strain": row["strain"],
                      "stress": row["stress"]}, arrays)

    # -- the run ----------------------------------------------------------------------------------
    def run(self, h5path, workdir=None) -> dict:
        h5path = Path(h5path)
        h5path.parent.mkdir(parents=True, exist_ok=True)
        workdir = Path(workdir) if workdir else h5path.with_suffix(".run")
        sim = Simulation(self.scene, self.model, self.stages, workdir=workdir,
                         outputs=self._extra_commands(), limit=self.limit)
        rank = sim.engine.rank
        meter = EnergyMeter(sim, self.plates)
        attrs = {
            "lmpdem_version": __version__, "lammps_version": str(sim.lmp.version()),
            "bond_law": self.model.bond_law, "contact_law": self.model.contact_law,
            "timestep": self.model.timestep, "stability_limit_dt": self.limit.dt_limit,
            "stability_limit_exact": int(self.limit.exact), "timestep_safety": self.model.timestep_safety,
            "density_scaling": self.density_scaling, "damping": self.model.damping,
            "mode": self.loading.mode, "strain_rate": self.loading.strain_rate,
            "plates": self.plates.model, "plate_thickness": self.specimen.spec.plate_t,
            "final_strain": self.loading.strain_limit, "stop_fraction": self.loading.stop_fraction,
            "gauge_length": self.gauge.length, "area": self.gauge.area, "depth_2d": self.depth_2d,
            "dimension": self.scene.dimension, "n_particles": self.scene.n_particles,
            "n_bonds": self.scene.n_bonds, "output_every": self.every,
            "specimen_stats": self.specimen.stats, "workdir": str(workdir),
            **self.attrs}
        rec = HDF5Recorder(h5path, attrs, rank)
        bar = ProgressBar(self.total_steps, rank=rank) if self.output.progress else None
        snaps = sorted(abs(float(s)) for s in self.output.snapshots)
        state = {"peak": 0.0, "peak_strain": 0.0, "n_breaks": 0, "reason": "final strain", "max_err": 0.0}
        t0 = time.perf_counter()

        def observe(s):
            row = self._state(s, meter)
            row["wall_time"] = time.perf_counter() - t0
            events = s.break_events()
            new = events[state["n_breaks"]:]
            state["n_breaks"] = len(events)
            rec.record(row, new)
            state["max_err"] = max(state["max_err"], row["balance_error"])
            while snaps and abs(row["strain"]) >= snaps[0]:
                snaps.pop(0)
                self._snapshot(s, rec, row)
            if bar:
                bar.update(row["step"], row["strain"], row["stress"], len(events))
            mag = abs(row["stress"])
            if mag > state["peak"]:
                state["peak"], state["peak_strain"] = mag, row["strain"]
            if self.loading.stop_fraction > 0 and state["peak"] > 0 and \
                    mag < self.loading.stop_fraction * state["peak"] and \
                    abs(row["strain"]) > abs(state["peak_strain"]):
                state["reason"] = f"stress below {self.loading.stop_fraction:g} x peak"
                return True
            return False

        sim.observe(observe, every=self.every)
        try:
            sim.run()
        finally:
            wall = time.perf_counter() - t0
            if bar:
                bar.close()
            steps = sim.step
            sim.close()
            rec.finish({"wall_time_s": wall, "steps": steps, "stop_reason": state["reason"],
                        "energy_balance_error_max": state["max_err"], "complete": 1})
        from .results import summary

        return summary(h5path)
