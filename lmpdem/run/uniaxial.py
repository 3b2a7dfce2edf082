"""Uniaxial compression and tension of a specimen: the main job of the package.

``UniaxialTest(specimen, loading, model, output).run("out.h5")`` composes a run from parts: the
plates' loading (``loading``: stages and plate fixes), observables that bring their own LAMMPS
commands and read named quantities (``observables``: strain and stress, lateral strain, contacts
and bonds, every energy term, quasi-static indicators) and reporters with their own triggers
(``reporters``: the results file's series and snapshots, the progress bar, LAMMPS' log and
dumps, the stop rule).  ``add_observable`` / ``add_reporter`` extend a test without editing the
package.  ``deck()`` is the deck the run executes (and ``lmpdem export`` writes).  SI units.
"""
from __future__ import annotations

import dataclasses
import time
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from .._version import __version__
from ..engine.deck import Deck, build
from ..engine.laws import pick
from ..engine.settings import Model, resolve_timestep
from ..engine.simulation import Simulation
from ..params import check, param
from ..specimen.builder import Specimen
from .loading import Gauge, UniaxialLoading, plate_commands, plate_velocity, uniaxial_stages, wall_springs
from .observables import Energies, Interactions, LateralStrain, PlateGauge, QuasiStatic, Snapshot
from .reporters import DumpWriter, ProgressBar, SeriesWriter, SnapshotWriter, StopBelowPeak, ThermoLog
from .results import ResultsFile
from .summary import summary


@dataclass(frozen=True)
class RunOutput:
    """What a run records and how often (SI units)."""

    every: int | None = param(None, "steps between outputs (default: about 400 over the run)", lo=1)
    snapshots: tuple[float, ...] = param((), "strains (magnitudes) at which full snapshots are stored", lo=0)
    dump_every: int = param(0, "also write a LAMMPS dump (dump.lammpstrj for MDAnalysis/OVITO; "
                            "pair/cluster scenes: forces.dump) every N steps (0: none)", lo=0)
    fluctuation_window: int = param(0, "steps k after each snapshot at which the grains' positions "
                                    "are stored too (x_window: displacement fluctuations and "
                                    "vortices, lmpdem analyze; the paper's k = 1000); 0: none", lo=0)
    progress: bool = param(True, "progress bar on stderr")
    depth_2d: float | None = param(None, "2D stress depth: stress = force / (width x depth_2d); "
                                   "default d50 (docs/conventions.md)", "m", lo=0, lo_open=True)

    def __post_init__(self):
        check(self, "output")


class Run:
    """A test while it runs: the simulation, the results file and the row of the current step
    (computed once per step, whichever reporter asks first)."""

    def __init__(self, test: "UniaxialTest", sim: Simulation, file: ResultsFile):
        self.test = test
        self.sim = sim
        self.file = file
        self.laws = sim.laws
        self.rank = sim.engine.rank
        self.snapshot = test.snapshot
        self.t0 = time.perf_counter()
        self._row = None

    def row(self) -> dict:
        step = self.sim.step
        if self._row is None or self._row["step"] != step:
            row = {}
            for obs in self.test.observables:
                row.update(obs.read(self.sim, row))
            row["wall_time"] = time.perf_counter() - self.t0
            self._row = row
        return self._row


