"""One source of truth: the API executes exactly the deck's command list."""
import numpy as np

from lmpdem.deck import Model, Run, build
from lmpdem.loading import Hold, Move, Stage
from lmpdem.simulation import Simulation
from lmpdem.verify.two_spheres import pair_scene


def test_api_journal_is_the_deck():
    scene = pair_scene()
    stages = [Stage(20, {"hold": Hold("a"), "pull": Move("b", (0.01, 0, 0))}), Stage(10, remove=("pull",))]
    with Simulation(scene, Model(), stages) as sim:
        sim.observe(lambda s: False, every=7)
        sim.run()
        journal = [c for c in sim.engine.journal if not c.startswith("run ")]
        commands = [e for e in sim.deck.entries if not isinstance(e, Run)]
        assert journal == commands
        assert sim.step == 30


def test_granular_types_one_per_radius_and_mass_from_density_column():
    scene = pair_scene()
    d = build(scene, Model(bond_law="bpm-python"), [Stage(1)])
    types = d.meta["types"]
    assert types.count == 2 and np.allclose(types.radius, [1e-3, 2e-3])
    # the plugin contact law takes K_n from the actual radii: one type per phase
    assert build(scene, Model(), [Stage(1)]).meta["types"].count == 1
    with Simulation(scene, Model(), [Stage(0)]) as sim:
        sim.run()
        m = sim.engine.atoms("rmass")
        assert np.allclose(m, scene.masses(), rtol=1e-14)
