"""Shared fixtures: small scenes and specimens built on demand (the two-sphere pair lives in
lmpdem.verify)."""
import os
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent


@pytest.fixture(autouse=True, scope="session")
def packing_cache(tmp_path_factory):
    """Packings cached per test session, never in the user's cache."""
    os.environ["LMPDEM_CACHE"] = str(tmp_path_factory.mktemp("lmpdem-cache"))


@pytest.fixture
def venv_bin():
    """Folder of the running interpreter's scripts (lmp, mpiexec, lmpdem)."""
    return Path(sys.executable).parent


@pytest.fixture
def clean_env():
    """Environment with nothing lmpdem-specific set (LD_LIBRARY_PATH, LMPDEM_*, PYTHONPATH)."""
    env = {k: v for k, v in os.environ.items()
           if not k.startswith(("LMPDEM", "LD_LIBRARY", "PYTHONPATH"))}
    return env


def small_spec(mode="compression", dimension=2, phases="one", **kw):
    """A specimen of a couple of hundred grains: 30 mm prism / 45 mm dog-bone, d 1-4 mm;
    ``plate_model`` picks the plates (default grains, 2 mm thick)."""
    from lmpdem.geometry import Outline
    from lmpdem.grading import GradingCurve
    from lmpdem.phases import PhaseModel
    from lmpdem.plates import Plates
    from lmpdem.specimen import SpecimenSpec

    shape = "prism" if mode == "compression" else "dogbone"
    o = Outline(shape, 0.03, 0.03 if shape == "prism" else 0.045, 0.02, dimension)
    g = GradingCurve(1e-3, 2e-3, 4e-3) if dimension == 2 else GradingCurve(1.5e-3, 2.5e-3, 4e-3)
    kw = {"outline": o, "grading": g, "plates": Plates(kw.pop("plate_model", "grains"), 2e-3),
          "phases": phases if isinstance(phases, PhaseModel) else PhaseModel(phases),
          **kw}
    return SpecimenSpec(**kw)
