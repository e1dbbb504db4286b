"""Errors of the cams module, under :class:`kinematica.errors.KinematicaError`."""

from __future__ import annotations

from ..errors import ModelError


class CamError(ModelError):
    """A cam description is invalid; carries every problem found (each with its location).

    Attributes
    ----------
    problems : list of Problem
    source : str or None
        File name, when the description came from a file.
    """

    what = "cam description"


class CamFileError(CamError):
    """A cam file could not be read, parsed or validated."""

    what = "cam file"


class UndercutError(CamError):
    """The cam surface undercuts (a cusp): the follower cannot trace the programmed motion.

    Attributes
    ----------
    cam_angles : ndarray
        Cam angles where it happens, rad.
    """

    what = "cam profile"

    def __init__(self, problems, source=None, cam_angles=()):
        super().__init__(problems, source)
        self.cam_angles = cam_angles
