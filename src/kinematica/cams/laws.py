"""Normalised follower motion laws: unit rise over unit duration, exact derivatives.

Every law is a :class:`PiecewiseLaw`: on each piece of ``u in [0, 1]`` the
displacement is a polynomial plus a sum of sinusoids, so its derivatives of
any order are exact closed forms (no numerical differentiation).  A law gives
``y(u)`` with ``y(0) = 0`` and ``y(1) = 1`` (``0`` for the dwell) and its
derivatives with respect to ``u``; :mod:`kinematica.cams.program` scales them
by the rise ``h`` and the duration ``beta`` of a segment (``S = h y``,
``V = h y'/beta``, ``A = h y''/beta**2``, ``J = h y'''/beta**3``).

The peak coefficients ``C_v = max|y'|``, ``C_a = max|y''|``, ``C_j = max|y'''|``
(cycloidal: 2, 2 pi, 4 pi**2) are computed from the exact derivatives.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from functools import cached_property

import numpy as np


@dataclass(frozen=True)
class Piece:
    """``y(u) = sum(poly[k] u**k) + sum(B sin(w u + p) for B, w, p in trig)`` on ``[lo, hi]``."""

    lo: float
    hi: float
    poly: tuple[float, ...]
    trig: tuple[tuple[float, float, float], ...] = ()

    def derivative(self) -> Piece:
        poly = tuple(k * c for k, c in enumerate(self.poly))[1:] or (0.0,)
        trig = tuple((b * w, w, p + math.pi / 2) for b, w, p in self.trig)
        return Piece(self.lo, self.hi, poly, trig)

    def integral(self) -> Piece:
        """An antiderivative (integration constant 0)."""
        poly = (0.0,) + tuple(c / (k + 1) for k, c in enumerate(self.poly))
        trig = tuple((b / w, w, p - math.pi / 2) for b, w, p in self.trig)
        return Piece(self.lo, self.hi, poly, trig)

    def shifted(self, c0=0.0, c1=0.0, scale=1.0) -> Piece:
        """``scale * y + c0 + c1 u``."""
        poly = [scale * c for c in self.poly] + [0.0] * max(0, 2 - len(self.poly))
        poly[0] += c0
        poly[1] += c1
        return Piece(self.lo, self.hi, tuple(poly), tuple((scale * b, w, p) for b, w, p in self.trig))

    def __call__(self, u):
        u = np.asarray(u, dtype=float)
        out = np.polynomial.polynomial.polyval(u, self.poly)
        for b, w, p in self.trig:
            out = out + b * np.sin(w * u + p)
        return out


@dataclass(frozen=True)
class PiecewiseLaw:
    """A normalised motion law made of :class:`Piece` s covering ``[0, 1]``.

    Attributes
    ----------
    name : str
    pieces : tuple of Piece
        Consecutive, covering ``[0, 1]``.
    """

    name: str
    pieces: tuple[Piece, ...]
    description: str = field(default="", compare=False)

    @cached_property
    def _derivs(self):
        out = [self.pieces]
        for _ in range(4):
            out.append(tuple(p.derivative() for p in out[-1]))
        return out

    def evaluate(self, u, order: int = 3):
        """``y`` and its derivatives up to *order* (at most 4) at ``u``.

        Parameters
        ----------
        u : array_like, shape (n,)
            Normalised time in ``[0, 1]`` (clipped).

        Returns
        -------
        ndarray, shape (order + 1, n)
            ``y, y', y'', y''', ...`` (per unit of ``u``).  At a break between
            pieces the right-hand piece is used (the left one at ``u = 1``).
        """
        u = np.clip(np.atleast_1d(np.asarray(u, dtype=float)), 0.0, 1.0)
        edges = np.array([p.hi for p in self.pieces[:-1]])
        k = np.searchsorted(edges, u, side="right")
        out = np.zeros((order + 1,) + u.shape)
        for n in range(order + 1):
            pieces = self._derivs[n]
            for m, p in enumerate(pieces):
                sel = k == m
                if np.any(sel):
                    out[n, sel] = p(u[sel])
        return out

    @cached_property
    def peaks(self) -> dict[str, float]:
        """Peak coefficients ``{"velocity": C_v, "acceleration": C_a, "jerk": C_j}``.

        Maxima of ``|y'|``, ``|y''|``, ``|y'''|`` over ``[0, 1]``, located on a
        dense grid and refined to round-off with the next derivative's root.
        """
        from scipy.optimize import brentq

        out = {}
        u = np.linspace(0.0, 1.0, 4001)
        for n, key in ((1, "velocity"), (2, "acceleration"), (3, "jerk")):
            vals = np.abs(self.evaluate(u, n + 1))
            best = float(np.max(vals[n]))
            # refine interior extremes: roots of the next derivative inside each piece
            d = self.evaluate(u, n + 1)
            for m in np.nonzero(np.sign(d[n + 1][:-1]) * np.sign(d[n + 1][1:]) < 0)[0]:
                f = lambda x: float(self.evaluate([x], n + 1)[n + 1, 0])  # noqa: E731
                try:
                    r = brentq(f, u[m], u[m + 1], xtol=1e-15)
                except ValueError:
                    continue
                best = max(best, float(abs(self.evaluate([r], n)[n, 0])))
            for p in self.pieces:  # ends of pieces, from both sides
                for x in (p.lo, p.hi):
                    best = max(best, float(abs(self._derivs[n][self.pieces.index(p)](x))))
            out[key] = best
        return out


def _integrate_shape(name, accel_pieces, description=""):
    """Build a law from its acceleration shape: integrate twice with y(0)=y'(0)=0, scale to y(1)=1."""
    vel, disp = [], []
    v0 = s0 = 0.0
    for a in accel_pieces:
        v = a.integral()
        v = v.shifted(c0=v0 - float(v(a.lo)))
        s = v.integral()
        s = s.shifted(c0=s0 - float(s(a.lo)))
        vel.append(v)
        disp.append(s)
        v0, s0 = float(v(a.hi)), float(s(a.hi))
    return PiecewiseLaw(name, tuple(p.shifted(scale=1.0 / s0) for p in disp), description)


