"""Snapshots for the micro-level analysis: orientations, and with ``output.fluctuation_window`` = k
the positions k steps after each snapshot, recorded without changing the run."""
import numpy as np

from helpers import small_spec
from lmpdem import Numerics, RunOutput, UniaxialLoading, UniaxialTest, build_specimen, read_results


def run(tmp_path, window):
    test = UniaxialTest(build_specimen(small_spec()),
                        UniaxialLoading("compression", strain_rate=1.0, final_strain=6e-4),
                        Numerics(damping=0.08),
                        RunOutput(progress=False, snapshots=(0.0, 5e-4), fluctuation_window=window))
    test.run(tmp_path / f"w{window}.h5")
    return read_results(tmp_path / f"w{window}.h5")


def test_window_positions_join_each_snapshot_and_leave_the_run_unchanged(tmp_path):
    plain, windowed = run(tmp_path, 0), run(tmp_path, 700)
    # the extra due steps split LAMMPS' run but not its trajectory: bit for bit the same run
    assert np.array_equal(plain.series["stress"], windowed.series["stress"])
    for a, b in zip(plain.snapshots, windowed.snapshots):
        assert np.array_equal(a["x"], b["x"]) and "x_window" not in a
        assert b["attrs"]["window_step"] == b["attrs"]["step"] + 700
        assert b["attrs"]["window_time"] > b["attrs"]["time"]
        moved = np.abs(b["x_window"] - b["x"]).max()
        assert 0 < moved < 1e-4                      # grains moved, by far less than a grain
    # orientations: unit quaternions, identity at the start, turned a little later
    q0, q1 = (s["quat"] for s in windowed.snapshots)
    assert np.allclose(q0, [1, 0, 0, 0]) and np.allclose(np.linalg.norm(q1, axis=1), 1)
    assert np.abs(q1[:, 3]).max() > 0 and np.allclose(q1[:, 1:3], 0)   # 2D: about z only
