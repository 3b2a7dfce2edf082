"""The loops figure of a cyclic run (lmpdem plot: loops.png), only for a cyclic run."""
import matplotlib.image as mpimg

from helpers import small_spec
from lmpdem import Numerics, RunOutput, UniaxialLoading, UniaxialTest, build_specimen
from lmpdem.analysis.plots import plot_all


def test_a_cyclic_run_has_its_loops_figure_and_a_monotonic_one_none(tmp_path):
    sp = build_specimen(small_spec())
    for name, kw in (("cyclic", {"cycle_strains": (4e-4, 8e-4)}), ("monotonic", {"final_strain": 5e-4})):
        test = UniaxialTest(sp, UniaxialLoading("compression", 1.0, **kw), Numerics(), RunOutput(progress=False))
        test.run(tmp_path / f"{name}.h5")
        files = plot_all(tmp_path / f"{name}.h5", tmp_path / name)
        loops = [f for f in files if f.name == "loops.png"]
        if name == "monotonic":
            assert not loops
            continue
        assert len(loops) == 1
        image = mpimg.imread(loops[0])
        assert image.shape[0] > 300 and image.shape[1] > 2 * image.shape[0], image.shape
