"""Reporters of a run (OpenMM style): each has its own trigger and is handed the output row of a
due step; what LAMMPS can carry itself (its log, dumps, the stop rule) a reporter also brings as
deck commands, so an exported deck does the same.

A reporter is a hook of the simulation (``engine.hooks.Hook``) bound to the running test:
``commands(run)`` (deck lines), ``trigger`` (None: deck lines only), ``start(run)`` (binds it),
``report(run, row)`` at each due step (True ends the stage: a stop rule) and ``finish(run)``.
It reads the row and the simulation's public interface (``sim.engine``), never LAMMPS itself.
A user adds one with ``UniaxialTest.add_reporter``; ``run`` is the running test
(``uniaxial.Run``: the simulation, the results file, the row of the current step).
"""
from __future__ import annotations

import sys

from .. import progress
from ..apparatus import PLATE_ROLES
from ..engine import ids
from ..engine.deck import Resume
from ..engine.hooks import Hook
from ..engine.triggers import Periodic, Scheduled
from ..errors import DiskFull, LmpdemError, ParameterError
from ..model.scene import inertia_factor

DUMP_NAME = "dump.lammpstrj"


class Reporter(Hook):
    trigger = None
    run = None   # the running test, once started

    def commands(self, run) -> list[str]:
        return []

    def start(self, run) -> None:
        self.run = run

    def act(self, sim) -> bool | None:
        return self.report(self.run, self.run.row())

    def report(self, run, row: dict) -> bool | None:
        return None

    def finish(self, run) -> None:
        pass


class SeriesWriter(Reporter):
    """Every ``every`` steps: the output row and the breaks since the last one, into the file."""

    def __init__(self, every: int):
        self.trigger = Periodic(every)
        self.n_breaks = 0

    def report(self, run, row):
        events = run.sim.break_events()
        run.file.record(row, events[self.n_breaks:])
        self.n_breaks = len(events)

    def state(self):
        return {"n_breaks": self.n_breaks}

    def restore(self, state):
        self.n_breaks = state["n_breaks"]


class SnapshotWriter(Reporter):
    """A full snapshot (``observables.Snapshot``) at the first output at or past each strain
    magnitude in ``strains``; with ``window`` = k > 0 the positions k steps later join it
    (``x_window`` and ``window_*`` attributes: the displacements over k steps that
    ``lmpdem.analysis`` turns into fluctuations and vortices)."""

    def __init__(self, every: int, strains, window: int = 0):
        self.trigger = Scheduled(every)
        self.todo = sorted(abs(float(s)) for s in strains)
        self.window = window
        self.waiting: dict[int, list[int]] = {}   # step -> snapshots waiting for their window

    def state(self):
        return {"todo": self.todo, "waiting": {str(k): v for k, v in self.waiting.items()}}

    def restore(self, state):
        self.todo = list(state["todo"])
        # a checkpoint between a snapshot and its window: the window still comes
        self.waiting = {int(k): list(v) for k, v in state["waiting"].items()}
        for step in self.waiting:
            self.trigger.add(step)

    def report(self, run, row):
        if self.trigger.periodic.due(row["step"]):
            while self.todo and abs(row["strain"]) >= self.todo[0]:
                self.todo.pop(0)
                index = run.file.snapshot({k: row[k] for k in ("step", "time", "strain", "stress")},
                                          run.snapshot.arrays(run.sim))
                if self.window:
                    self.waiting.setdefault(row["step"] + self.window, []).append(index)
                    self.trigger.add(row["step"] + self.window)
        for index in self.waiting.pop(row["step"], []):
            run.file.add_to_snapshot(index, {"window_" + k: row[k] for k in ("step", "time", "strain")},
                                     {"x_window": run.sim.engine.atoms("x")})


