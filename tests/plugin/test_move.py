"""fix lmpdem/move drives a group along one axis at the speed of fix lmpdem/adaptive exactly as
`fix move variable` does (positions, velocities, spins, forces, tallies and breaks identical bit
for bit on the breaking cluster), without re-arming the computes every step; fix lmpdem/adaptive
makes the energy computes it reads tally on its own steps."""
import numpy as np

from plugin_helpers import cluster_deck, read_dump, run_lmp, write_cluster, DUMP_FINAL

LINEAR = "fix mtop top move linear 0.05 0 -0.2 units box"
# lateral motion free, axial speed -0.2 m/s from the adaptive fix (indicator 0: it stays at v_fast)
SOURCE = "variable zero equal 0\nfix src all lmpdem/adaptive 100 v_zero 1e-3 -0.2 0.01\n"


def _run(tmp_path, name, mover, nsteps=2000):
    w = tmp_path / name
    w.mkdir()
    write_cluster(w / "cluster.data")
    deck = cluster_deck(nsteps=nsteps, extra_end=DUMP_FINAL)
    assert LINEAR in deck
    run_lmp(deck.replace(LINEAR, mover), w)
    breaks = [line for line in (w / "breaks.txt").read_text().splitlines() if not line.startswith("#")]
    return read_dump(w / "final.dump"), (w / "tallies.txt").read_text(), breaks


def test_same_trajectory_as_fix_move_variable(tmp_path):
    ours = _run(tmp_path, "ours", SOURCE + "fix mtop top lmpdem/move z src")
    ref = _run(tmp_path, "ref", SOURCE + "variable vz equal f_src\n"
               "fix mtop top move variable NULL NULL NULL NULL NULL v_vz")
    assert np.array_equal(ours[0], ref[0])
    assert ours[1] == ref[1]
    assert ours[2] == ref[2]
    assert len(ours[2]) > 10           # the driven top breaks bonds
    top = ours[0][:, 3] > ours[0][:, 3].max() - 1e-4
    assert np.allclose(ours[0][top, 6], -0.2)          # the prescribed axial velocity
    assert np.abs(ours[0][top, 4]).max() > 0           # free laterally


def test_adaptive_reads_energies_on_its_own_steps(tmp_path):
    """The indicator reads the bond energy every 7 steps (thermo every 500): no stale-energy
    error, and the speed follows it (halved while the indicator is above the target)."""
    src = ("variable ind equal c_cb[1]/(c_cb[1]+1e-9)\n"
           "fix src all lmpdem/adaptive 7 v_ind 1e-3 -0.2 0.01\n"
           "fix mtop top lmpdem/move z src\n"
           "fix pv all print 700 \"speed $(f_src:%.9g)\" file speed.txt screen no")
    _run(tmp_path, "adaptive", src, nsteps=1400)
    speeds = [float(l.split()[1]) for l in (tmp_path / "adaptive" / "speed.txt").read_text().splitlines()
              if l.startswith("speed")]
    assert speeds and speeds[-1] == -0.01     # loaded bonds: indicator ~1 > target, down to v_slow
