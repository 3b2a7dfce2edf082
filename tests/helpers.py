"""Helpers of the test suite (importable from every test folder: pytest's pythonpath has tests/):
the repository root and small specimens built on demand."""
from pathlib import Path

from lmpdem import GradingCurve, Outline, PhaseModel, Plates, SpecimenSpec

ROOT = Path(__file__).resolve().parent.parent


def small_spec(mode="compression", dimension=2, phases="one", plate_model="grains", **kw):
    """A specimen of a couple of hundred grains (2D; about 1 600 in 3D): 30 mm prism / 45 mm
    dog-bone, d 1-4 mm (3D: 1.5-4 mm), plates of ``plate_model`` 2 mm thick."""
    shape = "prism" if mode == "compression" else "dogbone"
    o = Outline(shape, 0.03, 0.03 if shape == "prism" else 0.045, 0.02, dimension)
    g = GradingCurve(1e-3, 2e-3, 4e-3) if dimension == 2 else GradingCurve(1.5e-3, 2.5e-3, 4e-3)
    kw = {"outline": o, "grading": g, "plates": Plates(plate_model, 2e-3),
          "phases": phases if isinstance(phases, PhaseModel) else PhaseModel(phases), **kw}
    return SpecimenSpec(**kw)
