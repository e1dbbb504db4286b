"""Gears and gear trains: involute geometry, tooth profiles, trains, planetary sets, design.

See docs/gears.md.  Lengths in m, angles in rad, speeds in rad/s unless a
name says otherwise (``rpm`` inputs are converted by the file reader).
"""

from .errors import (
    DesignError,
    GearError,
    GearFileError,
    GearGeometryError,
    InterferenceError,
    PlanetaryAssemblyError,
    TrainError,
)
from .involute import (
    ISO_53_A,
    BasicRack,
    GearPair,
    InvoluteGear,
    inverse_involute,
    involute,
    max_gear_teeth,
    min_pinion_teeth,
    module_from_diametral_pitch,
    nearest_standard_module,
    spur_pair,
    standard_diametral_pitches,
    standard_modules,
)

__all__ = [
    "BasicRack",
    "DesignError",
    "GearError",
    "GearFileError",
    "GearGeometryError",
    "GearPair",
    "ISO_53_A",
    "InterferenceError",
    "InvoluteGear",
    "PlanetaryAssemblyError",
    "TrainError",
    "involute",
    "inverse_involute",
    "max_gear_teeth",
    "min_pinion_teeth",
    "module_from_diametral_pitch",
    "nearest_standard_module",
    "spur_pair",
    "standard_diametral_pitches",
    "standard_modules",
]
