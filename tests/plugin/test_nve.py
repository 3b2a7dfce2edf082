"""fix lmpdem/nve/sphere integrates translation and spin exactly as nve/bpm/sphere does, without
the orientation: positions, velocities, spins, forces, tallies and breaks identical bit for bit
on the 216-atom breaking cluster (spinning grains, shear breaks, sliding bonds, contacts)."""
import numpy as np

from plugin_helpers import cluster_deck, read_dump, run_lmp, write_cluster, DUMP_FINAL


def _run(tmp_path, name, integrator):
    w = tmp_path / name
    w.mkdir()
    write_cluster(w / "cluster.data")
    deck = cluster_deck(extra_end=DUMP_FINAL).replace("fix integ inner nve/bpm/sphere",
                                                      f"fix integ inner {integrator}")
    assert f"fix integ inner {integrator}\n" in deck
    run_lmp(deck, w)
    breaks = [line for line in (w / "breaks.txt").read_text().splitlines() if not line.startswith("#")]
    return read_dump(w / "final.dump"), (w / "tallies.txt").read_text(), breaks


def test_same_trajectory_as_nve_bpm_sphere(tmp_path):
    ours = _run(tmp_path, "ours", "lmpdem/nve/sphere")
    bpm = _run(tmp_path, "bpm", "nve/bpm/sphere")
    assert np.array_equal(ours[0], bpm[0])
    assert ours[1] == bpm[1]
    assert ours[2] == bpm[2]
    assert len(ours[2]) > 100    # the scenario breaks bonds
    assert np.abs(ours[0][:, 7:10]).max() > 1e3    # and the grains spin