def _poly(name, coeffs, description=""):
    return PiecewiseLaw(name, (Piece(0.0, 1.0, tuple(float(c) for c in coeffs)),), description)


TWO_PI = 2 * math.pi
FOUR_PI = 4 * math.pi

DWELL = PiecewiseLaw("dwell", (Piece(0.0, 1.0, (0.0,)),), "no motion")
UNIFORM_VELOCITY = _poly("uniform_velocity", (0.0, 1.0), "constant velocity: y = u (infinite acceleration at its ends)")
PARABOLIC = PiecewiseLaw(
    "parabolic",
    (
        Piece(0.0, 0.5, (0.0, 0.0, 2.0)),
        Piece(0.5, 1.0, (-1.0, 4.0, -2.0)),
    ),
    "constant acceleration (parabolic): y = 2u² then 1 - 2(1 - u)²; jerk infinite at u = 0, 1/2, 1",
)
SIMPLE_HARMONIC = PiecewiseLaw(
    "simple_harmonic",
    (Piece(0.0, 1.0, (0.5,), ((-0.5, math.pi, math.pi / 2),)),),
    "simple harmonic: y = (1 - cos(pi u))/2; acceleration jumps at its ends",
)
CYCLOIDAL = PiecewiseLaw(
    "cycloidal",
    (Piece(0.0, 1.0, (0.0, 1.0), ((-1.0 / TWO_PI, TWO_PI, 0.0),)),),
    "cycloidal: y = u - sin(2 pi u)/(2 pi)",
)
POLY_345 = _poly("polynomial_345", (0, 0, 0, 10, -15, 6), "3-4-5 polynomial: y = 10u³ - 15u⁴ + 6u⁵")
POLY_4567 = _poly(
    "polynomial_4567", (0, 0, 0, 0, 35, -84, 70, -20), "4-5-6-7 polynomial: y = 35u⁴ - 84u⁵ + 70u⁶ - 20u⁷"
)
MODIFIED_TRAPEZOID = _integrate_shape(
    "modified_trapezoid",
    (
        Piece(0.0, 1 / 8, (0.0,), ((1.0, FOUR_PI, 0.0),)),
        Piece(1 / 8, 3 / 8, (1.0,)),
        Piece(3 / 8, 5 / 8, (0.0,), ((1.0, FOUR_PI, math.pi / 2 - FOUR_PI * 3 / 8),)),
        Piece(5 / 8, 7 / 8, (-1.0,)),
        Piece(7 / 8, 1.0, (0.0,), ((1.0, FOUR_PI, -FOUR_PI),)),  # -sin(4 pi (1 - u)) = sin(4 pi u - 4 pi)
    ),
    "modified trapezoid: sine ramps over 1/8, constant acceleration over 1/4",
)
MODIFIED_SINE = _integrate_shape(
    "modified_sine",
    (
        Piece(0.0, 1 / 8, (0.0,), ((1.0, FOUR_PI, 0.0),)),
        Piece(1 / 8, 7 / 8, (0.0,), ((1.0, FOUR_PI / 3, math.pi / 2 - FOUR_PI / 3 / 8),)),
        Piece(7 / 8, 1.0, (0.0,), ((1.0, FOUR_PI, -FOUR_PI),)),
    ),
    "modified sine: quarter-period sine of period 1/2 at the ends, 3/2 in the middle",
)

