"""One small 2D tension run shared by the analysis tests that read a results file: snapshots
before, at and after the peak (about 0.043 %), window positions 500 steps after each, a dump;
and the figures the plotting functions make, kept instead of written (``figures``)."""
import pytest

from helpers import small_spec
from lmpdem import Numerics, RunOutput, UniaxialLoading, UniaxialTest, build_specimen


@pytest.fixture(scope="session")
def tension_run(tmp_path_factory):
    test = UniaxialTest(build_specimen(small_spec("tension")),
                        UniaxialLoading("tension", strain_rate=1.0, final_strain=7e-4, stop_fraction=0),
                        Numerics(damping=0.1),
                        RunOutput(progress=False, snapshots=(0.0, 3e-4, 4.5e-4, 6.5e-4),
                                  fluctuation_window=500, dump_every=2000))
    path = tmp_path_factory.mktemp("analysis") / "t.h5"
    test.run(path)
    return path


@pytest.fixture
def figures(monkeypatch):
    """The figures the plotting functions make, by file name (kept open, not written)."""
    from lmpdem.analysis import maps, plots

    made = {}

    def keep(fig, path, dpi=120):
        made[path.name] = fig
        return path

    monkeypatch.setattr(plots, "_save", keep)
    monkeypatch.setattr(maps, "_save", keep)
    return made
