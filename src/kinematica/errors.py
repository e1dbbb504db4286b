"""Exceptions of kinematica, all under one root class.

Two tiers (see docs/architecture.md):

* bad input raises at once, naming what was expected and what came
  (:class:`MechanismFileError`, :class:`ModelError`, :class:`MobilityError`);
* a numerical failure of one pose raises :class:`AssemblyError`; inside a
  sweep it becomes NaN plus a per-sample status flag in the result instead.
"""

from __future__ import annotations

from dataclasses import dataclass


class KinematicaError(Exception):
    """Root of every error kinematica raises on purpose."""


@dataclass(frozen=True)
class Problem:
    """One thing wrong with a mechanism description.

    Attributes
    ----------
    location : tuple of str or int
        Path of the offending field, e.g. ``("joints", "A", "at")``.
    message : str
        What was expected and what was found.
    line : int or None
        1-based line in the source file, when the description came from one.
    """

    location: tuple
    message: str
    line: int | None = None

    def format(self, source: str | None = None) -> str:
        where = ".".join(str(p) for p in self.location) or "(top level)"
        prefix = ""
        if source is not None:
            prefix = f"{source}:{self.line}: " if self.line else f"{source}: "
        elif self.line:
            prefix = f"line {self.line}: "
        return f"{prefix}{where}: {self.message}"


class ModelError(KinematicaError, ValueError):
    """A description (mechanism, cam, sweep, ...) is invalid; carries every problem found at once.

    Subclasses name what they describe in ``what``; a single message may be given as a string.
    """

    what = "mechanism description"

    def __init__(self, problems: list[Problem] | str, source: str | None = None):
        if isinstance(problems, str):
            problems = [Problem((), problems)]
        self.problems = list(problems)
        self.source = source
        n = len(self.problems)
        head = f"{source}: " if source else ""
        lines = [f"{head}{n} problem{'s' if n != 1 else ''} in the {self.what}:"]
        lines += ["  " + p.format(source) for p in self.problems]
        super().__init__("\n".join(lines))


class MechanismFileError(ModelError):
    """A mechanism file could not be read, parsed or validated."""


class MobilityError(KinematicaError, ValueError):
    """The drivers do not match the mechanism's degrees of freedom."""


class AssemblyError(KinematicaError, RuntimeError):
    """A pose cannot be assembled, or Newton's method did not converge.

    Attributes
    ----------
    time : float or None
        Time of the failing pose, s.
    residual : float or None
        Largest constraint residual when the solver stopped.
    constraint : str or None
        Name of the joint or driver with the largest residual.
    """

    def __init__(self, message, *, time=None, residual=None, constraint=None):
        super().__init__(message)
        self.time = time
        self.residual = residual
        self.constraint = constraint


class UnsupportedError(KinematicaError, NotImplementedError):
    """The model declares an element that this solver does not handle yet."""


class ResourceLimitError(KinematicaError, ValueError):
    """A request would need more memory or time than the budget allows (see :mod:`kinematica.budget`).

    Raised before anything is allocated; the message states the estimate, the budget and the remedy.
    """
