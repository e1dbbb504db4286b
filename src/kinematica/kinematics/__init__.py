"""Layer 2: constraint equations and their solution (positions, velocities, accelerations)."""

from .constraints import evaluate as evaluate_constraints
from .designs import DesignBatch, with_designs
from .dyads import DyadPlan, build_plan
from .mobility import Mobility, mobility
from .newton import accelerations, assemble, newton_positions, velocities
from .results import (
    NEAR_SINGULAR,
    NOT_ASSEMBLED,
    NOT_CONVERGED,
    OK,
    STATUS_NAMES,
    KinematicResult,
    Passage,
    point_kinematics,
)
from .sweep import METHODS, check_drivers, dyad_plan, solve_pose, solve_positions, solve_sweep, sweep_times

__all__ = [
    "DesignBatch",
    "DyadPlan",
    "KinematicResult",
    "METHODS",
    "Mobility",
    "NEAR_SINGULAR",
    "Passage",
    "NOT_ASSEMBLED",
    "NOT_CONVERGED",
    "OK",
    "STATUS_NAMES",
    "accelerations",
    "assemble",
    "build_plan",
    "check_drivers",
    "dyad_plan",
    "evaluate_constraints",
    "mobility",
    "newton_positions",
    "point_kinematics",
    "solve_pose",
    "solve_positions",
    "solve_sweep",
    "sweep_times",
    "velocities",
    "with_designs",
]
