"""One source of truth: the API executes exactly the deck's command list."""
import numpy as np
import pytest

from lmpdem import Numerics
from lmpdem import Hold, Move, Simulation, Stage
from lmpdem.engine.deck import Resume, Steps, build
from lmpdem.verify.two_spheres import pair_scene


def test_api_journal_is_the_deck():
    scene = pair_scene()
    stages = [Stage(20, {"hold": Hold("a"), "pull": Move("b", (0.01, 0, 0))}), Stage(10, remove=("pull",))]
    with Simulation.of(scene, Numerics(), stages) as sim:
        sim.observe(lambda s: False, every=7)
        sim.run()
        journal = [c for c in sim.engine.journal if not c.startswith("run ")]
        commands = [e for e in sim.deck.entries if not isinstance(e, Steps)]
        assert journal == commands
        assert sim.step == 30


def test_granular_types_one_per_radius_and_mass_from_density_column():
    scene = pair_scene()
    d = build(scene, Numerics(bond_law="bpm-python", contact_law="granular"), [Stage(1)])
    types = d.meta.types
    assert types.count == 2 and np.allclose(types.radius, [1e-3, 2e-3])
    # the plugin contact law takes K_n from the actual radii: one type per phase
    assert build(scene, Numerics(), [Stage(1)]).meta.types.count == 1
    with Simulation.of(scene, Numerics(), [Stage(0)]) as sim:
        sim.run()
        m = sim.engine.atoms("rmass")
        assert np.allclose(m, scene.masses(), rtol=1e-14)


def test_newton_pair_off_only_where_no_force_goes_to_ghost_atoms():
    """pair lmpdem/contact (its list without newton) adds forces to owned atoms only, so its
    decks skip the reverse communication; pair_style granular (half list, newton) needs it.
    read_restart keeps the input's newton_pair, so a resumed deck says it before the restart."""
    scene = pair_scene()
    plugin = build(scene, Numerics(), [Stage(1)]).entries
    granular = build(scene, Numerics(bond_law="bpm-python", contact_law="granular"), [Stage(1)]).entries
    assert "newton off off" in plugin and "newton on off" not in plugin
    assert "newton on off" in granular
    resumed = [e for e in build(scene, Numerics(), [Stage(1)]).resumed(Resume("state.restart", 0, 0)).entries
               if isinstance(e, str)]
    assert resumed.index("newton off off") < resumed.index("read_restart state.restart")


def _flower(n_petals=30, bonded=(), roles=None):
    """A 5 mm sphere with n small spheres overlapping it all around (a dense 3D packing where a
    grain meets an unbonded plate), the petals apart from each other."""
    from lmpdem.model.scene import Scene

    k = np.arange(n_petals) + 0.5
    phi, z = np.pi * (1 + 5**0.5) * k, 1 - 2 * k / n_petals         # Fibonacci sphere
    u = np.c_[np.sqrt(1 - z**2) * np.cos(phi), np.sqrt(1 - z**2) * np.sin(phi), z]
    x = np.vstack([[0, 0, 0], 5.4e-3 * u])                        # 0.1 mm overlap each
    r = np.r_[5e-3, np.full(n_petals, 0.5e-3)]
    kw = {"roles": ("specimen", "plate_top"), "role": roles} if roles is not None else {}
    return Scene(x, r, bonds=np.array(bonded, dtype=np.int64).reshape(-1, 2), **kw)


def test_contact_slots_follow_the_most_unbonded_neighbours():
    from lmpdem.engine.laws import SLOTS_MIN, SLOTS_SPARE, contact_slots_for
    from lmpdem.engine.operations import RigidPlates

    assert contact_slots_for(_flower(30), [Stage(1)]) == 30 + SLOTS_SPARE
    # bonded neighbours are the bond style's, not the pair's
    bonded = [(0, j) for j in range(1, 21)]
    assert contact_slots_for(_flower(30, bonded), [Stage(1)]) == max(SLOTS_MIN, 10 + SLOTS_SPARE)
    # grains of one rigid plate never interact
    plate = np.ones(31, dtype=np.int64)
    rigid = RigidPlates("plate_top", (), (0.0,), 2, 3)
    assert contact_slots_for(_flower(30, roles=plate), [Stage(1, {"plates": rigid})]) == SLOTS_MIN
    assert contact_slots_for(_flower(30, roles=plate), [Stage(1)]) == 30 + SLOTS_SPARE
    # the deck says it; 30 overlapping unbonded neighbours run (24 slots would stop the run)
    scene = _flower(30)
    assert f"pair_style lmpdem/contact slots {30 + SLOTS_SPARE}" in build(scene, Numerics(), [Stage(1)]).entries
    with Simulation.of(scene, Numerics(), [Stage(2)]) as sim:
        sim.run()
        assert sim.step == 2
    with pytest.raises(Exception, match="more than 24 contacts"):
        with Simulation.of(scene, Numerics(contact_slots=24), [Stage(2)]) as sim:
            sim.run()


def test_a_deck_resumed_in_a_stage_does_not_release_what_that_stage_removed_at_its_start():
    """The removals at the start of the resumed stage ran before its checkpoint: the restart
    holds no such fix, and an unfix of it would stop LAMMPS."""
    stages = [Stage(5, {"hold": Hold("a")}), Stage(5, remove=("hold",))]
    deck = build(pair_scene(), Numerics(), stages)
    assert "unfix hold" in deck.entries
    assert "unfix hold" not in deck.resumed(Resume("state.restart", 1, 2)).entries
