"""Errors of the gears module, all under :class:`kinematica.errors.KinematicaError`.

They are bad-input errors (the CLI maps them to exit code 2) and each lists
every problem found, naming what was expected and what came.
"""

from __future__ import annotations

from ..errors import KinematicaError


class GearError(KinematicaError, ValueError):
    """Root of the gears module's errors; ``problems`` lists every problem found.

    Parameters
    ----------
    what : str
        What was being checked, e.g. ``"gear pair pinion–wheel"``.
    problems : list of str
        One sentence per problem.
    """

    def __init__(self, what: str, problems):
        self.what = what
        self.problems = [problems] if isinstance(problems, str) else list(problems)
        n = len(self.problems)
        if n == 1:
            super().__init__(f"{what}: {self.problems[0]}")
        else:
            super().__init__(f"{what}: {n} problems:\n" + "\n".join("  " + p for p in self.problems))


class GearGeometryError(GearError):
    """A gear's numbers do not describe a gear (teeth, module, pressure angle, pointed teeth)."""


class InterferenceError(GearError):
    """Two gears interfere, undercut, jam or do not keep contact (contact ratio below 1)."""


class TrainError(GearError):
    """A gear train does not close: unknown gears, shafts not connected, loops that lock."""


class PlanetaryAssemblyError(GearError):
    """A planetary set cannot be assembled (coaxiality, equal spacing, planets that clash)."""


class DesignError(GearError):
    """No tooth counts in the given ranges meet the target and the constraints."""


class GearFileError(GearError):
    """A gear file could not be read or validated; problems carry file, line and field."""
