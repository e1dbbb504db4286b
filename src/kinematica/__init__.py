"""kinematica: kinematic and dynamic analysis of planar machines and mechanisms.

Layers import downward only: ``model`` -> ``kinematics`` -> faces (``cli``, ``report``).
"""

from .errors import AssemblyError, KinematicaError, MechanismFileError, MobilityError, ModelError
from .kinematics import KinematicResult, mobility, solve_pose, solve_sweep
from .model import Mechanism, MechanismSpec, compile_mechanism, load_mechanism, save_mechanism

__version__ = "0.1.0"

__all__ = [
    "AssemblyError", "KinematicResult", "KinematicaError", "Mechanism", "MechanismFileError",
    "MechanismSpec", "MobilityError", "ModelError", "compile_mechanism", "load_mechanism", "mobility",
    "save_mechanism", "solve_pose", "solve_sweep",
]