class ProgressBar(Reporter):
    """tqdm's bar over the run's steps (``tqdm.auto``: a widget in a notebook, else one line
    fitted to the terminal's width): strain, stress and broken bonds beside the elapsed and the
    remaining time; a resumed run goes on from its step.  When the run ends one line says how.
    Nothing where the stream is neither a terminal nor a notebook (a log).  Rank 0 only."""

    def __init__(self, every: int, total_steps: int, stream=None):
        self.trigger = Periodic(every)
        self.total = max(int(total_steps), 1)
        self.stream = stream or sys.stderr
        self.bar = None

    def _open(self, step: int):
        # the bar starts at the first output's step (a resumed run's checkpoint), so the rate and
        # the time left count only the steps of this process
        self.bar = progress.bar(self.total, step, self.stream, unit="step", unit_scale=True,
                                bar_format="{percentage:3.0f}%|{bar}| {elapsed}<{remaining} {rate_fmt}{postfix}")

    def report(self, run, row):
        if run.rank != 0:
            return
        step = int(row["step"])
        if self.bar is None:
            self._open(step)
        broken = int(row["n_broken_tension"] + row["n_broken_shear"])
        self.bar.set_postfix_str(f"strain {row['strain'] * 100:+.4f} %, {row['stress'] / 1e6:+.3f} MPa, "
                                 f"{broken} broken", refresh=False)
        self.bar.update(step - self.bar.n)

    def finish(self, run):
        if self.bar is None:
            return
        shown, elapsed = not self.bar.disable, self.bar.format_dict["elapsed"]
        self.bar.close()
        end = run.end
        if shown and end:
            how = end["status"] + (f" ({end['stop_reason']})" if end["status"] == "stopped" else "")
            self.stream.write(f"{how} at step {self.bar.n} ({100 * self.bar.n / self.total:.0f} % of "
                              f"{self.total}) after {elapsed:.1f} s\n")
            self.stream.flush()


class Checkpoint(Reporter):
    """Every ``every`` steps (a multiple of the output interval): a LAMMPS restart file of the run
    in its folder (the last two are kept) and a record in the results file of what it covers and
    of the Python-side state of every part, so ``lmpdem run --resume OUT.h5`` continues from it.

    After writing one the run goes on from that very file in a new LAMMPS instance
    (``Simulation.reload``), exactly as a resumed run would: a killed and resumed run repeats
    the uninterrupted one bit for bit (tests/run/test_resume.py).  (Going on in the same
    instance is not enough: LAMMPS rebuilds on reading a restart what it otherwise keeps, and
    the sums of forces then part in the last bit within a few thousand steps.)"""

    NAMES = ("checkpoint.a.restart", "checkpoint.b.restart")

    def __init__(self, every: int):
        self.trigger = Periodic(every)
        self.count = 0

    def report(self, run, row):
        sim = run.sim
        if row["step"] == sim.stage_start:   # nothing to resume at a stage's first step
            return
        name = self.NAMES[self.count % 2]
        path = sim.workdir / name
        last = sim.workdir / self.NAMES[(self.count + 1) % 2]
        run.file.guard(last.stat().st_size if last.is_file() else 0)   # room for one more
        try:
            sim.engine.command(f"write_restart {name}")
        except LmpdemError as exc:
            if "I/O error" not in str(exc):
                raise
            path.unlink(missing_ok=True)   # a partial file; the last checkpoint is the other one
            raise DiskFull(f"no room for checkpoint {path} ({exc}); the results file holds the run "
                           "up to its last output and checkpoint: free space, then resume it") from None
        self.count += 1
        record = {"step": int(row["step"]), "restart": name, "stage": sim.stage_index,
                  "stage_done": int(row["step"] - sim.stage_start)}
        run.file.checkpoint({**record, "wall_time": row["wall_time"], "state": run.state()})
        if not run.laws.bond.no_resume:   # a law that cannot resume goes on in this instance
            sim.reload(Resume(name, record["stage"], record["stage_done"]))

    def state(self):
        return {"count": self.count}

    def restore(self, state):
        self.count = state["count"]


