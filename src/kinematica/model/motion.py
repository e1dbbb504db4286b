"""Input motions: a driver's value and its first two time derivatives.

Every motion is a function of time ``t`` (s) that returns the driver value and
its exact first and second derivatives, vectorised over any array of times.
Values are in SI: rad for angle drivers, m for travel drivers.
"""

from __future__ import annotations

import abc
from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np


class Motion(abc.ABC):
    """Base class of input motions."""

    @abc.abstractmethod
    def evaluate(self, t):
        """Value, velocity and acceleration of the input at times *t*.

        Parameters
        ----------
        t : array_like, shape (...)
            Times, s.

        Returns
        -------
        value, rate, rate2 : ndarray, shape (...)
            Input value (rad or m), its first (rad/s or m/s) and second
            (rad/s² or m/s²) time derivatives.
        """

    @property
    def period(self) -> float | None:
        """Time for one full revolution (angle drivers at constant speed), s."""
        return None

    @property
    def span(self) -> float | None:
        """Natural duration of the motion (a rise), s."""
        return None


@dataclass(frozen=True)
class ConstantSpeed(Motion):
    """``value = start + speed * t``."""

    start: float
    speed: float

    def evaluate(self, t):
        t = np.asarray(t, dtype=float)
        return self.start + self.speed * t, np.full_like(t, self.speed), np.zeros_like(t)

    @property
    def period(self):
        return 2 * np.pi / abs(self.speed) if self.speed != 0 else None


@dataclass(frozen=True)
class ConstantAcceleration(Motion):
    """``value = start + speed * t + acceleration * t**2 / 2``."""

    start: float
    speed: float
    acceleration: float

    def evaluate(self, t):
        t = np.asarray(t, dtype=float)
        return (
            self.start + self.speed * t + 0.5 * self.acceleration * t * t,
            self.speed + self.acceleration * t,
            np.full_like(t, self.acceleration),
        )


@dataclass(frozen=True)
class TableMotion(Motion):
    """A tabulated input, interpolated by a C2 cubic spline.

    ``periodic=True`` makes the spline periodic (values must then repeat at
    the ends, up to a whole number of turns for an angle when
    ``turns_per_period`` is given).
    """

    time: tuple
    value: tuple
    periodic: bool = False
    _spline: object = field(default=None, compare=False, repr=False)

    def __post_init__(self):
        from scipy.interpolate import CubicSpline

        t = np.asarray(self.time, dtype=float)
        v = np.asarray(self.value, dtype=float)
        if self.periodic:
            # a periodic spline of the increment beyond the linear trend
            trend = (v[-1] - v[0]) / (t[-1] - t[0])
            spline = CubicSpline(t, v - trend * (t - t[0]), bc_type="periodic")
        else:
            trend = 0.0
            spline = CubicSpline(t, v, bc_type="not-a-knot")
        object.__setattr__(self, "_spline", (spline, trend, float(t[0]), float(t[-1] - t[0])))

    def evaluate(self, t):
        spline, trend, t0, span = self._spline
        t = np.asarray(t, dtype=float)
        if self.periodic:
            k = np.floor((t - t0) / span)
            tt = t - k * span
            base = trend * (tt - t0) + trend * span * k
        else:
            tt, base = t, 0.0
        return spline(tt) + base, spline(tt, 1) + trend, spline(tt, 2)


@dataclass(frozen=True)
class ExpressionMotion(Motion):
    """A closed-form input written as text in the time ``t`` (SI units).

    The text is read by the safe expression language (:mod:`kinematica.model.expressions`):
    numbers, ``t``, ``pi``, ``e``, ``+ - * / **`` and the documented functions; nothing
    else is accepted and nothing is evaluated as code.  The derivatives are exact
    (forward-mode differentiation of the checked tree, cross-checked against sympy in the tests).
    Example: ``"0.5 + 2*pi*t + 0.1*sin(4*pi*t)"``.

    Raises
    ------
    ExpressionError
        (a :class:`~kinematica.errors.ModelError`, also a ``ValueError``) naming the refused construct.
    """

    expression: str
    _funcs: object = field(default=None, compare=False, repr=False)

    def __post_init__(self):
        from .expressions import parse_expression

        e = parse_expression(self.expression, ("t",), description="the time t")
        object.__setattr__(self, "_funcs", e)

    def evaluate(self, t):
        return self._funcs.derivatives(np.asarray(t, dtype=float))


@dataclass(frozen=True)
class FunctionMotion(Motion):
    """A user-supplied Python motion (API only).

    Parameters
    ----------
    value, rate, rate2 : callable
        Vectorised functions of time returning the input value and its first
        and second derivatives, SI units.
    """

    value: Callable
    rate: Callable
    rate2: Callable

    def evaluate(self, t):
        t = np.asarray(t, dtype=float)
        return tuple(
            np.broadcast_to(np.asarray(f(t), dtype=float), t.shape).copy() for f in (self.value, self.rate, self.rate2)
        )


#: rise laws of :class:`RiseMotion`: (position, velocity, acceleration) of a unit rise over unit time
def _law_constant_speed(u):
    return u, np.ones_like(u), np.zeros_like(u)


def _law_constant_acceleration(u):
    first = u < 0.5
    s = np.where(first, 2 * u * u, 1 - 2 * (1 - u) ** 2)
    v = np.where(first, 4 * u, 4 * (1 - u))
    a = np.where(first, 4.0, -4.0)
    return s, v, a


def _law_harmonic(u):
    return 0.5 * (1 - np.cos(np.pi * u)), 0.5 * np.pi * np.sin(np.pi * u), 0.5 * np.pi**2 * np.cos(np.pi * u)


def _law_cycloidal(u):
    w = 2 * np.pi * u
    return u - np.sin(w) / (2 * np.pi), 1 - np.cos(w), 2 * np.pi * np.sin(w)


RISE_LAWS = {
    "constant_speed": _law_constant_speed,
    "constant_acceleration": _law_constant_acceleration,
    "harmonic": _law_harmonic,
    "cycloidal": _law_cycloidal,
}


@dataclass(frozen=True)
class RiseMotion(Motion):
    """The input moved from ``start`` to ``stop`` in ``duration`` by a rise law, then held.

    Laws (seeds/001 "Input motion specification"), for ``u = t / duration``:

    * ``constant_speed``: ``s = u`` (infinite acceleration at the ends);
    * ``constant_acceleration``: ``s = 2u²`` to mid-rise, then ``1 - 2(1-u)²``;
    * ``harmonic``: ``s = (1 - cos(pi u)) / 2``;
    * ``cycloidal``: ``s = u - sin(2 pi u) / (2 pi)`` (zero velocity and acceleration at both ends).

    Before ``t = 0`` and after ``duration`` the input dwells at ``start`` / ``stop``.
    """

    start: float
    stop: float
    duration: float
    law: str = "cycloidal"

    def __post_init__(self):
        if self.law not in RISE_LAWS:
            raise ValueError(f"unknown rise law {self.law!r}; choose one of {', '.join(RISE_LAWS)}")
        if not self.duration > 0:
            raise ValueError(f"the rise duration must be positive, got {self.duration!r} s")

    def evaluate(self, t):
        t = np.asarray(t, dtype=float)
        u = np.clip(t / self.duration, 0.0, 1.0)
        s, v, a = RISE_LAWS[self.law](u)
        inside = (t >= 0) & (t <= self.duration)
        h = self.stop - self.start
        return (
            self.start + h * s,
            np.where(inside, h * v / self.duration, 0.0),
            np.where(inside, h * a / self.duration**2, 0.0),
        )

    @property
    def span(self):
        return self.duration
