"""Errors of the cams module, under :class:`kinematica.errors.KinematicaError`."""

from __future__ import annotations

from ..errors import KinematicaError, Problem


class CamError(KinematicaError, ValueError):
    """A cam description is invalid; carries every problem found (each with its location).

    Attributes
    ----------
    problems : list of Problem
    source : str or None
        File name, when the description came from a file.
    """

    what = "cam description"

    def __init__(self, problems, source: str | None = None):
        if isinstance(problems, str):
            problems = [Problem((), problems)]
        self.problems = list(problems)
        self.source = source
        n = len(self.problems)
        head = f"{source}: " if source else ""
        lines = [f"{head}{n} problem{'s' if n != 1 else ''} in the {self.what}:"]
        lines += ["  " + p.format(source) for p in self.problems]
        super().__init__("\n".join(lines))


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
