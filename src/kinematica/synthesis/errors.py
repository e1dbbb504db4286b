"""The error of the synthesis package (under the root :class:`~kinematica.errors.KinematicaError`)."""

from __future__ import annotations

from ..errors import KinematicaError


class SynthesisError(KinematicaError, ValueError):
    """A synthesis problem is ill-posed: bad input, too few points, or no real solution."""