class UniaxialTest:
    def __init__(self, specimen: Specimen, loading: UniaxialLoading, model: Model = Model(),
                 output: RunOutput = RunOutput(), attrs: dict | None = None):
        self.specimen = specimen
        self.loading = loading
        self.output = output
        spec = specimen.spec
        o = spec.outline
        scene = specimen.scene
        if model.density_scaling != 1.0:
            scene = dataclasses.replace(scene, mass=scene.masses() * model.density_scaling,
                                        interactions=scene.interactions)
        self.scene = scene
        self.depth_2d = output.depth_2d if output.depth_2d is not None else spec.grading.d50
        self.plates = spec.plates
        self.plates.check_mode(loading.mode)
        self.gauge = Gauge.of(o, spec.plate_t, self.depth_2d)
        # E_c of each grain against a platen: the phase's contact with the plate phase
        plate = spec.phases.plate_phase
        wall_e = np.array([scene.interactions(int(p), plate).E_c for p in range(len(scene.phases))])
        ground = wall_springs(self.plates, o, scene.positions, scene.radii, wall_e[scene.phase])
        self.timestep = resolve_timestep(scene, model, None if ground is None else (*ground, o.axis))
        self.model = dataclasses.replace(model, timestep=self.timestep.dt)
        self.laws = pick(scene, self.model)
        self.wall_moduli = wall_e[self.laws.contact.types().phase].tolist()
        self.stages = uniaxial_stages(loading, self.plates, self.gauge, o.dimension,
                                      self.timestep.dt, self.model.damping)
        self.total_steps = sum(s.steps for s in self.stages)
        self.every = output.every or max(1, self.total_steps // 400)
        self.attrs = dict(attrs or {})
        self.observables = [PlateGauge(self.gauge), LateralStrain(scene, o, spec.grading.d_max),
                            Interactions(), Energies(scene, self.plates, self.laws),
                            QuasiStatic(scene, loading.strain_rate, spec.grading.d50)]
        self.snapshot = Snapshot()
        self.reporters = [SeriesWriter(self.every), SnapshotWriter(self.every, output.snapshots,
                                                                   output.fluctuation_window)]
        if output.progress:
            self.reporters.append(ProgressBar(self.every, self.total_steps))
        self.reporters.append(ThermoLog(self.every))
        if output.dump_every:
            self.reporters.append(DumpWriter(output.dump_every))
        self.stop = StopBelowPeak(self.every, loading.stop_fraction, self.gauge.area) \
            if loading.stop_fraction > 0 else None

    def add_observable(self, observable) -> None:
        """Record the quantities of ``observable`` at every output (after the built-in ones)."""
        self.observables.append(observable)

    def add_reporter(self, reporter) -> None:
        """Hand the output rows to ``reporter`` at its trigger (before the stop rule)."""
        self.reporters.append(reporter)

    def _parts(self) -> list:
        return self.reporters + ([self.stop] if self.stop else [])

    def commands(self) -> list[str]:
        """The deck lines of the test: plate fixes, observables, snapshots, reporters."""
        cmds = plate_commands(self.plates, self.specimen.spec.outline,
                              plate_velocity(self.loading, self.gauge), self.wall_moduli)
        for obs in self.observables:
            cmds += obs.commands()
        cmds += self.snapshot.commands(self.laws)
        for rep in self._parts():
            cmds += rep.commands(self)
        return cmds

    def deck(self) -> Deck:
        return build(self.scene, self.model, self.stages, self.commands(), timestep=self.timestep)

    def _attrs(self, sim, workdir) -> dict:
        m, lo = self.model, self.loading
        return {
            "lmpdem_version": __version__, "lammps_version": str(sim.lmp.version()),
            "bond_law": m.bond_law, "contact_law": m.contact_law,
            "timestep": m.timestep, "stability_limit_dt": self.timestep.limit.dt_limit,
            "stability_limit_exact": int(self.timestep.limit.exact), "timestep_safety": m.timestep_safety,
            "density_scaling": m.density_scaling, "damping": m.damping,
            "mode": lo.mode, "strain_rate": lo.strain_rate,
            "plates": self.plates.model, "plate_thickness": self.specimen.spec.plate_t,
            "final_strain": lo.strain_limit, "stop_fraction": lo.stop_fraction,
            "gauge_length": self.gauge.length, "area": self.gauge.area, "depth_2d": self.depth_2d,
            "dimension": self.scene.dimension, "n_particles": self.scene.n_particles,
            "n_bonds": self.scene.n_bonds, "output_every": self.every,
            "specimen_stats": self.specimen.stats, "workdir": str(workdir), **self.attrs}

    def run(self, h5path, workdir=None) -> dict:
        """Run the test into results file ``h5path`` (its run folder: ``workdir``, default
        ``h5path`` with suffix .run); returns the summary."""
        h5path = Path(h5path)
        h5path.parent.mkdir(parents=True, exist_ok=True)
        workdir = Path(workdir) if workdir else h5path.with_suffix(".run")
        sim = Simulation(self.scene, self.model, self.stages, workdir=workdir,
                         outputs=self.commands(), timestep=self.timestep)
        run = Run(self, sim, ResultsFile(h5path, self._attrs(sim, workdir), sim.engine.rank))
        for rep in self._parts():
            if rep.trigger is not None:
                sim.observe(lambda s, rep=rep: rep.report(run, run.row()), trigger=rep.trigger)
            rep.start(run)
        try:
            sim.run()
        finally:
            wall = time.perf_counter() - run.t0
            for rep in self._parts():
                rep.finish(run)
            steps = sim.step
            sim.close()
            err = run.file.max_of("balance_error")
            run.file.finish({"wall_time_s": wall, "steps": steps,
                             "stop_reason": (self.stop and self.stop.reason) or "final strain",
                             "energy_balance_error_max": err, "complete": 1})
        return summary(h5path)
