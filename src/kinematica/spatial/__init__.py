"""Serial chains (arms, legs): models, kinematics, dynamics, simulation.

``model`` (frozen :class:`SerialChain`, DH/URDF/arm-file builders, mass properties) →
``kinematics`` (forward kinematics, Jacobians, point motion) and ``dynamics`` (RNEA, CRBA,
ABA, Coriolis, gravity, energies, Horn's coefficients) → ``simulation`` (solve_ivp under
torques or controllers).  See docs/spatial.md.
"""

from .catalogue import CATALOGUE, horn_chain, puma560, scheinman_arm
from .dynamics import (HornCoefficients, TorqueComponents, christoffel_symbols, coriolis_matrix, coriolis_vector,
                       forward_dynamics, gravity_torques, horn_coefficients, inverse_dynamics, kinetic_energy,
                       mass_matrix, mass_matrix_derivatives, potential_energy, torque_components)
from .kinematics import (PointKinematics, analytic_jacobian, forward_kinematics, jacobian, jacobian_derivative,
                         joint_frames, point_kinematics)
from .model import (DH, ArmModelError, Joint, Link, SerialChain, Shape, StateError, box, build_chain, dh_chain,
                    dh_joint, link, point_mass, rigid_body, solid_cylinder, thin_rod)

__all__ = [
    "CATALOGUE", "DH", "ArmModelError", "HornCoefficients", "Joint", "Link", "PointKinematics", "SerialChain",
    "Shape", "StateError", "TorqueComponents", "analytic_jacobian", "box", "build_chain", "christoffel_symbols",
    "coriolis_matrix", "coriolis_vector", "dh_chain", "dh_joint", "forward_dynamics", "forward_kinematics",
    "gravity_torques", "horn_chain", "horn_coefficients", "inverse_dynamics", "jacobian", "jacobian_derivative",
    "joint_frames", "kinetic_energy", "link", "mass_matrix", "mass_matrix_derivatives", "point_kinematics",
    "point_mass", "potential_energy", "puma560", "rigid_body", "scheinman_arm", "solid_cylinder", "thin_rod",
    "torque_components",
]
