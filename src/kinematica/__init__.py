"""kinematica: kinematic and dynamic analysis of planar machines and mechanisms.

Layers import downward only (docs/architecture.md, "Layers"; tests/test_layers.py enforces it):
leaves (``errors``, ``units``, ``budget``, ``_version``) -> ``model`` -> ``kinematics`` -> ``dynamics`` ->
domain packages (``cams``, ``gears``, ``spatial``, ``synthesis``, ``sweeps``) -> faces (``report``, ``cli``).
This root is the top: it is the public API and plugs the cams package into the model's cam joint.
"""

from ._version import __version__
from .errors import AssemblyError, KinematicaError, MechanismFileError, MobilityError, ModelError
from .kinematics import KinematicResult, mobility, solve_pose, solve_sweep
from .model import Mechanism, MechanismSpec, compile_mechanism, load_mechanism, save_mechanism
from .model.mechanism import provide_cam_contacts


def _cam_contact(profile, source=None):
    """The cams package's geometry for a cam joint (docs/architecture.md, "Cam and gear joints")."""
    from .cams.joint import cam_contact  # the cams package loads with the first cam joint compiled

    return cam_contact(profile, source)


# The model declares the cam joint and what it needs; the cams package (a layer above) provides it.
provide_cam_contacts(_cam_contact)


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
    "AssemblyError",
    "KinematicResult",
    "KinematicaError",
    "Mechanism",
    "MechanismFileError",
    "MechanismSpec",
    "MobilityError",
    "ModelError",
    "compile_mechanism",
    "load_mechanism",
    "mobility",
    "__version__",
    "save_mechanism",
    "solve_pose",
    "solve_sweep",
]
