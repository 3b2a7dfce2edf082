"""The main objects describe themselves in one short line (a console) and a small table (a
notebook), not as a dump of their fields."""
from helpers import small_spec
from lmpdem import Numerics, RunOutput, UniaxialLoading, UniaxialTest, build_specimen, read_results


def test_specimen_test_and_results_have_short_descriptions(tmp_path):
    sp = build_specimen(small_spec())
    test = UniaxialTest(sp, UniaxialLoading(strain_rate=1.0, final_strain=2e-4), Numerics(), RunOutput(progress=False))
    test.run(tmp_path / "r.h5")
    r = read_results(tmp_path / "r.h5")
    n = sp.scene.n_particles
    for obj, says in ((sp, f"grains {n} ("), (test, f"steps {test.total_steps},"), (r, "status finished")):
        line = repr(obj)
        assert line.startswith(type(obj).__name__ + "(") and says in line and len(line) < 200, line
        assert obj._repr_html_().startswith("<table>") and "array" not in obj._repr_html_()