#: every named law, by the name used in cam files
LAWS: dict[str, PiecewiseLaw] = {
    law.name: law
    for law in (
        DWELL,
        UNIFORM_VELOCITY,
        PARABOLIC,
        SIMPLE_HARMONIC,
        CYCLOIDAL,
        POLY_345,
        POLY_4567,
        MODIFIED_TRAPEZOID,
        MODIFIED_SINE,
    )
}
ALIASES = {
    "constant_velocity": "uniform_velocity",
    "constant_acceleration": "parabolic",
    "harmonic": "simple_harmonic",
    "shm": "simple_harmonic",
    "345": "polynomial_345",
    "4567": "polynomial_4567",
}


def get_law(name: str) -> PiecewiseLaw:
    """The law named *name* (or an alias such as ``"345"``); ``KeyError`` listing the names otherwise."""
    key = ALIASES.get(name, name)
    if key not in LAWS:
        raise KeyError(f"unknown motion law {name!r}; choose one of {', '.join(LAWS)} or 'polynomial'")
    return LAWS[key]


def polynomial_from_conditions(start: dict, end: dict, beta: float, name="polynomial") -> tuple[np.ndarray, int]:
    """Coefficients of the lowest-degree polynomial meeting boundary conditions.

    Parameters
    ----------
    start, end : dict
        Conditions at the segment's start and end, keys among ``"s"``, ``"v"``,
        ``"a"``, ``"j"`` (displacement, and its 1st–3rd derivatives per radian
        of cam angle), values in SI (m or rad of follower; per rad of cam).
    beta : float
        Duration of the segment, rad of cam angle.

    Returns
    -------
    coeffs : ndarray, shape (n,)
        ``S(x) = sum(coeffs[k] x**k)`` with ``x`` the cam angle from the
        segment's start, rad.
    n : int
        Number of conditions (degree ``n - 1``).

    Raises
    ------
    ValueError
        With no condition, or a singular system.
    """
    order = {"s": 0, "v": 1, "a": 2, "j": 3}
    rows, rhs = [], []
    for x, conds in ((0.0, start), (beta, end)):
        for key, val in conds.items():
            if val is None:
                continue
            rows.append((x, order[key]))
            rhs.append(float(val))
    n = len(rows)
    if n == 0:
        raise ValueError("a polynomial segment needs boundary conditions")
    M = np.zeros((n, n))
    for r, (x, d) in enumerate(rows):
        for k in range(d, n):
            M[r, k] = math.factorial(k) / math.factorial(k - d) * x ** (k - d)
    try:
        c = np.linalg.solve(M, np.array(rhs))
    except np.linalg.LinAlgError:
        raise ValueError("the boundary conditions do not determine a polynomial (singular system)") from None
    return c, n
