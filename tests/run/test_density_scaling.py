"""Density scaling is a change of the strain rate, exactly: the law has no rate term and Cundall
damping no time scale, so every mass x s with the plate velocity / sqrt(s) and the time step x
sqrt(s) gives the same positions at every step.  With s = 4 every scaling is a power of two,
exact in floating point: the curves agree bit for bit (only the time differs)."""
import numpy as np

from helpers import small_spec
from lmpdem import Numerics, RunOutput, UniaxialLoading, UniaxialTest, build_specimen, read_results


def test_density_scaling_by_four_is_halving_the_strain_rate_bit_for_bit(tmp_path):
    sp = build_specimen(small_spec())
    dt = 1e-7
    runs = {}
    for name, scaling, rate, step in (("plain", 1.0, 1.0, dt), ("scaled", 4.0, 0.5, 2 * dt)):
        test = UniaxialTest(sp, UniaxialLoading("compression", rate, 0.012, 0.5),
                            Numerics(damping=0.08, density_scaling=scaling, timestep=step),
                            RunOutput(progress=False, every=250))
        test.run(tmp_path / f"{name}.h5")
        runs[name] = read_results(tmp_path / f"{name}.h5")
    a, b = runs["plain"], runs["scaled"]
    for key in ("step", "strain", "stress", "W", "E_elastic", "E_kin_trans", "D_damping",
                "D_broken", "n_broken_tension"):
        assert np.array_equal(a.series[key], b.series[key]), key
    assert np.allclose(b.series["time"], 2 * a.series["time"], rtol=1e-12)
    assert len(a.breaks) > 50 and np.array_equal(a.breaks[["step", "id_a", "id_b", "F_n"]],
                                                  b.breaks[["step", "id_a", "id_b", "F_n"]])
