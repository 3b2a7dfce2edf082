"""The confined run's figure (lmpdem plot: confined.png): the deviator and sigma_3 against the
axial strain of the drive, and the volumetric strain, are the results file's series counted from
the confined state; a run without confinement series has none."""
import numpy as np

from helpers import small_spec
from lmpdem import Numerics, Plates, RunOutput, UniaxialLoading, UniaxialTest, build_specimen, read_results
from lmpdem.analysis.triaxial import confined_figure


def test_the_curves_are_the_drives_series(tension_run, tmp_path, figures):
    test = UniaxialTest(build_specimen(small_spec(plates=Plates("confined", 2e-3, 0.0, 1e6))),
                        UniaxialLoading("compression", 1.0, 0.002, 0.0), Numerics(damping=0.08),
                        RunOutput(progress=False))
    test.run(tmp_path / "c.h5")
    assert confined_figure(tmp_path / "c.h5", tmp_path).name == "confined.png"
    s = read_results(tmp_path / "c.h5").series
    drive = s["drive"] > 0.5
    (ax, bx) = figures["confined.png"].axes
    deviator, sigma_3 = ax.get_lines()
    assert np.array_equal(deviator.get_ydata(), s["deviator"][drive] / 1e6)
    assert np.allclose(sigma_3.get_ydata(), 1.0, rtol=0.02)
    eps = deviator.get_xdata()
    assert eps[0] == 0.0 and np.all(np.diff(eps) > 0)   # compression drawn positive, from the confined state
    volume = bx.get_lines()[0].get_ydata()
    assert volume[0] == 0.0 and volume.min() < 0.0   # compaction first
    assert confined_figure(tension_run, tmp_path) is None
