"""lmpdem: bonded-particle DEM of concrete (Nitka & Tejchman) on LAMMPS, verified against closed forms.

Importing lmpdem loads nothing heavy; LAMMPS is loaded (with the mpich wheel's libmpi preloaded)
when the first simulation starts.  SI units everywhere.
"""
from .deck import Model
from .errors import LmpdemError, ParameterError, StabilityError
from .loading import Displace, Force, Hold, Move, Orbit, Stage
from .material import CONCRETE, Material
from .scene import Scene
from .simulation import Simulation

__version__ = "0.1.0"
__all__ = ["CONCRETE", "Displace", "Force", "Hold", "LmpdemError", "Material", "Model", "Move",
           "Orbit", "ParameterError", "Scene", "Simulation", "Stage", "StabilityError"]
