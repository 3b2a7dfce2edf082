"""The run loop: observers on their triggers, early stop, stage boundaries, LAMMPS errors that
name the deck line."""
import pytest

from lmpdem import Hold, Numerics, Move, Periodic, Simulation, Stage
from lmpdem.engine.deck import Resume
from lmpdem.engine.lammps_engine import LammpsError
from lmpdem.engine.triggers import Scheduled
from lmpdem.verify.two_spheres import pair_scene

MODEL = Numerics(damping=0.0, timestep=1e-8)


def program():
    return [Stage(20, {"hold": Hold("a"), "pull": Move("b", (0.01, 0, 0))}, name="pull"),
            Stage(10, remove=("pull",), name="rest")]


def test_observers_are_called_on_their_schedule_across_stages():
    seen = {"every 7": [], "every 5": [], "stage": []}
    with Simulation.of(pair_scene(), MODEL, program()) as sim:
        sim.observe(lambda s: seen["every 7"].append(s.step), every=7)
        sim.observe(lambda s: (seen["every 5"].append(s.step), seen["stage"].append(s.stage_index)) and None,
                    trigger=Periodic(5))
        sim.run()
        assert sim.step == 30
    # an observer sees its due steps once, also where one stage ends and the next begins
    # (step 20 ends stage 0 and starts stage 1)
    assert seen["every 7"] == [0, 7, 14, 21, 28]
    assert seen["every 5"] == [0, 5, 10, 15, 20, 25, 30]
    assert seen["stage"] == [0, 0, 0, 0, 0, 1, 1]


def test_an_observer_returning_true_ends_the_stage_not_the_program():
    with Simulation.of(pair_scene(), MODEL, program()) as sim:
        sim.observe(lambda s: s.stage_index == 0 and s.step >= 8, every=4)
        sim.run()
        # stage 0 stopped at step 8; stage 1 ran its 10 steps from there
        assert sim.step == 18


def test_periodic_trigger():
    t = Periodic(5)
    assert t.due(0) and t.due(10) and not t.due(3)
    assert t.next_after(0) == 5 and t.next_after(7) == 10


def test_scheduled_trigger_adds_single_steps_to_a_period():
    t = Scheduled(5)
    t.add(7)
    assert t.due(5) and t.due(7) and not t.due(8)
    assert t.next_after(5) == 7 and t.next_after(7) == 10 and t.next_after(12) == 15


def test_lammps_error_names_the_command_and_its_deck_line():
    with Simulation.of(pair_scene(), MODEL, [Stage(5)], commands=["fix bad all nosuchstyle"]) as sim:
        with pytest.raises(LammpsError) as err:
            sim.run()
    line = sim.deck.commands.index("fix bad all nosuchstyle") + 1
    assert f"deck line {line}" in str(err.value) and "`fix bad all nosuchstyle`" in str(err.value)


def test_a_reload_asked_for_where_a_stage_ends_is_dropped():
    """A hook that writes a restart, asks for a reload and ends the stage at the same step: the
    next stage starts in this instance, and nothing restarts the stage that ended."""
    def checkpoint_and_stop(sim):
        if sim.step == 10:
            sim.engine.command("write_restart cp.restart")
            sim.reload(Resume("cp.restart", 0, 10))
            return True
        return False

    with Simulation.of(pair_scene(), MODEL, [Stage(20), Stage(10)]) as sim:
        sim.observe(checkpoint_and_stop, every=10)
        sim.run()
        assert sim.step == 20 and not any(c.startswith("read_restart") for c in sim.engine.journal)
