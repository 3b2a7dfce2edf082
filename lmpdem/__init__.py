"""lmpdem: bonded-particle DEM of concrete (Nitka & Tejchman) on LAMMPS, verified against closed forms.

The flat API: ``from lmpdem import UniaxialTest, SpecimenSpec, GradingCurve, Numerics, ...``.
Importing lmpdem loads nothing heavy; LAMMPS is loaded (with the mpich wheel's libmpi preloaded)
when the first simulation starts.  SI units everywhere.  The layers (docs/architecture.md):
model -> engine -> specimen -> run -> io / analysis.
"""
from ._version import __version__
from .engine.laws import BondState, BreakEvent
from .engine.operations import Displace, Force, Hold, Move, Orbit, Stage
from .engine.settings import Numerics
from .engine.simulation import Simulation
from .engine.triggers import Periodic, Trigger
from .errors import LmpdemError, ParameterError, StabilityError
from .model.material import CONCRETE, Material
from .model.phases import PhaseModel
from .model.scene import Scene
from .run.loading import UniaxialLoading
from .run.observables import Observable
from .run.reporters import Reporter
from .run.reader import read as read_results
from .run.summary import summary
from .run.output import RunOutput
from .run.uniaxial import UniaxialTest
from .specimen.builder import Specimen, SpecimenSpec, build_specimen
from .specimen.geometry import Outline, named_outline
from .specimen.imported import PackingSource
from .specimen.grading import GradingCurve, Recipe
from .specimen.packing import PackingSettings
from .specimen.plates import Plates

__all__ = ["BondState", "BreakEvent", "CONCRETE", "Displace", "Force", "GradingCurve", "Hold",
           "LmpdemError", "Material", "Move", "Numerics", "Observable", "Orbit", "Outline",
           "PackingSettings", "PackingSource", "ParameterError", "Periodic", "PhaseModel", "Plates", "Recipe",
           "Reporter", "RunOutput", "Scene", "Simulation", "Specimen", "SpecimenSpec",
           "StabilityError", "Stage", "Trigger", "UniaxialLoading", "UniaxialTest", "__version__",
           "build_specimen", "named_outline", "read_results", "summary"]
