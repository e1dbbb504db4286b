"""Layer 3: mass properties in use, forces, inverse and direct dynamics of planar mechanisms."""

from .inverse import ForceResult, inverse_dynamics
from .system import applied_forces, check_masses, energies, energy_rates, mass_matrix, quadratic_velocity_forces

__all__ = ["ForceResult", "applied_forces", "check_masses", "energies", "energy_rates", "inverse_dynamics",
           "mass_matrix", "quadratic_velocity_forces"]
