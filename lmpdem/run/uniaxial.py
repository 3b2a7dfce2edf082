"""Uniaxial compression and tension of a specimen: the main job of the package.

``UniaxialTest(specimen, loading, model, output).run("out.h5")`` composes a run from parts: the
specimen, the apparatus of its plates (``lmpdem.apparatus``: grain layers, platens: their fixes
and energy terms), the protocol (``protocol.Monotonic`` or ``protocol.Cyclic``: the stages and
the rules that steer and end them), observables that bring their own LAMMPS commands and read
named quantities (``observables``: strain and stress, lateral strain, contacts and bonds, every
energy term, quasi-static indicators) and reporters, hooks of the simulation with their own triggers
(``reporters``: the results file's series and snapshots, the progress bar, LAMMPS' log and
dumps, checkpoints).  ``add_observable`` / ``add_reporter`` extend a test without editing the
package.  ``deck()`` is the deck the run executes (and ``lmpdem export`` writes), built once,
with the test's one set of law objects.  SI units.
"""
from __future__ import annotations

import dataclasses
import hashlib
import time
from pathlib import Path

import numpy as np

from .._version import __version__
from ..engine import deck as deckmod
from ..engine.commands import tagged
from ..engine.deck import Deck, Resume
from ..engine.laws import pick
from ..engine.runtime import launch_rank
from ..engine.settings import Numerics, one_core_seconds, resolve_timestep
from ..engine.simulation import Simulation
from ..errors import Interrupted, ParameterError
from ..facts import Facts
from ..specimen.builder import Specimen
from .folder import RunFolder
from . import prechecks
from .judge import judge
from .signals import handle_sigterm, restore_sigterm
from .confinement import Confinement
from .loading import Gauge, UniaxialLoading
from .output import LONG_RUN, STRESS_AREAS, RunOutput
from .provenance import provenance
from .observables import (CrackMouth, Energies, Interactions, LateralStrain, PlateGauge, QuasiStatic, Snapshot,
                          StressPeaks)
from .protocol import protocol
from .reporters import Checkpoint, DumpWriter, ProgressBar, SeriesWriter, SnapshotWriter, ThermoLog
from .results import ResultsFile
from .summary import summary


ROWS_TO_BREAK = 20       # default outputs at least up to the strain that breaks the weakest bond
# default outputs over a run: a dog-bone fails within about a thousand steps (half of the 278
# breaks of the paper-count tension case fell within 1 000 steps, 68 % within its former
# interval of 1 692: the run judged itself untrustworthy), a prism over many; a splitting disc
# or a bending beam fails by one crack, as a dog-bone (``shapes.Prism.one_crack``; at 0.03 /s the
# 2D disc's run at compression's rows judged itself untrustworthy: 53 % of 49 breaks in one interval)
DEFAULT_ROWS = {"compression": 400, "tension": 4000}


class Run:
    """A test while it runs: the simulation, the results file and the row of the current step
    (computed once per step, whichever reporter asks first)."""

    def __init__(self, test: "UniaxialTest", sim: Simulation, file: ResultsFile, wall0: float = 0.0):
        self.test = test
        self.sim = sim
        self.file = file
        self.laws = sim.laws
        self.rank = sim.engine.rank
        self.snapshot = test.snapshot
        self.t0 = time.perf_counter() - wall0   # a resumed run goes on counting
        self._row = None
        self.end = None   # how the run ended (status, stop_reason), set before the reporters finish

    def parts(self) -> list:
        return self.test.observables + self.test._parts()

    def _names(self) -> list[str]:
        """A name per part (its class, numbered where one class is there twice): a resumed run
        may have parts the run it continues had not (a progress bar) or lack some."""
        seen: dict[str, int] = {}
        out = []
        for p in self.parts():
            k = type(p).__name__
            seen[k] = seen.get(k, 0) + 1
            out.append(k if seen[k] == 1 else f"{k}#{seen[k]}")
        return out

    def state(self) -> dict:
        """The Python-side state of every observable and reporter, by name (checkpoints)."""
        return {name: p.state() for name, p in zip(self._names(), self.parts())}

    def restore(self, states: dict) -> None:
        for name, p in zip(self._names(), self.parts()):
            if name in states:
                p.restore(states[name])

    def row(self) -> dict:
        step = self.sim.step
        if self._row is None or self._row["step"] != step:
            row = {}
            for obs in self.test.observables:
                row.update(obs.read(self.sim, row))
            row["wall_time"] = time.perf_counter() - self.t0
            self._row = row
        return self._row


