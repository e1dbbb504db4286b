"""kinematica: kinematic and dynamic analysis of planar machines and mechanisms.

Layers import downward only: ``model`` -> ``kinematics`` -> faces (``cli``, ``report``).
"""

from .errors import AssemblyError, KinematicaError, MechanismFileError, MobilityError, ModelError
from .kinematics import KinematicResult, mobility, solve_pose, solve_sweep
from .model import Mechanism, MechanismSpec, compile_mechanism, load_mechanism, save_mechanism

__version__ = "0.1.0"


def _attach_notebook_display():
    """Jupyter display for mechanisms and results; the drawing code loads only when shown."""

    def method(name):
        def show(self):
            from .report import notebook

            return getattr(notebook, name)(self)

        show.__name__ = name
        return show

    Mechanism._repr_png_ = method("mechanism_png")
    Mechanism._repr_html_ = method("mechanism_html")
    KinematicResult._repr_png_ = method("result_png")
    KinematicResult._repr_html_ = method("result_html")


_attach_notebook_display()

__all__ = [
    "AssemblyError", "KinematicResult", "KinematicaError", "Mechanism", "MechanismFileError",
    "MechanismSpec", "MobilityError", "ModelError", "compile_mechanism", "load_mechanism", "mobility",
    "save_mechanism", "solve_pose", "solve_sweep",
]