class ThermoLog(Reporter):
    """The stress and strain the test defines (``STRESS``, ``STRAIN``), the plates' work,
    reactions and displacements and the bond tallies in LAMMPS' own log every ``every`` steps,
    for decks run by ``lmp`` (API runs write no log)."""

    STRESS = f"v_{ids.STRESS_NOW}"
    STRAIN = f"v_{ids.STRAIN_NOW}"

    def __init__(self, every: int):
        self.every = every

    def commands(self, run):
        strain = f"variable {ids.STRAIN_NOW} equal {_displacement()}/{run.gauge.length!r}"
        thermo = ["step", "time", self.STRESS, self.STRAIN]
        thermo += [ids.PLATE_VECTOR.ref(fid, k) for fid in ids.PLATE_FIXES.values()
                   for k in ("work", "force", "displacement")]
        thermo += run.laws.bond.thermo()
        return [strain, f"thermo_style custom {' '.join(thermo)}", "thermo_modify format float %.15g",
                f"thermo {self.every}"]


class DumpWriter(Reporter):
    """A LAMMPS dump (``dump.lammpstrj``: MDAnalysis, OVITO) every ``every`` steps; the
    orientation quaternion (w, i, j, k) comes from a compute (dump custom has no quat of
    bpm/sphere atoms)."""

    def __init__(self, every: int, name: str = DUMP_NAME):
        self.every = every
        self.name = name

    def commands(self, run):
        # appended: a resumed run goes on writing the dump (cut back to its checkpoint)
        quat = " ".join(f"c_{ids.DUMP_QUAT}[{k}]" for k in range(1, 5))
        return [f"compute {ids.DUMP_QUAT} all property/atom quatw quati quatj quatk",
                f"dump {ids.DUMP} all custom {self.every} {self.name} "
                f"id type mol x y z radius vx vy vz fx fy fz omegax omegay omegaz {quat}",
                f"dump_modify {ids.DUMP} sort id append yes"]


class StopBelowPeak(Reporter):
    """The stop rule: end the test at the first output (every ``every`` steps) where |stress|
    has fallen below ``fraction`` x its largest value so far.

    LAMMPS itself evaluates it (plugin fix ``lmpdem/peakstop``; ``fix halt`` ends a deck run by
    ``lmp``), and the API run stops on the same fix at the same step.  Where the bond law counts
    its breaks in LAMMPS, the rule waits for the first break: before it, a drop is the elastic
    wave the plate's start sends through the specimen at fast rates, not failure."""

    def __init__(self, every: int, fraction: float, area: float):
        self.trigger = Periodic(every)
        self.every = every
        self.fraction = fraction
        self.area = area
        self.reason = ""

    def commands(self, run):
        n = self.every
        broken = run.laws.bond.broken_expression()
        armed = f"*(({broken})>0)" if broken else ""
        return [f"variable {ids.STOP_STRESS} equal v_{ids.STRESS_NOW}{armed}",
                f"fix {ids.STOP} all lmpdem/peakstop {n} v_{ids.STOP_STRESS} {self.fraction!r}",
                f"variable {ids.STOP} equal f_{ids.STOP}",
                halt(ids.HALT, n, ids.STOP)]

    def report(self, run, row):
        if run.sim.engine.fix_scalar(ids.STOP) > 0.5:
            self.reason = f"stress below {self.fraction:g} x peak"
            return True
        return None