class UniaxialTest(Facts):
    """A specimen, the apparatus that loads it and a protocol (``loading``: monotonic or
    cyclic, ``run.protocol``), with what the run records (``output``).  apparatus: an
    ``lmpdem.apparatus.Apparatus`` (default the one ``specimen.spec.plates`` names)."""

    def __init__(self, specimen: Specimen, loading: UniaxialLoading, model: Numerics = Numerics(),
                 output: RunOutput = RunOutput(), attrs: dict | None = None, apparatus=None):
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
        self.apparatus = spec.plates.apparatus if apparatus is None else apparatus
        self.apparatus.check_grains(scene)
        self.apparatus.mount(o, self.depth_2d)
        self.gauge = Gauge.of(o, spec.plate_t, self.depth_2d, output.stress_area, output.strain_length)
        self.protocol = protocol(loading, self.gauge, self.apparatus)
        self.protocol.check(self.apparatus)
        # E_c of each grain against a platen: the phase's contact with the plate phase
        plate = spec.phases.plate_phase
        wall_e = np.array([scene.interactions(int(p), plate).E_c for p in range(len(scene.phases))])
        ground = self.apparatus.wall_springs(o.axis, o.height, scene.positions, scene.radii, wall_e[scene.phase])
        self.timestep = resolve_timestep(scene, model, ground)
        # snapshots and dumps carry the orientations (rotation analysis): integrate them
        self.model = dataclasses.replace(model, timestep=self.timestep.dt, orientation=model.orientation
                                         or bool(output.snapshots) or bool(output.dump_every))
        self.laws = pick(scene, self.model)   # the run's one set of law objects
        self.wall_moduli = [(float(wall_e[p]), scene.phases[p].nu_c) for p in self.laws.contact.types().phase]
        # adaptive loading: DEFAULT_ROWS outputs at the fast rate, more where it slows down
        fast = loading.strain_rate / (loading.adaptive_rate or loading.strain_rate)
        planned = self.protocol.steps(self.timestep.dt)
        rows = DEFAULT_ROWS["tension" if o.kind.one_crack else loading.mode]   # a splitting disc cracks as a pull
        self.every = output.every or min(max(1, int(planned * fast) // rows),
                                         self._every_to_break(spec.phases.materials[:-1]),
                                         self.protocol.longest_every(self.timestep.dt))
        # the stages of a cyclic program end on outputs
        self.stages = self.protocol.stages(self.apparatus, o.dimension, self.timestep.dt, self.model.damping,
                                           self.every)
        self.total_steps = sum(s.steps for s in self.stages)
        self.attrs = dict(attrs or {})
        self.observables = [PlateGauge(self.gauge), StressPeaks(self.gauge),
                            LateralStrain(scene, o, spec.grading.d_max),
                            Interactions(), Energies(scene, self.apparatus, self.laws),
                            QuasiStatic(scene, loading.strain_rate, spec.grading.d50)]
        if o.mouth() is not None:
            self.observables.append(CrackMouth(scene, o, spec.grading.d_max))
        if self.apparatus.confining:
            self.observables.append(Confinement(self.apparatus))
        self.snapshot = Snapshot()
        self.reporters = [SeriesWriter(self.every), SnapshotWriter(self.every, output.snapshots,
                                                                   output.fluctuation_window)]
        if output.progress:
            self.reporters.append(ProgressBar(self.every, self.total_steps))
        self.reporters.append(ThermoLog(self.every))
        if output.dump_every:
            self.reporters.append(DumpWriter(output.dump_every))
        self.reporters += self.protocol.steering(self.every)
        self.stop = self.protocol.stop(self.every)
        cp = output.checkpoint_every
        if cp is None:
            cp = self.total_steps // 10 if self.total_steps > LONG_RUN else 0
        if cp:
            self.reporters.append(Checkpoint(-(-cp // self.every) * self.every))
        self._deck = None

    def _every_to_break(self, materials) -> int:
        """The default output interval's cap: ``ROWS_TO_BREAK`` outputs up to the strain at which
        a bond of the weakest phase breaks (a scene with stiff contacts and weak bonds peaks long
        before the DEFAULT_ROWS-th part of its planned run)."""
        lo = self.loading
        strains = [x / (2 * m.E_c) for m in materials for x in (m.tensile, m.cohesion) if x > 0]
        if not strains:
            return 2**62
        steps_per_strain = 1.0 / ((lo.adaptive_rate or lo.strain_rate) * self.timestep.dt)
        return max(1, int(min(strains) / ROWS_TO_BREAK * steps_per_strain))

    def warnings(self, results=None) -> list[str]:
        """What makes this run untrustworthy or too long (``run.prechecks``; the CLI prints
        them, ``--strict`` refuses to run); with the path of its ``results`` file also too
        little free space there."""
        return prechecks.warnings(self, results)

    def add_observable(self, observable) -> None:
        """Record the quantities of ``observable`` at every output (after the built-in ones)."""
        self.observables.append(observable)

    def facts(self) -> list[tuple[str, str]]:
        n = self.scene.n_particles
        hours = one_core_seconds(self.scene.dimension, n, self.total_steps) / 3600
        return [("loading", self.protocol.describe()),
                ("grains", str(n)), ("bonds", str(self.scene.n_bonds)),
                ("time step", f"{self.model.timestep * 1e9:.3g} ns"), ("steps", str(self.total_steps)),
                ("planned", f"{hours * 3600:.0f} s on one core at most" if hours < 1 else f"{hours:.2f} h on one core at most")]

    def add_reporter(self, reporter) -> None:
        """Hand the output rows to ``reporter`` at its trigger (before the stop rule)."""
        self.reporters.append(reporter)

    def _parts(self) -> list:
        return self.reporters + ([self.stop] if self.stop else [])

    def commands(self) -> list[str]:
        """The deck lines of the test, tagged: the apparatus' fixes, observables, snapshots,
        reporters."""
        o = self.specimen.spec.outline
        cmds = tagged(self.apparatus.fixes(o.axis, o.height, self.protocol.velocity, self.wall_moduli), "forces")
        for obs in self.observables:
            cmds += tagged(obs.commands(), "computes")
        cmds += tagged(self.snapshot.commands(self.laws), "computes")
        for rep in self._parts():
            cmds += tagged(rep.commands(self), "output")
        return cmds

    def deck(self) -> Deck:
        """The deck the run executes (and ``lmpdem export`` writes), built once: observables
        and reporters added later join a new one."""
        parts = len(self.observables) + len(self._parts())
        if self._deck is None or self._deck[0] != parts:
            deck = deckmod.build(self.scene, self.model, self.stages, self.commands(),
                                 timestep=self.timestep, laws=self.laws)
            self._deck = (parts, deck)
        return self._deck[1]

    def _attrs(self, sim, workdir) -> dict:
        m, lo, o = self.model, self.loading, self.specimen.spec.outline
        return {
            "lmpdem_version": __version__, "lammps_version": str(sim.engine.lammps_version),
            "bond_law": m.bond_law, "contact_law": m.contact_law,
            "timestep": m.timestep, "stability_limit_dt": self.timestep.limit.dt_limit,
            "stability_limit_exact": int(self.timestep.limit.exact), "timestep_safety": m.timestep_safety,
            "density_scaling": m.density_scaling, "damping": m.damping,
            "mode": lo.mode, "strain_rate": lo.strain_rate,
            "plates": self.apparatus.name, "plate_thickness": self.specimen.spec.plate_t,
            "final_strain": lo.strain_limit, "stop_fraction": lo.stop_fraction,
            "gauge_length": self.gauge.length, "area": self.gauge.area, "depth_2d": self.depth_2d,
            "stress_area": self.output.stress_area, "strain_length": self.output.strain_length,
            **{f"area_{a}": Gauge.section(self.specimen.spec.outline, self.depth_2d, a)
               for a in STRESS_AREAS},
            "shape": o.shape, **o.kind.attrs(o, o.depth if o.dimension == 3 else self.depth_2d),
            "dimension": self.scene.dimension, "n_particles": self.scene.n_particles,
            "n_bonds": self.scene.n_bonds, "output_every": self.every,
            "specimen_stats": self.specimen.stats, "workdir": str(workdir), **self.protocol.attrs(),
            **provenance(self.scene), **self.attrs}

    def run(self, h5path, resume: bool = False, folder: RunFolder | None = None,
            overwrite: bool = False) -> dict:
        """Run the test into results file ``h5path`` (its run folder: ``h5path`` with suffix
        .run, locked for the run: ``run.folder.RunFolder``; the CLI passes the ``folder`` it
        locked before packing); returns the summary.  ``resume``: continue the run of that file from its last
        checkpoint.  However the run ends, the file says how (``status``: finished, stopped by
        the stop rule, failed with the error and its step, interrupted by SIGINT/SIGTERM; and
        ``untrustworthy`` where the run's own numbers say so: ``run.judge``); an exception is
        raised again after the file is closed.  An existing ``h5path`` is refused unless
        ``overwrite`` (or ``resume``), as ``lmpdem run`` refuses it without --overwrite; it is
        replaced only once the new run has written its first outputs."""
        h5path = Path(h5path)
        own = folder is None
        if own and h5path.exists() and not (overwrite or resume):
            raise ParameterError(f"{h5path}: exists; pass overwrite=True to replace it (and its run folder "
                                 f"{h5path.with_suffix('.run')}), resume=True to continue it, or choose another name")
        folder = (folder or RunFolder(h5path, rank=launch_rank())).open()
        try:
            return self._run(h5path, resume, folder)
        finally:
            if own:
                folder.close()

    def _run(self, h5path: Path, resume: bool, folder: RunFolder) -> dict:
        workdir = folder.path
        deck = self.deck()
        deck_hash = hashlib.sha256(deck.text().encode()).hexdigest()
        cp = self._checkpoint(h5path, folder, deck_hash) if resume else None
        if not resume:
            folder.clear()
        if cp:
            deck = deck.resumed(Resume(cp["restart"], cp["stage"], cp["stage_done"]))
        sim = Simulation(deck, workdir=workdir)
        attrs = {**self._attrs(sim, workdir), "deck_sha256": deck_hash}
        try:
            file = ResultsFile(h5path, attrs, sim.engine.rank, resume=cp, ballast=folder.ballast)
        except BaseException:
            sim.close()
            raise
        run = Run(self, sim, file, cp["wall_time"] if cp else 0.0)
        if cp:
            run.restore(cp["state"])
        for rep in self._parts():
            rep.start(run)
            if rep.trigger is not None:
                sim.add(rep)
        end = {"status": "finished", "stop_reason": self.protocol.finished}
        old = handle_sigterm()
        try:
            sim.run()
            if self.stop is not None and self.stop.reason:
                end = {"status": "stopped", "stop_reason": self.stop.reason}
        except BaseException as exc:
            interrupted = isinstance(exc, (KeyboardInterrupt, Interrupted))
            end = {"status": "interrupted" if interrupted else "failed",
                   "stop_reason": ("interrupted by " + (str(exc) or "SIGINT")) if interrupted
                   else f"failed: {type(exc).__name__}",
                   "error_type": type(exc).__name__, "error_message": str(exc),
                   "error_step": _step(sim)}
            raise
        finally:
            restore_sigterm(old)
            self._close(run, end)
        return summary(h5path)

    def _close(self, run, end: dict) -> None:
        wall = time.perf_counter() - run.t0
        run.end = end
        for rep in self._parts():
            rep.finish(run)
        run.file.write_last()
        steps = _step(run.sim)
        end = {**end, "complete": int(end["status"] in ("finished", "stopped")), "wall_time_s": wall,
               "steps": steps, "energy_balance_error_max": run.file.max_of("balance_error")}
        doubts = judge(run.file) if end["complete"] else []
        if doubts:
            end["untrustworthy"] = "; ".join(doubts)
        run.file.finish(end)
        if end["status"] != "failed":   # after a failure the ranks may not all get here
            run.sim.engine.barrier()      # every rank reads the file only after rank 0 closed it
        run.sim.close()

    def _checkpoint(self, h5path, folder: RunFolder, deck_hash) -> dict:
        """The checkpoint to resume from, with the run folder's logs cut back to it."""
        from .reader import checkpoint_of, read

        if self.laws.bond.no_resume:
            raise ParameterError(self.laws.bond.no_resume)
        cp = checkpoint_of(h5path)
        if cp is None:
            raise ParameterError(f"{h5path}: no checkpoint to resume from (output.checkpoint_every "
                                 "sets how often a run writes them)")
        attrs = read(h5path).attrs
        if attrs.get("deck_sha256") != deck_hash:
            raise ParameterError(f"{h5path}: the scene or lmpdem changed since this run started; "
                                 "a resumed run must continue the same deck")
        if attrs.get("complete"):
            raise ParameterError(f"{h5path}: its run is complete ({attrs.get('stop_reason')}); "
                                 "nothing to resume")
        if not (folder.path / cp["restart"]).is_file():
            raise ParameterError(f"{h5path}: its checkpoint {folder.path / cp['restart']} is missing")
        folder.cut_back(cp["step"])
        return cp


def _step(sim) -> int | None:
    try:
        return sim.step
    except Exception:   # the engine is gone (closed or never started)
        return None
