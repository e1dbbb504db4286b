"""Cams and the Geneva mechanism.

* :mod:`~kinematica.cams.laws` — normalised motion laws with exact derivatives and peak coefficients;
* :mod:`~kinematica.cams.program` — segments stitched over 360°, SVAJ, continuity report;
* :mod:`~kinematica.cams.profile` — disk-cam synthesis for five follower types, pressure angle,
  curvature, undercut, base-circle sizing, the polar pitch curve of the planar cam joint;
* :mod:`~kinematica.cams.export` — CSV, DXF (ezdxf), SVG;
* :mod:`~kinematica.cams.geneva` — the external Geneva drive;
* :mod:`~kinematica.cams.files` — cam files (YAML/JSON, units, line numbers).
"""

from .errors import CamError, CamFileError, UndercutError
from .files import CamDesign, design_from_data, load_cam
from .geneva import GenevaGeometry, GenevaMotion, geneva_geometry, geneva_motion, geneva_peaks
from .laws import LAWS, PiecewiseLaw, get_law, polynomial_from_conditions
from .profile import CamProfile, Follower, PitchCurve, cam_profile, pitch_curve, size_base_circle
from .program import Junction, MotionProgram, Segment, SegmentDef, motion_program

__all__ = [
    "LAWS",
    "CamDesign",
    "CamError",
    "CamFileError",
    "CamProfile",
    "Follower",
    "GenevaGeometry",
    "GenevaMotion",
    "Junction",
    "MotionProgram",
    "PiecewiseLaw",
    "PitchCurve",
    "Segment",
    "SegmentDef",
    "UndercutError",
    "cam_profile",
    "design_from_data",
    "geneva_geometry",
    "geneva_motion",
    "geneva_peaks",
    "get_law",
    "load_cam",
    "motion_program",
    "pitch_curve",
    "polynomial_from_conditions",
    "size_base_circle",
]