class AdaptiveRate(Reporter):
    """Adaptive quasi-static loading (``loading.adaptive_rate``).  The indicator is the kinetic
    energy of the specimen grains about the affine velocity field (axial speed growing linearly
    from the bottom plate to the top plate), rotation included, over the elastic energy stored in bonds and
    contacts.  The top plate starts at the fast rate; every ``every`` steps plugin fix
    ``lmpdem/adaptive`` halves its speed (down to ``loading.strain_rate``) while the indicator
    exceeds ``loading.adaptive_target`` and raises it by 10 % (up to the fast rate) while it stays
    below a quarter of that.  LAMMPS carries the rule, so an exported deck loads the same way;
    the speed is recorded (``velocity_top``)."""

    def __init__(self, every: int, target: float, fast: float, slow: float):
        self.every, self.target, self.fast, self.slow = every, target, fast, slow

    def commands(self, run):
        bond, contact = run.laws.bond.elastic_energy_expression(), run.laws.contact.elastic_energy_expression()
        if bond is None or contact is None:
            raise ParameterError("loading.adaptive_rate needs the plugin laws (model.bond_law and "
                                 "model.contact_law 'plugin'): the others keep their energies in Python")
        sc, ax = run.scene, run.gauge.axis
        z0, z1 = (float(sc.positions[sc.indices(r), ax].mean()) for r in PLATE_ROLES.values())
        names = ("x", "y", "z")[:sc.dimension]
        parts = [f"(v{a}-v_{ids.ADAPT_VELOCITY}*({a}-{z0!r})/{z1 - z0!r})^2" if i == ax else f"v{a}^2"
                 for i, a in enumerate(names)]
        parts.append(f"{inertia_factor(sc.dimension, sc.mass_2d)!r}*radius^2*("
                     + "+".join(f"c_{ids.EROT_OMEGA}[{k}]^2" for k in (1, 2, 3)) + ")")
        return [f"variable {ids.KE_NONAFFINE} atom mass*({'+'.join(parts)})/2",
                f"compute {ids.KE_SPECIMEN} specimen reduce sum v_{ids.KE_NONAFFINE}",
                f"variable {ids.KINETIC_RATIO} equal c_{ids.KE_SPECIMEN}/({bond}+{contact}+1e-300)",
                f"fix {ids.ADAPT} all lmpdem/adaptive {self.every} v_{ids.KINETIC_RATIO} "
                f"{self.target!r} {self.fast!r} {self.slow!r}",
                f"variable {ids.ADAPT_VELOCITY} equal f_{ids.ADAPT}"]


class StopAtStrain(Reporter):
    """End the test at the first output where |strain| reaches ``final`` (adaptive loading: the
    number of steps is not known in advance); LAMMPS carries it (``fix halt``)."""

    def __init__(self, every: int, final: float, length: float):
        self.trigger = Periodic(every)
        self.every, self.final, self.length = every, final, length

    def commands(self, run):
        return [f"variable {ids.STRAIN_REACHED} equal abs{_displacement()}/{self.length!r}>={self.final!r}",
                halt(ids.FINAL_STRAIN, self.every, ids.STRAIN_REACHED)]

    def report(self, run, row):
        return run.sim.engine.variable(ids.STRAIN_REACHED) > 0.5


class StageEnd(Reporter):
    """End the current stage (a branch of ``protocol.Cyclic``) at the first output where its
    target is reached.  LAMMPS evaluates the stage's rule (``protocol.EndAt``: ``fix halt`` on
    ``ids.CYCLE_END``), which ends a stage of a deck run by ``lmp`` at the same step.  The rule
    is shut at a checkpoint's steps (``ids.CYCLE_GATE``): a checkpoint resumes the stage it was
    written in, so a stage that ended there would go on in the resumed run."""

    def __init__(self, every: int):
        self.trigger = Periodic(every)

    def commands(self, run):
        periods = [r.trigger.period for r in run.reporters if isinstance(r, Checkpoint)]
        gate = f"(step%{periods[0]})!=0" if periods else "1"
        return [f"variable {ids.CYCLE_GATE} equal {gate}"]

    def report(self, run, row):
        return run.sim.engine.variable(ids.CYCLE_END) > 0.5


def halt(fix_id: str, every: int, variable: str) -> str:
    """``fix halt``: end a run command (a deck run by ``lmp``: the stage) at the first step of
    ``every`` where equal-style ``variable`` is true; the API run reads the same variable."""
    return f"fix {fix_id} all halt {every} v_{variable} > 0.5 error continue message no"


def _displacement() -> str:
    """The top plate's axial displacement relative to the bottom plate's, as LAMMPS computes it."""
    top, bottom = (ids.PLATE_VECTOR.ref(ids.PLATE_FIXES[end], "displacement") for end in ("top", "bottom"))
    return f"({top}-{bottom})"

